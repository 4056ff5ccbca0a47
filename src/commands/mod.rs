//! The subcommands.

pub mod bench;
pub mod check;
pub mod compare;
pub mod encode;
pub mod gallery;
pub mod info;
pub mod render;
pub mod serve;
pub mod verify;
pub mod watch;

use crate::cli::{Cli, Command};

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Watch(args) => watch::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Gallery(args) => gallery::run(&args),
        Command::Serve(args) => serve::run(&args),
        Command::Encode(args) => encode::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Info(args) => info::run(&args),
    }
}
