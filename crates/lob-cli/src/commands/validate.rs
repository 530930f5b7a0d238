//! `lob-cli validate`: check scenario files and logs, explain every problem.

use crate::args::ValidateArgs;
use crate::error::CliError;

/// The command.
pub fn run(a: &ValidateArgs) -> Result<(), CliError> {
    let mut worst = 0u8;
    let mut invalid = 0;
    for path in &a.files {
        let is_log = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let result: Result<String, CliError> = if is_log {
            lob_io::log::load(path)
                .map(|log| {
                    format!(
                        "ok: {} (log, {} rows, {} format){}",
                        path.display(),
                        log.rows.len(),
                        match log.format {
                            lob_io::log::LogFormat::Generic => "generic",
                            lob_io::log::LogFormat::Kraken => "KrakenSDR",
                        },
                        if log.ignored_columns.is_empty() {
                            String::new()
                        } else {
                            format!("; columns not read: {}", log.ignored_columns.join(", "))
                        }
                    )
                })
                .map_err(CliError::from)
        } else {
            lob_scenario::load(path)
                .map_err(CliError::from)
                .and_then(|s| {
                    // Also check that the core accepts it (capacities).
                    s.mission_config(None)
                        .map_err(|e| CliError::Mission(e.to_string()))?;
                    let mut msg = format!(
                        "ok: {} (scenario `{}`, {} target(s), {} zone(s))",
                        path.display(),
                        s.name,
                        s.targets.len(),
                        s.zones.len()
                    );
                    for w in &s.warnings {
                        msg.push_str(&format!("\n  warning: {w}"));
                    }
                    if s.origin.is_none() {
                        msg.push_str(&format!(
                            "\n  warning: no [origin]: the map and mission files of `run --out` place the local frame at the default origin ({}°, {}°)",
                            lob_scenario::defaults::DEFAULT_ORIGIN_LAT_DEG,
                            lob_scenario::defaults::DEFAULT_ORIGIN_LON_DEG
                        ));
                    }
                    Ok(msg)
                })
        };
        match result {
            Ok(msg) => crate::console::outln(&crate::console::printable(&msg))?,
            Err(e) => {
                invalid += 1;
                crate::error::report(&e);
                worst = worst.max(e.exit_code());
            }
        }
    }
    if invalid == 0 {
        Ok(())
    } else {
        Err(CliError::Validation {
            count: invalid,
            total: a.files.len(),
            code: worst,
        })
    }
}
