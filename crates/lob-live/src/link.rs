//! The MAVLink side of the live loop (`mavlink` crate, ardupilotmega dialect): the
//! connection (tcp, udp, serial), lob's companion identity (component id 191,
//! `MAV_COMP_ID_ONBOARD_COMPUTER`, a 1 Hz heartbeat of type `MAV_TYPE_ONBOARD_CONTROLLER`),
//! a receiver thread, and the messages lob sends.

use crate::guidance::GuidanceMessage;
use mavlink::dialects::ardupilotmega as apm;
use mavlink::{Connection, MavConnection, MavHeader};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

pub use apm::MavMessage;

/// lob's component id: `MAV_COMP_ID_ONBOARD_COMPUTER`.
pub const COMPANION_COMPONENT_ID: u8 = 191;
/// MAV_FRAME_GLOBAL_RELATIVE_ALT (altitude above home; the `_INT` name is its deprecated synonym).
const FRAME_GLOBAL_RELATIVE_ALT_INT: apm::MavFrame = apm::MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT;

/// The `mavlink` crate's address of a `--mavlink` value: `tcp:HOST:PORT` connects
/// (`tcpout`), `udp:HOST:PORT` listens (`udpin`, where an autopilot or a router sends,
/// e.g. ArduPilot's `--out udp:HOST:PORT`), `serial:DEVICE:BAUD` opens a serial port; the
/// crate's own forms (`tcpout:`, `tcpin:`, `udpin:`, `udpout:`, `udpbcast:`) pass through.
pub fn address(spec: &str) -> Result<String, String> {
    let known = [
        "tcpout:",
        "tcpin:",
        "udpin:",
        "udpout:",
        "udpbcast:",
        "serial:",
    ];
    if known.iter().any(|k| spec.starts_with(k)) {
        return Ok(spec.to_string());
    }
    if let Some(rest) = spec.strip_prefix("tcp:") {
        return Ok(format!("tcpout:{rest}"));
    }
    if let Some(rest) = spec.strip_prefix("udp:") {
        return Ok(format!("udpin:{rest}"));
    }
    Err(format!(
        "`{spec}`: expected tcp:HOST:PORT, udp:HOST:PORT or serial:DEVICE:BAUD"
    ))
}

/// A received message with its sender.
#[derive(Debug, Clone)]
pub struct Received {
    /// The sender's system id.
    pub system_id: u8,
    /// The sender's component id.
    pub component_id: u8,
    /// The message.
    pub message: MavMessage,
}

/// What the receiver thread hands over.
#[derive(Debug, Clone)]
pub enum LinkEvent {
    /// A message.
    Message(Box<Received>),
    /// Reading failed (the thread keeps trying); the message says why.
    Problem(String),
}

/// An open MAVLink connection.
pub struct Link {
    conn: Arc<Connection<MavMessage>>,
    system_id: u8,
    /// The autopilot's system id (from its heartbeat; 1 until then).
    pub target_system: u8,
    /// The autopilot's component id (1: `MAV_COMP_ID_AUTOPILOT1`).
    pub target_component: u8,
}

fn header(system_id: u8) -> MavHeader {
    MavHeader {
        system_id,
        component_id: COMPANION_COMPONENT_ID,
        sequence: 0,
    }
}

/// The companion's heartbeat.
#[must_use]
pub fn heartbeat() -> MavMessage {
    MavMessage::HEARTBEAT(apm::HEARTBEAT_DATA {
        custom_mode: 0,
        mavtype: apm::MavType::MAV_TYPE_ONBOARD_CONTROLLER,
        autopilot: apm::MavAutopilot::MAV_AUTOPILOT_INVALID,
        base_mode: apm::MavModeFlag::empty(),
        system_status: apm::MavState::MAV_STATE_ACTIVE,
        mavlink_version: 3,
    })
}

fn cmd(command: u16) -> Result<apm::MavCmd, String> {
    <apm::MavCmd as num_traits::FromPrimitive>::from_u16(command)
        .ok_or_else(|| format!("MAV_CMD {command} is not in the ardupilotmega dialect"))
}

