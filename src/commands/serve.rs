//! `footlight serve DIR`: the preview page over a folder already on disk.

use std::time::Duration;

use crate::cli::ServeArgs;
use crate::serve::{self, Preview};

pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    if !args.dir.is_dir() {
        anyhow::bail!(
            "{} is not a folder; name a folder of frames (a render's out/ folder, a CI \
             artifact, a footlight check report)",
            args.dir.display()
        );
    }
    let preview = Preview::start(args.addr, &args.dir)?;
    eprintln!("{}", preview.announce());
    eprintln!("serving {} read-only; Ctrl-C stops", args.dir.display());
    serve::follow_folder(&preview, &args.dir, Duration::from_millis(500))
}
