//! Planner settings and the two presets (SPEC §5.10).
//!
//! [`PlannerSettings`] is the complete description of *how* the planner chooses a heading
//! (cost, sampling, refinement, lookahead, filter). *Where* it may fly (keep-out radius,
//! obstacles, fence) and *which* target it serves (multi-target strategy) belong to the
//! scenario ([`crate::sim::config::PlannerConfig`]), not to a preset.
//!
//! * [`Preset::Thesis`] — the thesis method, faithful to SPEC §5.10.
//! * [`Preset::Default`] — lob's best planner under the same V, Δt, ω_max, ε and noise.

use super::region_keep_out::{KeepOut, DEFAULT_MIN_RANGE_M};
use super::{Acquisition, EllipseMethod, PlanError};
use crate::estimate::Estimator;

/// The pass-by distance of [`Guidance::StandOff`] when none is given, metres (the
/// `default` preset's).
pub const DEFAULT_PASS_BY_M: f64 = 80.0;
/// The margin of [`KeepOutMargin::Fixed`] when none is given, metres (the thesis preset's).
pub const DEFAULT_FIXED_MARGIN_M: f64 = 5.0;
/// k of [`KeepOutMargin::Uncertainty`] when none is given (the `default` preset's).
pub const DEFAULT_UNCERTAINTY_FACTOR: f64 = 0.5;
/// The smallest margin of [`KeepOutMargin::Uncertainty`] when none is given, metres (the
/// `default` preset's).
pub const DEFAULT_UNCERTAINTY_MIN_M: f64 = 0.5;

/// A named planner preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Preset {
    /// The thesis method (SPEC §5.10).
    Thesis,
    /// lob's best planner.
    #[default]
    Default,
}

crate::vocabulary::named!(Preset, "planner preset", [Thesis => "thesis", Default => "default"]);

impl Preset {
    /// The full planner settings of this preset.
    ///
    /// ```
    /// use lob_core::plan::{CostKind, Preset};
    /// assert_eq!(Preset::Thesis.settings().cost, CostKind::SemiMajor);
    /// assert!(Preset::Thesis.settings().thesis_filter);
    /// ```
    #[must_use]
    pub fn settings(self) -> PlannerSettings {
        match self {
            Preset::Thesis => PlannerSettings::thesis(),
            Preset::Default => PlannerSettings::lob_default(),
        }
    }
}

/// What the planner minimizes for a candidate (SPEC §5.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum CostKind {
    /// Semi-major axis of the predicted region's ellipse (thesis J = max √λ(P)).
    #[default]
    SemiMajor,
    /// Area of the predicted region's ellipse (π·a·b).
    Area,
    /// 1σ semi-major axis of the predicted CRLB (J⁻¹) at the current estimate.
    CrlbSemiMajor,
    /// Determinant of the predicted CRLB (1/det J) at the current estimate.
    CrlbDet,
    /// Trace of the predicted CRLB (tr J⁻¹) at the current estimate.
    CrlbTrace,
}

crate::vocabulary::named!(CostKind, "planner cost", [
    SemiMajor => "semi_major",
    Area => "area",
    CrlbSemiMajor => "crlb_semi_major",
    CrlbDet => "crlb_det",
    CrlbTrace => "crlb_trace",
]);

impl CostKind {
    /// Is the cost computed from the Fisher information (no region clipping needed)?
    #[inline]
    #[must_use]
    pub fn is_fisher(self) -> bool {
        matches!(
            self,
            CostKind::CrlbSemiMajor | CostKind::CrlbDet | CostKind::CrlbTrace
        )
    }
}

/// Which estimate a predicted (noise-free) LOB points at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum AimPoint {
    /// The point estimate of the planner's estimator ([`PlannerSettings::estimator`]): the
    /// pseudo-linear least-squares estimate of all LOBs so far in the thesis.
    #[default]
    Ple,
    /// The centre of the selected ellipse of the feasible region.
    RegionCenter,
}

crate::vocabulary::named!(AimPoint, "aim point", [Ple => "ple", RegionCenter => "region_center"]);

