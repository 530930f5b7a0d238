//! A saved run read back for `export`: its settings checked by the rules a scenario file's
//! values are checked by (`lob_scenario`), so an edited `summary.json` cannot put an origin
//! at latitude 95, a zone of 10⁹ m or a negative ε or speed into the exported files.

use super::model::RunReport;
use lob_scenario::limits::{MAX_ALTITUDE_M, MAX_ORIGIN_DISTANCE_M, MIN_ALTITUDE_M};
use lob_scenario::resolve::check_param;
use lob_scenario::{SweepParam, Zone};

/// A number for a message: as written for ordinary magnitudes, with an exponent for huge or
/// tiny ones (`1e308`, not 309 digits).
fn shown(x: f64) -> String {
    if x != 0.0 && !(1e-5..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The first setting of `r` that a scenario could not hold, as a message naming its JSON
/// path; `Ok` when every one is in range.
pub fn check(r: &RunReport) -> Result<(), String> {
    let o = &r.origin;
    if !(-90.0..=90.0).contains(&o.lat_deg) || !(-180.0..=180.0).contains(&o.lon_deg) {
        return Err(format!(
            "`origin` = [{}, {}] is out of range: latitude in [-90, 90], longitude in [-180, 180]",
            shown(o.lat_deg),
            shown(o.lon_deg)
        ));
    }
    lob_scenario::GeoFrame::try_new(o.latlon())
        .map_err(|e| format!("`origin` cannot anchor a local frame: {e}"))?;
    let param =
        |what: &str, p: SweepParam, v: f64| check_param(p, v).map_err(|e| format!("`{what}`: {e}"));
    param("speed_mps", SweepParam::SpeedMps, r.speed_mps)?;
    param(
        "goal_semi_major_m",
        SweepParam::GoalSemiMajorM,
        r.goal_semi_major_m,
    )?;
    param(
        "keep_out_radius_m",
        SweepParam::KeepOutRadiusM,
        r.keep_out_radius_m,
    )?;
    for (what, h) in [
        ("altitude_m", r.altitude_m),
        ("vehicle.takeoff_altitude_m", r.vehicle.takeoff_altitude_m),
    ] {
        if !(MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&h) {
            return Err(format!(
                "`{what}` = {} is out of range: must be in [{MIN_ALTITUDE_M}, {MAX_ALTITUDE_M}] m above home",
                shown(h)
            ));
        }
    }
    let home = r.vehicle.home_altitude_amsl_m;
    if !(-500.0..=9000.0).contains(&home) {
        return Err(format!(
            "`vehicle.home_altitude_amsl_m` = {} is out of range: must be in [-500, 9000] m",
            shown(home)
        ));
    }
    for (i, s) in r.steps.iter().enumerate() {
        param(
            &format!("steps[{i}].epsilon_deg"),
            SweepParam::EpsilonDeg,
            s.epsilon_deg,
        )?;
        if let Some(sigma) = s.sigma_deg {
            param(
                &format!("steps[{i}].sigma_deg"),
                SweepParam::SigmaDeg,
                sigma,
            )?;
        }
        if let Some(v) = s.speed_mps {
            param(&format!("steps[{i}].speed_mps"), SweepParam::SpeedMps, v)?;
        }
        if s.target >= r.targets.len() {
            return Err(format!(
                "`steps[{i}].target` = {} names no target (the summary has {})",
                s.target,
                r.targets.len()
            ));
        }
    }
    for (i, z) in r.zones.iter().enumerate() {
        match z {
            Zone::Circle { radius_m, .. } => {
                if !(*radius_m > 0.0 && *radius_m <= MAX_ORIGIN_DISTANCE_M) {
                    return Err(format!(
                        "`zones[{i}].radius_m` = {} is out of range: must be in (0, {MAX_ORIGIN_DISTANCE_M}] m",
                        shown(*radius_m)
                    ));
                }
            }
            Zone::Polygon { vertices, .. } => {
                if vertices.len() < 3 {
                    return Err(format!(
                        "`zones[{i}].vertices` has {} vertices; a polygon needs at least 3",
                        vertices.len()
                    ));
                }
            }
        }
    }
    if let Some(f) = &r.fence {
        if f.len() < 3 {
            return Err(format!(
                "`fence` has {} vertices; a polygon needs at least 3",
                f.len()
            ));
        }
    }
    Ok(())
}
