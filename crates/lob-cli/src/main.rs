//! `lob-cli`: the lob command-line tool. Thin: it parses arguments and files, calls the
//! core (`lob-core`), the scenario crate (`lob-scenario`) and the log/replay crate (`lob-io`), and writes outputs.

mod args;
mod commands;
mod console;
mod error;
mod output;
mod resolve;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let _ = miette::set_hook(Box::new(|_| {
        Box::new(
            miette::MietteHandlerOpts::new()
                .wrap_lines(false)
                .terminal_links(false)
                .build(),
        )
    }));
    let cli = args::Cli::parse();
    let result = match &cli.command {
        args::Command::Run(a) => commands::run::run(a),
        args::Command::Montecarlo(a) => commands::montecarlo::run(a),
        args::Command::Sweep(a) => commands::sweep::run(a),
        args::Command::Validate(a) => commands::validate::run(a),
        args::Command::Replay(a) => commands::replay::run(a),
        args::Command::Export(a) => commands::export::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error::CliError::BrokenPipe) => ExitCode::from(141),
        Err(e) => {
            error::report(&e);
            ExitCode::from(e.exit_code())
        }
    }
}
