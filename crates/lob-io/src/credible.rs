//! The credible region of one fix (SPEC §12): the highest-posterior-density (HPD) region of
//! the emitter's position under a bearing [`ErrorModel`], at a stated probability.
//!
//! The posterior is p(q | bearings) ∝ π(q) · Πᵢ f(eᵢ(q)), f the model's error density and
//! eᵢ(q) the azimuth error of bearing i if the emitter were at q
//! ([`lob_core::calibration::ln_likelihood_at`]). The prior π is flat on the positions
//! within [`Prior::max_range_m`] of every sensor of the fix (a heavy-tailed model's
//! likelihood does not vanish far away, so the prior must be bounded).
//!
//! Bounded work: the posterior is evaluated on a grid of `grid × grid` cells over the
//! prior's bounding box; the cells are sorted by density and taken until their mass reaches
//! the level, the box is shrunk to those cells with a margin of [`ZOOM_MARGIN`] cells, and
//! the grid is laid again over that box, up to
//! [`MAX_LEVELS`] times, while the region holds fewer than [`MIN_REGION_CELLS`] cells.
//! On the last grid the cells are sorted by density and taken until their mass reaches the
//! level (the mass outside the last box, from the previous grid, counts in the total). The
//! region is the set of those cells: its density threshold decides membership
//! ([`CredibleRegion::contains`]), its outline is a set of polygons (rings of cell edges,
//! counter-clockwise; holes clockwise) and its area the cells' area.

use crate::calibration::model_file::Prior;
use lob_core::calibration::{ln_likelihood_at, ErrorModel};
use lob_core::frame::Point;
use lob_core::lob::Lob;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The default cells per side of a grid.
pub const DEFAULT_GRID: usize = 96;

/// Cells of margin around the region when the grid zooms onto it.
pub const ZOOM_MARGIN: usize = 3;

/// The most grids laid (the first over the whole prior).
pub const MAX_LEVELS: usize = 4;

/// Zoom again while the region holds fewer cells than this.
pub const MIN_REGION_CELLS: usize = 400;

/// What a credible region guarantees, as reported beside it.
pub const GUARANTEE: &str = "holds the emitter with the stated probability under the \
calibrated error model (highest posterior density, flat prior within the model's max range \
of every sensor)";

/// The HPD region of a fix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CredibleRegion {
    /// The stated probability.
    pub level: f64,
    /// What it guarantees ([`GUARANTEE`]).
    pub guarantee: String,
    /// Its area, m².
    pub area_m2: f64,
    /// The highest-density cell's centre (the posterior mode on the grid), local metres.
    pub mode: [f64; 2],
    /// The posterior mean over the last grid, local metres.
    pub mean: [f64; 2],
    /// The outline: rings of [x, y] (local metres), outer rings counter-clockwise, holes
    /// clockwise, each closed implicitly (the last vertex joins the first).
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// The outline as [lat, lon] (filled by the caller that knows the frame).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygons_latlon: Vec<Vec<[f64; 2]>>,
    /// Side of the last grid's cells, m.
    pub cell_m: f64,
    /// Cells in the region.
    pub cells: usize,
    /// ln-likelihood threshold: a position is in the region when its ln-likelihood is at
    /// least this (and it lies in the prior).
    pub ln_density_threshold: f64,
    /// The prior's max range, m.
    pub max_range_m: f64,
}

/// Why a fix has no credible region.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CredibleError {
    /// No bearings.
    #[error("no bearings")]
    NoLobs,
    /// The level is not in (0, 1).
    #[error("credible level must satisfy 0 < p < 1, got {0}")]
    Level(f64),
    /// The sensors' range discs do not overlap: no position is within range of them all.
    #[error("no position lies within {max_range_m} m of every sensor")]
    EmptyPrior {
        /// The prior's radius.
        max_range_m: f64,
    },
    /// The posterior vanished (every cell underflowed) or is not finite.
    #[error("the posterior is not finite on the grid")]
    NonFinite,
}

/// Options of [`credible_region`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CredibleOptions {
    /// The probability, 0 < p < 1.
    pub level: f64,
    /// The prior.
    pub prior: Prior,
    /// Cells per side (≥ 8).
    pub grid: usize,
}

struct Grid {
    x0: f64,
    y0: f64,
    cell: f64,
    n: usize,
    ln: Vec<f64>,
}

