//! The acquisition geometries (issue 19, item 5): seeded random starts 1.5–4 km from the
//! emitter with any heading, plus the hardest cases by name, each on `thesis-single`'s
//! vehicle and goal with Gaussian bearing noise σ = 1°. Shared by the `acquisition` example
//! (100 seeds each) and `tests/acquisition_geometries.rs` (fewer seeds).

use lob_core::frame::Point;
use lob_core::plan::{Acquisition, Preset};
use lob_core::sim::config::{NoiseModel, TargetConfig};
use lob_core::sim::MissionConfig;

/// One start: the vehicle's position and heading and the emitter's position.
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    /// A short label.
    pub name: &'static str,
    /// The start, metres.
    pub start: Point,
    /// The initial heading, degrees (math convention, 0 = east).
    pub heading_deg: f64,
    /// The emitter, metres.
    pub target: Point,
}

/// The seed of the random starts.
pub const GEOMETRY_SEED: u64 = 19;
/// How many random starts.
pub const RANDOM_STARTS: usize = 24;
/// The smallest and largest start range, metres.
pub const RANGE_M: (f64, f64) = (1500.0, 4000.0);
/// The measurement limit of every run (as `scenarios/thesis-single.toml`).
pub const MAX_MEASUREMENTS: u32 = 300;

impl Geometry {
    /// The start's range from the emitter, metres.
    pub fn range_m(&self) -> f64 {
        (self.target - self.start).norm()
    }

    /// The heading's angle off the bearing to the emitter, degrees in [0, 180] (0: straight
    /// at it, 180: away).
    pub fn off_bearing_deg(&self) -> f64 {
        let d = self.target - self.start;
        let b = d.y.atan2(d.x).to_degrees();
        let off = (self.heading_deg - b).rem_euclid(360.0);
        if off > 180.0 {
            360.0 - off
        } else {
            off
        }
    }

    /// The target's bounds, LOBs: R/(V·Δt) + 16 for the median and + 24 for the 90th
    /// percentile (V = 16 m/s, Δt = 10 s of `thesis-single`).
    pub fn bounds(&self) -> (f64, f64) {
        let steps = self.range_m() / (16.0 * 10.0);
        (steps + 16.0, steps + 24.0)
    }

    /// The mission: `thesis-single` (`default` preset) from this start with Gaussian noise
    /// σ = 1° and the given acquisition.
    pub fn config(&self, acquisition: Acquisition) -> MissionConfig {
        let mut c = MissionConfig::thesis_single(Preset::Default);
        c.agent.start = self.start;
        c.agent.initial_heading_deg = self.heading_deg;
        c.targets.clear();
        let pushed = c.targets.push(TargetConfig {
            position: self.target,
        });
        assert!(pushed.is_ok());
        c.sensor.noise = NoiseModel::Gaussian { sigma_deg: 1.0 };
        c.stop.max_measurements = MAX_MEASUREMENTS;
        c.planner.acquisition = Some(acquisition);
        c
    }
}

/// SplitMix64: a portable seeded generator for the random starts.
fn next_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// Every geometry: the case, straight at and away from the emitter at both ends of
/// the range, then [`RANDOM_STARTS`] seeded random starts (range uniform in [`RANGE_M`],
/// direction from the emitter and heading uniform in [0°, 360°), the emitter at the origin).
pub fn geometries() -> Vec<Geometry> {
    let origin = Point::new(0.0, 0.0);
    let mut out = vec![
        Geometry {
            name: "issue-away",
            start: Point::new(-2045.0, -69.0),
            heading_deg: -170.0,
            target: Point::new(-181.0, 90.0),
        },
        Geometry {
            name: "at-1.5km",
            start: Point::new(-1500.0, 0.0),
            heading_deg: 0.0,
            target: origin,
        },
        Geometry {
            name: "away-1.5km",
            start: Point::new(-1500.0, 0.0),
            heading_deg: 180.0,
            target: origin,
        },
        Geometry {
            name: "at-4km",
            start: Point::new(0.0, -4000.0),
            heading_deg: 90.0,
            target: origin,
        },
        Geometry {
            name: "away-4km",
            start: Point::new(0.0, -4000.0),
            heading_deg: -90.0,
            target: origin,
        },
    ];
    let mut state = GEOMETRY_SEED;
    for _ in 0..RANDOM_STARTS {
        let r = RANGE_M.0 + (RANGE_M.1 - RANGE_M.0) * next_unit(&mut state);
        let phi = 360.0 * next_unit(&mut state);
        let heading = 360.0 * next_unit(&mut state) - 180.0;
        let (s, c) = phi.to_radians().sin_cos();
        out.push(Geometry {
            name: "random",
            start: Point::new((r * c).round(), (r * s).round()),
            heading_deg: heading.round(),
            target: origin,
        });
    }
    out
}
