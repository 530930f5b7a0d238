//! The minimum-area enclosing ellipse of F (Löwner–John; SPEC §4.3).
//!
//! F is the convex hull of its vertices, so the smallest ellipse containing F is the
//! smallest containing the vertices x₁ … xₙ. Khachiyan's algorithm solves the dual
//! (D-optimal design) problem: find weights u ≥ 0, Σu = 1, maximizing
//! log det Σ uᵢ qᵢqᵢᵀ with the lifted points qᵢ = (xᵢ, 1). In the plane (d = 2) that is
//! equivalent to working with c = Σ uᵢxᵢ and S = Σ uᵢ(xᵢ − c)(xᵢ − c)ᵀ: the lifted
//! "leverage" is Mᵢ = 1 + gᵢ with gᵢ = (xᵢ − c)ᵀS⁻¹(xᵢ − c), and the optimum has
//! max gᵢ = d = 2, with the ellipse { x : (x − c)ᵀS⁻¹(x − c) ≤ 2 }.
//!
//! Each iteration moves weight toward the point of largest gⱼ (Khachiyan's step
//! α = (gⱼ − d)/((d + 1)gⱼ)) or, when that is the larger violation, away from the
//! supported point of smallest gₖ (the Todd–Yıldırım "away" step), and updates c and S in
//! O(1) by the rank-one formula S' = (1 − α)(S + α ddᵀ), d = xⱼ − c. Stop when
//! max gᵢ ≤ (1 + tol)(d + 1) − 1 and min over supported gᵢ ≥ (1 − tol)(d + 1) − 1.
//!
//! First-order iterations converge only linearly (hundreds of iterations for a 1e-7 gap on
//! a region of a dozen vertices, tens of thousands for a degenerate one). So by default
//! ([`KhachiyanOptions::polish`]) Newton's method finishes the job: on a candidate support
//! (the ≤ 6 points of largest leverage) it solves the optimality conditions Mᵢ = d + 1
//! exactly; an active-set walk drops a point whose weight turns negative and adds the worst
//! point found outside; the result is verified on all points against the tolerance. The
//! candidates come first from the uniform weights (often already right, then no iteration
//! is needed), else from first-order phases run to rough gaps of 3 %, 0.1 % and 0.01 %
//! (there, if the walk fails, every subset of ≥ 3 candidates is tried). If all that fails
//! the first-order iteration continues to the tolerance, so the answer is the optimum either
//! way (the tests compare both paths).
//!
//! The points are first centred and scaled to unit size (so far-from-origin regions lose
//! no digits). After convergence the ellipse is scaled by √(max gᵢ) instead of √d (for
//! every vertex exactly), and then re-checked in the output coordinates with
//! [`Ellipse::contains`] and inflated by the remaining rounding overshoot, so **every
//! vertex is inside the returned ellipse** as [`Ellipse::contains`] tests it.
//!
//! Work: O(n) per iteration on a fixed array of [`MAX_VERTICES`] weights; no allocation.
//! Special case: a triangle's optimal weights are uniform, so it converges at once to the
//! Steiner circumellipse (centroid, area 4π/(3√3)·area of the triangle).

use super::{check_finite, Ellipse, EllipseError};
use crate::frame::{Matrix2, Point};
use crate::math;

/// The most vertices [`min_area_enclosing`] accepts (its weight array is this long).
pub const MAX_VERTICES: usize = 512;

/// Parameters of Khachiyan's iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KhachiyanOptions {
    /// Relative tolerance on the leverage (optimality gap); the area is within about
    /// (1 + tol)^{3/2} of the optimum. Must be in (0, 1).
    pub tolerance: f64,
    /// The iteration bound.
    pub max_iterations: u32,
    /// Finish with Newton's method on the support found by a rough first-order phase
    /// (exact to rounding, far fewer iterations). Falls back to the plain iteration when
    /// the support is not identified. `false` gives the plain Khachiyan/Todd–Yıldırım
    /// iteration.
    pub polish: bool,
}

impl Default for KhachiyanOptions {
    /// tolerance 1e-7, at most 10 000 iterations, Newton polish on.
    fn default() -> Self {
        KhachiyanOptions {
            tolerance: 1e-7,
            max_iterations: 10_000,
            polish: true,
        }
    }
}

/// The result of Khachiyan's iteration with its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnclosingFit {
    /// The enclosing ellipse (contains every vertex).
    pub ellipse: Ellipse,
    /// Iterations used.
    pub iterations: u32,
    /// Did the iteration reach the tolerance? (If not, the ellipse still contains every
    /// vertex but may be larger than the optimum.)
    pub converged: bool,
    /// The final optimality gap max((max gᵢ + 1)/3 − 1, 1 − (min supported gᵢ + 1)/3).
    pub gap: f64,
}

