//! Minimal ε-violation by linear programming (SPEC §6; `std` only, clarabel).
//!
//! Find a point q and one slack sᵢ ≥ 0 per active LOB so that q lies in every wedge
//! widened by sᵢ, minimising Σ sᵢ. Each wedge side nᵢ·q ≤ cᵢ becomes
//! nᵢ·q − rᵢ sᵢ ≤ cᵢ, with rᵢ the range from the sensor to the optimum (re-linearised a
//! few times from F's vertex mean), so sᵢ is the angular violation in radians to first order.
//! The search area stays a hard constraint. The LOBs with a clearly positive slack are
//! the ones to drop.

use super::conflict::{LobSet, LOB_SET_CAPACITY};
use super::consistent::ConsistentRegion;
use super::IntegrityError;
use crate::frame::Point;
use crate::geometry::{HalfPlane, Wedge};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

/// Slacks at or below this (radians) count as zero.
pub const SLACK_THRESHOLD_RAD: f64 = 1e-6;

/// The LP optimum: the point and the slack of each active LOB.
#[derive(Debug, Clone, PartialEq)]
pub struct ViolationLp {
    /// The point q of least total violation, metres.
    pub point: Point,
    /// (LOB sequence number, slack in radians) for every active LOB.
    pub slacks: Vec<(u32, f64)>,
    /// Σ sᵢ, radians.
    pub total_rad: f64,
}

impl ViolationLp {
    /// The LOBs whose slack exceeds `threshold_rad` and 0.1 % of the largest slack,
    /// largest slack first.
    #[must_use]
    pub fn ranked(&self, threshold_rad: f64) -> Vec<(u32, f64)> {
        let max = self.slacks.iter().fold(0.0f64, |m, (_, s)| m.max(*s));
        let cut = threshold_rad.max(1e-3 * max);
        let mut big: Vec<(u32, f64)> = self
            .slacks
            .iter()
            .copied()
            .filter(|(_, s)| *s > cut)
            .collect();
        big.sort_by(|a, b| b.1.total_cmp(&a.1));
        big
    }

    /// [`ViolationLp::ranked`] as a set, at most [`LOB_SET_CAPACITY`] members.
    #[must_use]
    pub fn violating(&self, threshold_rad: f64) -> LobSet {
        let mut set = LobSet::new();
        for (i, _) in self
            .ranked(threshold_rad)
            .into_iter()
            .take(LOB_SET_CAPACITY)
        {
            set.insert(i);
        }
        set
    }
}

/// Re-linearisations of the ranges rᵢ at the previous optimum.
const LINEARISATIONS: usize = 4;

/// Solve the minimal-violation LP over the active LOBs of `region`'s history.
///
/// The ranges rᵢ are first taken to F's vertex mean, then re-taken to the previous
/// optimum a few times, so that sᵢ approximates the angular violation at the optimum
/// itself (a fixed linearisation would make far-away points look cheap).
pub fn min_violation<const N: usize, const L: usize>(
    region: &ConsistentRegion<N, L>,
) -> Result<ViolationLp, IntegrityError> {
    let f = region.region().vertices();
    let reference = if f.is_empty() {
        Point::zeros()
    } else {
        f.iter().fold(Point::zeros(), |a, p| a + p) / f.len() as f64
    };
    let lobs: Vec<(u32, Wedge)> = region
        .active_lobs()
        .map(|(i, l)| (i, Wedge::of_lob(l)))
        .collect();
    let area = region.initial_region().vertices();
    let mut at = reference;
    let mut slacks = Vec::new();
    for _ in 0..LINEARISATIONS {
        let (q, s) = solve_once(&lobs, area, reference, at)?;
        at = q;
        slacks = s;
    }
    let slacks: Vec<(u32, f64)> = lobs.iter().map(|(i, _)| *i).zip(slacks).collect();
    let total_rad = slacks.iter().map(|(_, s)| s).sum();
    Ok(ViolationLp {
        point: at,
        slacks,
        total_rad,
    })
}

/// One LP with the ranges taken at `range_point`; coordinates relative to `reference`.
fn solve_once(
    lobs: &[(u32, Wedge)],
    area: &[Point],
    reference: Point,
    range_point: Point,
) -> Result<(Point, Vec<f64>), IntegrityError> {
    let lp_error = |reason| IntegrityError::Lp { reason };
    let n = lobs.len();
    let n_var = 2 + n;
    let mut rows: Vec<usize> = Vec::new();
    let mut cols: Vec<usize> = Vec::new();
    let mut vals: Vec<f64> = Vec::new();
    let mut b: Vec<f64> = Vec::new();
    let mut add_row = |hp: &HalfPlane, slack: Option<(usize, f64)>, b: &mut Vec<f64>| {
        let r = b.len();
        rows.extend([r, r]);
        cols.extend([0, 1]);
        vals.extend([hp.normal.x, hp.normal.y]);
        if let Some((k, range)) = slack {
            rows.push(r);
            cols.push(2 + k);
            vals.push(-range);
        }
        b.push(hp.offset - hp.normal.dot(&reference));
    };
    for (k, (_, w)) in lobs.iter().enumerate() {
        let range = (range_point - w.apex).norm().max(1.0);
        for hp in w.half_planes() {
            add_row(&hp, Some((k, range)), &mut b);
        }
    }
    for i in 0..area.len() {
        let a = area[i];
        let d = area[(i + 1) % area.len()] - a;
        let len = d.norm();
        if len > 0.0 {
            add_row(&HalfPlane::left_of(a, d / len), None, &mut b);
        }
    }
    // sᵢ ≥ 0.
    for k in 0..n {
        let r = b.len();
        rows.push(r);
        cols.push(2 + k);
        vals.push(-1.0);
        b.push(0.0);
    }
    let m = b.len();
    let a_mat = CscMatrix::new_from_triplets(m, n_var, rows, cols, vals);
    let p_mat = CscMatrix::<f64>::zeros((n_var, n_var));
    let mut q = vec![1.0; n_var];
    q[0] = 0.0;
    q[1] = 0.0;
    let cones = [NonnegativeConeT(m)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|_| lp_error("invalid solver settings"))?;
    let mut solver = DefaultSolver::new(&p_mat, &q, &a_mat, &b, &cones, settings)
        .map_err(|_| lp_error("the LP could not be set up"))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        _ => return Err(lp_error("the LP solver did not converge")),
    }
    let x = &solver.solution.x;
    let point = reference + Point::new(x[0], x[1]);
    Ok((point, x[2..].iter().map(|s| s.max(0.0)).collect()))
}
