//! Guidance in each autopilot's own terms (SPEC §11) and the modes lob uses.
//!
//! - **ArduPlane GUIDED**: `MAV_CMD_GUIDED_CHANGE_HEADING` (COMMAND_LONG; heading type
//!   course over ground, the course in degrees, the lateral-acceleration limit V·ω_max in
//!   m/s²). The course holds until the next command or a mode change. Acknowledged.
//!   (`MAV_CMD_DO_REPOSITION` by COMMAND_INT — a point — is the alternative ArduPlane
//!   offers; [`Autopilot::reposition`] builds it.)
//! - **ArduCopter GUIDED**: `SET_POSITION_TARGET_GLOBAL_INT`, horizontal velocity along
//!   the course at the speed, zero climb, yaw = the course; ArduCopter stops a velocity
//!   target after 3 s without an update, so it is resent at least every
//!   [`RESEND_PERIOD_S`] of the autopilot's clock.
//! - **PX4 offboard**: the same setpoint stream (PX4 leaves offboard when setpoints stop
//!   for `COM_OF_LOSS_T`), streamed before OFFBOARD is selected, as PX4 requires.
//!
//! `SET_POSITION_TARGET_GLOBAL_INT` has no acknowledgement in MAVLink; every COMMAND_LONG
//! and COMMAND_INT (mode changes, the plane's course, the fence) is acknowledged and
//! checked.

use serde::Serialize;

/// Resend period of a setpoint stream (copter, PX4), autopilot seconds: > 2 Hz.
pub const RESEND_PERIOD_S: f64 = 0.4;

/// MAV_CMD_GUIDED_CHANGE_HEADING.
pub const CMD_GUIDED_CHANGE_HEADING: u16 = 43002;
/// MAV_CMD_DO_REPOSITION.
pub const CMD_DO_REPOSITION: u16 = 192;
/// MAV_CMD_DO_SET_MODE.
pub const CMD_DO_SET_MODE: u16 = 176;
/// MAV_CMD_DO_FENCE_ENABLE.
pub const CMD_DO_FENCE_ENABLE: u16 = 207;
/// MAV_CMD_SET_MESSAGE_INTERVAL.
pub const CMD_SET_MESSAGE_INTERVAL: u16 = 511;
/// MAV_CMD_REQUEST_MESSAGE.
pub const CMD_REQUEST_MESSAGE: u16 = 512;
/// MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.
pub const MODE_FLAG_CUSTOM: f32 = 1.0;
/// POSITION_TARGET_TYPEMASK: ignore position, acceleration and yaw rate (use velocity and
/// yaw).
pub const TYPEMASK_VELOCITY_YAW: u16 = 1 | 2 | 4 | 64 | 128 | 256 | 2048;

/// The autopilot lob guides (`--vehicle`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Autopilot {
    /// ArduPlane (`plane`).
    ArduPlane,
    /// ArduCopter (`copter`).
    ArduCopter,
    /// PX4 (`px4`), multicopter or fixed wing, offboard.
    Px4,
}

/// A mode lob selects, in the autopilot's terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// GUIDED (ArduPilot), OFFBOARD (PX4).
    Guided,
    /// LOITER (ArduPilot), AUTO.LOITER / Hold (PX4).
    Loiter,
    /// RTL.
    Rtl,
}

/// One message of guidance.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GuidanceMessage {
    /// A COMMAND_LONG (acknowledged).
    CommandLong {
        /// MAV_CMD.
        command: u16,
        /// param1–param7.
        params: [f32; 7],
    },
    /// A velocity + yaw setpoint (SET_POSITION_TARGET_GLOBAL_INT; not acknowledged).
    VelocityYaw {
        /// North velocity, m/s.
        vn_mps: f32,
        /// East velocity, m/s.
        ve_mps: f32,
        /// Yaw, rad clockwise from north.
        yaw_rad: f32,
    },
}

impl std::str::FromStr for Autopilot {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "plane" => Ok(Autopilot::ArduPlane),
            "copter" => Ok(Autopilot::ArduCopter),
            "px4" => Ok(Autopilot::Px4),
            _ => Err(format!("`{s}`: expected plane, copter or px4")),
        }
    }
}

