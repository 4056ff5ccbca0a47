//! `footlight check`: the command-line face of [`crate::check`].

use crate::check::{self, CheckJob, FrameResult, Outcome, Thresholds};
use crate::cli::{Annotate, CheckArgs};
use crate::output::frame_file_name;
use crate::render::ShaderSource;
use crate::Error;

pub fn run(args: &CheckArgs) -> anyhow::Result<()> {
    let job = CheckJob {
        scenes: args.scenes.clone(),
        golden: args.golden.clone(),
        report: args.report.clone(),
        junit: args.junit.clone(),
        update: args.update,
        bless_with: args.bless_with,
        shard: args.shard,
        thresholds: Thresholds {
            tolerance: args.tolerance,
            allowed: args.max_pixels,
            flip_mean: args.flip_mean,
            flip_p99: args.flip_p99,
            edge_allowed: args.max_edge_pixels,
        },
        backend: args.backend.backend,
        shader: match &args.backend.shader {
            Some(path) => ShaderSource::from_file(path)?,
            None => ShaderSource::builtin(),
        },
        limits: args.limits.limits(),
    };
    let results = check::run(&job)?;
    for r in &results {
        if r.failed() || job.update {
            eprintln!("{}", r.line(&job.golden));
        }
    }
    if args.annotate == Some(Annotate::Github) {
        for r in results.iter().filter(|r| r.failed()) {
            println!("{}", github_annotation(r, &job));
        }
    }
    let tally = Tally::of(&results);
    // Every output is attempted, whatever another's fate; the first failure is reported
    // after the summary.
    let mut output_errors: Vec<anyhow::Error> = Vec::new();
    if let Some(path) = &job.junit {
        if let Err(e) = check::junit::write(path, &results, &job.golden) {
            output_errors.push(e.into());
        }
    }
    if let Some(dir) = job.report.as_ref().filter(|_| tally.failed() > 0) {
        match check::report::write(dir, &results, &job.golden, args.gain) {
            Ok(()) => eprintln!("report: {}", dir.join("index.html").display()),
            Err(e) => output_errors.push(e.into()),
        }
    }
    // The summary line CI systems and log readers look for.
    eprintln!("{}", tally.summary());
    if let Some(e) = output_errors.into_iter().next() {
        return Err(e);
    }
    if tally.not_checked > 0 {
        return Err(Error::Unchecked(format!(
            "{} scene(s) could not be checked (see the ERROR lines); fix them before trusting \
             the other results",
            tally.not_checked
        ))
        .into());
    }
    if tally.failed() > 0 {
        anyhow::bail!("{}", tally.reason(&job));
    }
    if !job.update {
        eprintln!("all {} frame(s) match their goldens", results.len());
    }
    Ok(())
}

/// How a check's frames fared.
struct Tally {
    total: usize,
    differ: usize,
    missing: usize,
    not_checked: usize,
}

impl Tally {
    fn of(results: &[FrameResult]) -> Self {
        let count = |f: fn(&Outcome) -> bool| results.iter().filter(|r| f(&r.outcome)).count();
        Tally {
            total: results.len(),
            differ: count(|o| matches!(o, Outcome::Fail { .. } | Outcome::SizeMismatch { .. })),
            missing: count(|o| matches!(o, Outcome::MissingGolden { .. })),
            not_checked: count(|o| matches!(o, Outcome::NotChecked(_))),
        }
    }

    fn failed(&self) -> usize {
        self.differ + self.missing + self.not_checked
    }

    /// `check: 47 passed, 1 failed` (the words CI logs are searched for), then what the
    /// failures were when some were not differences.
    fn summary(&self) -> String {
        let mut line =
            format!("check: {} passed, {} failed", self.total - self.failed(), self.failed());
        if self.missing + self.not_checked > 0 {
            line += &format!(
                " ({} differ, {} without a golden, {} scene(s) not checked)",
                self.differ, self.missing, self.not_checked
            );
        }
        line
    }

    fn reason(&self, job: &CheckJob) -> String {
        match (self.differ, self.missing) {
            (0, missing) => format!(
                "{missing} frame(s) have no golden yet; bless them with `{}`",
                job.bless_command()
            ),
            (differ, 0) => format!("{differ} of {} frame(s) differ from their goldens", self.total),
            (differ, missing) => format!(
                "{differ} of {} frame(s) differ from their goldens and {missing} have none",
                self.total
            ),
        }
    }
}

/// A GitHub Actions error annotation for a failing frame: `::error file=..,title=..::..`,
/// escaped as the workflow commands require.
fn github_annotation(r: &FrameResult, job: &CheckJob) -> String {
    let data = |t: &str| t.replace('%', "%25").replace('\r', "%0D").replace('\n', "%0A");
    let property = |t: &str| data(t).replace(':', "%3A").replace(',', "%2C");
    let file = job.scenes.join(format!("{}.rhai", r.scene));
    let title = match r.outcome {
        Outcome::NotChecked(_) => format!("footlight check: {} not checked", r.scene),
        _ => format!("footlight check: {}/{}", r.scene, frame_file_name(r.frame)),
    };
    format!(
        "::error file={},title={}::{}",
        property(&file.display().to_string()),
        property(&title),
        data(&r.line(&job.golden))
    )
}
