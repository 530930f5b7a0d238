//! The final target of several (SPEC §5.8): the one answer a mission or a replay reports
//! as `final` is the target whose selected ellipse is largest — the one furthest from the
//! goal, so "final" is as good as the worst target.

/// Index of the final target among per-target final semi-majors (metres, in target
/// order): the largest, a missing one (`None`: the region never bounded) counting as
/// infinite; on a tie the first. `None` only for no targets.
///
/// The simulator (`sim::MissionSummary::final_target`), the replay of a log and
/// the Python bindings all report this target.
///
/// ```
/// use lob_core::track::final_target;
/// assert_eq!(final_target([Some(4.0), Some(9.0), Some(2.0)]), Some(1));
/// assert_eq!(final_target([Some(4.0), None, Some(2.0)]), Some(1));
/// assert_eq!(final_target([None, None]), Some(0));
/// assert_eq!(final_target([Some(3.0), Some(3.0)]), Some(0));
/// assert_eq!(final_target(core::iter::empty()), None);
/// ```
pub fn final_target(semi_majors_m: impl IntoIterator<Item = Option<f64>>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, a) in semi_majors_m.into_iter().enumerate() {
        let a = a.unwrap_or(f64::INFINITY);
        match best {
            Some((_, b)) if !(a > b) => {}
            _ => best = Some((i, a)),
        }
    }
    best.map(|(i, _)| i)
}
