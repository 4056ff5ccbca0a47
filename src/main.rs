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
            ExitCode::FAILURE
        }
    }
}
