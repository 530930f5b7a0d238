//! `[planner]`: the preset and the keys that override it, and the flown path (optimized or a
//! fixed straight line, circle or spiral).

use super::points::dist;
use super::Resolver;
use crate::defaults as d;
use crate::model::*;
use crate::schema::PlannerFile;
use lob_core::vocabulary::Named;
use std::ops::Range;

impl Resolver<'_> {
    /// `[planner]`; `start` and `targets` place a fixed path's orbit.
    pub(super) fn planner(
        &mut self,
        p: PlannerFile,
        start: Option<Xy>,
        targets: &[Target],
    ) -> Option<Planner> {
        let preset = self.choice(&p.preset, d::PRESET, "preset", Preset::ALL);
        let path = self.path(&p, start, targets);
        let cost = match &p.cost {
            None => Some(None),
            Some(_) => self.choice(&p.cost, "", "cost", CostKind::ALL).map(Some),
        };
        let ellipse = match &p.ellipse {
            None => Some(None),
            Some(_) => self
                .choice(&p.ellipse, "", "ellipse", EllipseMethod::ALL)
                .map(Some),
        };
        let estimator = match &p.estimator {
            None => Some(None),
            Some(_) => self
                .choice(&p.estimator, "", "estimator", Estimator::ALL)
                .map(Some),
        };
        // The parameters left out are the preset's; after an unknown preset (reported
        // above) they are not checked against a preset the file did not ask for.
        let (guidance, keep_out_margin) = match preset {
            Some(base) => (self.guidance(&p, base), self.keep_out_margin(&p, base)),
            None => (None, None),
        };
        let strategy = self.choice(
            &p.strategy,
            d::STRATEGY,
            "strategy",
            MultiTargetStrategy::ALL,
        );
        let samples = p
            .samples
            .as_ref()
            .map(|_| self.count(&p.samples, 0, "samples", 2));
        let horizon = p
            .horizon
            .as_ref()
            .map(|_| self.count_in(&p.horizon, 1, 8, "horizon"));
        let keep_out = match &p.keep_out {
            None => Some(None),
            Some(_) => self
                .choice(&p.keep_out, "", "keep_out", KeepOut::ALL)
                .map(Some),
        };
        let min_range_m = p.min_range_m.as_ref().map(|_| {
            self.num(
                &p.min_range_m,
                0.0,
                "min_range_m",
                |v| v >= 0.0,
                "must be ≥ 0",
            )
        });
        let wind = self.choice(&p.wind, WindMode::default().name(), "wind", WindMode::ALL);
        let acquisition = match &p.acquisition {
            None => Some(None),
            Some(_) => self
                .choice(&p.acquisition, "", "acquisition", Acquisition::ALL)
                .map(Some),
        };
        let keep_out_radius_m = self.keep_out_radius_m(&p);
        Some(Planner {
            preset: preset?,
            path: path?,
            cost: cost?,
            ellipse: ellipse?,
            strategy: strategy?,
            samples,
            horizon,
            thesis_filter: p.thesis_filter,
            estimator: estimator?,
            guidance: guidance?,
            keep_out_margin: keep_out_margin?,
            keep_out_radius_m,
            keep_out: keep_out?,
            min_range_m,
            wind: wind?,
            acquisition: acquisition?,
        })
    }

    /// `keep_out_radius_m` (≥ 0), or `keep_out_m`, its old name, with a deprecation warning;
    /// both is an error.
    fn keep_out_radius_m(&mut self, p: &PlannerFile) -> f64 {
        const KEY: &str = "keep_out_radius_m";
        match (&p.keep_out_radius_m, &p.keep_out_m) {
            (Some(_), Some(old)) => {
                self.problem_help(
                    old.span(),
                    "`keep_out_m` and `keep_out_radius_m` both give the keep-out radius",
                    "given twice",
                    "keep only `keep_out_radius_m` (`keep_out_m` is its old name)",
                );
                d::KEEP_OUT_RADIUS_M
            }
            (None, Some(old)) => {
                self.deprecated(old.span(), "keep_out_m", KEY);
                self.num(
                    &p.keep_out_m,
                    d::KEEP_OUT_RADIUS_M,
                    "keep_out_m",
                    |v| v >= 0.0,
                    "must be ≥ 0",
                )
            }
            _ => self.num(
                &p.keep_out_radius_m,
                d::KEEP_OUT_RADIUS_M,
                KEY,
                |v| v >= 0.0,
                "must be ≥ 0",
            ),
        }
    }

    /// `path` and the keys of the path it names.
    pub(super) fn path(
        &mut self,
        p: &PlannerFile,
        start: Option<Xy>,
        targets: &[Target],
    ) -> Option<PathKind> {
        let kind = self.choice_of(
            &p.path,
            d::PATH,
            "path",
            &[
                ("optimized", 0u8),
                ("straight", 1),
                ("circle", 2),
                ("spiral", 3),
            ],
        )?;
        let extras: [(&str, Option<Range<usize>>); 3] = [
            ("orbit_center", p.orbit_center.as_ref().map(|s| s.span())),
            (
                "orbit_radius_m",
                p.orbit_radius_m.as_ref().map(|s| s.span()),
            ),
            (
                "shrink_per_turn_m",
                p.shrink_per_turn_m.as_ref().map(|s| s.span()),
            ),
        ];
        let allowed: &[&str] = match kind {
            2 => &["orbit_center", "orbit_radius_m"],
            3 => &["orbit_center", "shrink_per_turn_m"],
            _ => &[],
        };
        for (key, span) in extras {
            if let Some(span) = span {
                if !allowed.contains(&key) {
                    self.problem(
                        span,
                        format!("`{key}` does not apply to this `path`"),
                        "not used by this path",
                    );
                }
            }
        }
        match kind {
            0 => Some(PathKind::Optimized),
            1 => Some(PathKind::Straight),
            _ => {
                let center = match &p.orbit_center {
                    Some(c) => Some(self.xy(c, "orbit_center")?),
                    None => None,
                };
                let c = center.or_else(|| targets.first().map(|t| t.position));
                if let (Some(c), Some(st), None) = (c, start, &p.orbit_radius_m) {
                    if dist(c, st) < d::MIN_TARGET_DISTANCE_M {
                        let span = p.orbit_center.as_ref().map_or(0..0, |s| s.span());
                        self.problem(span, "the orbit centre is at the start: the orbit radius (the start's distance from it) would be 0", "zero radius");
                        return None;
                    }
                }
                if kind == 2 {
                    let radius_m = p.orbit_radius_m.as_ref().map(|_| {
                        self.num(
                            &p.orbit_radius_m,
                            1.0,
                            "orbit_radius_m",
                            |v| v > 0.0,
                            "must be > 0",
                        )
                    });
                    Some(PathKind::Circle { center, radius_m })
                } else {
                    if p.shrink_per_turn_m.is_none() {
                        let span = p.path.as_ref().map_or(0..0, |s| s.span());
                        self.problem(span, "`path = \"spiral\"` needs `shrink_per_turn_m` (radius lost per revolution, m)", "missing shrink_per_turn_m");
                        return None;
                    }
                    let shrink_per_turn_m = self.num(
                        &p.shrink_per_turn_m,
                        1.0,
                        "shrink_per_turn_m",
                        |v| v > 0.0,
                        "must be > 0",
                    );
                    Some(PathKind::Spiral {
                        center,
                        shrink_per_turn_m,
                    })
                }
            }
        }
    }
}
