//! `footlight compare A B`: the accuracy figures between two image files, and a
//! difference picture. Every pixel counts as interior (there is no scene to find edges in).

use std::path::PathBuf;

use glam::DVec3;

use crate::accuracy::{compare, difference_image, PixelClass};
use crate::atomic::write_atomic;
use crate::cli::CompareArgs;
use crate::image::Encoding;
use crate::output::{encode_png, read_image};

pub fn run(args: &CompareArgs) -> anyhow::Result<()> {
    let encoding = args.encoding.encoding();
    let a = read_image(&args.a, encoding)?;
    let b = read_image(&args.b, encoding)?;
    if (a.width, a.height) != (b.width, b.height) {
        anyhow::bail!(
            "{} is {}x{} but {} is {}x{}; only images of one size can be compared",
            args.a.display(),
            a.width,
            a.height,
            args.b.display(),
            b.width,
            b.height
        );
    }
    let expected: Vec<DVec3> = b.pixels.iter().map(|p| DVec3::from(p.map(f64::from))).collect();
    let figures = compare(&a, &expected, &vec![PixelClass::Interior; a.pixels.len()], encoding);
    let diff_path = args.diff.clone().unwrap_or_else(|| {
        let mut p = PathBuf::from(&args.a);
        p.set_extension("diff.png");
        p
    });
    let diff = difference_image(&a, &expected, args.gain);
    write_atomic(&diff_path, &encode_png(&diff, Encoding::Srgb)?)?;
    println!("{figures}");
    println!("difference picture (x{}): {}", args.gain, diff_path.display());
    if let Err(why) = figures.check(&args.tolerances.tolerances()) {
        anyhow::bail!("the images differ beyond the tolerances: {why}");
    }
    Ok(())
}
