//! A recorded flight's MAVLink telemetry log (`.tlog`) and the placement of a recorded
//! receiver log's bearings in it (SPEC §11, after a flight).
//!
//! **The `.tlog` format** (what MAVProxy, QGroundControl and pymavlink's `mavutil` write):
//! a sequence of packets, each an 8-byte big-endian Unix time in microseconds (when the
//! recorder received it) followed by one MAVLink 1 (`0xFE`) or MAVLink 2 (`0xFD`) frame.
//! [`read_tlog`] reads each frame with the `mavlink` crate (ardupilotmega dialect); a frame
//! it cannot parse (an unknown message, a bad checksum) is counted, never fatal.
//!
//! **Clocks.** The vehicle's states are placed on the autopilot's clock, exactly as the
//! live loop places them ([`VehicleHistory`]): ATTITUDE and GLOBAL_POSITION_INT carry
//! `time_boot_ms`, and SYSTEM_TIME relates it to Unix time (the last SYSTEM_TIME with a
//! Unix time in the log is used). A KrakenSDR row is stamped in Unix milliseconds by the
//! receiver, whose clock is its GPS time — the time the autopilot's GPS also keeps — so a
//! row at Unix `t` was taken at boot time `t − (time_unix − time_boot)`. The recorder's
//! 8-byte timestamps (the ground station's clock, which lags by the link's latency) are
//! only the fallback when the log has no SYSTEM_TIME: then the offset is the recorder time
//! minus the `time_boot_ms` of the first ATTITUDE or GLOBAL_POSITION_INT.
//!
//! **Placement.** Each row takes the position and the heading (ATTITUDE yaw, not the
//! course over ground) interpolated at its time ([`VehicleHistory::place`], the live
//! loop's one implementation); its bearing becomes the receiver's relative DoA plus that
//! yaw. A row before the first or after the last state of the telemetry, or taken while
//! the vehicle turned faster than the limit, is rejected with its reason ([`RowRejection`]).

use std::path::Path;

use lob_io::log::{Log, LogFormat};
use mavlink::dialects::ardupilotmega::MavMessage;
use mavlink::MavlinkReader;

use crate::vehicle::{
    AttitudeSample, PlaceResult, PlacementLimits, PositionSample, Rejection, VehicleHistory,
};

/// One packet of a `.tlog`.
#[derive(Debug, Clone)]
pub struct TlogPacket {
    /// The recorder's receive time, Unix µs (the packet's 8-byte big-endian prefix).
    pub time_unix_us: u64,
    /// The message.
    pub message: MavMessage,
}

/// What [`read_tlog`] read.
#[derive(Debug, Clone, Default)]
pub struct Tlog {
    /// The packets it parsed, in file order.
    pub packets: Vec<TlogPacket>,
    /// Frames it could not parse (unknown message or bad checksum).
    pub skipped: usize,
}

/// A `.tlog` that cannot be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TelemetryError {
    /// Reading the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The bytes at `offset` are not a timestamp followed by a MAVLink frame.
    #[error("byte {offset}: {what}")]
    Format {
        /// Byte offset of the packet.
        offset: usize,
        /// What is wrong.
        what: &'static str,
    },
    /// The log has no ATTITUDE or no GLOBAL_POSITION_INT.
    #[error("the telemetry log has no {0}: no heading or position to place bearings with")]
    Missing(&'static str),
}

/// The length of the MAVLink frame starting at `b` (`None`: not a frame start).
fn frame_len(b: &[u8]) -> Option<usize> {
    match *b.first()? {
        0xFE => Some(usize::from(*b.get(1)?) + 8),
        0xFD => {
            let signed = b.get(2)? & 0x01 != 0;
            Some(usize::from(*b.get(1)?) + 12 + if signed { 13 } else { 0 })
        }
        _ => None,
    }
}