impl Grid {
    fn centre(&self, k: usize) -> Point {
        let (i, j) = (k % self.n, k / self.n);
        Point::new(
            self.x0 + (i as f64 + 0.5) * self.cell,
            self.y0 + (j as f64 + 0.5) * self.cell,
        )
    }
}

fn in_prior(lobs: &[Lob], q: Point, r2: f64) -> bool {
    lobs.iter().all(|l| (q - l.position).norm_squared() <= r2)
}

/// ln of the posterior density (up to a constant) of the emitter at `q` given `lobs`, the
/// likelihood averaged over `models` (parameter draws, equally weighted):
/// ln((1/B) Σ_b L(q; θ_b)); one model is its [`ln_likelihood_at`].
#[must_use]
pub fn ln_posterior_at(models: &[ErrorModel], lobs: &[Lob], q: Point) -> f64 {
    match models {
        [] => f64::NEG_INFINITY,
        [model] => ln_likelihood_at(model, lobs, q),
        _ => {
            let mut ln = [0.0; MAX_PARAMETER_DRAWS];
            let b = models.len().min(MAX_PARAMETER_DRAWS);
            for (slot, m) in ln.iter_mut().zip(&models[..b]) {
                *slot = ln_likelihood_at(m, lobs, q);
            }
            let max = ln[..b].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !max.is_finite() {
                return max;
            }
            let sum: f64 = ln[..b].iter().map(|l| (l - max).exp()).sum();
            max + (sum / b as f64).ln()
        }
    }
}

/// The most parameter draws a predictive credible region averages over.
pub const MAX_PARAMETER_DRAWS: usize = 256;

fn lay(models: &[ErrorModel], lobs: &[Lob], r2: f64, lo: Point, side: f64, n: usize) -> Grid {
    let cell = side / n as f64;
    let mut g = Grid {
        x0: lo.x,
        y0: lo.y,
        cell,
        n,
        ln: vec![f64::NEG_INFINITY; n * n],
    };
    for k in 0..n * n {
        let q = g.centre(k);
        if in_prior(lobs, q, r2) {
            g.ln[k] = ln_posterior_at(models, lobs, q);
        }
    }
    g
}

/// The `options.level` HPD region of the emitter given `lobs` (local frame, math bearings,
/// as measured) under `model` (see the [module docs](self)).
pub fn credible_region(
    model: &ErrorModel,
    lobs: &[Lob],
    options: &CredibleOptions,
) -> Result<CredibleRegion, CredibleError> {
    predictive_credible_region(std::slice::from_ref(model), lobs, options)
}