/// How the refine phase chooses the heading.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Guidance {
    /// Sample, score, refine and look ahead (SPEC §5.2–§5.5) with the settings' cost.
    Optimize,
    /// Stand-off guidance ([`super::standoff`]): fly tangent to the planning keep-out
    /// circle of the served target's estimate and orbit it at the tightest radius the turn
    /// rate allows; in open sky pass the estimate at `pass_by_m` and turn at the full rate.
    StandOff {
        /// The pass-by distance in open sky, metres (> 0).
        pass_by_m: f64,
    },
}

impl Guidance {
    /// Every kind name (the serde names), in declaration order.
    pub const NAMES: [&'static str; 2] = ["optimize", "stand_off"];

    /// The kind name (`optimize`, `stand_off`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Guidance::Optimize => "optimize",
            Guidance::StandOff { .. } => "stand_off",
        }
    }

    /// Guidance from its kind name and flat parameter (the scenario's `guidance` and
    /// `pass_by_m` keys). `name = None` keeps the kind of `base` (the preset's guidance);
    /// a missing `pass_by_m` is `base`'s when `base` is stand-off, else
    /// [`DEFAULT_PASS_BY_M`]. `pass_by_m` with `optimize` is an error; the result is
    /// validated ([`Guidance::validate`]).
    ///
    /// ```
    /// use lob_core::plan::Guidance;
    /// let base = Guidance::StandOff { pass_by_m: 80.0 };
    /// assert_eq!(Guidance::from_parts(None, Some(60.0), base), Ok(Guidance::StandOff { pass_by_m: 60.0 }));
    /// assert_eq!(Guidance::from_parts(Some("optimize"), None, base), Ok(Guidance::Optimize));
    /// assert!(Guidance::from_parts(Some("optimize"), Some(60.0), base).is_err());
    /// ```
    pub fn from_parts(
        name: Option<&str>,
        pass_by_m: Option<f64>,
        base: Guidance,
    ) -> Result<Self, PlanError> {
        let kind = name.unwrap_or(base.name());
        let g = match kind {
            "optimize" => {
                if pass_by_m.is_some() {
                    return Err(PlanError::ParameterNotApplicable {
                        parameter: "guidance.pass_by_m",
                        applies_to: "stand_off",
                    });
                }
                Guidance::Optimize
            }
            "stand_off" => Guidance::StandOff {
                pass_by_m: pass_by_m.unwrap_or(match base {
                    Guidance::StandOff { pass_by_m } => pass_by_m,
                    Guidance::Optimize => DEFAULT_PASS_BY_M,
                }),
            },
            _ => {
                return Err(PlanError::InvalidParameter {
                    parameter: "guidance",
                    rule: "must be optimize or stand_off",
                })
            }
        };
        g.validate()?;
        Ok(g)
    }

    /// Checks the parameters: the pass-by distance is finite and > 0.
    ///
    /// ```
    /// use lob_core::plan::Guidance;
    /// assert!(Guidance::StandOff { pass_by_m: 80.0 }.validate().is_ok());
    /// assert!(Guidance::StandOff { pass_by_m: 0.0 }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), PlanError> {
        match *self {
            Guidance::Optimize => Ok(()),
            Guidance::StandOff { pass_by_m } => {
                if pass_by_m.is_finite() && pass_by_m > 0.0 {
                    Ok(())
                } else {
                    Err(PlanError::InvalidParameter {
                        parameter: "guidance.pass_by_m",
                        rule: "must be finite and > 0",
                    })
                }
            }
        }
    }
}

/// The extra radius the planner keeps around each keep-out circle: the circles follow the
/// estimates, which move with every LOB. Entries are counted at the keep-out radius itself.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum KeepOutMargin {
    /// A fixed margin, metres.
    Fixed {
        /// The margin, metres (≥ 0).
        margin_m: f64,
    },
    /// `factor` times the estimate's 1σ position uncertainty (the CRLB semi-major at the
    /// estimate, SPEC §4.5), at least `min_m`: wide while the estimate still moves, tight
    /// once it has converged.
    Uncertainty {
        /// k, the multiple of the 1σ semi-major (≥ 0).
        factor: f64,
        /// The smallest margin, metres (≥ 0).
        min_m: f64,
    },
}

