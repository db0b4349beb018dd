//! Latin hypercube sampling.

use super::hash::{permute, permute_pow2, splitmix, stream_key, unit_f64};
use super::{ONE_MINUS_EPSILON, Sampler, SamplerError, SamplerKind, check_common};

/// `n` points such that in every dimension each interval `[k/n, (k+1)/n)` holds exactly one.
///
/// Coordinate `j` of point `i` is `(πⱼ(i) + uᵢⱼ)/n`, where `πⱼ` is a pseudo-random permutation
/// of `0..n` computed by hashing (Kensler 2013), so any point is available at random access
/// without a stored table, and `uᵢⱼ` is uniform on `[0, 1)`.
///
/// # Convergence
/// Never worse than iid up to a factor `n/(n-1)` (McKay, Beckman and Conover 1979; Stein 1987).
/// Removes the additive part of `f`: for `f = Σ fⱼ(xⱼ)` with smooth `fⱼ` the RMSE is `O(n^-3/2)`;
/// the interactions still converge at `O(n^-1/2)`.
///
/// # Example
/// ```
/// use mcint::sampler::{LatinHypercube, Sampler};
///
/// let s = LatinHypercube::new(3, 8, 5).unwrap();
/// let mut strata = vec![0; 8];
/// let mut p = [0.0; 3];
/// for i in 0..8 {
///     s.point(i, &mut p);
///     strata[(p[2] * 8.0) as usize] += 1;
/// }
/// assert_eq!(strata, vec![1; 8]);
/// ```
#[derive(Clone, Debug)]
pub struct LatinHypercube {
    dim: usize,
    n: u64,
    n_f64: f64,
    jitter_key: u64,
    /// One permutation key per dimension.
    keys: Vec<u32>,
}

impl LatinHypercube {
    /// The largest design: permutations act on 32-bit indices.
    pub const MAX_SAMPLES: u64 = 1 << 32;

    /// A Latin hypercube of `n` points in `dim` dimensions from `seed`.
    ///
    /// # Errors
    /// [`SamplerError::TooManySamples`] above [`Self::MAX_SAMPLES`], and the shared checks.
    pub fn new(dim: usize, n: u64, seed: u64) -> Result<Self, SamplerError> {
        check_common(SamplerKind::Lhs, dim, n, Self::MAX_SAMPLES)?;
        let perm_key = stream_key(seed, 3);
        Ok(LatinHypercube {
            dim,
            n,
            n_f64: n as f64,
            jitter_key: stream_key(seed, 2),
            keys: (0..dim)
                .map(|j| splitmix(perm_key, j as u64) as u32)
                .collect(),
        })
    }
}

impl Sampler for LatinHypercube {
    fn dim(&self) -> usize {
        self.dim
    }

    fn num_points(&self) -> u64 {
        self.n
    }

    fn fill(&self, start: u64, out: &mut [f64]) {
        let d = self.dim;
        if !self.n.is_power_of_two() {
            for (k, p) in out.chunks_exact_mut(d).enumerate() {
                self.point(start + k as u64, p);
            }
            return;
        }
        // Power-of-two designs: one hash round per stratum, column by column, so the loop
        // over points has no data-dependent exit and vectorizes.
        let rows = out.len() / d;
        // 1/n is exact for n = 2^k: the same values as dividing, without the division.
        let inv_n = 1.0 / self.n_f64;
        for (j, &key) in self.keys.iter().enumerate() {
            for k in 0..rows {
                let index = start + k as u64;
                let stratum = permute_pow2(index as u32, self.n, key);
                let u = unit_f64(splitmix(self.jitter_key, index * d as u64 + j as u64));
                out[k * d + j] = ((f64::from(stratum) + u) * inv_n).min(ONE_MINUS_EPSILON);
            }
        }
    }

    fn point(&self, index: u64, out: &mut [f64]) {
        debug_assert!(index < self.n && out.len() == self.dim);
        let base = index * self.dim as u64;
        for (j, (x, &key)) in out.iter_mut().zip(&self.keys).enumerate() {
            let stratum = permute(index as u32, self.n, key);
            let u = unit_f64(splitmix(self.jitter_key, base + j as u64));
            *x = ((f64::from(stratum) + u) / self.n_f64).min(ONE_MINUS_EPSILON);
        }
    }
}
