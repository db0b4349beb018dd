//! The test functions of [`functions`](super::functions) a block of points at a time, with the
//! bits of their one-point form.
//!
//! A block arrives row-major (`m × d`, a point per row). It is copied into a column-major
//! buffer (the estimator's scratch space, 34 KiB at most), a chunk of points at a time, so that every loop below runs down a
//! column: the same operation on consecutive points, which the compiler vectorizes (4 lanes
//! with AVX2). Each point still sees its own operations in the one-point order — the sums and
//! products over the axes run from axis 0 up and start from the first term, as `Iterator::sum`
//! and `product` do — so every value has the bits of [`TestFunction::eval`]. The library calls
//! (`exp`, `cos`, `powi` with a variable exponent) stay one per point: a vectorized `exp` would
//! change the last bits. What vectorizes is the arithmetic around them, and Keister's normal
//! quantile ([`normal_quantiles`]: its centre has no library call).

use super::functions::{Family, RIDGE_PEAKS, TestFunction, ridge_offset};
use crate::estimate::{BadPoint, BadSample, PointEstimator};
use crate::warp::normal_quantiles;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Doubles of columns at most: a chunk of `CHUNK_VALUES / d` points (at most [`MAX_CHUNK`]).
const CHUNK_VALUES: usize = 4096;
/// Points per chunk at most: the block size every engine uses.
const MAX_CHUNK: usize = crate::estimate::BLOCK;

/// A test function is a point estimator on the unit cube, `g(u) = f(u)`, whose blocks are
/// evaluated a column at a time (this module's kernels): the same bits as
/// [`TestFunction::eval`] point by point (and as `FnIntegrand::new(d, |x| f.eval(x))`), a
/// non-finite value a bad point.
impl PointEstimator for TestFunction {
    fn dim(&self) -> usize {
        TestFunction::dim(self)
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        scratch_len(TestFunction::dim(self))
    }

    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let v = TestFunction::eval(self, u);
        if !v.is_finite() {
            scratch.copy_from_slice(u);
            return Err(BadSample::NonFinite(v));
        }
        out[0] = v;
        Ok(())
    }

    fn eval_block(
        &self,
        points: &[f64],
        scratch: &mut [f64],
        values: &mut [f64],
    ) -> Result<(), BadPoint> {
        eval_rows(self, points, scratch, values);
        crate::estimate::first_non_finite(points, TestFunction::dim(self), scratch, values, 1)
    }
}

/// Writes `f` at each row of `points` (`m × d`, row-major) into `values` (`m`), with the bits of
/// [`TestFunction::eval`] at each row, using `scratch` for the columns: chunks of
/// `scratch.len() / (d + 1)` points (at most [`MAX_CHUNK`]); with room for no point, or past
/// [`CHUNK_VALUES`] dimensions, point by point.
pub(super) fn eval_rows(f: &TestFunction, points: &[f64], scratch: &mut [f64], values: &mut [f64]) {
    let d = f.dim();
    let chunk = (scratch.len() / (d + 1)).min(MAX_CHUNK);
    if d > CHUNK_VALUES || chunk == 0 {
        for (x, v) in points.chunks_exact(d).zip(values.iter_mut()) {
            *v = f.eval(x);
        }
        return;
    }
    let (columns, acc) = scratch.split_at_mut(chunk * d);
    for (rows, out) in points.chunks(chunk * d).zip(values.chunks_mut(chunk)) {
        let n = out.len();
        for (j, column) in columns.chunks_exact_mut(n).take(d).enumerate() {
            for (c, x) in column.iter_mut().zip(rows.chunks_exact(d)) {
                *c = x[j];
            }
        }
        let cols = Columns {
            values: &columns[..d * n],
            n,
        };
        chunk_values(f, cols, &mut acc[..n], out);
    }
}

/// The scratch [`eval_rows`] uses for blocks of [`MAX_CHUNK`] points in `d` dimensions: the
/// columns and a sum per point (and at least the `d` doubles a bad point is left in).
pub(super) fn scratch_len(d: usize) -> usize {
    if d > CHUNK_VALUES {
        d
    } else {
        (CHUNK_VALUES / d).min(MAX_CHUNK) * (d + 1)
    }
}

/// A chunk of `n` points, column-major: axis `j` of point `p` at `values[j * n + p]`.
#[derive(Clone, Copy)]
struct Columns<'a> {
    values: &'a [f64],
    n: usize,
}

impl<'a> Columns<'a> {
    /// Axis `j` of every point.
    fn axis(self, j: usize) -> &'a [f64] {
        &self.values[j * self.n..(j + 1) * self.n]
    }
}

