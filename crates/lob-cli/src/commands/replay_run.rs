//! A replay report → the CLI output model, so that `replay --out DIR` writes the same files
//! as `run --out DIR`: the plot, the maps and the recorded track as an autopilot mission.
//! The one place that knows both the replay report and the run model (the writers in
//! `output/` know only the model).

use crate::output::model::*;
use lob_io::motion::{track_motion, MotionError};
use lob_io::{FinalReport, ReplayReport};

/// The preset name written for replays.
pub const REPLAY_PRESET: &str = "replay";

fn target_report(index: usize, f: &FinalReport) -> TargetReport {
    let ellipse = match (
        f.ellipse_center,
        f.semi_major,
        f.semi_minor,
        f.orientation_deg,
    ) {
        (Some(center), Some(semi_major), Some(semi_minor), Some(orientation_deg)) => {
            Some(EllipseReport {
                center,
                semi_major,
                semi_minor,
                orientation_deg,
                level: None,
            })
        }
        _ => None,
    };
    TargetReport {
        target: index,
        name: f.target.clone(),
        truth: None,
        measurements: u32::try_from(f.lobs_used).unwrap_or(u32::MAX),
        reached_goal: false,
        reached_at_measurement: None,
        estimate: f.estimate,
        estimate_latlon: f.estimate_latlon,
        semi_major: f.semi_major,
        miss_distance: None,
        ellipse,
        confidence_ellipse: f.confidence_ellipse.as_ref().map(|c| EllipseReport {
            center: c.center,
            semi_major: c.semi_major,
            semi_minor: c.semi_minor,
            orientation_deg: c.orientation_deg,
            level: Some(c.level),
        }),
        region: f.region.clone(),
        region_contains_truth: None,
        ellipse_contains_truth: None,
        inconsistent_lobs: 0,
        credible_region: f.credible_region.as_ref().map(|c| CredibleRegionReport {
            level: c.level,
            area_m2: c.area_m2,
            guarantee: c.guarantee.clone(),
            polygons: c.outline_polygons(),
        }),
    }
}

/// The run model of a replay: one step per input row that has a position (in order), the
/// final region and ellipse per target, the recorded track as the mission path. There is no
/// truth, no goal and no planner: `preset` is [`REPLAY_PRESET`] and `goal_semi_major_m` 0.
/// Heading, speed and duration are the library's ([`track_motion`]); a speed from absurd
/// times is an error.
pub fn run_report(r: &ReplayReport) -> Result<RunReport, MotionError> {
    let motion = track_motion(r)?;
    let names: Vec<&str> = r.targets.iter().map(|t| t.target.as_str()).collect();
    let mut targets: Vec<TargetReport> = r
        .targets
        .iter()
        .enumerate()
        .map(|(i, t)| target_report(i, t))
        .collect();
    for t in &mut targets {
        t.inconsistent_lobs = u32::try_from(
            r.rows
                .iter()
                .filter(|row| row.target == t.name && row.status == lob_io::RowStatus::Inconsistent)
                .count(),
        )
        .unwrap_or(u32::MAX);
    }
    let located: Vec<_> = r
        .rows
        .iter()
        .filter(|row| row.position.iter().all(|c| c.is_finite()))
        .collect();
    let steps: Vec<StepReport> = located
        .iter()
        .zip(&motion.steps)
        .enumerate()
        .map(|(i, (row, m))| {
            let n = u32::try_from(i + 1).unwrap_or(u32::MAX);
            StepReport {
                index: n,
                measurement: n,
                time_s: row.time.unwrap_or(0.0),
                target: names.iter().position(|t| *t == row.target).unwrap_or(0),
                position: row.position,
                heading: m.heading_local_deg,
                speed_mps: m.speed_mps,
                altitude_m: None,
                bearing: row.bearing_local_deg,
                true_bearing: None,
                epsilon_deg: row.epsilon_deg,
                sigma_deg: Some(row.sigma_deg),
                semi_major: row.semi_major,
                estimate: row.estimate,
                ellipse_center: None,
                point_estimate: row.estimate,
                miss_distance: None,
                bounded: row.bounded,
                status: row.status.name().to_string(),
                // A replay row explains its integrity outcome in its note (below).
                integrity: None,
                warnings: row.note.iter().cloned().collect(),
            }
        })
        .collect();
    let final_index = r
        .targets
        .iter()
        .position(|t| t.target == r.final_.target)
        .unwrap_or(0);
    let mut warnings = r.warnings.clone();
    warnings.extend(motion.warnings.iter().cloned());
    Ok(RunReport {
        scenario: r.log.clone(),
        kind: RunKind::Replay,
        seed: 0,
        preset: REPLAY_PRESET.to_string(),
        measurements: u32::try_from(steps.len()).unwrap_or(u32::MAX),
        lobs: u32::try_from(steps.len()).unwrap_or(u32::MAX),
        reached_goal: false,
        time_s: motion.duration_s,
        goal_semi_major_m: 0.0,
        final_: target_report(final_index, &r.final_),
        final_position: steps.last().map_or([0.0, 0.0], |s| s.position),
        targets,
        steps,
        zones: Vec::new(),
        keep_out_radius_m: 0.0,
        keep_out: lob_core::plan::KeepOut::Estimate,
        fence: None,
        origin: OriginReport {
            lat_deg: r.origin[0],
            lon_deg: r.origin[1],
            is_default: false,
        },
        altitude_m: lob_scenario::defaults::ALTITUDE_M,
        speed_mps: motion.mission_speed_mps,
        vehicle: VehicleReport::default(),
        start_unix_s: motion.unix_times.then_some(0.0),
        zone_entries: 0,
        truth_keep_out_entries: 0,
        unsafe_turns: 0,
        stopped_at_limit: false,
        warnings,
    })
}