impl KeepOutMargin {
    /// The keep-out radius and the soft margin the planner plans with
    /// ([`super::Zones::keep_out_radius_m`], [`super::Zones::keep_out_margin_m`]) for the
    /// keep-out radius `keep_out_radius_m` and the largest 1σ position uncertainty
    /// `uncertainty_m` of the estimates the circles are centred on. A fixed margin widens
    /// the keep-out itself; an uncertainty margin is soft and at most `keep_out_radius_m`.
    ///
    /// ```
    /// use lob_core::plan::KeepOutMargin;
    /// let m = KeepOutMargin::Uncertainty { factor: 2.0, min_m: 1.0 };
    /// assert_eq!(m.planning_m(300.0, 3.0), (300.0, 6.0));
    /// assert_eq!(m.planning_m(300.0, 0.1), (300.0, 1.0));
    /// assert_eq!(KeepOutMargin::Fixed { margin_m: 5.0 }.planning_m(300.0, 3.0), (305.0, 0.0));
    /// ```
    #[must_use]
    pub fn planning_m(&self, keep_out_radius_m: f64, uncertainty_m: f64) -> (f64, f64) {
        match *self {
            KeepOutMargin::Fixed { margin_m } => (keep_out_radius_m + margin_m.max(0.0), 0.0),
            KeepOutMargin::Uncertainty { factor, min_m } => {
                let m = factor * uncertainty_m;
                let m = if m.is_nan() { f64::INFINITY } else { m };
                (
                    keep_out_radius_m,
                    m.min(keep_out_radius_m).max(min_m).max(0.0),
                )
            }
        }
    }

    /// Does the margin need the estimates' uncertainty?
    #[must_use]
    pub fn needs_uncertainty(&self) -> bool {
        matches!(self, KeepOutMargin::Uncertainty { .. })
    }

