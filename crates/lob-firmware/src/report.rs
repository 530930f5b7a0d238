//! The text lines the firmware prints over semihosting and the host program prints on
//! stdout, byte for byte the same format, so the two runs can be compared line by line.
//!
//! ```text
//! STEP mission=thesis preset=thesis lob=0 x=-2000.0 y=-2000.0 heading_deg=0.0 est_x=- est_y=- semi_major_m=- vertices=4 status=acquiring
//! FINAL mission=thesis preset=thesis lobs=51 reached_goal=true est_x=… est_y=… semi_major_m=… miss_m=… max_vertices=…
//! ```
//!
//! Floats are printed with `{:?}`: the shortest decimal that reads back as the same `f64`,
//! so a comparison sees the exact values; `-` stands for "none yet".

use core::fmt;

use lob_core::plan::Preset;
use lob_core::vocabulary::Named;

use crate::onboard_loop::{Final, Step};
use crate::Mission;

/// The name of a preset as the CLI spells it (`--preset thesis|default`).
#[must_use]
pub fn preset_name(preset: Preset) -> &'static str {
    match preset {
        Preset::Thesis => "thesis",
        Preset::Default => "default",
    }
}

/// An optional float: `{:?}` of the value or `-`.
struct Opt(Option<f64>);

impl fmt::Display for Opt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(v) => write!(f, "{v:?}"),
            None => f.write_str("-"),
        }
    }
}

/// The `STEP` line of one LOB.
#[derive(Debug, Clone, Copy)]
pub struct StepLine<'a> {
    /// The mission flown.
    pub mission: Mission,
    /// The step.
    pub step: &'a Step,
}

impl fmt::Display for StepLine<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.step;
        write!(
            f,
            "STEP mission={} preset={} lob={} x={:?} y={:?} heading_deg={:?} est_x={} est_y={} semi_major_m={} vertices={} status={}",
            self.mission.name,
            preset_name(self.mission.preset),
            s.index,
            s.position.x,
            s.position.y,
            s.heading_deg,
            Opt(s.estimate.map(|e| e.x)),
            Opt(s.estimate.map(|e| e.y)),
            Opt(s.semi_major_m),
            s.region_vertices,
            s.status.name(),
        )
    }
}

/// The `FINAL` line of a mission.
#[derive(Debug, Clone, Copy)]
pub struct FinalLine<'a> {
    /// The mission flown.
    pub mission: Mission,
    /// The end of the mission.
    pub end: &'a Final,
}

impl fmt::Display for FinalLine<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = self.end;
        write!(
            f,
            "FINAL mission={} preset={} lobs={} reached_goal={} est_x={} est_y={} semi_major_m={} miss_m={} max_vertices={}",
            self.mission.name,
            preset_name(self.mission.preset),
            e.lobs,
            e.reached_goal,
            Opt(e.estimate.map(|p| p.x)),
            Opt(e.estimate.map(|p| p.y)),
            Opt(e.semi_major_m),
            Opt(e.miss_distance_m),
            e.max_region_vertices,
        )
    }
}
