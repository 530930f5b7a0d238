//! The session directory, written as it happens (every file flushed at least every
//! second, and at the end):
//!
//! | file | one line per |
//! |---|---|
//! | `receiver.log` | raw receiver line: `wall_unix_s<TAB>line` |
//! | `vehicle.csv` | vehicle position (GLOBAL_POSITION_INT) with the latest yaw, mode and armed state |
//! | `commands.csv` | message sent to the autopilot and each acknowledgement |
//! | `events.log` | notable event: mode changes, malformed lines, rejected bearings, failsafes |
//! | `bearings.csv` | placed bearing, in `lob-cli replay`'s log format |
//! | `rejected.csv` | bearing not placed, with its reason |
//! | `replay.txt` | the `lob-cli replay` command that gives the live estimates bit for bit |
//! | `summary.json` | the final replay report (written at the end) |

use crate::error::LiveError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The header of `bearings.csv` (lob-io's generic log columns).
pub const BEARINGS_HEADER: &str = "lat,lon,bearing_deg,time,heading_deg,confidence,target";

/// The wall clock, Unix seconds (for the log only; never for alignment).
#[must_use]
pub fn wall_unix_s() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The open session files (or none, without `--out`).
pub struct Session {
    dir: Option<PathBuf>,
    files: Vec<(String, BufWriter<File>)>,
    last_flush: Instant,
}

const FILES: [(&str, &str); 6] = [
    ("receiver.log", ""),
    (
        "vehicle.csv",
        "time_boot_s,lat,lon,relative_alt_m,vn_mps,ve_mps,yaw_deg,mode,armed",
    ),
    (
        "commands.csv",
        "wall_unix_s,autopilot_boot_s,direction,message,detail",
    ),
    ("events.log", ""),
    ("bearings.csv", BEARINGS_HEADER),
    ("rejected.csv", "receiver_line,time_unix_s,reason"),
];

impl Session {
    /// Opens `dir` (created; files in it are replaced), or writes nothing for `None`.
    pub fn open(dir: Option<&Path>) -> Result<Self, LiveError> {
        let mut files = Vec::new();
        if let Some(d) = dir {
            std::fs::create_dir_all(d)
                .map_err(|e| LiveError::io(format!("create {}", d.display()), e))?;
            for (name, header) in FILES {
                let p = d.join(name);
                let f = File::create(&p)
                    .map_err(|e| LiveError::io(format!("create {}", p.display()), e))?;
                let mut w = BufWriter::new(f);
                if !header.is_empty() {
                    writeln!(w, "{header}")
                        .map_err(|e| LiveError::io(format!("write {}", p.display()), e))?;
                }
                files.push((name.to_string(), w));
            }
        }
        Ok(Session {
            dir: dir.map(Path::to_path_buf),
            files,
            last_flush: Instant::now(),
        })
    }

    /// The directory, if any.
    #[must_use]
    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }

    fn line(&mut self, file: &str, text: &str) {
        if let Some((_, w)) = self.files.iter_mut().find(|(n, _)| n == file) {
            // A full disk must not stop the guidance loop: the failure shows at the flush.
            let _ = writeln!(w, "{text}");
        }
    }

    /// A raw receiver line.
    pub fn receiver_line(&mut self, line: &str) {
        let t = wall_unix_s();
        self.line("receiver.log", &format!("{t:.6}\t{line}"));
    }

    /// A vehicle state line (already CSV).
    pub fn vehicle(&mut self, csv: &str) {
        self.line("vehicle.csv", csv);
    }

    /// A message sent or received (`direction` `sent` / `ack` / …).
    pub fn command(
        &mut self,
        autopilot_boot_s: Option<f64>,
        direction: &str,
        message: &str,
        detail: &str,
    ) {
        let t = wall_unix_s();
        let b = autopilot_boot_s.map_or(String::new(), |b| format!("{b:.3}"));
        let detail = detail.replace('"', "'");
        self.line(
            "commands.csv",
            &format!("{t:.6},{b},{direction},{message},\"{detail}\""),
        );
    }

    /// An event.
    pub fn event(&mut self, text: &str) {
        let t = wall_unix_s();
        self.line("events.log", &format!("{t:.3}\t{text}"));
    }

    /// A placed bearing (a `bearings.csv` line, already formatted).
    pub fn bearing(&mut self, csv: &str) {
        self.line("bearings.csv", csv);
    }

    /// A rejected bearing.
    pub fn rejected(&mut self, receiver_line: usize, time_unix_s: f64, reason: &str) {
        let reason = reason.replace('"', "'");
        self.line(
            "rejected.csv",
            &format!("{receiver_line},{time_unix_s},\"{reason}\""),
        );
    }

    /// Writes a whole file (`replay.txt`, `summary.json`).
    pub fn write_file(&self, name: &str, text: &str) -> Result<(), LiveError> {
        if let Some(d) = &self.dir {
            let p = d.join(name);
            std::fs::write(&p, text)
                .map_err(|e| LiveError::io(format!("write {}", p.display()), e))?;
        }
        Ok(())
    }

    /// Flushes when a second has passed since the last flush.
    pub fn tick(&mut self) -> Result<(), LiveError> {
        if self.last_flush.elapsed() >= Duration::from_secs(1) {
            self.flush()?;
        }
        Ok(())
    }

    /// Flushes every file.
    pub fn flush(&mut self) -> Result<(), LiveError> {
        self.last_flush = Instant::now();
        for (name, w) in &mut self.files {
            w.flush()
                .map_err(|e| LiveError::io(format!("write {name}"), e))?;
        }
        Ok(())
    }
}