/// The `options.level` HPD region of the emitter given `lobs` under the posterior averaged
/// over the parameter draws `models` ([`ln_posterior_at`]; at most
/// [`MAX_PARAMETER_DRAWS`] are used): a predictive credible region that carries the
/// calibration's own parameter uncertainty. One model is [`credible_region`].
pub fn predictive_credible_region(
    models: &[ErrorModel],
    lobs: &[Lob],
    options: &CredibleOptions,
) -> Result<CredibleRegion, CredibleError> {
    let models = &models[..models.len().min(MAX_PARAMETER_DRAWS)];
    if lobs.is_empty() || models.is_empty() {
        return Err(CredibleError::NoLobs);
    }
    let level = options.level;
    if !(level.is_finite() && level > 0.0 && level < 1.0) {
        return Err(CredibleError::Level(level));
    }
    let r = options.prior.max_range_m;
    let r2 = r * r;
    let n = options.grid.max(8);
    let Some((mut lo, mut side)) = prior_box(lobs, r) else {
        return Err(CredibleError::EmptyPrior { max_range_m: r });
    };
    let mut outside_mass = 0.0; // mass outside the current box, on the current scale
    let mut grid = lay(models, lobs, r2, lo, side, n);
    let mut level_no = 1;
    loop {
        let max = grid.ln.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !max.is_finite() {
            return Err(CredibleError::EmptyPrior { max_range_m: r });
        }
        let area = grid.cell * grid.cell;
        let mass: Vec<f64> = grid.ln.iter().map(|l| (l - max).exp() * area).collect();
        let inside: f64 = mass.iter().sum();
        let total = inside + outside_mass;
        if !(total.is_finite() && total > 0.0) {
            return Err(CredibleError::NonFinite);
        }
        let mut order: Vec<usize> = (0..mass.len()).collect();
        order.sort_by(|a, b| mass[*b].total_cmp(&mass[*a]).then(a.cmp(b)));
        let take = |target: f64| {
            let mut acc = 0.0;
            let mut count = 0;
            for &k in &order {
                if acc >= target || mass[k] == 0.0 {
                    break;
                }
                acc += mass[k];
                count += 1;
            }
            count
        };
        let region_cells = take(level * total);
        // Zoom onto the region's cells with a margin of ZOOM_MARGIN cells; the mass outside
        // the new box is carried over from this grid.
        let keep = region_cells.max(1);
        let (mut bl, mut bh) = ((n, n), (0, 0));
        for &k in &order[..keep] {
            let (i, j) = (k % n, k / n);
            bl = (bl.0.min(i), bl.1.min(j));
            bh = (bh.0.max(i), bh.1.max(j));
        }
        let (i0, j0) = (
            bl.0.saturating_sub(ZOOM_MARGIN),
            bl.1.saturating_sub(ZOOM_MARGIN),
        );
        let (i1, j1) = (
            (bh.0 + 1 + ZOOM_MARGIN).min(n),
            (bh.1 + 1 + ZOOM_MARGIN).min(n),
        );
        let cells_side = (i1 - i0).max(j1 - j0);
        if region_cells >= MIN_REGION_CELLS || level_no >= MAX_LEVELS || 2 * cells_side > n {
            let chosen = &order[..region_cells];
            let threshold = chosen.last().map_or(max, |k| grid.ln[*k]);
            let set: std::collections::HashSet<usize> = chosen.iter().copied().collect();
            let mode = grid.centre(order[0]);
            let mean = (0..mass.len())
                .filter(|k| mass[*k] > 0.0)
                .fold(Point::new(0.0, 0.0), |acc, k| {
                    acc + grid.centre(k) * mass[k]
                })
                / inside;
            return Ok(CredibleRegion {
                level,
                guarantee: GUARANTEE.to_string(),
                area_m2: region_cells as f64 * area,
                mode: [mode.x, mode.y],
                mean: [mean.x, mean.y],
                polygons: outline(&grid, &set),
                polygons_latlon: Vec::new(),
                cell_m: grid.cell,
                cells: region_cells,
                ln_density_threshold: threshold,
                max_range_m: r,
            });
        }
        let new_side = cells_side as f64 * grid.cell;
        let new_lo = Point::new(
            grid.x0 + i0 as f64 * grid.cell,
            grid.y0 + j0 as f64 * grid.cell,
        );
        // Mass left outside the new box, rescaled to the new grid's maximum below.
        let outside_now: f64 = (0..mass.len())
            .filter(|k| {
                let (i, j) = (k % n, k / n);
                !(i >= i0 && i < i0 + cells_side && j >= j0 && j < j0 + cells_side)
            })
            .map(|k| mass[k])
            .sum::<f64>()
            + outside_mass;
        let next = lay(models, lobs, r2, new_lo, new_side, n);
        let next_max = next.ln.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !next_max.is_finite() {
            return Err(CredibleError::NonFinite);
        }
        outside_mass = outside_now * (max - next_max).exp();
        side = new_side;
        lo = new_lo;
        grid = next;
        level_no += 1;
        debug_assert!(side > 0.0 && lo.x.is_finite());
    }
}

/// One polygon of a credible region's outline: an exterior ring (counter-clockwise) and the
/// holes inside it (clockwise), local metres, each ring closed implicitly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutlinePolygon {
    /// The exterior ring.
    pub exterior: Vec<[f64; 2]>,
    /// The holes.
    pub holes: Vec<Vec<[f64; 2]>>,
}

