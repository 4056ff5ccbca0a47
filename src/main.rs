//! The `footlight` binary: parse the command line, run the command, report.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    footlight::process::keep_freed_memory();
    footlight::process::report_panics_as_bugs();
    let _runtime_dir = footlight::process::private_runtime_dir();
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("error,wgpu_hal=off"),
    )
    .init();
    let cli = footlight::cli::Cli::parse();
    match footlight::commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            // The machine's failure (no adapter, a full disk) and a check that could not
            // check apart from the job's, so that a scheduler or CI can tell them apart.
            let status = err
                .chain()
                .filter_map(|e| e.downcast_ref::<footlight::Error>())
                .map(footlight::Error::exit_status)
                .max()
                .unwrap_or(1);
            ExitCode::from(status)
        }
    }
}