/// Reads the packets of a `.tlog` (see the [module docs](self)).
///
/// ```
/// use lob_live::telemetry::read_tlog;
/// // One MAVLink 1 HEARTBEAT (seq 0, system 1, component 1) at Unix 1 s.
/// let mut bytes = 1_000_000u64.to_be_bytes().to_vec();
/// bytes.extend([0xFE, 9, 0, 1, 1, 0, 0, 0, 0, 0, 1, 3, 81, 4, 3]);
/// let crc = { // CRC-16/MCRF4XX over everything after the magic, plus HEARTBEAT's CRC_EXTRA 50.
///     let mut c: u16 = 0xFFFF;
///     for &b in bytes[9..].iter().chain([50u8].iter()) {
///         let mut t = b ^ (c & 0xFF) as u8; t ^= t << 4;
///         c = (c >> 8) ^ (u16::from(t) << 8) ^ (u16::from(t) << 3) ^ (u16::from(t) >> 4);
///     }
///     c
/// };
/// bytes.extend(crc.to_le_bytes());
/// let log = read_tlog(&bytes)?;
/// assert_eq!((log.packets.len(), log.skipped), (1, 0));
/// assert_eq!(log.packets[0].time_unix_us, 1_000_000);
/// # Ok::<(), lob_live::telemetry::TelemetryError>(())
/// ```
pub fn read_tlog(bytes: &[u8]) -> Result<Tlog, TelemetryError> {
    let mut out = Tlog::default();
    let mut at = 0;
    while at < bytes.len() {
        let Some(stamp) = bytes.get(at..at + 8) else {
            return Err(TelemetryError::Format {
                offset: at,
                what: "a truncated timestamp (fewer than 8 bytes left)",
            });
        };
        let mut be = [0u8; 8];
        be.copy_from_slice(stamp);
        let time_unix_us = u64::from_be_bytes(be);
        let frame_at = at + 8;
        let len = frame_len(&bytes[frame_at..]).ok_or(TelemetryError::Format {
            offset: frame_at,
            what: "not a MAVLink frame (expected the magic byte 0xFE or 0xFD after the 8-byte timestamp)",
        })?;
        let Some(frame) = bytes.get(frame_at..frame_at + len) else {
            return Err(TelemetryError::Format {
                offset: frame_at,
                what: "a truncated MAVLink frame at the end of the file",
            });
        };
        let mut reader = MavlinkReader::new(frame);
        match reader.read_any_message::<MavMessage>() {
            Ok((_, message)) => out.packets.push(TlogPacket {
                time_unix_us,
                message,
            }),
            Err(_) => out.skipped += 1,
        }
        at = frame_at + len;
    }
    Ok(out)
}

/// A flight's vehicle states from its telemetry, on the autopilot's clock.
#[derive(Debug, Clone)]
pub struct Telemetry {
    history: VehicleHistory,
    first_boot_s: f64,
    last_boot_s: f64,
    /// Frames [`read_tlog`] skipped.
    pub skipped: usize,
    /// Whether the clock relation came from SYSTEM_TIME (`false`: the recorder's
    /// timestamps, see the [module docs](self)).
    pub clock_from_system_time: bool,
}

impl Telemetry {
    /// The states of a `.tlog` file.
    pub fn load(path: &Path) -> Result<Self, TelemetryError> {
        let bytes = std::fs::read(path).map_err(|source| TelemetryError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_tlog(&read_tlog(&bytes)?)
    }

    /// The states of parsed packets.
    pub fn from_tlog(log: &Tlog) -> Result<Self, TelemetryError> {
        let mut history = VehicleHistory::new(f64::INFINITY);
        let mut fallback: Option<(u64, u32)> = None;
        let mut clock_from_system_time = false;
        for p in &log.packets {
            match &p.message {
                MavMessage::SYSTEM_TIME(t) if t.time_unix_usec > 0 => {
                    history.system_time(t.time_unix_usec, t.time_boot_ms);
                    clock_from_system_time = true;
                }
                MavMessage::GLOBAL_POSITION_INT(g) => {
                    fallback.get_or_insert((p.time_unix_us, g.time_boot_ms));
                    history.push_position(PositionSample::from(g));
                }
                MavMessage::ATTITUDE(a) => {
                    fallback.get_or_insert((p.time_unix_us, a.time_boot_ms));
                    history.push_attitude(AttitudeSample::from(a));
                }
                _ => {}
            }
        }
        if !clock_from_system_time {
            if let Some((unix_us, boot_ms)) = fallback {
                history.system_time(unix_us, boot_ms);
            }
        }
        let first_position = history.first_position_time_s();
        let first_attitude = history.first_attitude_time_s();
        let (Some(p0), Some(a0)) = (first_position, first_attitude) else {
            return Err(TelemetryError::Missing(if first_position.is_none() {
                "GLOBAL_POSITION_INT"
            } else {
                "ATTITUDE"
            }));
        };
        let last = history
            .latest_time_s()
            .ok_or(TelemetryError::Missing("ATTITUDE"))?;
        Ok(Telemetry {
            history,
            first_boot_s: p0.max(a0),
            last_boot_s: last,
            skipped: log.skipped,
            clock_from_system_time,
        })
    }

    /// The span with both a position and a heading, Unix s (autopilot clock).
    #[must_use]
    pub fn span_unix_s(&self) -> (f64, f64) {
        let offset = self.history.clock_offset_s().unwrap_or(0.0);
        (self.first_boot_s + offset, self.last_boot_s + offset)
    }

    /// The state history (the live loop's [`VehicleHistory`]).
    #[must_use]
    pub fn history(&self) -> &VehicleHistory {
        &self.history
    }
}

/// Why a row of a recorded log was not placed in the telemetry.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum RowRejection {
    /// The row has no time.
    NoTime,
    /// The row's time is outside the telemetry's span.
    OutsideTelemetry {
        /// The row's time, Unix s.
        time_s: f64,
        /// The span's first time, Unix s.
        first_s: f64,
        /// The span's last time, Unix s.
        last_s: f64,
    },
    /// The placement refused it (e.g. taken during a turn).
    Placement(Rejection),
}

