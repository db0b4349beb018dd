//! The VEGAS map: a separable, piecewise-linear change of variables of the unit cube that
//! learns where an integrand lives (Lepage 1978, "A new algorithm for adaptive multidimensional
//! integration", J. Comput. Phys. 27; vegas 6's `AdaptiveMap`).
//!
//! On each axis `d` a grid `0 = x₀ < x₁ < … < x_N = 1` of `N` increments `Δxᵢ = xᵢ₊₁ − xᵢ`
//! maps `y ∈ [0, 1)` (uniform) to
//!
//! ```text
//! x(y) = x_i + Δx_i (yN − i),   i = ⌊yN⌋,     J_d(y) = N Δx_i,
//! ```
//!
//! so equal shares `1/N` of `y` go to every increment, and the map's density in `x` is
//! `p(x) = Π_d 1/J_d`: narrow increments are where points crowd. Then
//! `∫ f dx = ∫ J(y) f(x(y)) dy`, whose variance vanishes when `J f` is constant — the map is
//! an importance-sampling [`Proposal`] with `p ∝ |f|` as its limit for separable `f`.
//!
//! **Training** ([`MapTraining`]) accumulates `(J f)²` per increment per axis; **adaptation**
//! ([`VegasMap::adapt`]) makes the increments' shares of `Σ (J f)²` equal after smoothing and
//! damping, which is the variance-minimizing grid for separable integrands:
//!
//! ```text
//! d̄ᵢ = mean of (J f)² in increment i;   smoothing  dᵢ ← (d̄ᵢ₋₁ + 6d̄ᵢ + d̄ᵢ₊₁)/8  (ends (7, 1)/8),
//! normalized to Σ dᵢ = 1;  damping  dᵢ ← ((1 − dᵢ)/ln(1/dᵢ))^α;
//! new grid: the N points that cut Σ dᵢ into equal parts, dᵢ spread uniformly over increment i.
//! ```
//!
//! `α` sets the speed (vegas 0.5, GSL 1.5): 0 freezes the map, larger values adapt faster but
//! can oscillate. It is bounded by [`MAX_ALPHA`]: the damping of two increments' shares
//! `s₁ > s₂` weighs them `(ln(1/s₂)/ln(1/s₁))^α` to one, which for a large `α` gives nearly all
//! the new increments to the one increment of largest share. Each iteration then shrinks it up
//! to `N`-fold, and within a few iterations the grid is squeezed to rounding width around one
//! point and starves the rest of the cube: the 2-D Genz Gaussian of `mcint integrate` is 15σ
//! off at `α = 8` and gives 2·10⁻¹⁷ ± 10⁻¹⁸ for 0.326 at `α = 10¹⁰`.

use super::error::AdaptiveError;
use crate::estimate::Proposal;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The most increments on one axis: `2^20`.
pub const MAX_INCREMENTS: usize = 1 << 20;

/// The most increments of a map on all its axes together: `2^22`, so that a map, its training
/// sums and its file stay a few hundred MiB at most. It allows the full [`MAX_INCREMENTS`] on
/// 4 axes, vegas's default 1000 per axis up to 4194 dimensions, and 64 per axis in 65536.
/// [`Vegas`](super::Vegas) fits its increments per axis under it.
pub const MAX_MAP_INCREMENTS: usize = 1 << 22;

/// The largest map file [`VegasMap::read`] accepts: 64 bytes per increment of the largest map
/// ([`MAX_MAP_INCREMENTS`]), 256 MiB. A node takes at most 24 bytes in the JSON that
/// [`VegasMap::write`] makes (`2.2250738585072014e-308,`), and each axis at most 10 more
/// (`[0.0,` … `1.0],`) over at least one increment: 34 bytes per increment, so the limit leaves
/// room for pretty-printing and hand editing, while anything larger (`/dev/zero`, a wrong file)
/// is refused after reading no more than this.
pub const MAX_MAP_FILE_BYTES: u64 = 64 * MAX_MAP_INCREMENTS as u64;

/// The largest damping `α` of the map's adaptation: 2, the top of the range vegas documents
/// and GSL recommends ("typically set between one and two"). Above it the damping stops
/// damping: the increment of largest share takes nearly every new increment, and the grid
/// collapses onto one point within a few iterations (see the module docs).
pub const MAX_ALPHA: f64 = 2.0;

