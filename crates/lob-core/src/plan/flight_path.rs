//! What the vehicle flies (SPEC §5.9): the planner's path, or an open-loop baseline path
//! for comparison.

use super::baseline::BaselinePath;

/// The path a mission flies: the planner's (`optimized`, the default) or a
/// [`BaselinePath`]. Serde names: `"optimized"`, `{ baseline = "straight" }`,
/// `{ baseline = { circle = { center = [x, y] } } }`, `{ baseline = { spiral = { … } } }`.
///
/// ```
/// use lob_core::plan::{BaselinePath, FlightPath};
/// assert_eq!(FlightPath::default(), FlightPath::Optimized);
/// assert_eq!(FlightPath::Optimized.baseline(), None);
/// let straight = FlightPath::Baseline(BaselinePath::Straight);
/// assert_eq!(straight.baseline(), Some(&BaselinePath::Straight));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FlightPath {
    /// The planner chooses each heading (SPEC §5.2–§5.8).
    #[default]
    Optimized,
    /// An open-loop comparison path flown instead of planning.
    Baseline(BaselinePath),
}

impl FlightPath {
    /// The baseline path flown, `None` for the planner's.
    #[must_use]
    pub fn baseline(&self) -> Option<&BaselinePath> {
        match self {
            FlightPath::Optimized => None,
            FlightPath::Baseline(b) => Some(b),
        }
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::frame::Point;

    /// The serde names of docs/mission-api.md, both ways.
    #[test]
    fn serde_names_are_the_documented_ones() {
        let cases = [
            (FlightPath::Optimized, r#""optimized""#),
            (
                FlightPath::Baseline(BaselinePath::Straight),
                r#"{"baseline":"straight"}"#,
            ),
            (
                FlightPath::Baseline(BaselinePath::Circle {
                    center: Some(Point::new(1.0, 2.0)),
                }),
                r#"{"baseline":{"circle":{"center":[1.0,2.0]}}}"#,
            ),
        ];
        for (path, json) in cases {
            assert_eq!(serde_json::to_string(&path).unwrap(), json);
            assert_eq!(serde_json::from_str::<FlightPath>(json).unwrap(), path);
        }
        assert!(serde_json::from_str::<FlightPath>(r#""straight""#).is_err());
    }
}
