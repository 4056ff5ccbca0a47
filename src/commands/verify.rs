//! `footlight verify DIR`: the command-line side of [`crate::output::verify`].

use crate::cli::VerifyArgs;
use crate::frames::FrameSet;
use crate::Error;

pub fn run(args: &VerifyArgs) -> anyhow::Result<()> {
    let frames = match &args.frames {
        Some(FrameSet::Range(range)) => Some(range.clone().collect::<Vec<u32>>()),
        Some(FrameSet::List(list)) => Some(list.clone()),
        _ => None,
    };
    let verdict = crate::output::verify::verify(&args.dir, frames.as_deref())?;
    for note in &verdict.notes {
        eprintln!("note: {note}");
    }
    if verdict.problems.is_empty() {
        if !args.quiet {
            eprintln!("{}: every frame present, as recorded, from one job", verdict.summary);
        }
        return Ok(());
    }
    for problem in &verdict.problems {
        eprintln!("{problem}");
    }
    Err(Error::User(format!("{}: {} problem(s) above", verdict.summary, verdict.problems.len()))
        .into())
}
