//! Core mission records → the CLI output model: the one place that knows both.

use super::model::*;
use lob_core::frame::Point;
use lob_core::sim::{IntegrityAction, MissionSummary, StepRecord, TargetSummary};
use lob_core::vocabulary::Named;
use lob_scenario::{defaults, Scenario, WarningKind};

fn xy(p: Point) -> Xy {
    [p.x, p.y]
}

/// An angle in degrees wrapped into [−180°, 180°).
pub fn wrap_deg(a: f64) -> f64 {
    (a + 180.0).rem_euclid(360.0) - 180.0
}

fn dist(a: Xy, b: Xy) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The geodetic origin for lat/lon outputs: the scenario's, or the documented default.
pub fn origin_of(s: &Scenario) -> OriginReport {
    match s.origin {
        Some(o) => OriginReport {
            lat_deg: o.lat_deg,
            lon_deg: o.lon_deg,
            is_default: false,
        },
        None => OriginReport {
            lat_deg: defaults::DEFAULT_ORIGIN_LAT_DEG,
            lon_deg: defaults::DEFAULT_ORIGIN_LON_DEG,
            is_default: true,
        },
    }
}

/// The name of what the integrity policy did with a LOB, as written in `steps[]`.
pub fn integrity_name(a: Option<IntegrityAction>) -> Option<&'static str> {
    a.map(|a| a.name())
}

/// Builds the report of one mission; `regions[t]` is target `t`'s final feasible region
/// as its track holds it (metres, counter-clockwise); `keep_out` is what the planner kept
/// the keep-out radius from.
pub fn run_report(
    s: &Scenario,
    preset: &str,
    records: &[StepRecord],
    summary: &MissionSummary,
    regions: &[Vec<Xy>],
    keep_out: lob_core::plan::KeepOut,
    frame_warning: bool,
) -> RunReport {
    let origin = origin_of(s);
    let geo = lob_scenario::GeoFrame::new(origin.latlon());
    let steps: Vec<StepReport> = records.iter().map(|r| step_report(s, r)).collect();
    let targets: Vec<TargetReport> = summary
        .targets
        .iter()
        .map(|ts| target_report(s, &geo, ts, regions))
        .collect();
    let final_ = summary
        .final_target()
        .and_then(|ft| targets.iter().find(|t| t.target == usize::from(ft.target)))
        .cloned()
        .or_else(|| targets.first().cloned())
        .unwrap_or_else(|| empty_target(s));
    let mut warnings = s.warning_texts();
    warnings.extend(mission_warnings(summary, &origin, frame_warning, s));
    let mut report = RunReport {
        scenario: s.name.clone(),
        kind: RunKind::Mission,
        seed: summary.seed,
        preset: preset.to_string(),
        measurements: summary.measurements,
        lobs: summary.lobs,
        reached_goal: summary.reached_goal,
        time_s: summary.time_s,
        goal_semi_major_m: s.goal.semi_major_m,
        final_,
        targets,
        steps,
        zones: s.zones.clone(),
        keep_out_radius_m: s.planner.keep_out_radius_m,
        keep_out,
        fence: s.fence.clone(),
        origin,
        altitude_m: s.agent.altitude_m,
        speed_mps: s.agent.speed_mps,
        vehicle: VehicleReport {
            kind: s.vehicle.kind,
            firmware: s.vehicle.firmware,
            home_altitude_amsl_m: s.vehicle.home_altitude_amsl_m,
            takeoff_altitude_m: s.vehicle.takeoff_altitude_m,
        },
        start_unix_s: s.vehicle.start_unix_s,
        zone_entries: summary.zone_entries,
        truth_keep_out_entries: summary.truth_keep_out_entries,
        unsafe_turns: summary.unsafe_turns,
        stopped_at_limit: summary.stopped_at_limit,
        final_position: xy(summary.final_position),
        warnings,
    };
    let left_out = super::mission::build(&report).left_out;
    if left_out > 0 {
        report.warnings.push(format!(
            "{left_out} measurement position(s) inside a no-fly zone or outside the fence are left out of mission.waypoints and mission.plan"
        ));
    }
    report
}

