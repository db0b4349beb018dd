//! The `net` criterion: one base-2 digital net, its error bounded by the tail of its Walsh
//! coefficients (Hickernell and Jiménez Rugama 2016, "Reliable adaptive cubature using digital
//! sequences"; GAIL `cubSobol_g`, QMCPy `CubQMCNetG`).
//!
//! For the first `n = 2^m` points of a digital sequence, the discrete Walsh coefficients
//! `f̃_m(κ)` are the fast Walsh–Hadamard transform of the values in the net's natural order,
//! divided by `n`; `f̃_m(0)` is the sample mean. The coefficients are reordered by a map `κ̃`
//! built from the data, so that `|f̃(κ̃(κ))|` roughly falls with `κ` (the map is refined at the
//! top `r = 4` levels as `m` grows), and the error is bounded by
//!
//! ```text
//! |μ − μ̂_n| ≤ 𝔉(m) S̃_{m−r,m},   S̃_{m−r,m} = Σ_{κ = 2^(m−r−1)}^{2^(m−r)−1} |f̃_m(κ̃(κ))|,
//! 𝔉(m) = 5 · 2^−m   (QMCPy's inflation for r = 4),
//! ```
//!
//! `m` growing from 10 by one (doubling `n`, every earlier value reused, the transform updated
//! by one butterfly level) until the bound fits the tolerance.
//!
//! The guarantee is deterministic: it holds for every integrand in the cone of functions whose
//! Walsh coefficients decay steadily, the cone the inflation `𝔉` defines. It is not a
//! probability statement, and an integrand outside the cone (a spike between the points, a
//! function whose fine-scale coefficients grow) can stop early with an error above the bound.
//! The points are Owen-scrambled by default, which keeps the net property; the proof is for
//! linearly scrambled and digitally shifted nets, and QMCPy applies the rule to nested
//! scrambles as here. The rule keeps every coefficient: `12` bytes per point and output, held
//! within the memory budget (the default budget is the largest power of two that fits 1 GiB).
//!
//! The rule needs only a transform in which the sample mean is coefficient 0 and a map of the
//! rest; the lattice analogue (`CubQMCLatticeG`, the fast Fourier transform of a rank-1 lattice)
//! slots in beside it.

use super::{Context, Criterion, StoppedIntegral, StoppingError};
use crate::estimate::error::IntegrateError;
use crate::estimate::evaluate::{CHUNK, evaluate_natural};
use crate::estimate::integral::{Integral, Unit};
use crate::estimate::mean_var::MeanVar;
use crate::estimate::point_estimator::PointEstimator;
use rayon::prelude::*;

/// The first step's points, `2^10`.
pub(super) const FIRST: u64 = 1 << 10;
/// The levels of the map refined at each step, and the lag of the bound's sum.
const LAG: u32 = 4;
/// Bytes held per point and output: a coefficient and its map entry.
const BYTES_PER_POINT: u64 = 12;
/// The memory the coefficients may hold when no budget is given: the default budget is the
/// largest power of two that fits it (a budget given explicitly is checked against the
/// process's real memory budget instead, [`crate::memory::check`]).
const DEFAULT_MEMORY: u64 = 1 << 30;

/// The default budget, a power of two, whose coefficients fit [`DEFAULT_MEMORY`] for `outputs`
/// outputs.
pub(super) fn budget_limit(outputs: usize) -> u64 {
    let most = DEFAULT_MEMORY / (BYTES_PER_POINT * outputs.max(1) as u64);
    1u64 << most.max(1).ilog2()
}

/// Whether the coefficients of `budget` points and `outputs` outputs fit the memory budget.
pub(super) fn check_budget(budget: u64, outputs: usize) -> Result<(), StoppingError> {
    let bytes = crate::memory::times(budget, BYTES_PER_POINT.saturating_mul(outputs as u64));
    crate::memory::check("the net criterion's coefficients", bytes).map_err(|source| {
        StoppingError::Memory {
            budget,
            outputs,
            source,
        }
    })
}

/// `𝔉(m) = 5 · 2^−m`.
fn inflation(m: u32) -> f64 {
    5.0 * 0.5f64.powi(m as i32)
}

