//! The checks every table shares: problems at a span, numbers in a range, counts, seeds and
//! names from a vocabulary.

use super::Resolver;
use super::{ScenarioWarning, WarningKind};
use crate::error::{Problem, ProblemKind};
use lob_core::vocabulary::Named;
use std::ops::Range;
use toml::Spanned;

impl Resolver<'_> {
    /// A problem with the value at `span`.
    pub(super) fn problem(&mut self, span: Range<usize>, message: impl Into<String>, label: &str) {
        let span = super::set_aside::to_file_span(&self.inserted, &span);
        let p = Problem::at(
            ProblemKind::Semantic,
            self.file,
            self.text,
            span,
            message,
            label,
            None,
        );
        self.problems.push(p);
    }

    /// A deprecation warning for the old spelling `old` at `span`, naming its file:line:column
    /// and the spelling `new` to write instead.
    pub(super) fn deprecated(&mut self, span: Range<usize>, old: &'static str, new: &'static str) {
        let span = super::set_aside::to_file_span(&self.inserted, &span);
        let (line, column) = crate::error::line_column(self.text, span.start);
        self.deprecations.push(ScenarioWarning {
            kind: WarningKind::DeprecatedKey { old, new },
            message: format!(
                "{}:{line}:{column}: `{old}` is deprecated: write `{new}` (the same meaning)",
                self.file
            ),
        });
    }

    /// A problem with the value at `span`, with a hint at the fix.
    pub(super) fn problem_help(
        &mut self,
        span: Range<usize>,
        message: impl Into<String>,
        label: &str,
        help: &str,
    ) {
        let span = super::set_aside::to_file_span(&self.inserted, &span);
        let p = Problem::at(
            ProblemKind::Semantic,
            self.file,
            self.text,
            span,
            message,
            label,
            Some(help.to_string()),
        );
        self.problems.push(p);
    }

    /// An optional angle offset in degrees that must lie in (−90°, 90°) (bias, noise bounds).
    pub(super) fn offset_deg(&mut self, v: &Option<Spanned<f64>>, default: f64, key: &str) -> f64 {
        self.num(v, default, key, |x| x.abs() < 90.0, "must be in (-90, 90)")
    }

    /// A mission altitude above home, m, in
    /// [[`MIN_ALTITUDE_M`](crate::limits::MIN_ALTITUDE_M),
    /// [`MAX_ALTITUDE_M`](crate::limits::MAX_ALTITUDE_M)], or the default.
    pub(super) fn altitude(&mut self, v: &Option<Spanned<f64>>, default: f64, key: &str) -> f64 {
        use crate::limits::{MAX_ALTITUDE_M, MIN_ALTITUDE_M};
        self.num(
            v,
            default,
            key,
            |h| (MIN_ALTITUDE_M..=MAX_ALTITUDE_M).contains(&h),
            &format!("must be in [{MIN_ALTITUDE_M}, {MAX_ALTITUDE_M}] m above home"),
        )
    }

    /// A finite number satisfying `ok` (`rule` says what it must be), or the default.
    pub(super) fn num(
        &mut self,
        v: &Option<Spanned<f64>>,
        default: f64,
        key: &str,
        ok: impl Fn(f64) -> bool,
        rule: &str,
    ) -> f64 {
        match v {
            None => default,
            Some(s) => {
                let x = *s.get_ref();
                if !x.is_finite() {
                    self.problem(
                        s.span(),
                        format!("`{key}` must be a finite number, got {x}"),
                        "not finite",
                    );
                    default
                } else if !ok(x) {
                    self.problem(
                        s.span(),
                        format!("`{key}` = {x} is out of range: {rule}"),
                        rule,
                    );
                    default
                } else {
                    x
                }
            }
        }
    }

    /// An integer count ≥ `min`, or the default.
    pub(super) fn count(
        &mut self,
        v: &Option<Spanned<i64>>,
        default: u32,
        key: &str,
        min: i64,
    ) -> u32 {
        match v {
            None => default,
            Some(s) => {
                let x = *s.get_ref();
                if x < min || x > i64::from(u32::MAX) {
                    self.problem(
                        s.span(),
                        format!("`{key}` = {x} is out of range: must be an integer ≥ {min}"),
                        "out of range",
                    );
                    default
                } else {
                    x as u32
                }
            }
        }
    }

    /// An integer in [`min`, `max`], or `min` when left out.
    pub(super) fn count_in(
        &mut self,
        v: &Option<Spanned<i64>>,
        min: i64,
        max: i64,
        key: &str,
    ) -> u32 {
        match v {
            None => min as u32,
            Some(s) => {
                let x = *s.get_ref();
                if x < min || x > max {
                    self.problem(
                        s.span(),
                        format!(
                            "`{key}` = {x} is out of range: must be an integer in [{min}, {max}]"
                        ),
                        "out of range",
                    );
                    min as u32
                } else {
                    x as u32
                }
            }
        }
    }

    /// A seed (an integer ≥ 0), or the default.
    pub(super) fn seed(&mut self, v: &Option<Spanned<i64>>, default: u64, key: &str) -> u64 {
        match v {
            None => default,
            Some(s) => {
                let x = *s.get_ref();
                if x < 0 {
                    self.problem(s.span(), format!("`{key}` = {x} must be ≥ 0"), "negative");
                    default
                } else {
                    x as u64
                }
            }
        }
    }

    /// A core vocabulary value ([`Named`]) by its name: the accepted names are the enum's.
    pub(super) fn choice<T: Named>(
        &mut self,
        v: &Option<Spanned<String>>,
        default: &str,
        key: &str,
        options: &[T],
    ) -> Option<T> {
        let named: Vec<(&str, T)> = options.iter().map(|o| (o.name(), *o)).collect();
        self.choice_of(v, default, key, &named)
    }

    /// One of `options` (name, value) by its name.
    pub(super) fn choice_of<T: Copy>(
        &mut self,
        v: &Option<Spanned<String>>,
        default: &str,
        key: &str,
        options: &[(&str, T)],
    ) -> Option<T> {
        let (name, span) = match v {
            None => (default.to_string(), None),
            Some(s) => (s.get_ref().clone(), Some(s.span())),
        };
        if let Some((_, t)) = options.iter().find(|(n, _)| *n == name) {
            return Some(*t);
        }
        let list = options
            .iter()
            .map(|(n, _)| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        self.problem(
            span.unwrap_or(0..0),
            format!("`{key}` = \"{name}\" is not one of {list}"),
            "unknown choice",
        );
        None
    }
}
