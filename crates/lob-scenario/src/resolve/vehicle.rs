//! `[vehicle]`: the autopilot a mission is written for, its home and take-off altitudes and
//! the mission's UTC start time.

use super::Resolver;
use crate::defaults as d;
use crate::model::{Firmware, Vehicle, VehicleType};
use crate::schema::VehicleFile;
use lob_core::vocabulary::Named;

impl Resolver<'_> {
    /// `[vehicle]`; the take-off altitude defaults to the agent's `altitude_m`.
    pub(super) fn vehicle(&mut self, v: Option<&VehicleFile>, altitude_m: f64) -> Option<Vehicle> {
        let none = VehicleFile::default();
        let v = v.unwrap_or(&none);
        let kind = self.choice(&v.kind, d::VEHICLE_TYPE, "type", VehicleType::ALL);
        let firmware = self.choice(&v.firmware, d::VEHICLE_FIRMWARE, "firmware", Firmware::ALL);
        let home_altitude_amsl_m = self.num(
            &v.home_altitude_amsl_m,
            d::HOME_ALTITUDE_AMSL_M,
            "home_altitude_amsl_m",
            |h| (-500.0..=9000.0).contains(&h),
            "must be in [-500, 9000] m",
        );
        let takeoff_altitude_m =
            self.altitude(&v.takeoff_altitude_m, altitude_m, "takeoff_altitude_m");
        let heading_lag_s = self.num(
            &v.heading_lag_s,
            0.0,
            "heading_lag_s",
            |t| (0.0..=super::environment::MAX_HEADING_LAG_S).contains(&t),
            "must be in [0, 60] s",
        );
        let start_unix_s = match &v.start_time {
            None => None,
            Some(t) => match crate::time::parse_utc(t.get_ref()) {
                Some(s) => Some(s),
                None => {
                    self.problem(
                        t.span(),
                        format!(
                            "`start_time` = \"{}\" is not an ISO 8601 UTC time like 2026-05-01T09:30:00Z",
                            t.get_ref()
                        ),
                        "not a UTC time",
                    );
                    None
                }
            },
        };
        Some(Vehicle {
            kind: kind?,
            firmware: firmware?,
            home_altitude_amsl_m,
            takeoff_altitude_m,
            start_unix_s,
            heading_lag_s,
        })
    }
}