impl std::fmt::Display for RowRejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RowRejection::NoTime => write!(f, "no time: cannot be matched to the telemetry"),
            RowRejection::OutsideTelemetry {
                time_s,
                first_s,
                last_s,
            } => write!(
                f,
                "time {time_s:.3} is outside the telemetry's span [{first_s:.3}, {last_s:.3}] (Unix s, autopilot clock)"
            ),
            RowRejection::Placement(r) => write!(f, "{r}"),
        }
    }
}

/// One row [`align_log`] rejected.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RejectedRow {
    /// Its 1-based data row.
    pub row: usize,
    /// Its 1-based line in the file.
    pub line: usize,
    /// Why.
    pub reason: RowRejection,
}

/// A recorded log placed in a flight's telemetry.
#[derive(Debug, Clone)]
pub struct AlignedLog {
    /// The rows that were placed, with the telemetry's position, heading and the bearing
    /// turned by that heading (row numbers kept).
    pub log: Log,
    /// The rows that were not, with their reasons.
    pub rejected: Vec<RejectedRow>,
}

/// Places each row of a KrakenSDR log in `telemetry` (see the [module docs](self)):
/// its position and heading from the telemetry at its time, its bearing the relative DoA
/// (the row's azimuth minus the receiver's heading) plus the ATTITUDE yaw. Only a
/// KrakenSDR log has relative bearings; a generic log is an error. `limits` gives the
/// yaw-rate limit (the age limits do not apply after a flight).
pub fn align_log(
    log: &Log,
    telemetry: &Telemetry,
    limits: &PlacementLimits,
) -> Result<AlignedLog, &'static str> {
    if log.format != LogFormat::Kraken {
        return Err("the telemetry applies to KrakenSDR logs (their DoA is relative to the vehicle); a generic log's bearings are azimuths already");
    }
    let limits = PlacementLimits {
        max_age_s: f64::INFINITY,
        future_tolerance_s: 0.0,
        ..*limits
    };
    let (first_s, last_s) = telemetry.span_unix_s();
    let mut rows = Vec::with_capacity(log.rows.len());
    let mut rejected = Vec::new();
    for r in &log.rows {
        let reject = |reason| RejectedRow {
            row: r.row,
            line: r.line,
            reason,
        };
        let Some(time_s) = r.time else {
            rejected.push(reject(RowRejection::NoTime));
            continue;
        };
        if !(time_s >= first_s && time_s <= last_s) {
            rejected.push(reject(RowRejection::OutsideTelemetry {
                time_s,
                first_s,
                last_s,
            }));
            continue;
        }
        match telemetry.history.place(time_s, None, &limits) {
            PlaceResult::Placed(p) => {
                let relative_deg = r.bearing_deg - r.heading_deg.unwrap_or(0.0);
                let mut row = r.clone();
                row.lat = p.lat_deg;
                row.lon = p.lon_deg;
                row.heading_deg = Some(p.yaw_deg);
                row.bearing_deg = (relative_deg + p.yaw_deg).rem_euclid(360.0);
                rows.push(row);
            }
            PlaceResult::Rejected(why) => rejected.push(reject(RowRejection::Placement(why))),
            PlaceResult::Wait => rejected.push(reject(RowRejection::OutsideTelemetry {
                time_s,
                first_s,
                last_s,
            })),
        }
    }
    Ok(AlignedLog {
        log: Log {
            format: log.format,
            rows,
            ignored_columns: log.ignored_columns.clone(),
            warnings: log.warnings.clone(),
        },
        rejected,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use mavlink::dialects::ardupilotmega::{
        ATTITUDE_DATA, GLOBAL_POSITION_INT_DATA, SYSTEM_TIME_DATA,
    };
    use mavlink::{MavHeader, MavlinkVersion};

    fn packet(bytes: &mut Vec<u8>, unix_us: u64, seq: u8, m: &MavMessage) {
        bytes.extend(unix_us.to_be_bytes());
        let header = MavHeader {
            system_id: 1,
            component_id: 1,
            sequence: seq,
        };
        mavlink::write_versioned_msg(bytes, MavlinkVersion::V2, header, m).unwrap();
    }

    /// A flight east at 20 m/s, nose 30° left of the course (yaw 60°), boot 0–10 s =
    /// Unix 1 700 000 000–010 s, the recorder 0.2 s late.
    pub(crate) fn flight() -> Vec<u8> {
        let mut b = Vec::new();
        let unix0_us = 1_700_000_000_000_000u64;
        packet(
            &mut b,
            unix0_us + 200_000,
            0,
            &MavMessage::SYSTEM_TIME(SYSTEM_TIME_DATA {
                time_unix_usec: unix0_us,
                time_boot_ms: 0,
            }),
        );
        for i in 0..=10u32 {
            let boot_ms = i * 1000;
            let rx = unix0_us + u64::from(boot_ms) * 1000 + 200_000;
            let g = GLOBAL_POSITION_INT_DATA {
                time_boot_ms: boot_ms,
                lat: 470_000_000,
                lon: 80_000_000 + (i as i32) * 2_630, // ≈ 20 m/s east at 47°N
                vy: 2000,
                ..Default::default()
            };
            packet(&mut b, rx, 1, &MavMessage::GLOBAL_POSITION_INT(g));
            let a = ATTITUDE_DATA {
                time_boot_ms: boot_ms,
                yaw: 60f32.to_radians(),
                ..Default::default()
            };
            packet(&mut b, rx, 2, &MavMessage::ATTITUDE(a));
        }
        b
    }

    #[test]
    fn a_tlog_reads_back_every_packet_with_its_timestamp() {
        let bytes = flight();
        let log = read_tlog(&bytes).unwrap();
        assert_eq!(log.packets.len(), 23);
        assert_eq!(log.skipped, 0);
        assert_eq!(log.packets[0].time_unix_us, 1_700_000_000_200_000);
        assert!(matches!(log.packets[0].message, MavMessage::SYSTEM_TIME(_)));
        assert_eq!(log.packets[22].time_unix_us, 1_700_000_010_200_000);
    }

    #[test]
    fn a_corrupt_frame_is_skipped_and_a_truncated_file_is_an_error() {
        let mut bytes = flight();
        bytes[8 + 12] ^= 0xFF; // the first frame's payload: its checksum fails
        let log = read_tlog(&bytes).unwrap();
        assert_eq!((log.packets.len(), log.skipped), (22, 1));
        let cut = &bytes[..bytes.len() - 3];
        assert!(matches!(read_tlog(cut), Err(TelemetryError::Format { .. })));
        let mut garbage = flight();
        garbage[8] = 0x00;
        assert!(matches!(
            read_tlog(&garbage),
            Err(TelemetryError::Format { offset: 8, .. })
        ));
    }

    #[test]
    fn rows_take_the_yaw_and_position_at_their_time_and_outside_rows_are_rejected() {
        let t = Telemetry::from_tlog(&read_tlog(&flight()).unwrap()).unwrap();
        assert!(t.clock_from_system_time);
        assert_eq!(t.span_unix_s(), (1_700_000_000.0, 1_700_000_010.0));
        let line = |ms: u64, doa: f64, heading: f64| {
            format!("{ms},{doa},90,-40,433000000,UCA,100,s1,47.5,8.5,{heading},,0")
        };
        // DoA 10° relative, receiver heading 90° (its course): the azimuth 100° becomes
        // 10° + yaw 60° = 70°.
        let text = [
            line(1_699_999_999_500, 10.0, 90.0),
            line(1_700_000_004_500, 10.0, 90.0),
            line(1_700_000_010_500, 10.0, 90.0),
        ]
        .join("\n");
        let dir = std::env::temp_dir().join(format!("lob-live-telemetry-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("kraken.csv");
        std::fs::write(&path, text).unwrap();
        let log = lob_io::log::load(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let a = align_log(&log, &t, &PlacementLimits::default()).unwrap();
        assert_eq!(a.log.rows.len(), 1);
        let r = &a.log.rows[0];
        assert!((r.bearing_deg - 70.0).abs() < 1e-4, "{}", r.bearing_deg);
        assert!((r.lon - (8.0 + 4.5 * 2.63e-4)).abs() < 1e-9, "{}", r.lon);
        assert_eq!(r.lat, 47.0);
        assert_eq!(
            a.rejected.iter().map(|x| x.row).collect::<Vec<_>>(),
            vec![1, 3]
        );
        assert!(matches!(
            a.rejected[0].reason,
            RowRejection::OutsideTelemetry { .. }
        ));
    }
}
