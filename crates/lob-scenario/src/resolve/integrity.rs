//! `[integrity]`: what a mission does when the wedges become inconsistent (SPEC §6).

use super::Resolver;
use crate::defaults as d;
use crate::schema::IntegrityFile;
use lob_core::integrity::Policy;
use std::ops::Range;

impl Resolver<'_> {
    /// `[integrity]`: the policy and its parameters; a parameter of another policy is an
    /// error.
    pub(super) fn integrity(
        &mut self,
        f: Option<&IntegrityFile>,
        epsilon_deg: f64,
    ) -> Option<Policy> {
        // The choices are the core's policy names, in its order (0 skip … 4 inflate).
        let choices: [(&str, u8); 5] = [
            (Policy::NAMES[0], 0),
            (Policy::NAMES[1], 1),
            (Policy::NAMES[2], 2),
            (Policy::NAMES[3], 3),
            (Policy::NAMES[4], 4),
        ];
        let kind = self.choice_of(
            &f.and_then(|i| i.policy.clone()),
            d::INTEGRITY_POLICY,
            "policy",
            &choices,
        )?;
        let Some(f) = f else {
            return Some(Policy::default());
        };
        let extras: [(&str, Option<Range<usize>>, bool); 3] = [
            (
                "max_drops",
                f.max_drops.as_ref().map(|s| s.span()),
                kind == 2 || kind == 3,
            ),
            (
                "inflate_factor",
                f.inflate_factor.as_ref().map(|s| s.span()),
                kind == 4,
            ),
            (
                "inflate_max_deg",
                f.inflate_max_deg.as_ref().map(|s| s.span()),
                kind == 4,
            ),
        ];
        for (key, span, allowed) in extras {
            if let (Some(span), false) = (span, allowed) {
                self.problem(
                    span,
                    format!("`{key}` does not apply to this integrity `policy`"),
                    "not used by this policy",
                );
            }
        }
        Some(match kind {
            0 => Policy::SkipLob,
            1 => Policy::Stop,
            2 | 3 => {
                let max_drops = match &f.max_drops {
                    None => d::INTEGRITY_MAX_DROPS,
                    Some(_) => self.count_in(&f.max_drops, 1, 2, "max_drops"),
                } as u8;
                if kind == 2 {
                    Policy::DropOffending { max_drops }
                } else {
                    Policy::DropOffendingLp { max_drops }
                }
            }
            _ => {
                let factor = self.num(
                    &f.inflate_factor,
                    d::INFLATE_FACTOR,
                    "inflate_factor",
                    |v| v > 1.0,
                    "must be > 1",
                );
                let max_deg = self.num(
                    &f.inflate_max_deg,
                    d::INFLATE_MAX_DEG,
                    "inflate_max_deg",
                    |v| v > epsilon_deg && v < 90.0,
                    "must satisfy ε < inflate_max_deg < 90",
                );
                Policy::InflateEpsilon { factor, max_deg }
            }
        })
    }
}