/// The minimum-area ellipse containing all `vertices` (SPEC §4.3) by Khachiyan's algorithm.
/// Errors with [`EllipseError::NoConvergence`] when the bound is reached first (use
/// [`khachiyan`] to get the containing, not-quite-optimal ellipse anyway).
///
/// ```
/// use lob_core::ellipse::enclosing::{min_area_enclosing, KhachiyanOptions};
/// use lob_core::frame::Point;
/// let tri = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
/// let e = min_area_enclosing(&tri, &KhachiyanOptions::default())?;
/// // Steiner circumellipse: area 4π/(3√3) × triangle area (½).
/// let want = 4.0 * std::f64::consts::PI / (3.0 * 3f64.sqrt()) * 0.5;
/// assert!((e.area_m2() - want).abs() < 1e-9);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn min_area_enclosing(
    vertices: &[Point],
    options: &KhachiyanOptions,
) -> Result<Ellipse, EllipseError> {
    let fit = khachiyan(vertices, options)?;
    if fit.converged {
        Ok(fit.ellipse)
    } else {
        Err(EllipseError::NoConvergence {
            method: "Khachiyan",
            iterations: fit.iterations,
        })
    }
}

/// Khachiyan's iteration with Todd–Yıldırım away steps; returns the containing ellipse
/// whether or not the tolerance was reached, with diagnostics.
pub fn khachiyan(
    vertices: &[Point],
    options: &KhachiyanOptions,
) -> Result<EnclosingFit, EllipseError> {
    let n = vertices.len();
    if n < 3 {
        return Err(EllipseError::TooFewVertices {
            method: "enclosing",
            needed: 3,
            got: n,
        });
    }
    if n > MAX_VERTICES {
        return Err(EllipseError::TooManyVertices {
            method: "enclosing",
            capacity: MAX_VERTICES,
            got: n,
        });
    }
    if !(options.tolerance > 0.0 && options.tolerance < 1.0) {
        return Err(EllipseError::InvalidParameter {
            what: "Khachiyan tolerance",
            value: options.tolerance,
        });
    }
    check_finite(vertices)?;

    // Normalize: centre on the vertex mean, unit maximum radius.
    let mut mean = Point::zeros();
    for v in vertices {
        mean += v - vertices[0];
    }
    let mean = vertices[0] + mean / n as f64;
    let mut scale = 0.0f64;
    for v in vertices {
        scale = scale.max((v - mean).norm());
    }
    if !(scale > 0.0) {
        return Err(EllipseError::Degenerate {
            reason: "all vertices coincide",
        });
    }
    let inv_scale = 1.0 / scale;
    let x = |i: usize| (vertices[i] - mean) * inv_scale;

    // Weights on the stack; a small array for the common small region (zeroing 4 KB
    // would cost more than the whole fit).
    let mut small = [0.0f64; 64];
    let mut large;
    let u: &mut [f64] = if n <= small.len() {
        &mut small[..n]
    } else {
        large = [0.0f64; MAX_VERTICES];
        &mut large[..n]
    };
    u.fill(1.0 / n as f64);
    let tol = options.tolerance;
    let mut iterations = 0u32;
    let (mut converged, mut gap) = (false, f64::INFINITY);
    if options.polish {
        // Often the points of largest leverage under uniform weights already are the
        // support: try Newton at once (greedy walk only).
        if polish(u, &x, tol, false)? {
            (converged, gap) = (true, support_gap(u, &x)?);
        }
        // Otherwise rough first-order phases locate the support, and Newton finishes.
        for rough in POLISH_STAGES {
            if converged {
                break;
            }
            if rough <= tol {
                break;
            }
            let (ok, _) = iterate(u, &x, rough, options.max_iterations, &mut iterations)?;
            if ok && polish(u, &x, tol, rough <= EXHAUSTIVE_FROM_GAP)? {
                (converged, gap) = (true, support_gap(u, &x)?);
                break;
            }
        }
    }
    if !converged {
        (converged, gap) = iterate(u, &x, tol, options.max_iterations, &mut iterations)?;
    }
    // The final moments exactly from the weights; scale to the largest leverage.
    let (c, s) = weighted_moments(u, &x);
    let s_inv = inverse_spd(&s)?;
    let mut g_max = 0.0f64;
    for i in 0..n {
        g_max = g_max.max(quad(&s_inv, x(i) - c));
    }
    let unit = Ellipse::from_covariance(c, &s, math::sqrt(g_max))?;
    let mut ellipse = Ellipse {
        center: mean + unit.center * scale,
        semi_major_m: unit.semi_major_m * scale,
        semi_minor_m: unit.semi_minor_m * scale,
        orientation: unit.orientation,
    };
    // Close the last rounding gap in the output coordinates.
    for _ in 0..4 {
        let worst = ellipse.max_normalized_distance_sq(vertices);
        if worst <= 1.0 {
            break;
        }
        ellipse = ellipse.scaled(math::sqrt(worst) * (1.0 + 4.0 * f64::EPSILON));
    }
    if !ellipse.is_finite() {
        return Err(EllipseError::Degenerate {
            reason: "enclosing ellipse is not finite",
        });
    }
    Ok(EnclosingFit {
        ellipse,
        iterations,
        converged,
        gap,
    })
}