/// Checks that the increments of all axes together, `total`, fit [`MAX_MAP_INCREMENTS`].
fn check_total(total: u64) -> Result<(), AdaptiveError> {
    if total > MAX_MAP_INCREMENTS as u64 {
        return Err(AdaptiveError::MapSize {
            increments: total,
            max: MAX_MAP_INCREMENTS,
        });
    }
    Ok(())
}

/// Checks a damping `alpha` against `[0, MAX_ALPHA]`.
pub(crate) fn check_alpha(alpha: f64) -> Result<(), AdaptiveError> {
    if (0.0..=MAX_ALPHA).contains(&alpha) {
        Ok(())
    } else {
        Err(AdaptiveError::Parameter {
            name: "alpha",
            value: alpha,
            expected: "the map's damping must lie in [0, 2] (vegas uses 0.5, GSL 1.5); above 2 the grid collapses onto one point and the estimate is lost",
        })
    }
}

/// A VEGAS map of `[0, 1)^d` (see the module docs). Serializable as `{"grid": [[x₀, …], …]}`,
/// validated when read.
///
/// # Example
/// ```
/// use mcint::adaptive::{MapTraining, VegasMap};
///
/// // Train one axis on f(x) = x²: the increments shrink where f is large.
/// let mut map = VegasMap::uniform(1, 8).unwrap();
/// let mut training = MapTraining::new(&map);
/// let mut x = [0.0];
/// for i in 0..1000 {
///     let y = [(i as f64 + 0.5) / 1000.0];
///     let jac = map.map(&y, &mut x);
///     training.add(&map, &y, (jac * x[0] * x[0]).powi(2));
/// }
/// map.adapt(&training, 1.0);
/// let g = map.grid(0);
/// assert!(g[8] - g[7] < g[1] - g[0]);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MapFile", into = "MapFile")]
pub struct VegasMap {
    /// Per axis, its `N + 1` nodes from 0 to 1.
    grid: Vec<Vec<f64>>,
    /// Every increment of every axis, end to end, as (lower node, width): the hot path's table.
    flat: Vec<[f64; 2]>,
    /// Per axis: where its increments start in `flat`, `N` and `N − 1`.
    axes: Vec<Axis>,
}

/// One axis's place in [`VegasMap::flat`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct Axis {
    start: usize,
    n: f64,
    last: i32,
}

/// The map's file form, checked into a [`VegasMap`] when read.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    grid: Vec<Vec<f64>>,
}

impl TryFrom<MapFile> for VegasMap {
    type Error = AdaptiveError;

    fn try_from(file: MapFile) -> Result<Self, AdaptiveError> {
        VegasMap::from_grid(file.grid)
    }
}

impl From<VegasMap> for MapFile {
    fn from(map: VegasMap) -> Self {
        MapFile { grid: map.grid }
    }
}

impl VegasMap {
    /// The map of a checked grid, with its lookup tables.
    fn build(grid: Vec<Vec<f64>>) -> Self {
        let mut flat = Vec::with_capacity(grid.iter().map(Vec::len).sum());
        let mut axes = Vec::with_capacity(grid.len());
        for nodes in &grid {
            axes.push(Axis {
                start: flat.len(),
                n: (nodes.len() - 1) as f64,
                last: (nodes.len() - 2) as i32,
            });
            flat.extend(nodes.windows(2).map(|w| [w[0], w[1] - w[0]]));
        }
        VegasMap { grid, flat, axes }
    }

    /// Rebuilds the lookup tables after the grid changed.
    fn rebuild(&mut self) {
        *self = VegasMap::build(std::mem::take(&mut self.grid));
    }
}

impl VegasMap {
    /// The identity map of `[0, 1)^dim` with `increments` equal increments per axis.
    ///
    /// # Errors
    /// [`AdaptiveError::Dimension`] for `dim = 0`, [`AdaptiveError::Increments`] for 0 or more
    /// than [`MAX_INCREMENTS`] increments, [`AdaptiveError::MapSize`] for more than
    /// [`MAX_MAP_INCREMENTS`] on all axes together.
    pub fn uniform(dim: usize, increments: usize) -> Result<Self, AdaptiveError> {
        if dim == 0 {
            return Err(AdaptiveError::Dimension);
        }
        if !(1..=MAX_INCREMENTS).contains(&increments) {
            return Err(AdaptiveError::Increments(increments));
        }
        check_total((dim as u64).saturating_mul(increments as u64))?;
        let axis: Vec<f64> = (0..=increments)
            .map(|i| i as f64 / increments as f64)
            .collect();
        Ok(VegasMap::build(vec![axis; dim]))
    }