impl Autopilot {
    /// The name of `--vehicle`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Autopilot::ArduPlane => "plane",
            Autopilot::ArduCopter => "copter",
            Autopilot::Px4 => "px4",
        }
    }

    /// The HEARTBEAT `custom_mode` of a mode. PX4 packs its main mode in bits 16–23 and
    /// its sub mode in bits 24–31.
    #[must_use]
    pub fn custom_mode(self, mode: Mode) -> u32 {
        let px4 = |main: u32, sub: u32| (main << 16) | (sub << 24);
        match (self, mode) {
            (Autopilot::ArduPlane, Mode::Guided) => 15,
            (Autopilot::ArduPlane, Mode::Loiter) => 12,
            (Autopilot::ArduPlane, Mode::Rtl) => 11,
            (Autopilot::ArduCopter, Mode::Guided) => 4,
            (Autopilot::ArduCopter, Mode::Loiter) => 5,
            (Autopilot::ArduCopter, Mode::Rtl) => 6,
            (Autopilot::Px4, Mode::Guided) => px4(6, 0),
            (Autopilot::Px4, Mode::Loiter) => px4(4, 3),
            (Autopilot::Px4, Mode::Rtl) => px4(4, 5),
        }
    }

    /// The name of a HEARTBEAT `custom_mode`, for the status line and the log.
    #[must_use]
    pub fn mode_name(self, custom_mode: u32) -> String {
        for m in [Mode::Guided, Mode::Loiter, Mode::Rtl] {
            if self.custom_mode(m) == custom_mode {
                return match (self, m) {
                    (Autopilot::Px4, Mode::Guided) => "OFFBOARD".to_string(),
                    (_, Mode::Guided) => "GUIDED".to_string(),
                    (_, Mode::Loiter) => "LOITER".to_string(),
                    (_, Mode::Rtl) => "RTL".to_string(),
                };
            }
        }
        format!("mode {custom_mode}")
    }

    /// MAV_CMD_DO_SET_MODE to `mode`.
    #[must_use]
    pub fn set_mode(self, mode: Mode) -> GuidanceMessage {
        let c = self.custom_mode(mode);
        let params = match self {
            Autopilot::Px4 => [
                MODE_FLAG_CUSTOM,
                ((c >> 16) & 0xff) as f32,
                ((c >> 24) & 0xff) as f32,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            _ => [MODE_FLAG_CUSTOM, c as f32, 0.0, 0.0, 0.0, 0.0, 0.0],
        };
        GuidanceMessage::CommandLong {
            command: CMD_DO_SET_MODE,
            params,
        }
    }

    /// Does the autopilot need the course resent as a stream (velocity setpoints)?
    #[must_use]
    pub fn streams_setpoints(self) -> bool {
        !matches!(self, Autopilot::ArduPlane)
    }

    /// Guidance along `course_deg` (clockwise from north) at `speed_mps`, turning with at
    /// most `lateral_accel_mps2` (= V·ω_max).
    #[must_use]
    pub fn course(
        self,
        course_deg: f64,
        speed_mps: f64,
        lateral_accel_mps2: f64,
    ) -> GuidanceMessage {
        let course = course_deg.rem_euclid(360.0);
        match self {
            Autopilot::ArduPlane => GuidanceMessage::CommandLong {
                command: CMD_GUIDED_CHANGE_HEADING,
                // HEADING_TYPE_COURSE_OVER_GROUND = 0.
                params: [
                    0.0,
                    course as f32,
                    lateral_accel_mps2 as f32,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                ],
            },
            Autopilot::ArduCopter | Autopilot::Px4 => {
                let r = course.to_radians();
                GuidanceMessage::VelocityYaw {
                    vn_mps: (speed_mps * r.cos()) as f32,
                    ve_mps: (speed_mps * r.sin()) as f32,
                    yaw_rad: r as f32,
                }
            }
        }
    }

    /// `MAV_CMD_DO_REPOSITION` to a point (sent as COMMAND_INT: params 1–4, lat/lon ×10⁷,
    /// altitude): param1 ground speed (−1 default), param2 flag 1 = switch to GUIDED.
    #[must_use]
    pub fn reposition(self, lat_deg: f64, lon_deg: f64, alt_m: f32) -> ([f32; 4], i32, i32, f32) {
        (
            [-1.0, 1.0, 0.0, f32::NAN],
            (lat_deg * 1e7).round() as i32,
            (lon_deg * 1e7).round() as i32,
            alt_m,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_in_each_autopilots_terms() {
        assert_eq!(Autopilot::ArduPlane.custom_mode(Mode::Guided), 15);
        assert_eq!(Autopilot::ArduCopter.custom_mode(Mode::Guided), 4);
        assert_eq!(Autopilot::Px4.custom_mode(Mode::Guided), 6 << 16);
        assert_eq!(Autopilot::Px4.mode_name(6 << 16), "OFFBOARD");
        assert_eq!(Autopilot::ArduPlane.mode_name(12), "LOITER");
        assert_eq!(Autopilot::ArduPlane.mode_name(5), "mode 5");
        match Autopilot::Px4.set_mode(Mode::Loiter) {
            GuidanceMessage::CommandLong { command, params } => {
                assert_eq!(command, CMD_DO_SET_MODE);
                assert_eq!(&params[..3], &[1.0, 4.0, 3.0]);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_course_is_a_heading_command_for_a_plane_and_a_velocity_for_a_copter() {
        match Autopilot::ArduPlane.course(-90.0, 16.0, 0.84) {
            GuidanceMessage::CommandLong { command, params } => {
                assert_eq!(command, CMD_GUIDED_CHANGE_HEADING);
                assert_eq!(params[0], 0.0);
                assert_eq!(params[1], 270.0);
                assert!((params[2] - 0.84).abs() < 1e-6);
            }
            other => panic!("{other:?}"),
        }
        match Autopilot::ArduCopter.course(90.0, 10.0, 1.0) {
            GuidanceMessage::VelocityYaw {
                vn_mps,
                ve_mps,
                yaw_rad,
            } => {
                assert!(vn_mps.abs() < 1e-5 && (ve_mps - 10.0).abs() < 1e-5);
                assert!((yaw_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
            }
            other => panic!("{other:?}"),
        }
    }
}