/// Twice the signed area of a ring (> 0: counter-clockwise).
fn signed_area2(ring: &[[f64; 2]]) -> f64 {
    let m = ring.len();
    (0..m)
        .map(|t| {
            let (a, b) = (ring[t], ring[(t + 1) % m]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// Is `p` inside `ring` (even-odd rule)?
fn inside(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    let m = ring.len();
    let mut odd = false;
    for t in 0..m {
        let (a, b) = (ring[t], ring[(t + 1) % m]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                odd = !odd;
            }
        }
    }
    odd
}

impl CredibleRegion {
    /// The outline as polygons with holes (for GeoJSON, KML and plots): each clockwise ring of
    /// [`CredibleRegion::polygons`] becomes a hole of the smallest counter-clockwise ring that
    /// holds it.
    #[must_use]
    pub fn outline_polygons(&self) -> Vec<OutlinePolygon> {
        let mut out: Vec<OutlinePolygon> = Vec::new();
        let mut areas = Vec::new();
        for r in self.polygons.iter().filter(|r| signed_area2(r) > 0.0) {
            out.push(OutlinePolygon {
                exterior: r.clone(),
                holes: Vec::new(),
            });
            areas.push(signed_area2(r));
        }
        for h in self.polygons.iter().filter(|r| signed_area2(r) < 0.0) {
            // A point inside the hole near its first edge: the middle of that edge, moved a
            // hair to the hole's inside (its right: the hole runs clockwise).
            let (a, b) = (h[0], h[1 % h.len()]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let eps = 1e-6;
            let probe = [
                0.5 * (a[0] + b[0]) + eps * dy,
                0.5 * (a[1] + b[1]) - eps * dx,
            ];
            let owner = (0..out.len())
                .filter(|k| inside(&out[*k].exterior, probe))
                .min_by(|i, j| areas[*i].total_cmp(&areas[*j]));
            if let Some(k) = owner {
                out[k].holes.push(h.clone());
            }
        }
        out
    }

    /// Is `q` (local metres) in the region under `model` and `lobs` (the same as built it)?
    #[must_use]
    pub fn contains(&self, model: &ErrorModel, lobs: &[Lob], q: Point) -> bool {
        self.contains_predictive(std::slice::from_ref(model), lobs, q)
    }

    /// Is `q` in the region built by [`predictive_credible_region`] from `models` and `lobs`?
    #[must_use]
    pub fn contains_predictive(&self, models: &[ErrorModel], lobs: &[Lob], q: Point) -> bool {
        let models = &models[..models.len().min(MAX_PARAMETER_DRAWS)];
        let r2 = self.max_range_m * self.max_range_m;
        in_prior(lobs, q, r2) && ln_posterior_at(models, lobs, q) >= self.ln_density_threshold
    }

    /// The distance from `q` (local metres) to the region's outline, m (0 when the outline
    /// is empty).
    #[must_use]
    pub fn distance_to_outline_m(&self, q: Point) -> f64 {
        let mut best = f64::INFINITY;
        for ring in &self.polygons {
            let m = ring.len();
            for t in 0..m {
                let (a, b) = (ring[t], ring[(t + 1) % m]);
                let (ax, ay, bx, by) = (a[0], a[1], b[0], b[1]);
                let (dx, dy) = (bx - ax, by - ay);
                let len2 = dx * dx + dy * dy;
                let u = if len2 > 0.0 {
                    (((q.x - ax) * dx + (q.y - ay) * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let (px, py) = (ax + u * dx - q.x, ay + u * dy - q.y);
                best = best.min((px * px + py * py).sqrt());
            }
        }
        if best.is_finite() {
            best
        } else {
            0.0
        }
    }
}

/// The posterior mass (under `models`, [`ln_posterior_at`]) of the positions denser than
/// `q`: the smallest level whose HPD region holds `q` (it is in the region at level p when
/// this is at most p). One grid of `options.grid` cells per side over the prior's box
/// (bounded work; cells as dense as `q` count half).
pub fn posterior_mass_above(
    models: &[ErrorModel],
    lobs: &[Lob],
    options: &CredibleOptions,
    q: Point,
) -> Result<f64, CredibleError> {
    let models = &models[..models.len().min(MAX_PARAMETER_DRAWS)];
    if lobs.is_empty() || models.is_empty() {
        return Err(CredibleError::NoLobs);
    }
    let r = options.prior.max_range_m;
    let r2 = r * r;
    let Some((lo, side)) = prior_box(lobs, r) else {
        return Err(CredibleError::EmptyPrior { max_range_m: r });
    };
    let grid = lay(models, lobs, r2, lo, side, options.grid.max(8));
    let max = grid.ln.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return Err(CredibleError::NonFinite);
    }
    let at = if in_prior(lobs, q, r2) {
        ln_posterior_at(models, lobs, q)
    } else {
        f64::NEG_INFINITY
    };
    let (mut above, mut total) = (0.0, 0.0);
    for l in &grid.ln {
        let m = (l - max).exp();
        total += m;
        if *l > at {
            above += m;
        } else if *l == at {
            above += 0.5 * m;
        }
    }
    if !(total > 0.0) {
        return Err(CredibleError::NonFinite);
    }
    Ok(above / total)
}

/// The prior's bounding box (the intersection of the sensors' disc boxes, squared): its low
/// corner and side, or `None` when the discs' boxes do not overlap.
fn prior_box(lobs: &[Lob], r: f64) -> Option<(Point, f64)> {
    let (mut lo, mut hi) = (
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        Point::new(f64::INFINITY, f64::INFINITY),
    );
    for l in lobs {
        lo = Point::new(lo.x.max(l.position.x - r), lo.y.max(l.position.y - r));
        hi = Point::new(hi.x.min(l.position.x + r), hi.y.min(l.position.y + r));
    }
    if !(hi.x > lo.x && hi.y > lo.y) {
        return None;
    }
    let side = (hi.x - lo.x).max(hi.y - lo.y);
    let centre = (lo + hi) * 0.5;
    Some((centre - Point::new(side, side) * 0.5, side))
}

/// The outline of a set of grid cells: rings of boundary edges, each cell counter-clockwise.
fn outline(grid: &Grid, set: &std::collections::HashSet<usize>) -> Vec<Vec<[f64; 2]>> {
    let n = grid.n as i64;
    let has = |i: i64, j: i64| {
        i >= 0 && j >= 0 && i < n && j < n && set.contains(&((j * n + i) as usize))
    };
    // Directed edges between lattice vertices (i, j), the region on the left.
    let mut next: HashMap<(i64, i64), Vec<(i64, i64)>> = HashMap::new();
    let mut cells: Vec<usize> = set.iter().copied().collect();
    cells.sort_unstable();
    for k in cells {
        let (i, j) = ((k % grid.n) as i64, (k / grid.n) as i64);
        if !has(i, j - 1) {
            next.entry((i, j)).or_default().push((i + 1, j));
        }
        if !has(i + 1, j) {
            next.entry((i + 1, j)).or_default().push((i + 1, j + 1));
        }
        if !has(i, j + 1) {
            next.entry((i + 1, j + 1)).or_default().push((i, j + 1));
        }
        if !has(i - 1, j) {
            next.entry((i, j + 1)).or_default().push((i, j));
        }
    }
    let mut starts: Vec<(i64, i64)> = next.keys().copied().collect();
    starts.sort_unstable();
    let mut rings = Vec::new();
    for s in starts {
        while next.get(&s).is_some_and(|v| !v.is_empty()) {
            let mut ring = vec![s];
            let mut at = s;
            let mut came = (0, 0);
            while let Some(outs) = next.get_mut(&at).filter(|o| !o.is_empty()) {
                // At a vertex where two cells touch by a corner, turn left (keep cells apart).
                let pick = if outs.len() > 1 {
                    let left = (-came.1, came.0);
                    outs.iter()
                        .position(|o| (o.0 - at.0, o.1 - at.1) == left)
                        .unwrap_or(0)
                } else {
                    0
                };
                let to = outs.swap_remove(pick);
                came = (to.0 - at.0, to.1 - at.1);
                at = to;
                if at == s {
                    break;
                }
                ring.push(at);
            }
            // Drop the vertices in the middle of a straight run.
            let m = ring.len();
            let simplified: Vec<[f64; 2]> = (0..m)
                .filter(|&t| {
                    let (a, b, c) = (ring[(t + m - 1) % m], ring[t], ring[(t + 1) % m]);
                    (b.0 - a.0) * (c.1 - b.1) - (b.1 - a.1) * (c.0 - b.0) != 0
                })
                .map(|t| {
                    let (i, j) = ring[t];
                    [
                        grid.x0 + i as f64 * grid.cell,
                        grid.y0 + j as f64 * grid.cell,
                    ]
                })
                .collect();
            if simplified.len() >= 3 {
                rings.push(simplified);
            }
        }
    }
    rings
}

#[cfg(test)]
mod tests {
    use super::*;
    use lob_core::angle::{Angle, HalfWidth};

    #[test]
    fn holes_go_to_the_ring_that_holds_them() {
        let square =
            |x0: f64, y0: f64, s: f64| vec![[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]];
        let mut hole = square(2.0, 2.0, 1.0);
        hole.reverse();
        let far = square(20.0, 0.0, 2.0);
        let c = CredibleRegion {
            level: 0.95,
            guarantee: GUARANTEE.to_string(),
            area_m2: 32.0,
            mode: [0.0, 0.0],
            mean: [0.0, 0.0],
            polygons: vec![far.clone(), square(0.0, 0.0, 6.0), hole.clone()],
            polygons_latlon: Vec::new(),
            cell_m: 1.0,
            cells: 39,
            ln_density_threshold: 0.0,
            max_range_m: 100.0,
        };
        let o = c.outline_polygons();
        assert_eq!(o.len(), 2);
        assert!(o[0].holes.is_empty() && o[0].exterior == far);
        assert_eq!(o[1].holes, vec![hole]);
    }

    fn lobs_toward(truth: Point, sensors: &[(f64, f64)], errors_deg: &[f64]) -> Vec<Lob> {
        let eps = HalfWidth::from_deg(30.0).unwrap();
        sensors
            .iter()
            .zip(errors_deg)
            .map(|(&(x, y), e)| {
                let s = Point::new(x, y);
                // An azimuth error e turns the math bearing by −e.
                let b = Angle::of_vector(truth.x - s.x, truth.y - s.y).rad() - e.to_radians();
                Lob::new(s, Angle::from_rad(b), eps).unwrap()
            })
            .collect()
    }

    fn shoelace(ring: &[[f64; 2]]) -> f64 {
        let m = ring.len();
        (0..m)
            .map(|t| {
                let (a, b) = (ring[t], ring[(t + 1) % m]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            / 2.0
    }

    #[test]
    fn region_holds_the_truth_its_outline_matches_its_area() {
        let model = ErrorModel::wrapped_normal_uniform(0.0, 10.0, 0.1).unwrap();
        let truth = Point::new(0.0, 0.0);
        let lobs = lobs_toward(
            truth,
            &[(-400.0, -300.0), (500.0, -200.0), (100.0, 450.0)],
            &[3.0, -5.0, 2.0],
        );
        let o = CredibleOptions {
            level: 0.95,
            prior: Prior {
                max_range_m: 1500.0,
            },
            grid: 64,
        };
        let c = credible_region(&model, &lobs, &o).unwrap();
        assert!(c.contains(&model, &lobs, truth));
        assert!(!c.contains(&model, &lobs, Point::new(5000.0, 0.0)));
        assert!(c.cells >= MIN_REGION_CELLS || c.cell_m < 20.0, "{c:?}");
        let area: f64 = c.polygons.iter().map(|r| shoelace(r)).sum();
        assert!(
            (area - c.area_m2).abs() < 1e-6 * c.area_m2,
            "{area} {}",
            c.area_m2
        );
        let outline = c.outline_polygons();
        assert!(!outline.is_empty());
        let nested: f64 = outline
            .iter()
            .map(|p| shoelace(&p.exterior) + p.holes.iter().map(|h| shoelace(h)).sum::<f64>())
            .sum();
        assert!((nested - c.area_m2).abs() < 1e-6 * c.area_m2);
        // A higher level is a larger region.
        let c99 = credible_region(&model, &lobs, &CredibleOptions { level: 0.99, ..o }).unwrap();
        assert!(c99.area_m2 > c.area_m2);
        assert!(matches!(
            credible_region(&model, &lobs, &CredibleOptions { level: 1.0, ..o }),
            Err(CredibleError::Level(_))
        ));
        // Parameter draws: equal draws are the model itself; spread draws widen the region.
        let same = predictive_credible_region(&[model, model], &lobs, &o).unwrap();
        assert_eq!(same.cells, c.cells);
        assert!((same.area_m2 - c.area_m2).abs() < 1e-9 * c.area_m2);
        let wide = ErrorModel::wrapped_normal_uniform(0.0, 20.0, 0.1).unwrap();
        let spread = predictive_credible_region(&[model, wide], &lobs, &o).unwrap();
        assert!(
            spread.area_m2 > c.area_m2,
            "{} {}",
            spread.area_m2,
            c.area_m2
        );
        assert!(spread.contains_predictive(&[model, wide], &lobs, truth));
        // The mass denser than a point: small at the truth, all of it far away.
        let at_truth = posterior_mass_above(&[model], &lobs, &o, truth).unwrap();
        assert!(at_truth < 0.95, "{at_truth}");
        let far_mass = posterior_mass_above(&[model], &lobs, &o, Point::new(1200.0, 0.0)).unwrap();
        assert!(far_mass > 0.95 && far_mass <= 1.0, "{far_mass}");
        assert!(c.distance_to_outline_m(Point::new(5000.0, 0.0)) > 4000.0);
        let far = CredibleOptions {
            prior: Prior { max_range_m: 100.0 },
            ..o
        };
        assert!(matches!(
            credible_region(&model, &lobs, &far),
            Err(CredibleError::EmptyPrior { .. })
        ));
    }
}