    /// Every kind name (the serde names), in declaration order.
    pub const NAMES: [&'static str; 2] = ["fixed", "uncertainty"];

    /// The kind name (`fixed`, `uncertainty`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            KeepOutMargin::Fixed { .. } => "fixed",
            KeepOutMargin::Uncertainty { .. } => "uncertainty",
        }
    }

    /// A margin from its kind name and flat parameters (the scenario's `keep_out_margin`,
    /// `keep_out_margin_m`, `keep_out_margin_k`, `keep_out_margin_min_m` keys).
    /// `name = None` keeps the kind of `base` (the preset's margin); a missing parameter is
    /// `base`'s when `base` is of the same kind, else [`DEFAULT_FIXED_MARGIN_M`],
    /// [`DEFAULT_UNCERTAINTY_FACTOR`], [`DEFAULT_UNCERTAINTY_MIN_M`]. A parameter of the
    /// other kind is an error; the result is validated ([`KeepOutMargin::validate`]).
    ///
    /// ```
    /// use lob_core::plan::KeepOutMargin;
    /// let base = KeepOutMargin::Uncertainty { factor: 0.5, min_m: 0.5 };
    /// assert_eq!(
    ///     KeepOutMargin::from_parts(None, None, Some(2.0), None, base),
    ///     Ok(KeepOutMargin::Uncertainty { factor: 2.0, min_m: 0.5 })
    /// );
    /// assert_eq!(
    ///     KeepOutMargin::from_parts(Some("fixed"), None, None, None, base),
    ///     Ok(KeepOutMargin::Fixed { margin_m: 5.0 })
    /// );
    /// assert!(KeepOutMargin::from_parts(None, Some(5.0), None, None, base).is_err());
    /// ```
    pub fn from_parts(
        name: Option<&str>,
        margin_m: Option<f64>,
        factor: Option<f64>,
        min_m: Option<f64>,
        base: KeepOutMargin,
    ) -> Result<Self, PlanError> {
        let kind = name.unwrap_or(base.name());
        let m = match kind {
            "fixed" => {
                let other = if factor.is_some() {
                    Some("keep_out_margin.factor")
                } else if min_m.is_some() {
                    Some("keep_out_margin.min_m")
                } else {
                    None
                };
                if let Some(parameter) = other {
                    return Err(PlanError::ParameterNotApplicable {
                        parameter,
                        applies_to: "uncertainty",
                    });
                }
                KeepOutMargin::Fixed {
                    margin_m: margin_m.unwrap_or(match base {
                        KeepOutMargin::Fixed { margin_m } => margin_m,
                        KeepOutMargin::Uncertainty { .. } => DEFAULT_FIXED_MARGIN_M,
                    }),
                }
            }
            "uncertainty" => {
                if margin_m.is_some() {
                    return Err(PlanError::ParameterNotApplicable {
                        parameter: "keep_out_margin.margin_m",
                        applies_to: "fixed",
                    });
                }
                let (base_factor, base_min_m) = match base {
                    KeepOutMargin::Uncertainty { factor, min_m } => (factor, min_m),
                    KeepOutMargin::Fixed { .. } => {
                        (DEFAULT_UNCERTAINTY_FACTOR, DEFAULT_UNCERTAINTY_MIN_M)
                    }
                };
                KeepOutMargin::Uncertainty {
                    factor: factor.unwrap_or(base_factor),
                    min_m: min_m.unwrap_or(base_min_m),
                }
            }
            _ => {
                return Err(PlanError::InvalidParameter {
                    parameter: "keep_out_margin",
                    rule: "must be fixed or uncertainty",
                })
            }
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks the parameters: every one finite and ≥ 0.
    ///
    /// ```
    /// use lob_core::plan::KeepOutMargin;
    /// assert!(KeepOutMargin::Fixed { margin_m: 0.0 }.validate().is_ok());
    /// assert!(KeepOutMargin::Uncertainty { factor: -1.0, min_m: 0.5 }.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), PlanError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        let bad = match *self {
            KeepOutMargin::Fixed { margin_m } => {
                (!ok(margin_m)).then_some("keep_out_margin.margin_m")
            }
            KeepOutMargin::Uncertainty { factor, min_m } => {
                if !ok(factor) {
                    Some("keep_out_margin.factor")
                } else if !ok(min_m) {
                    Some("keep_out_margin.min_m")
                } else {
                    None
                }
            }
        };
        match bad {
            Some(parameter) => Err(PlanError::InvalidParameter {
                parameter,
                rule: "must be finite and ≥ 0",
            }),
            None => Ok(()),
        }
    }
}

/// The complete planner settings (the algorithm; constraints come from the scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlannerSettings {
    /// The cost minimized (SPEC §5.3).
    pub cost: CostKind,
    /// The ellipse method used by the region costs (`semi_major`, `area`).
    pub cost_ellipse: EllipseMethod,
    /// Where predicted LOBs point.
    pub aim: AimPoint,
    /// The point estimator the planner plans with (SPEC §4.4): its estimate is the aim
    /// point [`AimPoint::Ple`] and the centre of each keep-out circle (SPEC §5.6). The
    /// thesis uses the PLE; the `default` preset Stansfield's estimator, whose 1/r²
    /// weights keep the far LOBs of the approach (and their bias) from pulling the
    /// keep-out circle off the target.
    pub estimator: Estimator,
    /// K: headings sampled evenly over [ψ − ω_maxΔt, ψ + ω_maxΔt] (at least 2).
    pub samples: u16,
    /// Golden-section iterations refining the best sample (0 = none).
    pub refine_iterations: u8,
    /// H: steps looked ahead (1 = greedy, the thesis).
    pub horizon: u8,
    /// Turn levels per later segment of a lookahead sequence (odd; includes straight).
    pub lookahead_levels: u8,
    /// Upper bound on predicted steps scored per plan step (bounded work onboard).
    pub lookahead_budget: u32,
    /// The thesis filter (SPEC §5.4).
    pub thesis_filter: bool,
    /// LOBs needed (at least) before leaving the acquire phase.
    pub acquire_min_lobs: u16,
    /// How the acquire phase flies (SPEC §5.1): hold, or turn across the bearing while the
    /// geometry is degenerate ([`super::acquisition`]).
    pub acquisition: Acquisition,
    /// How the refine phase chooses the heading.
    pub guidance: Guidance,
    /// The extra radius kept around keep-out circles when planning.
    pub keep_out_margin: KeepOutMargin,
    /// What the keep-out radius is kept from: the estimates or the regions (SPEC §5.6a,
    /// [`super::region_keep_out`]).
    pub keep_out: KeepOut,
    /// With [`KeepOut::Region`]: until a region is bounded, the emitter is taken to be at
    /// least this far from the latest observation point, metres (≥ 0; see
    /// [`super::region_keep_out`]).
    pub min_range_m: f64,
}