/// The name of a MAV_CMD for the log.
#[must_use]
pub fn command_name(command: u16) -> String {
    cmd(command).map_or_else(|_| format!("MAV_CMD {command}"), |c| format!("{c:?}"))
}

impl Link {
    /// Connects to `spec` (see [`address`]) as system `system_id`, component 191.
    pub fn connect(spec: &str, system_id: u8) -> Result<Self, String> {
        let addr = address(spec)?;
        let mut conn = mavlink::connect::<MavMessage>(&addr).map_err(|e| format!("{spec}: {e}"))?;
        conn.set_protocol_version(mavlink::MavlinkVersion::V2);
        conn.set_allow_recv_any_version(true);
        Ok(Link {
            conn: Arc::new(conn),
            system_id,
            target_system: 1,
            target_component: 1,
        })
    }

    /// Sends one message.
    pub fn send(&self, m: &MavMessage) -> Result<(), String> {
        self.conn
            .send(&header(self.system_id), m)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// Starts the receiver thread; `emit` returns false when the loop has gone.
    pub fn spawn_receiver<F>(
        &self,
        stop: Arc<AtomicBool>,
        mut emit: F,
    ) -> std::io::Result<JoinHandle<()>>
    where
        F: FnMut(LinkEvent) -> bool + Send + 'static,
    {
        let conn = Arc::clone(&self.conn);
        std::thread::Builder::new()
            .name("lob-mavlink-rx".to_string())
            .spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    match conn.recv() {
                        Ok((h, m)) => {
                            let r = Received {
                                system_id: h.system_id,
                                component_id: h.component_id,
                                message: m,
                            };
                            if !emit(LinkEvent::Message(Box::new(r))) {
                                return;
                            }
                        }
                        Err(mavlink::error::MessageReadError::Io(e))
                            if matches!(
                                e.kind(),
                                std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                            ) => {}
                        Err(mavlink::error::MessageReadError::Io(e)) => {
                            if !emit(LinkEvent::Problem(e.to_string())) {
                                return;
                            }
                            std::thread::sleep(Duration::from_millis(200));
                        }
                        // A frame that does not parse is skipped.
                        Err(_) => {}
                    }
                }
            })
    }

    /// Starts the 1 Hz companion heartbeat.
    pub fn spawn_heartbeat(&self, stop: Arc<AtomicBool>) -> std::io::Result<JoinHandle<()>> {
        let conn = Arc::clone(&self.conn);
        let h = header(self.system_id);
        std::thread::Builder::new()
            .name("lob-heartbeat".to_string())
            .spawn(move || {
                let hb = heartbeat();
                while !stop.load(Ordering::Relaxed) {
                    let _ = conn.send(&h, &hb);
                    for _ in 0..10 {
                        if stop.load(Ordering::Relaxed) {
                            return;
                        }
                        std::thread::sleep(Duration::from_millis(100));
                    }
                }
            })
    }

    /// A COMMAND_LONG.
    pub fn command_long(
        &self,
        command: u16,
        params: [f32; 7],
        confirmation: u8,
    ) -> Result<MavMessage, String> {
        Ok(MavMessage::COMMAND_LONG(apm::COMMAND_LONG_DATA {
            param1: params[0],
            param2: params[1],
            param3: params[2],
            param4: params[3],
            param5: params[4],
            param6: params[5],
            param7: params[6],
            command: cmd(command)?,
            target_system: self.target_system,
            target_component: self.target_component,
            confirmation,
        }))
    }

    /// A COMMAND_INT in MAV_FRAME_GLOBAL_RELATIVE_ALT_INT.
    pub fn command_int(
        &self,
        command: u16,
        params: [f32; 4],
        x: i32,
        y: i32,
        z: f32,
    ) -> Result<MavMessage, String> {
        Ok(MavMessage::COMMAND_INT(apm::COMMAND_INT_DATA {
            param1: params[0],
            param2: params[1],
            param3: params[2],
            param4: params[3],
            x,
            y,
            z,
            command: cmd(command)?,
            target_system: self.target_system,
            target_component: self.target_component,
            frame: FRAME_GLOBAL_RELATIVE_ALT_INT,
            current: 0,
            autocontinue: 0,
        }))
    }

    /// The message of a guidance step (`time_boot_ms` stamps a setpoint; `alt_m` is the
    /// altitude above home it holds).
    pub fn guidance(
        &self,
        g: &GuidanceMessage,
        time_boot_ms: u32,
        alt_m: f32,
    ) -> Result<MavMessage, String> {
        match *g {
            GuidanceMessage::CommandLong { command, params } => {
                self.command_long(command, params, 0)
            }
            GuidanceMessage::VelocityYaw {
                vn_mps,
                ve_mps,
                yaw_rad,
            } => Ok(MavMessage::SET_POSITION_TARGET_GLOBAL_INT(
                apm::SET_POSITION_TARGET_GLOBAL_INT_DATA {
                    time_boot_ms,
                    lat_int: 0,
                    lon_int: 0,
                    alt: alt_m,
                    vx: vn_mps,
                    vy: ve_mps,
                    vz: 0.0,
                    afx: 0.0,
                    afy: 0.0,
                    afz: 0.0,
                    yaw: yaw_rad,
                    yaw_rate: 0.0,
                    type_mask: apm::PositionTargetTypemask::from_bits_truncate(
                        crate::guidance::TYPEMASK_VELOCITY_YAW,
                    ),
                    target_system: self.target_system,
                    target_component: self.target_component,
                    coordinate_frame: FRAME_GLOBAL_RELATIVE_ALT_INT,
                },
            )),
        }
    }

    /// MISSION_COUNT of the fence.
    #[must_use]
    pub fn fence_count(&self, count: u16) -> MavMessage {
        MavMessage::MISSION_COUNT(apm::MISSION_COUNT_DATA {
            count,
            target_system: self.target_system,
            target_component: self.target_component,
            mission_type: apm::MavMissionType::MAV_MISSION_TYPE_FENCE,
            opaque_id: 0,
        })
    }

    /// MISSION_ITEM_INT `seq` of the fence: `command` (MAV_CMD_NAV_FENCE_*), `param1`
    /// (vertex count or radius), position.
    pub fn fence_item(
        &self,
        seq: u16,
        command: u16,
        param1: f32,
        lat_deg: f64,
        lon_deg: f64,
    ) -> Result<MavMessage, String> {
        Ok(MavMessage::MISSION_ITEM_INT(apm::MISSION_ITEM_INT_DATA {
            param1,
            param2: 0.0,
            param3: 0.0,
            param4: 0.0,
            x: (lat_deg * 1e7).round() as i32,
            y: (lon_deg * 1e7).round() as i32,
            z: 0.0,
            seq,
            command: cmd(command)?,
            target_system: self.target_system,
            target_component: self.target_component,
            frame: apm::MavFrame::MAV_FRAME_GLOBAL,
            current: 0,
            autocontinue: 0,
            mission_type: apm::MavMissionType::MAV_MISSION_TYPE_FENCE,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_map_onto_the_crates_forms() {
        assert_eq!(
            address("tcp:127.0.0.1:5760").unwrap(),
            "tcpout:127.0.0.1:5760"
        );
        assert_eq!(address("udp:0.0.0.0:14550").unwrap(), "udpin:0.0.0.0:14550");
        assert_eq!(
            address("serial:/dev/ttyACM0:57600").unwrap(),
            "serial:/dev/ttyACM0:57600"
        );
        assert!(address("http://x").is_err());
    }

    #[test]
    fn commands_are_named() {
        assert_eq!(command_name(43002), "MAV_CMD_GUIDED_CHANGE_HEADING");
        assert_eq!(command_name(176), "MAV_CMD_DO_SET_MODE");
    }
}
