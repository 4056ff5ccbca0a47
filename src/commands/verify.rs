//! `footlight verify DIR`: the command-line side of [`crate::output::verify`].

use crate::cli::VerifyArgs;
use crate::Error;

pub fn run(args: &VerifyArgs) -> anyhow::Result<()> {
    let verdict = crate::output::verify::verify(&args.dir)?;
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
