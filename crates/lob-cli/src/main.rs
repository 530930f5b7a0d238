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
    let cli = match args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    let result = match &cli.command {
        args::Command::Run(a) => commands::run::run(a),
        args::Command::Montecarlo(a) => commands::montecarlo::run(a),
        args::Command::Sweep(a) => commands::sweep::run(a),
        args::Command::Validate(a) => commands::validate::run(a),
        args::Command::Replay(a) => commands::replay::run(a),
        args::Command::Calibrate(a) => commands::calibrate::run(a),
        args::Command::Export(a) => commands::export::run(a),
        args::Command::Live(a) => commands::live::run(a),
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

/// Ends the process for a clap outcome that is not a command: `--help` and `--version` go
/// to stdout through [`console::out`] (so `--help > /dev/full` fails with exit 5 and a
/// closed pipe exits 141, like every other output), usage errors to stderr (exit 2).
fn clap_exit(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            // Colours only on a terminal, where clap's own printer is used.
            let written = if std::io::IsTerminal::is_terminal(&std::io::stdout()) {
                e.print().map_err(console::stdout_error)
            } else {
                console::out(&e.render().to_string())
            };
            match written {
                Ok(()) => ExitCode::SUCCESS,
                Err(err) => {
                    error::report(&err);
                    ExitCode::from(err.exit_code())
                }
            }
        }
        _ => {
            let _ = e.print();
            ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2))
        }
    }
}