/// The optimality gaps at which the Newton polish is tried (a degenerate support may need
/// a closer start).
const POLISH_STAGES: [f64; 3] = [3e-2, 1e-3, 1e-4];

/// From this stage on a failed greedy walk is followed by the exhaustive subset search.
const EXHAUSTIVE_FROM_GAP: f64 = 3e-2;

/// The most support points the Newton polish handles (a planar Löwner–John ellipse touches
/// at most 5 points generically).
const MAX_SUPPORT: usize = 6;

/// Khachiyan / Todd–Yıldırım iterations on the weights `u` until the gap is ≤ `tol` or the
/// total iteration count reaches `max_iterations`. Returns (converged, gap).
fn iterate(
    u: &mut [f64],
    x: &impl Fn(usize) -> Point,
    tol: f64,
    max_iterations: u32,
    iterations: &mut u32,
) -> Result<(bool, f64), EllipseError> {
    let d = 2.0; // dimension
    let (mut c, mut s) = weighted_moments(u, x);
    let mut since_refresh = 0u32;
    loop {
        let s_inv = inverse_spd(&s)?;
        let (mut j, mut g_max) = (0usize, f64::NEG_INFINITY);
        let (mut k, mut g_min) = (0usize, f64::INFINITY);
        for (i, w) in u.iter().enumerate() {
            let g = quad(&s_inv, x(i) - c);
            if g > g_max {
                g_max = g;
                j = i;
            }
            if *w > 0.0 && g < g_min {
                g_min = g;
                k = i;
            }
        }
        let plus = (g_max + 1.0) / (d + 1.0) - 1.0;
        let minus = 1.0 - (g_min + 1.0) / (d + 1.0);
        let gap = plus.max(minus);
        if plus <= tol && minus <= tol {
            return Ok((true, gap));
        }
        if *iterations >= max_iterations {
            return Ok((false, gap));
        }
        *iterations += 1;
        let (idx, alpha, drop) = if plus >= minus {
            (j, (g_max - d) / ((d + 1.0) * g_max), false)
        } else {
            // Away step: negative α, at most removing k's whole weight (a drop step).
            let limit = -u[k] / (1.0 - u[k]);
            let a = if g_min > 0.0 {
                (g_min - d) / ((d + 1.0) * g_min)
            } else {
                limit
            };
            if a <= limit {
                (k, limit, true)
            } else {
                (k, a, false)
            }
        };
        for w in u.iter_mut() {
            *w *= 1.0 - alpha;
        }
        u[idx] += alpha;
        if drop || u[idx] < 0.0 {
            u[idx] = 0.0;
        }
        since_refresh += 1;
        if since_refresh >= 32 {
            // Refresh from the weights so rounding in the rank-one updates cannot drift.
            (c, s) = weighted_moments(u, x);
            since_refresh = 0;
        } else {
            let dv = x(idx) - c;
            c = c * (1.0 - alpha) + x(idx) * alpha;
            s = (s + dv * dv.transpose() * alpha) * (1.0 - alpha);
        }
    }
}

/// The gap max gᵢ/d − 1 (over all points) and 1 − min gᵢ/d (over supported points) in the
/// lifted form, from the weights.
fn support_gap(u: &[f64], x: &impl Fn(usize) -> Point) -> Result<f64, EllipseError> {
    let (c, s) = weighted_moments(u, x);
    let s_inv = inverse_spd(&s)?;
    let mut gap = 0.0f64;
    for (i, w) in u.iter().enumerate() {
        let m = (1.0 + quad(&s_inv, x(i) - c)) / 3.0 - 1.0;
        gap = gap.max(m);
        if *w > 0.0 {
            gap = gap.max(-m);
        }
    }
    Ok(gap)
}

