//! Missions under every integrity policy (SPEC §6): outliers are detected at the LOB that
//! empties the region, reported (`StepStatus::Inconsistent` plus what the policy did), and
//! the region recovers as the policy says.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use lob_core::plan::Preset;
use lob_core::sim::config::{InconsistencyPolicy, NoiseModel};
use lob_core::sim::mission::{run_mission, IntegrityAction, MissionSummary, StepRecord};
use lob_core::sim::{MissionConfig, StepStatus};

fn outlier_config(policy: InconsistencyPolicy) -> MissionConfig {
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.sensor.noise = NoiseModel::Gaussian { sigma_deg: 1.0 };
    c.sensor.outlier_rate = 0.2;
    c.sensor.outlier_magnitude_deg = 30.0;
    c.stop.on_inconsistent = policy;
    c
}

fn run(policy: InconsistencyPolicy, seed: u64) -> (Vec<StepRecord>, MissionSummary) {
    let mut records = Vec::new();
    let s = run_mission(&outlier_config(policy), seed, &mut |r| records.push(*r)).unwrap();
    (records, s)
}

fn actions(records: &[StepRecord]) -> Vec<IntegrityAction> {
    records.iter().filter_map(|r| r.integrity).collect()
}

#[test]
fn every_policy_reports_each_inconsistent_lob_with_its_action() {
    let policies = [
        InconsistencyPolicy::SkipLob,
        InconsistencyPolicy::Stop,
        InconsistencyPolicy::DropOffending { max_drops: 1 },
        InconsistencyPolicy::DropOffending { max_drops: 2 },
        InconsistencyPolicy::DropOffendingLp { max_drops: 1 },
        InconsistencyPolicy::InflateEpsilon {
            factor: 1.5,
            max_deg: 30.0,
        },
    ];
    for policy in policies {
        let (records, s) = run(policy, 4);
        let flagged = records
            .iter()
            .filter(|r| r.status == StepStatus::Inconsistent)
            .count();
        assert!(flagged > 0, "{policy:?}");
        // Exactly the inconsistent LOBs carry an action.
        assert!(records
            .iter()
            .all(|r| (r.status == StepStatus::Inconsistent) == r.integrity.is_some()));
        assert_eq!(
            s.targets[0].inconsistent_lobs as usize, flagged,
            "{policy:?}"
        );
        let a = actions(&records);
        match policy {
            InconsistencyPolicy::SkipLob => {
                assert!(a.iter().all(|x| *x == IntegrityAction::Refused));
                // A refusal does not stop the mission: LOBs follow the first one.
                let first = records.iter().position(|r| r.integrity.is_some()).unwrap();
                assert!(records.len() > first + 1);
            }
            InconsistencyPolicy::Stop => {
                assert_eq!(a, vec![IntegrityAction::Refused]);
                assert_eq!(records.last().unwrap().status, StepStatus::Inconsistent);
                assert!(s.stopped_at_limit && !s.reached_goal);
            }
            InconsistencyPolicy::DropOffending { max_drops }
            | InconsistencyPolicy::DropOffendingLp { max_drops } => {
                assert!(a
                    .iter()
                    .any(|x| matches!(x, IntegrityAction::Dropped { .. })));
                for x in &a {
                    if let IntegrityAction::Dropped { dropped, .. } = x {
                        assert!((1..=max_drops).contains(dropped), "{x:?}");
                    }
                }
            }
            InconsistencyPolicy::InflateEpsilon { max_deg, .. } => {
                assert!(a
                    .iter()
                    .any(|x| matches!(x, IntegrityAction::Inflated { .. })));
                for x in &a {
                    if let IntegrityAction::Inflated {
                        widened,
                        max_epsilon_deg,
                    } = x
                    {
                        assert!(*widened >= 1);
                        assert!(*max_epsilon_deg > 3.0 && *max_epsilon_deg <= max_deg + 1e-9);
                    }
                }
            }
        }
    }
}

#[test]
fn skip_is_the_core_default_and_refusal_keeps_the_region() {
    assert_eq!(
        MissionConfig::default().stop.on_inconsistent,
        InconsistencyPolicy::SkipLob
    );
    let (records, _) = run(InconsistencyPolicy::SkipLob, 4);
    // A refused LOB leaves the region as it was: same vertex count and boundedness.
    for w in records.windows(2) {
        if w[1].integrity == Some(IntegrityAction::Refused) {
            assert_eq!(w[1].region_vertices, w[0].region_vertices);
            assert_eq!(w[1].bounded, w[0].bounded);
        }
    }
}

#[test]
fn invalid_policy_parameters_are_config_errors() {
    for policy in [
        InconsistencyPolicy::DropOffending { max_drops: 0 },
        InconsistencyPolicy::DropOffending { max_drops: 3 },
        InconsistencyPolicy::InflateEpsilon {
            factor: 1.0,
            max_deg: 30.0,
        },
        // The cap must exceed ε (3°).
        InconsistencyPolicy::InflateEpsilon {
            factor: 2.0,
            max_deg: 2.0,
        },
    ] {
        assert!(
            run_mission(&outlier_config(policy), 1, &mut |_| {}).is_err(),
            "{policy:?}"
        );
    }
}

#[test]
fn orbit_radius_sets_the_circle_baseline() {
    use lob_core::sim::config::BaselinePath;
    let mut c = MissionConfig::paths(BaselinePath::Circle { center: None });
    c.agent.max_turn_rate_deg_s = 3.0;
    let radii = |c: &MissionConfig| {
        let mut r = Vec::new();
        run_mission(c, 1, &mut |s| r.push(s.position.norm())).unwrap();
        r
    };
    let default = radii(&c);
    c.planner.orbit_radius_m = Some(400.0);
    let wide = radii(&c);
    assert!(
        default.iter().all(|r| (r - 200.0).abs() < 5.0),
        "{default:?}"
    );
    assert!(wide[10] > default[10] + 50.0, "{wide:?}");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        c.planner.orbit_radius_m = Some(bad);
        assert!(run_mission(&c, 1, &mut |_| {}).is_err(), "{bad}");
    }
}