impl PlannerSettings {
    /// The thesis preset (SPEC §5.10): greedy one-step, `semi_major` of the `vertex`
    /// ellipse of the region clipped by a noise-free LOB toward the PLE estimate; K = 32
    /// samples + golden-section refinement in place of fmincon; the filter on.
    #[must_use]
    pub const fn thesis() -> Self {
        PlannerSettings {
            cost: CostKind::SemiMajor,
            cost_ellipse: EllipseMethod::Vertex,
            aim: AimPoint::Ple,
            estimator: Estimator::Ple,
            samples: 32,
            refine_iterations: 12,
            horizon: 1,
            lookahead_levels: 1,
            lookahead_budget: 64,
            thesis_filter: true,
            acquire_min_lobs: 3,
            acquisition: Acquisition::Hold,
            guidance: Guidance::Optimize,
            keep_out_margin: KeepOutMargin::Fixed {
                margin_m: DEFAULT_FIXED_MARGIN_M,
            },
            keep_out: KeepOut::Estimate,
            min_range_m: DEFAULT_MIN_RANGE_M,
        }
    }

    /// lob's default preset: eight-step lookahead over two-segment turn sequences scored by
    /// the predicted CRLB semi-major at the PLE estimate, no filter; stand-off guidance;
    /// the keep-out kept from the regions ([`KeepOut::Region`]).
    #[must_use]
    pub const fn lob_default() -> Self {
        PlannerSettings {
            cost: CostKind::CrlbSemiMajor,
            cost_ellipse: EllipseMethod::Vertex,
            aim: AimPoint::Ple,
            estimator: Estimator::Stansfield,
            samples: 16,
            refine_iterations: 8,
            horizon: 8,
            lookahead_levels: 5,
            lookahead_budget: 4608,
            thesis_filter: false,
            acquire_min_lobs: 3,
            acquisition: Acquisition::CrossBearing,
            guidance: Guidance::StandOff {
                pass_by_m: DEFAULT_PASS_BY_M,
            },
            keep_out_margin: KeepOutMargin::Uncertainty {
                factor: DEFAULT_UNCERTAINTY_FACTOR,
                min_m: DEFAULT_UNCERTAINTY_MIN_M,
            },
            keep_out: KeepOut::Region,
            min_range_m: DEFAULT_MIN_RANGE_M,
        }
    }
}

impl PlannerSettings {
    /// Checks the parameters of the guidance and the keep-out margin
    /// ([`Guidance::validate`], [`KeepOutMargin::validate`]) and the minimum range
    /// (finite, ≥ 0). [`super::Planner::new`] calls it and also checks the sampling and
    /// the horizon.
    ///
    /// ```
    /// use lob_core::plan::PlannerSettings;
    /// let mut s = PlannerSettings::lob_default();
    /// assert!(s.validate().is_ok());
    /// s.min_range_m = -1.0;
    /// assert!(s.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), PlanError> {
        self.guidance.validate()?;
        self.keep_out_margin.validate()?;
        if !(self.min_range_m.is_finite() && self.min_range_m >= 0.0) {
            return Err(PlanError::InvalidParameter {
                parameter: "min_range_m",
                rule: "must be finite and ≥ 0",
            });
        }
        Ok(())
    }
}

impl Default for PlannerSettings {
    /// The same as [`PlannerSettings::lob_default`].
    fn default() -> Self {
        Self::lob_default()
    }
}
