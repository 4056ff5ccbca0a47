//! `footlight gallery`: the command-line side of [`crate::gallery`].

use crate::cli::GalleryArgs;
use crate::gallery::{self, GalleryJob};

pub fn run(args: &GalleryArgs) -> anyhow::Result<()> {
    let job = GalleryJob {
        scripts: args.scripts.clone(),
        page: args.page.clone(),
        width: args.width,
        height: args.height,
        backend: args.backend,
        quiet: args.quiet,
        animations: args.animations.map(|k| k.extension()),
    };
    let entries = gallery::run(&job)?;
    if !args.quiet {
        eprintln!(
            "gallery: {} scripts; wrote {} and {}/",
            entries.len(),
            job.page.display(),
            gallery::image_folder(&job.page).display()
        );
    }
    Ok(())
}
