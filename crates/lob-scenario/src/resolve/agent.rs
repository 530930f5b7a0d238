//! `[agent]`: the vehicle's start, heading, speed, Δt, turn rate, motion model and altitude.

use super::points::dist;
use super::Resolver;
use crate::defaults as d;
use crate::geo::GeoFrame;
use crate::model::{Agent, Motion, Target, Xy};
use crate::schema::AgentFile;
use lob_core::vocabulary::Named;
use std::ops::Range;
use toml::Spanned;

/// `[agent]` as resolved: the agent when every value is good, and what other tables check
/// against even when one is not.
pub(super) struct AgentTable {
    /// The agent, `None` after a problem.
    pub agent: Option<Agent>,
    /// The start, when good.
    pub start: Option<Xy>,
    /// Where the start is written (the table when it is missing).
    pub start_span: Range<usize>,
    /// The second fix, when given and good.
    pub second_fix: Option<Xy>,
    /// Where the second fix is written (the table when it is not).
    pub second_fix_span: Range<usize>,
    /// The mission altitude, m (the default after a problem).
    pub altitude_m: f64,
}

impl Resolver<'_> {
    /// `[agent]`.
    pub(super) fn agent(&mut self, raw: Spanned<AgentFile>, geo: Option<&GeoFrame>) -> AgentTable {
        let agent_span = raw.span();
        let a = raw.into_inner();
        let start = self.point(
            &a.start,
            &a.start_latlon,
            geo,
            "start",
            agent_span.clone(),
            true,
        );
        let heading_deg = match (&a.heading_deg, &a.heading_azimuth_deg) {
            (Some(_), Some(z)) => {
                self.problem(
                    z.span(),
                    "give `heading_deg` or `heading_azimuth_deg`, not both",
                    "given twice",
                );
                d::HEADING_DEG
            }
            (None, Some(z)) => {
                90.0 - self.num(
                    &Some(z.clone()),
                    0.0,
                    "heading_azimuth_deg",
                    |v| (-360.0..=360.0).contains(&v),
                    "must be in [-360, 360] degrees",
                )
            }
            (h, None) => self.num(
                h,
                d::HEADING_DEG,
                "heading_deg",
                |v| (-360.0..=360.0).contains(&v),
                "must be in [-360, 360] degrees",
            ),
        };
        let second_fix = self.point(
            &a.second_fix,
            &a.second_fix_latlon,
            geo,
            "second_fix",
            agent_span.clone(),
            false,
        );
        let speed_mps = self.num(
            &a.speed_mps,
            d::SPEED_MPS,
            "speed_mps",
            |v| v > 0.0,
            "must be > 0",
        );
        let dt_s = self.num(&a.dt_s, d::DT_S, "dt_s", |v| v > 0.0, "must be > 0");
        let max_turn_rate_deg_s = self.num(
            &a.max_turn_rate_deg_s,
            d::MAX_TURN_RATE_DEG_S,
            "max_turn_rate_deg_s",
            |v| v > 0.0 && v <= 360.0,
            "must be in (0, 360]",
        );
        let motion = self.choice(&a.motion, d::MOTION, "motion", Motion::ALL);
        let altitude_m = self.altitude(&a.altitude_m, d::ALTITUDE_M, "altitude_m");
        let span_of = |xy: &Option<Spanned<_>>, ll: &Option<Spanned<_>>| {
            xy.as_ref()
                .or(ll.as_ref())
                .map_or(agent_span.clone(), |s: &Spanned<_>| s.span())
        };
        AgentTable {
            agent: match (start, motion) {
                (Some(start), Some(motion)) => Some(Agent {
                    start,
                    heading_deg,
                    second_fix,
                    speed_mps,
                    dt_s,
                    max_turn_rate_deg_s,
                    motion,
                    altitude_m,
                }),
                _ => None,
            },
            start,
            start_span: span_of(&a.start, &a.start_latlon),
            second_fix,
            second_fix_span: span_of(&a.second_fix, &a.second_fix_latlon),
            altitude_m,
        }
    }

    /// The start and the second fix: neither on top of a target (its bearing is undefined),
    /// and the second fix not the start again.
    pub(super) fn agent_clear_of_targets(&mut self, agent: &AgentTable, targets: &[Target]) {
        if let Some(st) = agent.start {
            for t in targets {
                if dist(t.position, st) < d::MIN_TARGET_DISTANCE_M {
                    self.problem(agent.start_span.clone(), format!("the start is on top of target `{}` (closer than {} m): its bearing is undefined", t.name, d::MIN_TARGET_DISTANCE_M), "start on a target");
                }
            }
        }
        if let (Some(sf), Some(st)) = (agent.second_fix, agent.start) {
            let span = agent.second_fix_span.clone();
            if dist(sf, st) < d::DUPLICATE_FIX_M {
                self.problem(
                    span.clone(),
                    "`second_fix` is the start position again (duplicate fix)",
                    "duplicate fix",
                );
            }
            for t in targets {
                if dist(t.position, sf) < d::MIN_TARGET_DISTANCE_M {
                    self.problem(
                        span.clone(),
                        format!("`second_fix` is on top of target `{}`", t.name),
                        "on a target",
                    );
                }
            }
        }
    }
}