/// `f` at the `n` points of `cols` into `out`, with `acc` (`n` doubles) as working space.
fn chunk_values(f: &TestFunction, cols: Columns<'_>, acc: &mut [f64], out: &mut [f64]) {
    let (a, u) = (f.a(), f.u());
    match f.family() {
        Family::Oscillatory => {
            sum_terms(cols, acc, |j| a[j], |a, x| x * a);
            let phase = 2.0 * PI * u[0];
            for (v, &s) in out.iter_mut().zip(acc.iter()) {
                *v = (phase + s).cos();
            }
        }
        Family::ProductPeak => {
            for (j, column) in (0..a.len()).map(|j| (j, cols.axis(j))) {
                let (c, uj) = (a[j].powi(-2), u[j]);
                let term = |x: f64| 1.0 / (c + (x - uj) * (x - uj));
                if j == 0 {
                    for (v, &x) in out.iter_mut().zip(column) {
                        *v = term(x);
                    }
                } else {
                    for (v, &x) in out.iter_mut().zip(column) {
                        *v *= term(x);
                    }
                }
            }
        }
        Family::CornerPeak => {
            sum_terms(cols, acc, |j| a[j], |a, x| x * a);
            let power = -(a.len() as i32 + 1);
            for (v, &s) in out.iter_mut().zip(acc.iter()) {
                *v = (1.0 + s).powi(power);
            }
        }
        Family::Gaussian => {
            sum_terms(
                cols,
                acc,
                |j| (a[j], u[j]),
                |(a, u), x| a * a * ((x - u) * (x - u)),
            );
            for (v, &s) in out.iter_mut().zip(acc.iter()) {
                *v = (-s).exp();
            }
        }
        Family::Continuous => {
            sum_terms(cols, acc, |j| (a[j], u[j]), |(a, u), x| a * (x - u).abs());
            for (v, &s) in out.iter_mut().zip(acc.iter()) {
                *v = (-s).exp();
            }
        }
        Family::Discontinuous => {
            sum_terms(cols, acc, |j| a[j], |a, x| x * a);
            let second = (a.len() > 1).then(|| cols.axis(1));
            for (p, (v, &s)) in out.iter_mut().zip(acc.iter()).enumerate() {
                let outside = cols.axis(0)[p] > u[0] || second.is_some_and(|x1| x1[p] > u[1]);
                *v = if outside { 0.0 } else { s.exp() };
            }
        }
        Family::Keister => {
            for j in 0..a.len() {
                normal_quantiles(cols.axis(j), out);
                if j == 0 {
                    for (s, &q) in acc.iter_mut().zip(out.iter()) {
                        let y = q * FRAC_1_SQRT_2;
                        *s = y * y;
                    }
                } else {
                    for (s, &q) in acc.iter_mut().zip(out.iter()) {
                        let y = q * FRAC_1_SQRT_2;
                        *s += y * y;
                    }
                }
            }
            let scale = f.scale;
            for (v, &s) in out.iter_mut().zip(acc.iter()) {
                *v = scale * s.sqrt().cos();
            }
        }
        Family::Ridge => {
            let norm: f64 = a.iter().map(|a| a / PI.sqrt()).product();
            for peak in 0..RIDGE_PEAKS {
                let t = ridge_offset(peak);
                sum_terms(
                    cols,
                    acc,
                    |j| (a[j], u[j]),
                    |(a, u), x| {
                        let z = a * (x - u - t);
                        z * z
                    },
                );
                if peak == 0 {
                    for (v, &r2) in out.iter_mut().zip(acc.iter()) {
                        *v = (-r2).exp();
                    }
                } else {
                    for (v, &r2) in out.iter_mut().zip(acc.iter()) {
                        *v += (-r2).exp();
                    }
                }
            }
            for v in out.iter_mut() {
                *v = norm * *v / RIDGE_PEAKS as f64;
            }
        }
    }
}

/// `acc[p] = Σⱼ term(coef(j), xⱼ)` for every point `p` of `cols`, axis 0 first, the sum
/// starting from the first term (as `Iterator::sum` does: `−0 + t = t`), one column at a time
/// with the axis's coefficients taken out of the loop.
#[inline(always)]
fn sum_terms<C: Copy>(
    cols: Columns<'_>,
    acc: &mut [f64],
    coef: impl Fn(usize) -> C,
    term: impl Fn(C, f64) -> f64,
) {
    let d = cols.values.len() / cols.n.max(1);
    for (j, column) in cols.values.chunks_exact(cols.n.max(1)).take(d).enumerate() {
        let c = coef(j);
        if j == 0 {
            for (s, &x) in acc.iter_mut().zip(column) {
                *s = term(c, x);
            }
        } else {
            for (s, &x) in acc.iter_mut().zip(column) {
                *s += term(c, x);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::{Sampler, SamplerKind};

    /// Every family, in dimensions 1 to 9 and one past the chunk buffer, at scrambled Sobol
    /// points with the cube's corners and edges mixed in (Keister's tails, the discontinuity's
    /// edges), in blocks of lengths that leave every remainder of the vector loops: the block
    /// form has the one-point form's bits at every point.
    #[test]
    fn blocks_have_the_bits_of_one_point() {
        for family in Family::ALL {
            let past = (family == Family::Gaussian).then_some(CHUNK_VALUES + 1);
            for dim in (1..=9).chain(past) {
                let (a, u): (Vec<f64>, Vec<f64>) = (0..dim)
                    .map(|j| {
                        let a = family.default_a() * (1.0 + 0.1 * j as f64);
                        let a = if family == Family::Oscillatory && j % 2 == 1 {
                            -a
                        } else {
                            a
                        };
                        (a, 0.3 + 0.05 * (j % 8) as f64)
                    })
                    .unzip();
                let f = TestFunction::new(family, dim, &a, &u).unwrap();
                let n = if dim > CHUNK_VALUES { 3 } else { 300 };
                let sobol = SamplerKind::Sobol.build(dim, n as u64, 5).unwrap();
                let mut points = vec![0.0; n * dim];
                sobol.fill(0, &mut points);
                for (k, x) in points.iter_mut().enumerate().filter(|(k, _)| k % 7 == 0) {
                    *x = [0.0, 1e-300, 0.5, 1.0 - 1e-16, 0.075, 0.925][k % 6];
                }
                for len in [1, 5, 17, n].into_iter().filter(|&len| len <= n) {
                    let block = &points[..len * dim];
                    let mut values = vec![f64::NAN; len];
                    let mut scratch = vec![0.0; scratch_len(dim)];
                    eval_rows(&f, block, &mut scratch, &mut values);
                    for (x, v) in block.chunks_exact(dim).zip(&values) {
                        let one = f.eval(x);
                        assert_eq!(
                            v.to_bits(),
                            one.to_bits(),
                            "{family} d = {dim}: {v} vs {one}"
                        );
                    }
                }
            }
        }
    }
}
