//! The geodetic origin of a scenario: WGS84 lat/lon ↔ the local ENU frame (SPEC §2).
//!
//! The frame is the core's [`lob_core::geodesy::GeoFrame`], the one geodetic frame that
//! scenarios, logs, Python and the live loop share; this module re-exports it under the
//! names the scenario format's users import, with the message helper for distances.

pub use lob_core::geodesy::{wrap_lon_deg, GeoFrame, GeodesyError, Km, LatLon};

/// A distance for a message: `"2979 km"`, or `"1.000e97 km"` when absurdly large
/// ([`Km`] as a string).
pub fn km(d_m: f64) -> String {
    Km(d_m).to_string()
}
