//! `footlight watch`: the command-line side of [`crate::watch`]: arguments, and the
//! signals that end it (Ctrl-C, SIGTERM, SIGHUP).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use crate::cli::WatchArgs;
use crate::commands::render::job_for_scene;
use crate::watch::files::Message;
use crate::watch::{self, WatchJob};

pub fn run(args: &WatchArgs) -> anyhow::Result<()> {
    let mut render = job_for_scene(args.script.as_ref(), &args.scene)?;
    render.backend = args.backend.backend;
    render.shader = args.backend.shader.clone();
    render.format = args.format;
    render.compression = args.png_compression;
    render.limits = args.limits.limits();
    render.quiet = args.quiet;
    let job = WatchJob {
        render,
        debounce: Duration::from_millis(args.debounce),
        poll: args.poll,
        serve: args.serve,
        started_in: std::env::current_dir()
            .map_err(|e| anyhow::anyhow!("cannot read the current folder: {e}"))?,
    };

    let (sender, receiver) = std::sync::mpsc::channel();
    let stop = Arc::new(AtomicBool::new(false));
    let (flag, on_stop) = (stop.clone(), sender.clone());
    let out = job.render.out.clone();
    // The first signal ends the watch after the frame being rendered; a second one ends
    // the process at once, status.json saying so first.
    ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            watch::status::mark_stopped(&out);
            std::process::exit(130);
        }
        let _ = on_stop.send(Message::Stop);
    })
    .map_err(|e| anyhow::anyhow!("cannot handle Ctrl-C and SIGTERM: {e}"))?;
    watch::run(&job, stop, sender, receiver)?;
    Ok(())
}
