//! The subcommands.

pub mod info;
pub mod render;

use crate::cli::{Cli, Command};

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Render(args) => render::run(&args).map(|_| ()),
        Command::Info(args) => info::run(&args),
    }
}