/// Butterflies `(a, b) → ((a + b)/2, (a − b)/2)` between the two halves.
fn butterfly(a: &mut [f64], b: &mut [f64]) {
    for (p, q) in a.iter_mut().zip(b) {
        let (u, v) = (*p, *q);
        *p = 0.5 * (u + v);
        *q = 0.5 * (u - v);
    }
}

/// Points per parallel piece of the transform: below `2^16` points in all the transform runs on
/// one thread, where splitting it would cost more than it saves.
const PIECE: usize = 1 << 16;

/// In-place fast Walsh–Hadamard transform divided by the length (a power of two): a butterfly
/// at every level, the levels below [`PIECE`] within pieces and the ones above across them, in
/// parallel (element-wise: the same bits for any thread count).
fn fwht(x: &mut [f64]) {
    x.par_chunks_mut(PIECE.min(x.len())).for_each(|piece| {
        let mut h = 1;
        while h < piece.len() {
            for block in piece.chunks_exact_mut(2 * h) {
                let (a, b) = block.split_at_mut(h);
                butterfly(a, b);
            }
            h *= 2;
        }
    });
    let mut h = PIECE;
    while h < x.len() {
        x.par_chunks_mut(2 * h).for_each(|block| {
            let (a, b) = block.split_at_mut(h);
            a.par_chunks_mut(PIECE)
                .zip(b.par_chunks_mut(PIECE))
                .for_each(|(a, b)| butterfly(a, b));
        });
        h *= 2;
    }
}

/// One output's Walsh coefficients of the first `2^m` points and their map `κ̃`.
#[derive(Debug)]
struct Walsh {
    m: u32,
    coef: Vec<f64>,
    map: Vec<u32>,
}

impl Walsh {
    /// The coefficients of `values` (natural order, `2^m` of them), the map refined at every
    /// level.
    fn new(mut values: Vec<f64>) -> Self {
        fwht(&mut values);
        let m = values.len().ilog2();
        let mut w = Walsh {
            m,
            map: (0..values.len() as u32).collect(),
            coef: values,
        };
        for l in (1..m).rev() {
            w.refine(l);
        }
        w
    }

    /// Room for the next `2^m` values: the upper half of the coefficients, to be filled with
    /// the values of points `2^m..2^(m+1)` in natural order and then [`double`](Self::double)d.
    fn upper_half(&mut self) -> &mut [f64] {
        let n = self.coef.len();
        self.coef.resize(2 * n, 0.0);
        &mut self.coef[n..]
    }

    /// Doubles the points, the upper half holding the new values: their transform, one
    /// butterfly level joining it to the old one, the map extended and refined at the top
    /// [`LAG`] levels.
    fn double(&mut self) {
        let n = self.coef.len() / 2;
        let (old, new) = self.coef.split_at_mut(n);
        fwht(new);
        old.par_chunks_mut(PIECE)
            .zip(new.par_chunks_mut(PIECE))
            .for_each(|(a, b)| butterfly(a, b));
        self.map.extend_from_within(..);
        for k in &mut self.map[n..] {
            *k += n as u32;
        }
        self.m += 1;
        for l in (self.m.saturating_sub(LAG).max(1)..self.m).rev() {
            self.refine(l);
        }
    }

    /// At level `l` (`n_l = 2^l`): where the coefficient mapped at `n_l + q` is larger than the
    /// one at `q` (`1 ≤ q < n_l`, the first block deciding), the two swap places in every block
    /// of `2 n_l`.
    fn refine(&mut self, l: u32) {
        let nl = 1usize << l;
        let (coef, map) = (&self.coef, &mut self.map);
        for q in 1..nl {
            if coef[map[nl + q] as usize].abs() > coef[map[q] as usize].abs() {
                for b in (0..map.len()).step_by(2 * nl) {
                    map.swap(b + q, b + nl + q);
                }
            }
        }
    }

    /// The error bound `𝔉(m) S̃_{m−r,m}`.
    fn bound(&self) -> f64 {
        let lo = 1usize << (self.m - LAG - 1);
        let sum: f64 = self.map[lo..2 * lo]
            .iter()
            .map(|&k| self.coef[k as usize].abs())
            .sum();
        inflation(self.m) * sum
    }
}