/// One LOB of a mission: `estimate` is the reported one (the ellipse centre once the region
/// is bounded, else the point estimate), named apart as `ellipse_center` and
/// `point_estimate`.
fn step_report(s: &Scenario, r: &StepRecord) -> StepReport {
    let truth = |t: usize| s.targets.get(t).map(|t| t.position);
    let t = usize::from(r.target);
    let estimate = r.estimate.map(xy);
    let mut warnings = Vec::new();
    if r.warnings.unsafe_turn {
        warnings.push("unsafe_turn".to_string());
    }
    if r.warnings.zone_entry {
        warnings.push("zone_entry".to_string());
    }
    if r.warnings.truth_keep_out_entry {
        warnings.push("truth_keep_out_entry".to_string());
    }
    if r.warnings.region_simplified {
        warnings.push("region_simplified".to_string());
    }
    StepReport {
        index: r.index + 1,
        measurement: r.epoch + 1,
        time_s: r.time_s,
        target: t,
        position: xy(r.position),
        heading: wrap_deg(r.heading_deg),
        speed_mps: Some(s.agent.speed_mps),
        altitude_m: None,
        bearing: r.measured_bearing_deg,
        true_bearing: Some(r.true_bearing_deg),
        epsilon_deg: s.sensor.epsilon_deg,
        sigma_deg: Some(s.sensor.sigma_deg.unwrap_or(s.sensor.epsilon_deg / 3.0)),
        semi_major: r.semi_major_m,
        estimate,
        ellipse_center: estimate.filter(|_| r.bounded),
        point_estimate: r.point_estimate.map(xy),
        miss_distance: estimate.zip(truth(t)).map(|(e, p)| dist(e, p)),
        bounded: r.bounded,
        status: r.status.name().to_string(),
        integrity: integrity_name(r.integrity).map(str::to_string),
        warnings,
    }
}

/// The end state of one target.
fn target_report(
    s: &Scenario,
    geo: &lob_scenario::GeoFrame,
    ts: &TargetSummary,
    regions: &[Vec<Xy>],
) -> TargetReport {
    let truth = |t: usize| s.targets.get(t).map(|t| t.position);
    let t = usize::from(ts.target);
    let estimate = ts.estimate.map(xy);
    let ellipse = match (
        ts.ellipse_center,
        ts.semi_major_m,
        ts.semi_minor_m,
        ts.orientation_deg,
    ) {
        (Some(c), Some(a), Some(b), Some(th)) => Some(EllipseReport {
            center: xy(c),
            semi_major: a,
            semi_minor: b,
            orientation_deg: th,
            level: None,
        }),
        _ => None,
    };
    TargetReport {
        target: t,
        name: s
            .targets
            .get(t)
            .map_or_else(|| format!("T{}", t + 1), |x| x.name.clone()),
        truth: truth(t),
        measurements: ts.measurements,
        reached_goal: ts.reached_goal,
        reached_at_measurement: ts.reached_at_measurement,
        estimate,
        estimate_latlon: estimate.map(|e| {
            let ll = geo.to_latlon(e);
            [ll.lat_deg, ll.lon_deg]
        }),
        semi_major: ts.semi_major_m,
        miss_distance: ts.miss_distance_m,
        ellipse,
        confidence_ellipse: None,
        region: regions.get(t).cloned().unwrap_or_default(),
        region_contains_truth: Some(ts.region_contains_truth),
        ellipse_contains_truth: Some(ts.ellipse_contains_truth),
        inconsistent_lobs: ts.inconsistent_lobs,
        credible_region: None,
    }
}

/// The mission's own remarks beside the scenario's: the loop limit (once: not when the
/// scenario already has its [`WarningKind::BelowLoopLimit`]), and the default origin when
/// map files are written.
fn mission_warnings(
    summary: &MissionSummary,
    origin: &OriginReport,
    frame_warning: bool,
    s: &Scenario,
) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(r) = summary.loop_limit_warning_m {
        if !s.has_warning(WarningKind::BelowLoopLimit) {
            warnings.push(format!(
                "goal semi-major is below the loop limit ≈ {r:.1} m (SPEC §5.7)"
            ));
        }
    }
    if frame_warning && origin.is_default {
        warnings.push(format!(
            "the scenario has no [origin]: map and mission files place its local frame at the default origin ({}°, {}°)",
            origin.lat_deg, origin.lon_deg
        ));
    }
    warnings
}

fn empty_target(s: &Scenario) -> TargetReport {
    TargetReport {
        target: 0,
        name: s
            .targets
            .first()
            .map_or_else(|| "T1".to_string(), |t| t.name.clone()),
        truth: s.targets.first().map(|t| t.position),
        measurements: 0,
        reached_goal: false,
        reached_at_measurement: None,
        estimate: None,
        estimate_latlon: None,
        semi_major: None,
        miss_distance: None,
        ellipse: None,
        confidence_ellipse: None,
        region: Vec::new(),
        region_contains_truth: None,
        ellipse_contains_truth: None,
        inconsistent_lobs: 0,
        credible_region: None,
    }
}