/// Newton's method on the optimality conditions restricted to a candidate support S:
/// Mᵢ(w) = qᵢᵀX(w)⁻¹qᵢ = d + 1 for i ∈ S, X(w) = Σ_S wⱼqⱼqⱼᵀ, with the Jacobian
/// ∂Mᵢ/∂wⱼ = −(qᵢᵀX⁻¹qⱼ)². (At a solution Σw = 1 follows from Σ wᵢMᵢ = tr I = d + 1.)
///
/// The candidates are the (at most [`MAX_SUPPORT`]) points of largest leverage under the
/// rough weights. First a greedy active-set walk (drop the most negative weight, add the
/// worst point outside); if that does not end at a verified optimum and `exhaustive` is
/// set, every subset of 3 or more candidates is tried (at most 42 small solves). A subset is accepted when Newton
/// converges with all weights positive and every point satisfies Mᵢ ≤ (d + 1)(1 + tol):
/// the optimality conditions of this convex problem, so the answer is the optimum.
/// On success writes the weights into `u` and returns true; otherwise leaves `u` unchanged
/// and returns false (the caller continues the first-order iteration).
// Index loops over the small support arrays read like the formulas.
#[allow(clippy::needless_range_loop)]
fn polish(
    u: &mut [f64],
    x: &impl Fn(usize) -> Point,
    tol: f64,
    exhaustive: bool,
) -> Result<bool, EllipseError> {
    let n = u.len();
    let (c, s) = weighted_moments(u, x);
    let s_inv = inverse_spd(&s)?;
    // Candidates: the largest leverages, descending.
    let mut cand = [0usize; MAX_SUPPORT];
    let mut g_of = [f64::NEG_INFINITY; MAX_SUPPORT];
    let mut m = 0usize;
    for i in 0..n {
        let g = quad(&s_inv, x(i) - c);
        let mut pos = m;
        while pos > 0 && g_of[pos - 1] < g {
            pos -= 1;
        }
        if pos < MAX_SUPPORT {
            let mut t = m.min(MAX_SUPPORT - 1);
            while t > pos {
                cand[t] = cand[t - 1];
                g_of[t] = g_of[t - 1];
                t -= 1;
            }
            cand[pos] = i;
            g_of[pos] = g;
            m = (m + 1).min(MAX_SUPPORT);
        }
    }
    let accept = |support: &[usize], w: &[f64], u: &mut [f64]| {
        u.fill(0.0);
        for (j, &i) in support.iter().enumerate() {
            u[i] = w[j];
        }
    };
    // Greedy walk from the three largest leverages (three points always have a positive
    // solution, the Steiner ellipse), adding the worst point outside each time.
    let mut support = cand;
    let mut k = m.min(3);
    // Warm starts: the last solution, a small weight for an added point.
    let mut warm = [1.0 / 3.0; MAX_SUPPORT];
    for _attempt in 0..8 {
        match newton_on(&support[..k], &warm[..k], x, false) {
            NewtonOutcome::Solved(w, x_inv) => {
                let (worst_i, worst_m) = worst_leverage(n, &x_inv, x);
                if worst_m <= 3.0 * (1.0 + tol) {
                    accept(&support[..k], &w[..k], u);
                    return Ok(true);
                }
                if k >= MAX_SUPPORT || support[..k].contains(&worst_i) {
                    break;
                }
                warm[..k].copy_from_slice(&w[..k]);
                warm[k] = 0.05;
                support[k] = worst_i;
                k += 1;
            }
            NewtonOutcome::Failed(w) => {
                if k <= 3 {
                    break;
                }
                let min_j = (0..k).fold(0, |a, j| if w[j] < w[a] { j } else { a });
                support.copy_within(min_j + 1..k, min_j);
                warm.copy_within(min_j + 1..k, min_j);
                k -= 1;
            }
        }
    }
    if !exhaustive {
        return Ok(false);
    }
    // Exhaustive: every subset of ≥ 3 candidates, larger leverages first.
    for mask in 1u32..(1u32 << m) {
        if mask.count_ones() < 3 {
            continue;
        }
        let mut sub = [0usize; MAX_SUPPORT];
        let mut k = 0usize;
        for (j, &i) in cand.iter().enumerate().take(m) {
            if mask & (1 << j) != 0 {
                sub[k] = i;
                k += 1;
            }
        }
        let start = [1.0 / k as f64; MAX_SUPPORT];
        if let NewtonOutcome::Solved(w, x_inv) = newton_on(&sub[..k], &start[..k], x, true) {
            if worst_leverage(n, &x_inv, x).1 <= 3.0 * (1.0 + tol) {
                accept(&sub[..k], &w[..k], u);
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// X⁻¹, the kernel K = (qᵢᵀX⁻¹qⱼ) (lower triangle), the residuals Mᵢ − 3 and their largest
/// magnitude, for one weight vector.
#[derive(Clone, Copy)]
struct NewtonState {
    x_inv: [[f64; 3]; 3],
    kk: [[f64; MAX_SUPPORT]; MAX_SUPPORT],
    f: [f64; MAX_SUPPORT],
    worst: f64,
}

impl NewtonState {
    const ZERO: NewtonState = NewtonState {
        x_inv: [[0.0; 3]; 3],
        kk: [[0.0; MAX_SUPPORT]; MAX_SUPPORT],
        f: [0.0; MAX_SUPPORT],
        worst: 0.0,
    };

    /// Evaluate in place for the lifted support points `qs[..k]` and weights `w`; false
    /// when X(w) is singular.
    // Index loops over the small support arrays read like the formulas.
    #[allow(clippy::needless_range_loop)]
    fn eval(&mut self, qs: &[[f64; 3]; MAX_SUPPORT], k: usize, w: &[f64; MAX_SUPPORT]) -> bool {
        // X = Σ wⱼqⱼqⱼᵀ with qⱼ = (xⱼ, yⱼ, 1): six distinct entries.
        let (mut sxx, mut sxy, mut syy, mut sx, mut sy, mut s1) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for j in 0..k {
            let [px, py, _] = qs[j];
            let (wx, wy) = (w[j] * px, w[j] * py);
            sxx += wx * px;
            sxy += wx * py;
            syy += wy * py;
            sx += wx;
            sy += wy;
            s1 += w[j];
        }
        let xm = [[sxx, sxy, sx], [sxy, syy, sy], [sx, sy, s1]];
        let Some(x_inv) = super::inverse3(&xm) else {
            return false;
        };
        self.x_inv = x_inv;
        let mut worst = 0.0f64;
        for a in 0..k {
            let xa = lifted_mat_vec(&x_inv, qs[a]);
            for b in 0..=a {
                self.kk[a][b] = xa[0] * qs[b][0] + xa[1] * qs[b][1] + xa[2];
            }
            self.f[a] = self.kk[a][a] - 3.0;
            worst = worst.max(math::abs(self.f[a]));
        }
        self.worst = worst;
        true
    }
}

enum NewtonOutcome {
    /// Converged with all weights positive: the weights and X⁻¹.
    Solved([f64; MAX_SUPPORT], [[f64; 3]; 3]),
    /// No positive solution found: the last (possibly negative) full-step weights.
    Failed([f64; MAX_SUPPORT]),
}

/// Newton on Mᵢ(w) = 3 over `support` from `start` (renormalized). Undamped, it gives up
/// at the first step that leaves the positive orthant (quick rejection for the greedy
/// walk); damped, it halves such steps (down to 1/64) and requires the residual to fall.
/// The Newton system (K∘K)Δ = F is symmetric positive semi-definite (a Hadamard square of
/// a Gram matrix), solved by an LDLᵀ factorization; the current and the trial state live
/// in two fixed buffers (no copies of the work arrays).
// Index loops over the small support arrays read like the formulas.
#[allow(clippy::needless_range_loop)]
fn newton_on(
    support: &[usize],
    start: &[f64],
    x: &impl Fn(usize) -> Point,
    damped: bool,
) -> NewtonOutcome {
    let k = support.len();
    let mut qs = [[0.0f64; 3]; MAX_SUPPORT];
    for (qj, &i) in qs.iter_mut().zip(support) {
        let p = x(i);
        *qj = [p.x, p.y, 1.0];
    }
    let mut w = [0.0f64; MAX_SUPPORT];
    let total: f64 = start.iter().sum();
    for j in 0..k {
        w[j] = start[j] / total;
    }
    let mut states = [NewtonState::ZERO; 2];
    let mut cur = 0usize;
    if !states[cur].eval(&qs, k, &w) {
        return NewtonOutcome::Failed(w);
    }
    // Newton converges quadratically from a good start; an undamped run that has not
    // converged in 10 steps is on the wrong support.
    let max_steps = if damped { 30 } else { 10 };
    for _ in 0..max_steps {
        let worst = states[cur].worst;
        if worst <= 1e-12 {
            return NewtonOutcome::Solved(w, states[cur].x_inv);
        }
        // (K∘K) Δ = F, then w += tΔ with t halved until all weights stay positive and the
        // residual decreases.
        let Some(delta) = solve_hadamard_square(&states[cur].kk, &states[cur].f, k) else {
            return NewtonOutcome::Failed(w);
        };
        let mut full = w;
        for j in 0..k {
            full[j] += delta[j];
        }
        let mut t = 1.0;
        let mut moved = false;
        let next = 1 - cur;
        while t >= 1.0 / 64.0 {
            let mut trial = w;
            let mut positive = true;
            for j in 0..k {
                trial[j] += t * delta[j];
                positive &= trial[j] > 0.0;
            }
            if positive
                && states[next].eval(&qs, k, &trial)
                && (!damped || states[next].worst < worst)
            {
                w = trial;
                cur = next;
                moved = true;
                break;
            }
            if !damped {
                break;
            }
            t *= 0.5;
        }
        if !moved {
            return NewtonOutcome::Failed(full);
        }
    }
    NewtonOutcome::Failed(w)
}

/// The point of largest lifted leverage qᵢᵀX⁻¹qᵢ over all points.
fn worst_leverage(n: usize, x_inv: &[[f64; 3]; 3], x: &impl Fn(usize) -> Point) -> (usize, f64) {
    let (mut worst_i, mut worst_m) = (0usize, f64::NEG_INFINITY);
    for i in 0..n {
        let p = x(i);
        let m = lifted_leverage(x_inv, p);
        if m > worst_m {
            worst_m = m;
            worst_i = i;
        }
    }
    (worst_i, worst_m)
}

/// M·q for a lifted point q = (x, y, 1) (its third coordinate is not read).
#[inline]
fn lifted_mat_vec(m: &[[f64; 3]; 3], q: [f64; 3]) -> [f64; 3] {
    let (x, y) = (q[0], q[1]);
    [
        m[0][0] * x + m[0][1] * y + m[0][2],
        m[1][0] * x + m[1][1] * y + m[1][2],
        m[2][0] * x + m[2][1] * y + m[2][2],
    ]
}

/// qᵀMq for q = (p, 1) and a symmetric M (its upper triangle is read).
#[inline]
fn lifted_leverage(m: &[[f64; 3]; 3], p: Point) -> f64 {
    let (x, y) = (p.x, p.y);
    x * (m[0][0] * x + 2.0 * (m[0][1] * y + m[0][2])) + y * (m[1][1] * y + 2.0 * m[1][2]) + m[2][2]
}

/// Solve (K∘K)·Δ = f for the k×k kernel K given by its lower triangle, by an LDLᵀ
/// factorization (K∘K is symmetric positive semi-definite, so no pivoting is needed);
/// `None` when a pivot is not clearly positive (singular to rounding).
// Index loops are the clearest form of dense elimination.
#[allow(clippy::needless_range_loop)]
fn solve_hadamard_square(
    kk: &[[f64; MAX_SUPPORT]; MAX_SUPPORT],
    f: &[f64; MAX_SUPPORT],
    k: usize,
) -> Option<[f64; MAX_SUPPORT]> {
    // l[i][j] (j < i) the unit lower factor, d[j] the pivots; ld[i][j] = l[i][j]·d[j].
    let mut l = [[0.0f64; MAX_SUPPORT]; MAX_SUPPORT];
    let mut ld = [[0.0f64; MAX_SUPPORT]; MAX_SUPPORT];
    let mut d = [0.0f64; MAX_SUPPORT];
    for i in 0..k {
        for j in 0..i {
            let mut s = kk[i][j] * kk[i][j];
            for p in 0..j {
                s -= ld[i][p] * l[j][p];
            }
            ld[i][j] = s;
            l[i][j] = s / d[j];
        }
        let mut s = kk[i][i] * kk[i][i];
        for p in 0..i {
            s -= ld[i][p] * l[i][p];
        }
        if !(s > 1e-14) {
            return None;
        }
        d[i] = s;
    }
    let mut out = [0.0f64; MAX_SUPPORT];
    for i in 0..k {
        let mut v = f[i];
        for p in 0..i {
            v -= l[i][p] * out[p];
        }
        out[i] = v;
    }
    for i in (0..k).rev() {
        let mut v = out[i] / d[i];
        for p in (i + 1)..k {
            v -= l[p][i] * out[p];
        }
        out[i] = v;
    }
    Some(out)
}

/// c = Σ uᵢxᵢ and S = Σ uᵢ(xᵢ − c)(xᵢ − c)ᵀ (weights sum to 1).
fn weighted_moments(u: &[f64], x: &impl Fn(usize) -> Point) -> (Point, Matrix2) {
    let mut total = 0.0;
    let mut c = Point::zeros();
    for (i, w) in u.iter().enumerate() {
        c += x(i) * *w;
        total += *w;
    }
    let c = c / total;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (i, w) in u.iter().enumerate() {
        let d = x(i) - c;
        sxx += w * d.x * d.x;
        sxy += w * d.x * d.y;
        syy += w * d.y * d.y;
    }
    (c, Matrix2::new(sxx, sxy, sxy, syy) / total)
}

/// The inverse of a symmetric positive-definite 2×2 matrix; `Degenerate` when singular
/// (collinear points).
fn inverse_spd(s: &Matrix2) -> Result<Matrix2, EllipseError> {
    let (a, b, d) = (s[(0, 0)], 0.5 * (s[(0, 1)] + s[(1, 0)]), s[(1, 1)]);
    let det = a * d - b * b;
    // Relative to the squared trace: below this the points are collinear to rounding.
    if !(det > 1e-24 * (a + d) * (a + d)) {
        return Err(EllipseError::Degenerate {
            reason: "vertices are collinear",
        });
    }
    Ok(Matrix2::new(d, -b, -b, a) / det)
}

/// vᵀ M v for a symmetric M.
#[inline]
fn quad(m: &Matrix2, v: Point) -> f64 {
    m[(0, 0)] * v.x * v.x + 2.0 * m[(0, 1)] * v.x * v.y + m[(1, 1)] * v.y * v.y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::Angle;

    fn opts() -> KhachiyanOptions {
        KhachiyanOptions::default()
    }

    #[test]
    fn triangle_is_steiner_circumellipse() {
        let t = [
            Point::new(3000.0, -1000.0),
            Point::new(3010.0, -998.0),
            Point::new(3004.0, -990.0),
        ];
        let fit = khachiyan(&t, &opts()).unwrap();
        assert!(fit.converged);
        let tri_area = 0.5 * crate::frame::cross(t[1] - t[0], t[2] - t[0]).abs();
        let want = 4.0 * math::PI / (3.0 * math::sqrt(3.0)) * tri_area;
        assert!((fit.ellipse.area_m2() - want).abs() < 1e-9 * want);
        let g = (t[0] + t[1] + t[2]) / 3.0;
        assert!((fit.ellipse.center - g).norm() < 1e-9);
        for v in t {
            assert!(fit.ellipse.contains(v));
            // Every vertex is on the boundary.
            assert!((fit.ellipse.normalized_distance_sq(v) - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn square_and_regular_polygons_give_circumcircle() {
        for n in [4usize, 5, 6, 12, 50] {
            let r = 2.5;
            let mut v = [Point::zeros(); 50];
            for (k, p) in v.iter_mut().take(n).enumerate() {
                let a = math::TAU * k as f64 / n as f64 + 0.1;
                *p = Point::new(1e5 + r * math::cos(a), r * math::sin(a));
            }
            let e = min_area_enclosing(&v[..n], &opts()).unwrap();
            assert!((e.semi_major_m - r).abs() < 1e-6 * r, "{n}: {e:?}");
            assert!((e.semi_minor_m - r).abs() < 1e-6 * r, "{n}: {e:?}");
            assert!((e.center - Point::new(1e5, 0.0)).norm() < 1e-6);
            assert!(v[..n].iter().all(|p| e.contains(*p)));
        }
    }

    #[test]
    fn rectangle_is_scaled_inscribed_axes() {
        // For a 2w × 2h rectangle the optimum is the axis-aligned ellipse √2·(w, h).
        let (w, h) = (5.0, 1.0);
        let rect = [
            Point::new(-w, -h),
            Point::new(w, -h),
            Point::new(w, h),
            Point::new(-w, h),
        ];
        let e = min_area_enclosing(&rect, &opts()).unwrap();
        assert!((e.semi_major_m - w * math::sqrt(2.0)).abs() < 1e-6);
        assert!((e.semi_minor_m - h * math::sqrt(2.0)).abs() < 1e-6);
        assert!(e.orientation.diff(Angle::ZERO).rad().abs() < 1e-6);
    }

    #[test]
    fn rejects_degenerate() {
        let line = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
        ];
        assert!(matches!(
            khachiyan(&line, &opts()),
            Err(EllipseError::Degenerate { .. })
        ));
        let same = [Point::new(1.0, 1.0); 4];
        assert!(matches!(
            khachiyan(&same, &opts()),
            Err(EllipseError::Degenerate { .. })
        ));
        let bad = KhachiyanOptions {
            tolerance: 0.0,
            ..opts()
        };
        assert!(khachiyan(&[Point::zeros(); 3], &bad).is_err());
    }

    #[test]
    fn unconverged_still_contains() {
        let v = [
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.3),
            Point::new(5.0, 2.0),
            Point::new(1.0, 3.0),
            Point::new(-0.5, 1.5),
        ];
        let few = KhachiyanOptions {
            tolerance: 1e-12,
            max_iterations: 2,
            polish: false,
        };
        let fit = khachiyan(&v, &few).unwrap();
        assert!(!fit.converged);
        assert!(v.iter().all(|p| fit.ellipse.contains(*p)));
        assert!(matches!(
            min_area_enclosing(&v, &few),
            Err(EllipseError::NoConvergence { .. })
        ));
    }
}
#[cfg(test)]
mod polish_tests {
    use super::*;
    use crate::prelude::*;
    use crate::sim::SimRng;

    #[test]
    fn polish_agrees_with_plain_iteration_and_needs_few_iterations() {
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let mut rng = SimRng::new(2015, 0);
        let mut r: ConvexRegion<64> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 1e5)).unwrap();
        for k in 0..1000 {
            let phi = -2.4 + 0.16 * k as f64;
            let p = Point::new(1000.0 * math::cos(phi), 1000.0 * math::sin(phi));
            let err = rng.uniform_range(-0.9, 0.9) * eps.rad();
            let lob = Lob::new(p, Angle::of_vector(-p.x, -p.y) + Angle::from_rad(err), eps);
            let _ = r.add_lob(&lob.unwrap()).unwrap();
            if [9, 99, 999].contains(&k) {
                let fast = khachiyan(r.vertices(), &KhachiyanOptions::default()).unwrap();
                let plain = khachiyan(
                    r.vertices(),
                    &KhachiyanOptions {
                        tolerance: 1e-10,
                        max_iterations: 100_000,
                        polish: false,
                    },
                )
                .unwrap();
                assert!(fast.converged && plain.converged);
                assert!(fast.gap < 1e-12, "{}", fast.gap);
                assert!(fast.iterations <= 40, "{}", fast.iterations);
                let (a, b) = (fast.ellipse, plain.ellipse);
                assert!((a.area_m2() - b.area_m2()).abs() <= 1e-8 * b.area_m2());
                assert!((a.center - b.center).norm() <= 1e-7 * b.semi_major_m);
                // The polished optimum is never larger than the tolerance-limited one.
                assert!(a.area_m2() <= b.area_m2() * (1.0 + 1e-12));
            }
        }
    }
}
#[cfg(test)]
mod degenerate_support {
    use super::*;

    /// A long thin region whose tip has three nearly coincident vertices: plain Khachiyan
    /// needs ~23 000 iterations for a 1e-7 gap; the polish finds the optimum at once.
    #[test]
    fn elongated_polygon_with_clustered_tip() {
        let v: [Point; 9] = [
            Point::new(17517.695596414585, 0.0),
            Point::new(17516.929491411604, 0.8877849246126392),
            Point::new(17502.752328230545, 3.861841510690824),
            Point::new(17170.763497473246, 9.81499170761722),
            Point::new(17150.90078261281, -9.275835765298957),
            Point::new(17202.891668353564, -10.457466123411486),
            Point::new(17303.710303030464, -11.006660818280805),
            Point::new(17428.51676780504, -8.639350208113376),
            Point::new(17517.513261634882, -0.4333767098212647),
        ];
        let fast = khachiyan(&v, &KhachiyanOptions::default()).unwrap();
        assert!(fast.converged && fast.gap < 1e-12, "{fast:?}");
        assert!(fast.iterations < 100, "{}", fast.iterations);
        let plain = khachiyan(
            &v,
            &KhachiyanOptions {
                tolerance: 1e-7,
                max_iterations: 100_000,
                polish: false,
            },
        )
        .unwrap();
        assert!(plain.converged);
        let (a, b) = (fast.ellipse.area_m2(), plain.ellipse.area_m2());
        assert!(a <= b && (b - a) <= 1e-6 * b, "{a} {b}");
        assert!(v.iter().all(|p| fast.ellipse.contains(*p)));
    }
}
#[cfg(test)]
mod cost_probe {
    use super::*;
    use crate::prelude::*;
    use crate::sim::SimRng;

    /// Run under valgrind/callgrind to count instructions (ignored by default).
    #[test]
    #[ignore]
    fn cost_probe() {
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let mut rng = SimRng::new(2015, 0);
        let mut r: ConvexRegion<64> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::new(-400.0, -700.0), 1e5))
                .unwrap();
        let which: usize = std::env::var("PROBE_N")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(100);
        for k in 0..which {
            let phi = -2.4 + 0.16 * k as f64;
            let p = Point::new(1000.0 * math::cos(phi), 1000.0 * math::sin(phi));
            let err = rng.uniform_range(-0.9, 0.9) * eps.rad();
            let lob = Lob::new(p, Angle::of_vector(-p.x, -p.y) + Angle::from_rad(err), eps);
            let _ = r.add_lob(&lob.unwrap()).unwrap();
        }
        for _ in 0..1000 {
            let _ = core::hint::black_box(khachiyan(
                core::hint::black_box(r.vertices()),
                &KhachiyanOptions::default(),
            ));
        }
    }
}
