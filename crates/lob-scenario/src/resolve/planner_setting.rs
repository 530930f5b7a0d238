//! `[planner]` settings with parameters (`guidance` + `pass_by_m`, `keep_out_margin` + its
//! `keep_out_margin_*` keys): the core builds and checks each, a parameter left out is the
//! preset's, and every bad parameter of a setting is reported.

use super::Resolver;
use crate::model::{Guidance, KeepOutMargin, Preset};
use crate::schema::PlannerFile;
use lob_core::plan::PlanError;
use lob_core::vocabulary::Named;
use toml::Spanned;

impl Resolver<'_> {
    /// `guidance` and `pass_by_m`: `Some(None)` when neither is given (the preset decides),
    /// `None` after a problem. The core builds and checks the guidance
    /// ([`Guidance::from_parts`]); a parameter left out is the preset's.
    pub(super) fn guidance(&mut self, p: &PlannerFile, preset: Preset) -> Option<Option<Guidance>> {
        if p.guidance.is_none() && p.pass_by_m.is_none() {
            return Some(None);
        }
        let name = match &p.guidance {
            None => None,
            Some(_) => Some(self.choice_of(
                &p.guidance,
                "",
                "guidance",
                &Guidance::NAMES.map(|n| (n, n)),
            )?),
        };
        let base = preset.settings().guidance;
        let params = [("guidance.pass_by_m", "pass_by_m", &p.pass_by_m)];
        self.setting(&params, "guidance", &p.guidance, base.name(), preset, |v| {
            Guidance::from_parts(name, v[0], base)
        })
    }

    /// `keep_out_margin`, `keep_out_margin_m`, `keep_out_margin_k`, `keep_out_margin_min_m`:
    /// `Some(None)` when none is given (the preset decides), `None` after a problem. The
    /// core builds and checks the margin ([`KeepOutMargin::from_parts`]); a parameter left
    /// out is the preset's.
    pub(super) fn keep_out_margin(
        &mut self,
        p: &PlannerFile,
        preset: Preset,
    ) -> Option<Option<KeepOutMargin>> {
        if p.keep_out_margin.is_none()
            && p.keep_out_margin_m.is_none()
            && p.keep_out_margin_k.is_none()
            && p.keep_out_margin_min_m.is_none()
        {
            return Some(None);
        }
        let name = match &p.keep_out_margin {
            None => None,
            Some(_) => Some(self.choice_of(
                &p.keep_out_margin,
                "",
                "keep_out_margin",
                &KeepOutMargin::NAMES.map(|n| (n, n)),
            )?),
        };
        let base = preset.settings().keep_out_margin;
        let params = [
            (
                "keep_out_margin.margin_m",
                "keep_out_margin_m",
                &p.keep_out_margin_m,
            ),
            (
                "keep_out_margin.factor",
                "keep_out_margin_k",
                &p.keep_out_margin_k,
            ),
            (
                "keep_out_margin.min_m",
                "keep_out_margin_min_m",
                &p.keep_out_margin_min_m,
            ),
        ];
        self.setting(
            &params,
            "keep_out_margin",
            &p.keep_out_margin,
            base.name(),
            preset,
            |v| KeepOutMargin::from_parts(name, v[0], v[1], v[2], base),
        )
    }

    /// A setting with parameters built by the core's `build` from the values of `params`
    /// (core parameter name, file key, value). Every problem is reported: the parameter
    /// the core names is reported and set aside, and the rest are built again, so the
    /// core's one validator finds each bad key of the table.
    pub(super) fn setting<T, const N: usize>(
        &mut self,
        params: &[(&str, &str, &Option<Spanned<f64>>); N],
        kind_key: &str,
        kind: &Option<Spanned<String>>,
        base_kind: &str,
        preset: Preset,
        build: impl Fn([Option<f64>; N]) -> Result<T, PlanError>,
    ) -> Option<Option<T>> {
        let mut live = params.map(|(_, _, v)| v.as_ref().map(|v| *v.get_ref()));
        let mut failed = false;
        // Each round sets one parameter aside; one more round for an error without one.
        for _ in 0..=N {
            match build(live) {
                Ok(t) => return (!failed).then_some(Some(t)),
                Err(e) => {
                    failed = true;
                    self.setting_problem(e, params, kind_key, kind, base_kind, preset);
                    let named = match e {
                        PlanError::InvalidParameter { parameter, .. }
                        | PlanError::ParameterNotApplicable { parameter, .. } => {
                            params.iter().position(|(core, _, _)| *core == parameter)
                        }
                        _ => None,
                    };
                    match named {
                        Some(i) if live[i].is_some() => live[i] = None,
                        _ => return None,
                    }
                }
            }
        }
        None
    }

    /// Reports the core's error `e` about a setting with parameters at the key it names:
    /// `params` maps the core's parameter names to the file's keys and values; `kind_key`
    /// is the key of the setting's kind name (left out: the preset's kind `base_kind`).
    pub(super) fn setting_problem(
        &mut self,
        e: PlanError,
        params: &[(&str, &str, &Option<Spanned<f64>>)],
        kind_key: &str,
        kind: &Option<Spanned<String>>,
        base_kind: &str,
        preset: Preset,
    ) {
        let at = |parameter: &str| {
            params
                .iter()
                .find(|(core, _, _)| *core == parameter)
                .and_then(|(_, key, v)| v.as_ref().map(|v| (*key, *v.get_ref(), v.span())))
        };
        match e {
            PlanError::InvalidParameter { parameter, rule } => match at(parameter) {
                Some((key, x, span)) => {
                    self.problem(span, format!("`{key}` = {x} is out of range: {rule}"), rule)
                }
                None => self.problem(
                    kind.as_ref().map_or(0..0, |k| k.span()),
                    format!("`{kind_key}` {rule}"),
                    rule,
                ),
            },
            PlanError::ParameterNotApplicable {
                parameter,
                applies_to,
            } => {
                let Some((key, _, span)) = at(parameter) else {
                    let span = kind.as_ref().map_or(0..0, |k| k.span());
                    self.problem(span, format!("`{kind_key}`: {e}"), "invalid");
                    return;
                };
                match kind {
                    Some(k) => self.problem(
                        span,
                        format!(
                            "`{key}` applies only to `{kind_key} = \"{applies_to}\"`, not to `{kind_key} = \"{}\"`",
                            k.get_ref()
                        ),
                        "not used by this kind",
                    ),
                    None => self.problem_help(
                        span,
                        format!(
                            "`{key}` applies only to `{kind_key} = \"{applies_to}\"`; the `{}` preset's {kind_key} is \"{base_kind}\"",
                            preset.name()
                        ),
                        "not used by the preset's kind",
                        &format!("set `{kind_key} = \"{applies_to}\"` in [planner], or leave `{key}` out"),
                    ),
                }
            }
            other => {
                let span = kind.as_ref().map_or(0..0, |k| k.span());
                self.problem(span, format!("`{kind_key}`: {other}"), "invalid");
            }
        }
    }
}
