//! Jittered (stratified) sampling on a regular grid.

use super::{ONE_MINUS_EPSILON, Sampler, SamplerError, SamplerKind};
use crate::hash::{splitmix, unit_f64};
use crate::stream::StreamKey;

/// One uniformly jittered point in each cell of an `m × … × m` grid: `n = m^d` points.
///
/// Point `i` lies in the cell whose base-`m` digits are those of `i` (the last dimension varies
/// fastest), at `xⱼ = (cⱼ + uᵢⱼ)/m` with `uᵢⱼ` uniform on `[0, 1)`.
///
/// # Counts that are not `m^d`
/// A jittered grid exists only for `n = m^d`. Any other `n` is refused with
/// [`SamplerError::NotAGridCount`], which names the nearest valid counts; the sampler never drops
/// or duplicates strata silently.
///
/// # Convergence
/// For smooth `f`, `Var F̂ = O(n^-1-2/d)`: RMSE `O(n^-1/2-1/d)`. For `f` with a discontinuity
/// along a smooth surface, `O(n^-1/2-1/(2d))`.
///
/// # Example
/// ```
/// use mcint::sampler::{Sampler, Stratified};
///
/// assert!(Stratified::new(2, 1000, 1).is_err()); // not a square
/// let s = Stratified::new(2, 1024, 1).unwrap(); // 32 × 32
/// let mut p = [0.0; 2];
/// s.point(33, &mut p); // cell (1, 1)
/// assert_eq!(((p[0] * 32.0) as u32, (p[1] * 32.0) as u32), (1, 1));
/// ```
#[derive(Clone, Debug)]
pub struct Stratified {
    dim: usize,
    n: u64,
    /// Cells per axis.
    m: u64,
    key: u64,
}

impl Stratified {
    /// A jittered grid of `n = m^dim` points from `seed`.
    ///
    /// # Errors
    /// [`SamplerError::NotAGridCount`] when `n` is not a `dim`-th power, and the shared checks.
    pub fn new(dim: usize, n: u64, seed: u64) -> Result<Self, SamplerError> {
        SamplerKind::Stratified.check_size(dim, n)?;
        Ok(Stratified {
            dim,
            n,
            m: integer_root(n, dim),
            key: StreamKey::new(seed).child(1).get(),
        })
    }

    /// The largest valid design size not above `n`: `⌊n^(1/d)⌋^d` (at least 1).
    pub fn grid_count_at_most(n: u64, dim: usize) -> u64 {
        checked_pow(integer_root(n.max(1), dim.max(1)), dim.max(1)).unwrap_or(1)
    }

    /// The smallest valid design size not below `n`: `⌈n^(1/d)⌉^d`, or `None` past `u64`.
    pub fn grid_count_at_least(n: u64, dim: usize) -> Option<u64> {
        let below = Self::grid_count_at_most(n, dim);
        if below >= n {
            return Some(below);
        }
        let m = integer_root(n.max(1), dim.max(1));
        m.checked_add(1)
            .and_then(|next| checked_pow(next, dim.max(1)))
    }

    /// Cells per axis, `m = n^(1/d)`.
    pub fn cells_per_axis(&self) -> u64 {
        self.m
    }
}

/// Whether `n` (`≥ 1`) is `m^d` for a whole `m`, the grid of `d` (`≥ 1`) dimensions having
/// `m` cells per axis.
pub(super) fn check_grid(n: u64, dim: usize) -> Result<(), SamplerError> {
    let m = integer_root(n, dim);
    if checked_pow(m, dim) != Some(n) {
        return Err(SamplerError::NotAGridCount {
            samples: n,
            dim,
            below: checked_pow(m, dim),
            above: m.checked_add(1).and_then(|next| checked_pow(next, dim)),
        });
    }
    Ok(())
}

/// `m^d`, or `None` on overflow.
fn checked_pow(m: u64, d: usize) -> Option<u64> {
    u32::try_from(d).ok().and_then(|d| m.checked_pow(d))
}

/// The largest `m` with `m^d ≤ n` (`n ≥ 1`, `d ≥ 1`).
fn integer_root(n: u64, d: usize) -> u64 {
    let mut m = (n as f64).powf(1.0 / d as f64).round() as u64;
    while m > 1 && checked_pow(m, d).is_none_or(|p| p > n) {
        m -= 1;
    }
    while m
        .checked_add(1)
        .and_then(|next| checked_pow(next, d))
        .is_some_and(|p| p <= n)
    {
        m += 1;
    }
    m.max(1)
}

impl Sampler for Stratified {
    fn dim(&self) -> usize {
        self.dim
    }

    fn num_points(&self) -> u64 {
        self.n
    }

    fn point(&self, index: u64, out: &mut [f64]) {
        debug_assert!(index < self.n && out.len() == self.dim);
        let m = self.m as f64;
        let base = index * self.dim as u64;
        let mut cell = index;
        for (j, x) in out.iter_mut().enumerate().rev() {
            let c = cell % self.m;
            cell /= self.m;
            let u = unit_f64(splitmix(self.key, base + j as u64));
            *x = ((c as f64 + u) / m).min(ONE_MINUS_EPSILON);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_roots_are_exact() {
        assert_eq!(integer_root(1 << 20, 2), 1024);
        assert_eq!(integer_root((1 << 20) - 1, 2), 1023);
        assert_eq!(integer_root(u64::MAX, 1), u64::MAX);
        assert_eq!(integer_root(u64::MAX, 2), u32::MAX as u64);
        assert_eq!(integer_root(7, 64), 1);
    }

    #[test]
    fn wrong_counts_name_their_neighbours() {
        let e = Stratified::new(2, 1000, 0).unwrap_err();
        assert_eq!(
            e,
            SamplerError::NotAGridCount {
                samples: 1000,
                dim: 2,
                below: Some(961),
                above: Some(1024)
            }
        );
        assert!(e.to_string().contains("961 and 1024"));
    }
}
