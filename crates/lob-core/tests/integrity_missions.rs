//! Missions under every integrity policy (SPEC §6): outliers are detected at the LOB that
//! empties the region, reported (`StepStatus::Inconsistent` plus what the policy did), and
//! the region recovers as the policy says.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use lob_core::plan::Preset;
use lob_core::sim::config::{NoiseModel, Policy};
use lob_core::sim::mission::{run_mission, MissionSummary, StepRecord};
use lob_core::sim::{MissionConfig, StepStatus};
use lob_core::track::IntegrityAction;

fn outlier_config(policy: Policy) -> MissionConfig {
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.sensor.noise = NoiseModel::Gaussian { sigma_deg: 1.0 };
    c.sensor.outlier_rate = 0.2;
    c.sensor.outlier_magnitude_deg = 30.0;
    c.stop.policy = policy;
    c
}

fn run(policy: Policy, seed: u64) -> (Vec<StepRecord>, MissionSummary) {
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
        Policy::SkipLob,
        Policy::Stop,
        Policy::DropOffending { max_drops: 1 },
        Policy::DropOffending { max_drops: 2 },
        Policy::DropOffendingLp { max_drops: 1 },
        Policy::InflateEpsilon {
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
            Policy::SkipLob => {
                assert!(a.iter().all(|x| *x == IntegrityAction::Refused));
                // A refusal does not stop the mission: LOBs follow the first one.
                let first = records.iter().position(|r| r.integrity.is_some()).unwrap();
                assert!(records.len() > first + 1);
            }
            Policy::Stop => {
                assert_eq!(a, vec![IntegrityAction::Refused]);
                assert_eq!(records.last().unwrap().status, StepStatus::Inconsistent);
                assert!(s.stopped_at_limit && !s.reached_goal);
            }
            Policy::DropOffending { max_drops } | Policy::DropOffendingLp { max_drops } => {
                assert!(a
                    .iter()
                    .any(|x| matches!(x, IntegrityAction::Dropped { .. })));
                for x in &a {
                    if let IntegrityAction::Dropped { lobs, .. } = x {
                        assert!((1..=usize::from(max_drops)).contains(&lobs.len()), "{x:?}");
                    }
                }
            }
            Policy::InflateEpsilon { max_deg, .. } => {
                assert!(a
                    .iter()
                    .any(|x| matches!(x, IntegrityAction::Inflated { .. })));
                for x in &a {
                    if let IntegrityAction::Inflated {
                        lobs,
                        max_epsilon_deg,
                    } = x
                    {
                        assert!(!lobs.is_empty());
                        assert!(*max_epsilon_deg > 3.0 && *max_epsilon_deg <= max_deg + 1e-9);
                    }
                }
            }
            other => panic!("policy {other:?} not covered by this test"),
        }
    }
}

#[test]
fn drop_is_the_default_and_a_skip_refusal_keeps_the_region() {
    // One default for the core, the simulator and the scenario format.
    assert_eq!(
        MissionConfig::default().stop.policy,
        Policy::DropOffending { max_drops: 1 }
    );
    assert_eq!(MissionConfig::default().stop.policy, Policy::default());
    let (records, _) = run(Policy::SkipLob, 4);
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
        Policy::DropOffending { max_drops: 0 },
        Policy::DropOffending { max_drops: 3 },
        Policy::InflateEpsilon {
            factor: 1.0,
            max_deg: 30.0,
        },
        // The cap must exceed ε (3°).
        Policy::InflateEpsilon {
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
    c.orbit_radius_m = Some(400.0);
    let wide = radii(&c);
    assert!(
        default.iter().all(|r| (r - 200.0).abs() < 5.0),
        "{default:?}"
    );
    assert!(wide[10] > default[10] + 50.0, "{wide:?}");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        c.orbit_radius_m = Some(bad);
        assert!(run_mission(&c, 1, &mut |_| {}).is_err(), "{bad}");
    }
}

/// The one serde form of the integrity policy: the same flat table as a scenario's
/// `[integrity]`, read back through the one validator.
#[test]
fn policy_serde_is_the_flat_integrity_table() {
    for p in [
        Policy::SkipLob,
        Policy::Stop,
        Policy::DropOffending { max_drops: 2 },
        Policy::DropOffendingLp { max_drops: 1 },
        Policy::InflateEpsilon {
            factor: 1.5,
            max_deg: 20.0,
        },
    ] {
        let json = serde_json::to_string(&p).unwrap();
        assert!(
            json.contains(&format!("\"policy\":\"{}\"", p.name())),
            "{json}"
        );
        assert_eq!(serde_json::from_str::<Policy>(&json).unwrap(), p);
        let toml_text = toml::to_string(&p).unwrap();
        assert_eq!(toml::from_str::<Policy>(&toml_text).unwrap(), p);
    }
    assert_eq!(
        toml::from_str::<Policy>("policy = \"inflate\"\ninflate_max_deg = 25.0").unwrap(),
        Policy::InflateEpsilon {
            factor: 1.5,
            max_deg: 25.0
        }
    );
    for bad in [
        "policy = \"drop\"\nmax_drops = 3",
        "policy = \"skip\"\nmax_drops = 1",
        "policy = \"report_and_stop\"",
        "policy = \"drop\"\nmaxdrops = 1",
    ] {
        assert!(toml::from_str::<Policy>(bad).is_err(), "{bad}");
    }
}

/// Simulated GPS error (SPEC §6, `sensor.position_sigma_m`): the LOBs are reported off
/// their true positions and the tracks are told σ_pos, so the regions stay honest (they
/// hold the truth and stay wider than the positions allow); the run is seeded like every
/// other error source.
#[test]
fn simulated_position_error_keeps_the_regions_honest() {
    use lob_core::plan::Preset;
    let exact = MissionConfig::thesis_single(Preset::Default);
    let mut gps = exact.clone();
    gps.sensor.position_sigma_m = 5.0;
    for seed in 1..=4 {
        let (_, a) = run_with(&gps, seed);
        let (_, b) = run_with(&gps, seed);
        assert_eq!(a, b, "seed {seed}: not deterministic");
        let (_, e) = run_with(&exact, seed);
        assert_ne!(a, e, "seed {seed}: the position error changed nothing");
        let t = &a.targets[0];
        assert!(
            t.region_contains_truth,
            "seed {seed}: the region lost the truth"
        );
        // The region does not claim a precision the positions do not have: wedges widened
        // by 3σ_pos = 15 m keep it above the 10 m goal the exact run reaches.
        let (gps_a, exact_a) = (t.semi_major_m.unwrap(), e.targets[0].semi_major_m.unwrap());
        assert!(e.reached_goal && exact_a <= 10.0, "seed {seed}: {e:?}");
        assert!(
            gps_a > exact_a,
            "seed {seed}: {gps_a} m vs exact {exact_a} m"
        );
    }
    let mut bad = exact;
    bad.sensor.position_sigma_m = -1.0;
    assert!(run_mission(&bad, 1, &mut |_| {}).is_err());
}

fn run_with(c: &MissionConfig, seed: u64) -> (Vec<StepRecord>, MissionSummary) {
    let mut records = Vec::new();
    let s = run_mission(c, seed, &mut |r: &StepRecord| records.push(*r)).unwrap();
    (records, s)
}
