//! The scenario's zones and fence uploaded as the autopilot's fence (mission protocol,
//! `MAV_MISSION_TYPE_FENCE`) and enabled, before guidance starts.

use super::*;

impl Loop<'_> {
    /// The fence items of the scenario's zones and fence (the model the mission files use).
    pub(super) fn fence_items(&self, frame: &GeoFrame) -> Vec<(u16, f32, f64, f64)> {
        let sc = &self.cfg.scenario;
        let fence = autopilot_mission::fence_of_zones(&sc.zones, sc.fence.as_deref());
        autopilot_mission::fence_mission_items(&fence, frame)
            .iter()
            .map(|i| (i.command, i.param1 as f32, i.lat_deg, i.lon_deg))
            .collect()
    }

    /// Uploads the fence (mission protocol, MAV_MISSION_TYPE_FENCE) and enables it. An
    /// autopilot that asks with the deprecated MISSION_REQUEST is answered too.
    #[allow(deprecated)]
    pub(super) fn upload_fence(&mut self, frame: &GeoFrame) -> Result<usize, String> {
        let items = self.fence_items(frame);
        if items.is_empty() {
            return Ok(0);
        }
        let count = u16::try_from(items.len()).map_err(|_| "too many fence items".to_string())?;
        let m = self.link.fence_count(count);
        self.link.send(&m)?;
        self.log_sent("MISSION_COUNT", &format!("fence, {count} items"));
        loop {
            let got = self.pump_until(Duration::from_secs(5), |m| match m {
                MavMessage::MISSION_REQUEST_INT(r) => {
                    r.mission_type == apm::MavMissionType::MAV_MISSION_TYPE_FENCE
                }
                MavMessage::MISSION_REQUEST(r) => {
                    r.mission_type == apm::MavMissionType::MAV_MISSION_TYPE_FENCE
                }
                MavMessage::MISSION_ACK(a) => {
                    a.mission_type == apm::MavMissionType::MAV_MISSION_TYPE_FENCE
                }
                _ => false,
            });
            let seq = match got {
                Some(MavMessage::MISSION_REQUEST_INT(r)) => r.seq,
                Some(MavMessage::MISSION_REQUEST(r)) => r.seq,
                Some(MavMessage::MISSION_ACK(a)) => {
                    let b = self.boot_s();
                    self.session.command(
                        b,
                        "ack",
                        "MISSION_ACK",
                        &format!("fence {:?}", a.mavtype),
                    );
                    if a.mavtype == apm::MavMissionResult::MAV_MISSION_ACCEPTED {
                        break;
                    }
                    return Err(format!(
                        "fence upload refused by the autopilot: {:?}",
                        a.mavtype
                    ));
                }
                _ => {
                    return Err("fence upload: no request or acknowledgement within 5 s".to_string())
                }
            };
            let (command, p1, lat, lon) = *items.get(usize::from(seq)).ok_or_else(|| {
                format!("fence upload: the autopilot asked for item {seq} of {count}")
            })?;
            let m = self.link.fence_item(seq, command, p1, lat, lon)?;
            self.link.send(&m)?;
            self.log_sent(
                "MISSION_ITEM_INT",
                &format!(
                    "fence {seq}: {} {p1} {lat} {lon}",
                    link::command_name(command)
                ),
            );
        }
        self.command(
            guidance::CMD_DO_FENCE_ENABLE,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        )?;
        Ok(items.len())
    }
}
