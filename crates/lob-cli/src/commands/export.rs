//! `lob-cli export`: re-export a saved run's summary.json into every format.

use crate::args::ExportArgs;
use crate::error::CliError;
use crate::output::{self, model::RunReport};
use lob_scenario::limits::{read_input, InputKind};

/// The command.
pub fn run(a: &ExportArgs) -> Result<(), CliError> {
    let text = read_input(&a.summary, InputKind::SummaryJson)
        .map_err(|e| CliError::Io(format!("cannot read {}: {e}", a.summary.display())))?;
    let report: RunReport = serde_json::from_str(&text).map_err(|e| {
        CliError::BadSavedRun(format!(
            "{}:{}:{}: not a summary.json written by `lob-cli run --out`: {e}",
            a.summary.display(),
            e.line(),
            e.column()
        ))
    })?;
    output::saved::check(&report).map_err(|e| {
        CliError::BadSavedRun(format!("{}: {e}; nothing exported", a.summary.display()))
    })?;
    let written = output::write_run_outputs(&report, &a.out, a.force)?;
    for p in written {
        crate::console::outln(&crate::console::printable(&p.display().to_string()))?;
    }
    Ok(())
}
