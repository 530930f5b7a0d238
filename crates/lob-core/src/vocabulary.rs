//! The names of lob's configuration vocabulary (SPEC §9): one enum per concept, its names
//! here in the core, one way to read them.
//!
//! Every front end (the scenario format, the CLI, Python) spells a motion model, preset,
//! cost, ellipse method, multi-target strategy or estimator by the name of its core enum
//! and parses it with [`Named::from_name`]; the lists of accepted names in error messages
//! come from [`Named::ALL`]. The enums with parameters have their own one constructor:
//! [`crate::integrity::Policy::from_parts`], [`crate::plan::Guidance::from_parts`],
//! [`crate::plan::KeepOutMargin::from_parts`] (their kind names in `NAMES`) and, in the
//! simulator, `NoiseModel` (serde).
//!
//! This module is a leaf: the trait and the `named!` macro. Each enum's names are given
//! beside its definition (`named!(EllipseMethod, "ellipse method", [Vertex => "vertex", …])`).
//!
//! ```
//! use lob_core::vocabulary::Named;
//! use lob_core::ellipse::EllipseMethod;
//! assert_eq!(EllipseMethod::from_name("enclosing"), Some(EllipseMethod::Enclosing));
//! assert_eq!(EllipseMethod::Vertex.name(), "vertex");
//! assert_eq!(EllipseMethod::CONCEPT, "ellipse method");
//! ```

/// A configuration enum without parameters, known by its snake_case names (its serde
/// names).
pub trait Named: Sized + Copy + PartialEq + 'static {
    /// What the concept is called in messages ("ellipse method").
    const CONCEPT: &'static str;
    /// Every value, in declaration order.
    const ALL: &'static [Self];

    /// The snake_case name (as in files, on the command line, in Python).
    fn name(&self) -> &'static str;

    /// The value of a name, if it is one.
    #[must_use]
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// Every name, in declaration order.
    fn names() -> impl Iterator<Item = &'static str> {
        Self::ALL.iter().map(|v| v.name())
    }
}

/// `named!(Enum, "concept", [Variant => "name", …])` implements [`Named`] for a field-less
/// enum; each enum's names are given beside its definition.
macro_rules! named {
    ($ty:ty, $concept:literal, [$($variant:ident => $name:literal),+ $(,)?]) => {
        impl $crate::vocabulary::Named for $ty {
            const CONCEPT: &'static str = $concept;
            const ALL: &'static [Self] = &[$(<$ty>::$variant),+];
            fn name(&self) -> &'static str {
                match self {
                    $(<$ty>::$variant => $name),+
                }
            }
        }
    };
}
pub(crate) use named;

#[cfg(test)]
#[cfg(feature = "serde")]
mod tests {
    use super::*;
    use crate::ellipse::EllipseMethod;
    use crate::estimate::confidence::SigmaSource;
    use crate::estimate::Estimator;
    use crate::kinematics::Motion;
    use crate::plan::{AimPoint, CostKind, MultiTargetStrategy, Preset};

    /// The names are the serde names: one spelling everywhere.
    fn check<T: Named + serde::Serialize + core::fmt::Debug>() {
        for v in T::ALL {
            let json = serde_json::to_string(v).unwrap();
            assert_eq!(json, alloc::format!("\"{}\"", v.name()), "{v:?}");
            assert_eq!(T::from_name(v.name()), Some(*v));
        }
        assert_eq!(T::from_name("no such name"), None);
    }

    #[test]
    fn names_are_the_serde_names() {
        check::<Motion>();
        check::<Preset>();
        check::<CostKind>();
        check::<EllipseMethod>();
        check::<MultiTargetStrategy>();
        check::<AimPoint>();
        check::<Estimator>();
        check::<SigmaSource>();
    }
}