    /// The identity map with `increments[d]` equal increments on axis `d`.
    ///
    /// # Errors
    /// As for [`uniform`](Self::uniform).
    pub fn uniform_axes(increments: &[usize]) -> Result<Self, AdaptiveError> {
        check_total(increments.iter().map(|&n| n as u64).sum())?;
        let mut grid = Vec::with_capacity(increments.len());
        for &n in increments {
            grid.push(Self::uniform(1, n)?.grid.remove(0));
        }
        if grid.is_empty() {
            return Err(AdaptiveError::Dimension);
        }
        Ok(VegasMap::build(grid))
    }

    /// A map from its grid: per axis the nodes `0 = x₀ < x₁ < … < x_N = 1`.
    ///
    /// # Errors
    /// [`AdaptiveError::Dimension`] for no axes, [`AdaptiveError::Increments`] for an axis with
    /// fewer than 2 or more than `MAX_INCREMENTS + 1` nodes, [`AdaptiveError::MapSize`] for
    /// more than [`MAX_MAP_INCREMENTS`] increments on all axes together,
    /// [`AdaptiveError::BadGrid`] for nodes that are not finite and strictly increasing from 0
    /// to 1.
    pub fn from_grid(grid: Vec<Vec<f64>>) -> Result<Self, AdaptiveError> {
        if grid.is_empty() {
            return Err(AdaptiveError::Dimension);
        }
        check_total(
            grid.iter()
                .map(|nodes| nodes.len().saturating_sub(1) as u64)
                .sum(),
        )?;
        for (axis, nodes) in grid.iter().enumerate() {
            if !(2..=MAX_INCREMENTS + 1).contains(&nodes.len()) {
                return Err(AdaptiveError::Increments(nodes.len().saturating_sub(1)));
            }
            let increasing = nodes.windows(2).all(|w| w[0] < w[1]);
            if !increasing || nodes[0] != 0.0 || nodes[nodes.len() - 1] != 1.0 {
                return Err(AdaptiveError::BadGrid { axis });
            }
        }
        Ok(VegasMap::build(grid))
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.grid.len()
    }

    /// The nodes of axis `d`.
    pub fn grid(&self, d: usize) -> &[f64] {
        &self.grid[d]
    }

    /// The increments of axis `d`.
    pub fn increments(&self, d: usize) -> usize {
        self.grid[d].len() - 1
    }

    /// Writes `x(y)` into `x` and returns the Jacobian `J(y) = Π_d N_d Δx_{i_d}`.
    #[inline]
    pub fn map(&self, y: &[f64], x: &mut [f64]) -> f64 {
        let mut jac = 1.0;
        for ((axis, &y), x) in self.axes.iter().zip(y).zip(x.iter_mut()) {
            let (i, lo, width) = self.locate(axis, y);
            *x = lo + width * (y * axis.n - i as f64);
            jac *= width * axis.n;
        }
        jac
    }

    /// [`map`](Self::map) that also writes the increment each coordinate fell in into `cells`,
    /// for [`MapTraining::add_cells`].
    #[inline]
    pub fn map_cells(&self, y: &[f64], x: &mut [f64], cells: &mut [u32]) -> f64 {
        // Slices of one length, indexed: no bounds checks in the loop.
        let d = self.axes.len();
        let (axes, y, x, cells) = (&self.axes[..d], &y[..d], &mut x[..d], &mut cells[..d]);
        let mut jac = 1.0;
        for k in 0..d {
            let (i, lo, width) = self.locate(&axes[k], y[k]);
            x[k] = lo + width * (y[k] * axes[k].n - i as f64);
            jac *= width * axes[k].n;
            cells[k] = i as u32;
        }
        jac
    }

