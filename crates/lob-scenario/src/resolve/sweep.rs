//! `[sweep]`: one parameter over a range of values, and the editing of a scenario for each
//! value ([`Scenario::with_param`]), checked by the same rules as the file's value.

use super::Resolver;
use crate::defaults as d;
use crate::model::*;
use crate::schema::SweepFile;
use lob_core::integrity::Policy;
use toml::Spanned;

impl Resolver<'_> {
    /// `[sweep]`: a known parameter, a non-empty range within the limits, every value allowed.
    pub(super) fn sweep(&mut self, sw: &Spanned<SweepFile>) -> Option<Sweep> {
        let f = sw.get_ref();
        let param = match SweepParam::parse(f.param.get_ref()) {
            Some(p) => p,
            None => {
                self.problem(
                    f.param.span(),
                    format!(
                        "sweep `param` = \"{}\" is not one of {}",
                        f.param.get_ref(),
                        SweepParam::names()
                    ),
                    "unknown parameter",
                );
                return None;
            }
        };
        if let Some(&(old, p)) = SweepParam::DEPRECATED
            .iter()
            .find(|(old, _)| old == f.param.get_ref())
        {
            self.deprecated(f.param.span(), old, p.name());
        }
        let from = self.num(&Some(f.from.clone()), 0.0, "from", |_| true, "");
        let to = self.num(&Some(f.to.clone()), 0.0, "to", |_| true, "");
        let step = self.num(
            &Some(f.step.clone()),
            1.0,
            "step",
            |v| v > 0.0,
            "must be > 0",
        );
        if !(from <= to) {
            self.problem(
                sw.span(),
                format!("sweep needs from ≤ to, got from = {from}, to = {to}"),
                "empty range",
            );
            return None;
        }
        let runs = self.count(&f.runs, d::MONTECARLO_RUNS, "runs", 1);
        let sweep = Sweep {
            param,
            from,
            to,
            step,
            runs,
        };
        let values = match sweep.values() {
            Ok(v) => v,
            Err(msg) => {
                self.problem(sw.span(), msg, "unusable range");
                return None;
            }
        };
        if u64::from(runs).saturating_mul(values.len() as u64) > crate::limits::MAX_SWEEP_MISSIONS
            || runs > crate::limits::MAX_RUNS
        {
            self.problem(
                sw.span(),
                format!(
                    "sweep of {} values × {runs} runs exceeds the limit of {} runs per value or {} missions in all",
                    values.len(),
                    crate::limits::MAX_RUNS,
                    crate::limits::MAX_SWEEP_MISSIONS
                ),
                "too many missions",
            );
            return None;
        }
        for v in values {
            if let Err(msg) = check_param(param, v) {
                self.problem(
                    sw.span(),
                    format!("sweep value {v}: {msg}"),
                    "value out of range",
                );
                return None;
            }
        }
        Some(sweep)
    }
}

/// Whether `value` is allowed for `param` (the same rules as in a file).
pub fn check_param(param: SweepParam, value: f64) -> Result<(), String> {
    let ok = value.is_finite()
        && match param {
            SweepParam::EpsilonDeg => value > 0.0 && value < 90.0,
            SweepParam::KeepOutRadiusM => value >= 0.0,
            SweepParam::MaxTurnRateDegS => value > 0.0 && value <= 360.0,
            _ => value > 0.0,
        };
    if ok {
        Ok(())
    } else {
        let rule = match param {
            SweepParam::EpsilonDeg => "must satisfy 0 < ε < 90",
            SweepParam::KeepOutRadiusM => "must be ≥ 0",
            SweepParam::MaxTurnRateDegS => "must be in (0, 360]",
            _ => "must be > 0",
        };
        Err(format!(
            "`{}` = {value} is out of range: {rule}",
            param.name()
        ))
    }
}

impl Scenario {
    /// The scenario with one parameter set to `value` (for sweeps); checked like a file value.
    pub fn with_param(&self, param: SweepParam, value: f64) -> Result<Scenario, String> {
        check_param(param, value)?;
        let mut s = self.clone();
        match param {
            SweepParam::GoalSemiMajorM => s.goal.semi_major_m = value,
            SweepParam::EpsilonDeg => {
                if let Policy::InflateEpsilon { max_deg, .. } = s.integrity {
                    if value >= max_deg {
                        return Err(format!(
                            "`epsilon_deg` = {value} must stay below the integrity `inflate_max_deg` = {max_deg}"
                        ));
                    }
                }
                s.sensor.epsilon_deg = value
            }
            SweepParam::SpeedMps => s.agent.speed_mps = value,
            SweepParam::DtS => s.agent.dt_s = value,
            SweepParam::MaxTurnRateDegS => s.agent.max_turn_rate_deg_s = value,
            SweepParam::KeepOutRadiusM => s.planner.keep_out_radius_m = value,
            SweepParam::SigmaDeg => match &mut s.sensor.noise {
                NoiseModel::Gaussian { sigma_deg }
                | NoiseModel::TruncatedGaussian { sigma_deg, .. } => *sigma_deg = value,
                _ => return Err("`sigma_deg` can only be swept for gaussian noise".to_string()),
            },
        }
        Ok(super::warnings::with_warnings(s))
    }
}
