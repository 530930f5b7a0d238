//! One simulated mission (SPEC §5, §7): the agent flies, measures a LOB to each unfinished
//! target every Δt, updates one feasible region and one estimate per target, and plans its
//! next heading, until every target's selected ellipse has a semi-major ≤ ρ_d or a limit.
//!
//! [`StepRecord`] is reported per LOB (one per target per epoch) to an observer closure;
//! [`MissionSummary`] is returned at the end.

use crate::frame::Point;

use super::config::MAX_TARGETS;

/// What the mission was doing when a LOB was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum StepStatus {
    /// Holding the heading until the region is bounded and the estimate trustworthy
    /// (decided from the measurements only).
    Acquiring,
    /// Planning: the region is bounded, the planner chooses headings.
    Refining,
    /// Flying an open-loop baseline path (no planning).
    Baseline,
    /// This target's selected ellipse reached the goal semi-major ρ_d with this LOB.
    Done,
    /// This LOB would have emptied the region: the LOBs are inconsistent (SPEC §6). The
    /// region was left as before the LOB.
    Inconsistent,
}

/// Warnings attached to one LOB.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepWarnings {
    /// No sampled heading was safe: the safest turn was taken instead (SPEC §5.6).
    pub unsafe_turn: bool,
    /// The step flown to reach this position entered a no-fly zone or left the fence.
    pub zone_entry: bool,
    /// The region overflowed its capacity and was simplified conservatively.
    pub region_simplified: bool,
}

/// One LOB of the mission, as reported to the observer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepRecord {
    /// LOB number in the mission (0-based, over all targets).
    pub index: u32,
    /// Measurement epoch (0-based): all LOBs of one epoch share a position and time.
    pub epoch: u32,
    /// Mission time, s.
    pub time_s: f64,
    /// Which target (index into the configuration's `targets`).
    pub target: u8,
    /// Agent position when measuring, metres.
    pub position: Point,
    /// Agent heading, degrees, math convention.
    pub heading_deg: f64,
    /// Measured bearing, degrees, math convention.
    pub measured_bearing_deg: f64,
    /// True bearing (simulation truth), degrees, math convention.
    pub true_bearing_deg: f64,
    /// Vertex count of the target's feasible region after this LOB.
    pub region_vertices: u16,
    /// Is the region bounded by the LOBs (no search-area edge left)?
    pub bounded: bool,
    /// Semi-major axis of the selected ellipse (the stop method), metres; `None` while the
    /// region is unbounded.
    pub semi_major_m: Option<f64>,
    /// The target's point estimate after this LOB (PLE), metres; `None` before two LOBs.
    pub estimate: Option<Point>,
    /// What the mission was doing.
    pub status: StepStatus,
    /// Warnings.
    pub warnings: StepWarnings,
}

/// The end state of one target.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TargetSummary {
    /// Which target.
    pub target: u8,
    /// LOBs taken for this target.
    pub measurements: u32,
    /// Did its selected ellipse reach ρ_d?
    pub reached_goal: bool,
    /// Epoch (1-based count of measurements taken by then) at which ρ_d was reached.
    pub reached_at_measurement: Option<u32>,
    /// Final point estimate (PLE), metres.
    pub estimate: Option<Point>,
    /// Final selected ellipse: centre, metres.
    pub ellipse_center: Option<Point>,
    /// Final selected ellipse: semi-major a, metres.
    pub semi_major_m: Option<f64>,
    /// Final selected ellipse: semi-minor b, metres.
    pub semi_minor_m: Option<f64>,
    /// Final selected ellipse: orientation of the major axis, degrees (math convention).
    pub orientation_deg: Option<f64>,
    /// Distance from the estimate to the true target, metres.
    pub miss_distance_m: Option<f64>,
    /// Does the final feasible region contain the true target?
    pub region_contains_truth: bool,
    /// Does the final selected ellipse contain the true target?
    pub ellipse_contains_truth: bool,
    /// LOBs that would have emptied the region (inconsistent).
    pub inconsistent_lobs: u32,
    /// Vertex count of the final region.
    pub region_vertices: u16,
}

/// The result of one mission.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MissionSummary {
    /// The seed the mission ran with.
    pub seed: u64,
    /// Measurement epochs flown (one position, one LOB per unfinished target each).
    pub measurements: u32,
    /// LOBs over all targets.
    pub lobs: u32,
    /// Did every target reach ρ_d?
    pub reached_goal: bool,
    /// Mission time, s.
    pub time_s: f64,
    /// Per target, in configuration order.
    pub targets: heapless::Vec<TargetSummary, MAX_TARGETS>,
    /// Steps whose flown path entered a no-fly zone or left the fence (whole path checked).
    pub zone_entries: u32,
    /// Steps on which no sampled heading was safe and the safest turn was flown.
    pub unsafe_turns: u32,
    /// `Some(r)` when ρ_d is below the loop limit r ≈ (V/ω_max)·ε, metres (SPEC §5.7).
    pub loop_limit_warning_m: Option<f64>,
    /// Did the mission stop at a limit (measurements, time, inconsistency) before the goal?
    pub stopped_at_limit: bool,
    /// Final agent position, metres.
    pub final_position: Point,
}

impl MissionSummary {
    /// The target whose final semi-major is largest (the mission's "final" answer; for one
    /// target simply that target).
    #[must_use]
    pub fn final_target(&self) -> Option<&TargetSummary> {
        self.targets.iter().fold(None, |best, t| match best {
            None => Some(t),
            Some(b) => {
                let a_t = t.semi_major_m.unwrap_or(f64::INFINITY);
                let a_b = b.semi_major_m.unwrap_or(f64::INFINITY);
                if a_t > a_b {
                    Some(t)
                } else {
                    Some(b)
                }
            }
        })
    }
}
