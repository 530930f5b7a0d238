//! `lob-live`: the live loop of SPEC §11 — bearings from a running direction finder,
//! the vehicle's state from a running autopilot over MAVLink, the same [`lob_core::track::Track`]
//! and planner as the simulator, and guidance back to the autopilot in its own terms.
//!
//! - [`bearing`] reads one receiver line (KrakenSDR `DOA_value.html`, or the generic
//!   NDJSON/CSV line format of `docs/live.md`) into a [`bearing::ReceivedBearing`];
//! - [`source`] runs a bearing source (KrakenSDR over HTTP, a line stream over stdin, TCP
//!   or UDP) on its own thread, every raw line handed over as it arrived;
//! - [`vehicle`] keeps the vehicle's state history and its clock (SYSTEM_TIME) and places
//!   a bearing at the interpolated state at its timestamp ([`vehicle::Placement`]), or says
//!   why not ([`vehicle::Rejection`]);
//! - [`link`] is the MAVLink side: the companion identity (component 191, 1 Hz heartbeat),
//!   stream requests, commands with their acknowledgements, the fence upload;
//! - [`guidance`] turns a planned course into each autopilot's messages (ArduPlane and
//!   ArduCopter GUIDED, PX4 offboard) and names its modes;
//! - [`session`] writes the session directory as it happens;
//! - [`telemetry`] reads a recorded flight's `.tlog` and places a recorded receiver log's
//!   bearings in it (`lob-cli replay --telemetry`);
//! - [`replay_log`] makes a recorded log ready for replay after a flight (placed in the
//!   telemetry when given) with every warning, the one path of `lob-cli replay` and
//!   `lobcore.replay`;
//! - [`live_loop`] drives it all: [`live_loop::run`].
//!
//! Everything here is tested on 127.0.0.1 against the fake KrakenSDR and the fake autopilot
//! of `tests/live/` (pymavlink).

pub mod bearing;
pub mod config;
pub mod error;
pub mod guidance;
pub mod http;
pub mod link;
pub mod live_loop;
pub mod localize;
pub mod replay_log;
pub mod session;
pub mod source;
pub mod telemetry;
pub mod vehicle;

pub use config::{Handover, LiveConfig};
pub use error::LiveError;
pub use live_loop::{run, LiveOutcome, LiveResult};