pub(super) fn run(
    cx: &Context<'_, impl crate::work::Executor>,
    est: &(impl PointEstimator + ?Sized),
) -> Result<StoppedIntegral, IntegrateError> {
    let k = est.outputs();
    let sampler = cx.samplers(est.dim(), 1, cx.max_samples)?.remove(0);
    let mut r = StoppedIntegral::new(Criterion::Net);
    let mut sums = vec![MeanVar::new(); k];
    let mut walsh: Vec<Walsh> = Vec::with_capacity(k);
    // The values of several outputs, block by block, before they go to their own transforms.
    let mut blocks = Vec::new();
    let (mut start, mut end) = (0u64, FIRST);
    loop {
        let len = (end - start) as usize;
        if k == 1 && start > 0 {
            evaluate_natural(est, &sampler, start, walsh[0].upper_half(), cx.exec)?;
        } else {
            blocks.resize(len * k, 0.0);
            evaluate_natural(est, &sampler, start, &mut blocks, cx.exec)?;
        }
        for j in 0..k {
            let values = if k == 1 && start > 0 {
                &mut walsh[0].coef[len..]
            } else {
                let block = len.min(CHUNK as usize);
                let mut values = vec![0.0; len];
                for (dst, src) in values
                    .chunks_exact_mut(block)
                    .zip(blocks.chunks_exact(block * k))
                {
                    dst.copy_from_slice(&src[j * block..(j + 1) * block]);
                }
                if start == 0 {
                    walsh.push(Walsh {
                        m: 0,
                        coef: values,
                        map: Vec::new(),
                    });
                    &mut walsh[j].coef[..]
                } else {
                    let upper = walsh[j].upper_half();
                    upper.copy_from_slice(&values);
                    upper
                }
            };
            sums[j].merge(&MeanVar::from_slice(values));
        }
        for w in &mut walsh {
            if start == 0 {
                *w = Walsh::new(std::mem::take(&mut w.coef));
            } else {
                w.double();
            }
        }
        r.samples_used = end;
        let outputs = walsh
            .iter()
            .zip(&sums)
            .enumerate()
            .map(|(j, (w, &s))| {
                let integral = Integral::from_units(s, Unit::Deterministic, end, 1, 0);
                cx.bound(j, integral, w.bound())
            })
            .collect();
        r.record(outputs, end, false);
        if r.met() || 2 * end > cx.max_samples {
            return Ok(r);
        }
        (start, end) = (end, 2 * end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The transform of the values of `2^m` points, built in one go or by doubling from
    /// `2^(m−1)`, is the same to rounding, and the mean is coefficient 0; a Walsh function
    /// `(−1)^(bit 2 of i)` transforms to a single coefficient at 4.
    #[test]
    fn doubling_equals_the_direct_transform() {
        let values: Vec<f64> = (0..64).map(|i| ((i * 37 % 11) as f64).sin()).collect();
        let direct = Walsh::new(values.clone());
        let mut doubled = Walsh::new(values[..32].to_vec());
        doubled.upper_half().copy_from_slice(&values[32..]);
        doubled.double();
        for (a, b) in direct.coef.iter().zip(&doubled.coef) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
        let mean = values.iter().sum::<f64>() / 64.0;
        assert!((direct.coef[0] - mean).abs() < 1e-15);
        let mut walsh: Vec<f64> = (0..16)
            .map(|i| if i & 4 == 0 { 1.0 } else { -1.0 })
            .collect();
        fwht(&mut walsh);
        let nonzero: Vec<usize> = (0..16).filter(|&i| walsh[i] != 0.0).collect();
        assert_eq!(nonzero, [4]);
        assert_eq!(walsh[4], 1.0);
    }

    /// The map is a permutation that keeps 0 in place.
    #[test]
    fn the_map_is_a_permutation() {
        let values: Vec<f64> = (0..1024).map(|i| 1.0 / (1.0 + (i % 97) as f64)).collect();
        let mut w = Walsh::new(values[..512].to_vec());
        w.upper_half().copy_from_slice(&values[512..]);
        w.double();
        let mut seen = w.map.clone();
        seen.sort_unstable();
        assert!(seen.iter().enumerate().all(|(i, &k)| k as usize == i));
        assert_eq!(w.map[0], 0);
    }
}