    /// The increment `i = ⌊yN⌋` of an axis (clamped to `0..N`), its lower node and width.
    #[inline(always)]
    fn locate(&self, axis: &Axis, y: f64) -> (i32, f64, f64) {
        // A signed conversion is one instruction; the clamp catches y = 1 and rounding.
        let i = ((y * axis.n) as i32).max(0).min(axis.last);
        let [lo, width] = self.flat[axis.start + i as usize];
        (i, lo, width)
    }

    /// Adapts the grid to `training` with damping `alpha`, meant to lie in `[0, MAX_ALPHA]`
    /// (see the module docs: [`Vegas`](super::Vegas) and [`adapt_to_samples`](Self::adapt_to_samples)
    /// refuse anything else; here a larger value collapses the grid as described). An axis whose
    /// data is all zero, or not finite (squares beyond `f64::MAX`), is left as it is, as is every
    /// axis for `alpha = 0`. Returns the axes left unchanged for lack of usable data.
    ///
    /// `training` must come from this map (same increments).
    pub fn adapt(&mut self, training: &MapTraining, alpha: f64) -> Vec<usize> {
        let mut unchanged = Vec::new();
        if alpha == 0.0 {
            return unchanged;
        }
        // Axes adapt independently: in parallel, each with its own arithmetic, the same bits.
        let kept: Vec<bool> = self
            .grid
            .par_iter_mut()
            .enumerate()
            .map(|(d, nodes)| {
                let n = nodes.len() - 1;
                let (sums, counts) = training.axis(d);
                let mut weights: Vec<f64> = sums
                    .iter()
                    .zip(counts)
                    .map(|(&s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
                    .collect();
                if n < 2 || !smooth_and_damp(&mut weights, alpha) {
                    return false;
                }
                *nodes = regrid(nodes, &weights, n);
                true
            })
            .collect();
        unchanged.extend((0..kept.len()).filter(|&d| !kept[d]));
        self.rebuild();
        unchanged
    }

    /// The same map with `increments` increments per axis, each axis's density kept (its
    /// nodes are where the old piecewise-uniform density cuts equal shares).
    ///
    /// # Errors
    /// [`AdaptiveError::Increments`] for 0 or more than [`MAX_INCREMENTS`],
    /// [`AdaptiveError::MapSize`] for more than [`MAX_MAP_INCREMENTS`] on all axes together.
    pub fn with_increments(&self, increments: usize) -> Result<Self, AdaptiveError> {
        if !(1..=MAX_INCREMENTS).contains(&increments) {
            return Err(AdaptiveError::Increments(increments));
        }
        check_total((self.dim() as u64).saturating_mul(increments as u64))?;
        let grid = self
            .grid
            .iter()
            .map(|nodes| regrid(nodes, &vec![1.0; nodes.len() - 1], increments))
            .collect();
        Ok(VegasMap::build(grid))
    }

    /// Trains the map on samples `xs` (points of `[0, 1)^d`, row-major) with values `fs`
    /// and adapts it `iterations` times (vegas's `adapt_to_samples`): preconditioning from
    /// points a user already has, before any integration.
    ///
    /// # Errors
    /// [`AdaptiveError::SampleLength`] when `xs` is not `d` coordinates per value of `fs` or a
    /// coordinate lies outside `[0, 1]`, [`AdaptiveError::NonFinite`] for a non-finite value,
    /// [`AdaptiveError::Parameter`] for `alpha` outside `[0, MAX_ALPHA]`.
    pub fn adapt_to_samples(
        &mut self,
        xs: &[f64],
        fs: &[f64],
        alpha: f64,
        iterations: u32,
    ) -> Result<(), AdaptiveError> {
        check_alpha(alpha)?;
        let d = self.dim();
        if xs.len() != d * fs.len() || xs.iter().any(|x| !(0.0..=1.0).contains(x)) {
            return Err(AdaptiveError::SampleLength {
                points: xs.len(),
                values: fs.len(),
                dim: d,
            });
        }
        if let Some(i) = fs.iter().position(|f| !f.is_finite()) {
            return Err(AdaptiveError::NonFinite {
                point: xs[i * d..(i + 1) * d].to_vec(),
                value: fs[i],
            });
        }
        let mut y = vec![0.0; d];
        let mut scratch = vec![0.0; d];
        for _ in 0..iterations {
            let mut training = MapTraining::new(self);
            for (x, &f) in xs.chunks_exact(d).zip(fs) {
                for (k, (y, &x)) in y.iter_mut().zip(x).enumerate() {
                    *y = self.inverse(k, x);
                }
                let jac = self.map(&y, &mut scratch);
                training.add(self, &y, (jac * f).powi(2));
            }
            self.adapt(&training, alpha);
        }
        Ok(())
    }

    /// Writes the map as JSON (`{"grid": [[…], …]}`), atomically.
    ///
    /// # Errors
    /// [`AdaptiveError::Write`] when the file cannot be written.
    pub fn write(&self, path: &Path) -> Result<(), AdaptiveError> {
        let text = serde_json::to_string(self).expect("a map serializes");
        crate::io::write_atomic(path, |w| w.write_all(text.as_bytes()))?;
        Ok(())
    }

    /// Reads a map written by [`write`](Self::write), checking it. Files above
    /// [`MAX_MAP_FILE_BYTES`] are refused once that much is read (a device such as `/dev/zero`
    /// included), before any parsing.
    ///
    /// # Errors
    /// [`AdaptiveError::MapInput`] when the file cannot be read or is too large,
    /// [`AdaptiveError::MapFile`] when it is not a valid map.
    pub fn read(path: &Path) -> Result<Self, AdaptiveError> {
        let text = crate::io::read_input_text(path, MAX_MAP_FILE_BYTES)?;
        serde_json::from_str(&text).map_err(|e| AdaptiveError::MapFile {
            path: path.to_owned(),
            reason: e.to_string(),
        })
    }

    /// `y` with `x(y) = x` on axis `d`.
    fn inverse(&self, d: usize, x: f64) -> f64 {
        let nodes = &self.grid[d];
        let n = nodes.len() - 1;
        let i = nodes.partition_point(|&g| g <= x).clamp(1, n) - 1;
        (i as f64 + (x - nodes[i]) / (nodes[i + 1] - nodes[i])) / n as f64
    }
}

/// Smooths, normalizes and damps the mean training data of one axis in place; `false` when
/// there is nothing usable (all zero, or not finite).
fn smooth_and_damp(w: &mut [f64], alpha: f64) -> bool {
    let n = w.len();
    let mut prev = w[0];
    let first = (7.0 * w[0] + w[1]) / 8.0;
    let last = (7.0 * w[n - 1] + w[n - 2]) / 8.0;
    for i in 1..n - 1 {
        let here = w[i];
        w[i] = (prev + 6.0 * here + w[i + 1]) / 8.0;
        prev = here;
    }
    w[0] = first;
    w[n - 1] = last;
    let sum: f64 = w.iter().sum();
    if !(sum > 0.0 && sum.is_finite()) {
        return false;
    }
    for v in w.iter_mut() {
        let share = *v / sum;
        // ((1 − s)/ln(1/s))^α → 0 as s → 0; s = 1 (all data in one increment) stays 1.
        *v = if share <= 0.0 {
            0.0
        } else if share < 1.0 - 1e-8 {
            ((share - 1.0) / share.ln()).powf(alpha)
        } else {
            1.0
        };
    }
    true
}

/// The `new` nodes that cut the piecewise-uniform weights `w` over the increments of `nodes`
/// into equal shares.
fn regrid(nodes: &[f64], w: &[f64], new: usize) -> Vec<f64> {
    let total: f64 = w.iter().sum();
    let share = total / new as f64;
    let mut out = Vec::with_capacity(new + 1);
    out.push(0.0);
    let mut j = 0; // the old increment being consumed
    let mut left = w[0]; // weight of increment j not yet assigned
    for _ in 1..new {
        let mut need = share;
        while need > left && j + 1 < w.len() {
            need -= left;
            j += 1;
            left = w[j];
        }
        left -= need;
        let fraction = if w[j] > 0.0 {
            (1.0 - left / w[j]).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let x = nodes[j] + fraction * (nodes[j + 1] - nodes[j]);
        // Rounding can leave a node on its neighbour: keep the grid strictly increasing.
        let prev = *out.last().expect("starts with 0");
        out.push(if x > prev { x } else { next_up(prev) });
    }
    out.push(1.0);
    if out[new - 1] >= 1.0 {
        // Only under extreme rounding (nodes pushed up to 1): fall back to a uniform grid.
        return (0..=new).map(|i| i as f64 / new as f64).collect();
    }
    out
}

/// The next double above `x ≥ 0`.
fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// What one pass of training accumulated: per axis per increment, `Σ (J f)²` and the count of
/// points. Separate passes (threads, ranks) merge in a fixed order ([`MapTraining::merged`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MapTraining {
    /// Where each axis starts in `sums`/`counts`.
    offsets: Vec<usize>,
    sums: Vec<f64>,
    counts: Vec<u64>,
}

impl MapTraining {
    /// Nothing yet, for the increments of `map`.
    pub fn new(map: &VegasMap) -> Self {
        let mut offsets = Vec::with_capacity(map.dim() + 1);
        let mut at = 0;
        for d in 0..map.dim() {
            offsets.push(at);
            at += map.increments(d);
        }
        offsets.push(at);
        MapTraining {
            offsets,
            sums: vec![0.0; at],
            counts: vec![0; at],
        }
    }

    /// Adds `value` (vegas: `(J f)²`) for the point `y` of `map`'s `y` space.
    #[inline]
    pub fn add(&mut self, map: &VegasMap, y: &[f64], value: f64) {
        for ((axis, &y), &offset) in map.axes.iter().zip(y).zip(&self.offsets) {
            let (i, _, _) = map.locate(axis, y);
            self.sums[offset + i as usize] += value;
            self.counts[offset + i as usize] += 1;
        }
    }

    /// Adds `value` for a point whose increments [`VegasMap::map_cells`] wrote into `cells`.
    #[inline]
    pub fn add_cells(&mut self, cells: &[u32], value: f64) {
        let d = cells.len();
        for (&offset, &i) in self.offsets[..d].iter().zip(cells) {
            let k = offset + i as usize;
            self.sums[k] += value;
            self.counts[k] += 1;
        }
    }

    /// The sum of `parts` (of one map), element by element in the order given, in parallel
    /// over the elements: the same bits as merging them one after another.
    pub fn merged(parts: &[&MapTraining]) -> Option<MapTraining> {
        let (first, rest) = parts.split_first()?;
        let mut all = (*first).clone();
        all.add_all(rest);
        Some(all)
    }

    /// Adds `parts` (of the same map) to these sums, element by element in the order given, in
    /// parallel over the elements: the same bits as adding them one after another, so that
    /// merging passes in batches gives the bits of merging them all at once.
    pub fn add_all(&mut self, parts: &[&MapTraining]) {
        const SPAN: usize = 1024;
        self.sums
            .par_chunks_mut(SPAN)
            .zip(self.counts.par_chunks_mut(SPAN))
            .enumerate()
            .for_each(|(c, (sums, counts))| {
                let at = c * SPAN;
                for p in parts {
                    for (a, b) in sums.iter_mut().zip(&p.sums[at..]) {
                        *a += b;
                    }
                    for (a, b) in counts.iter_mut().zip(&p.counts[at..]) {
                        *a += b;
                    }
                }
            });
    }

    /// The bytes of the sums and counts of a training of `increments` increments on all axes
    /// of `dim` axes.
    pub(crate) fn bytes(increments: u64, dim: usize) -> u64 {
        crate::memory::times(increments, 16).saturating_add(8 * (dim as u64 + 1))
    }

    /// Clears the accumulators, keeping their storage.
    pub fn clear(&mut self) {
        self.sums.fill(0.0);
        self.counts.fill(0);
    }

    /// Axis `d`'s sums and counts.
    fn axis(&self, d: usize) -> (&[f64], &[u64]) {
        let r = self.offsets[d]..self.offsets[d + 1];
        (&self.sums[r.clone()], &self.counts[r])
    }
}

impl Proposal for VegasMap {
    fn dim(&self) -> usize {
        self.grid.len()
    }

    #[inline]
    fn sample(&self, u: &[f64], x: &mut [f64]) -> f64 {
        1.0 / self.map(u, x)
    }

    fn pdf(&self, x: &[f64]) -> f64 {
        let mut p = 1.0;
        for (nodes, &x) in self.grid.iter().zip(x) {
            if !(0.0..=1.0).contains(&x) {
                return 0.0;
            }
            let n = nodes.len() - 1;
            let i = nodes.partition_point(|&g| g <= x).clamp(1, n) - 1;
            p /= n as f64 * (nodes[i + 1] - nodes[i]);
        }
        p
    }
}
