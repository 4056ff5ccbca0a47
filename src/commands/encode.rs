//! `footlight encode DIR --video FILE`: the frames of a folder as one video.

use crate::cli::EncodeArgs;
use crate::output::video::{encode_folder, EncodeJob};

pub fn run(args: &EncodeArgs) -> anyhow::Result<()> {
    let Some(video) = args.video.options() else {
        anyhow::bail!("encode needs --video FILE: the video to write");
    };
    let job =
        EncodeJob { dir: args.dir.clone(), video, fps: args.fps, allow_gaps: args.allow_gaps };
    let done = encode_folder(&job)?;
    if !args.quiet {
        let (first, last) = (done.frames[0], done.frames[done.frames.len() - 1]);
        eprintln!(
            "wrote {} frame(s) ({first} to {last}) at {} fps to {}",
            done.frames.len(),
            done.fps,
            done.video.display()
        );
    }
    Ok(())
}
