//! The Halton sequence, optionally scrambled by random digit permutations.

use super::{ONE_MINUS_EPSILON, Sampler, SamplerError, SamplerKind, check_common};
use crate::hash::{splitmix, unit_f64};
use crate::stream::StreamKey;

/// The Halton sequence (Halton 1960): coordinate `j` of point `i` is the radical inverse of `i`
/// in the `j`-th prime `bⱼ`,
///
/// ```text
/// Φ_b(i) = Σₖ dₖ b^-(k+1)   where i = Σₖ dₖ b^k, 0 ≤ dₖ < b.
/// ```
///
/// Unscrambled, point 0 is the origin, as in scipy's `qmc.Halton(scramble=False)`. The first
/// `b^m` points put exactly one point in each interval `[k b^-m, (k+1) b^-m)` of dimension `j`.
///
/// # Scrambling
/// With `scramble = true` every digit position `k < D` of every dimension (`D` digits cover all
/// indices below `n`) gets its own uniformly random permutation `σⱼ,ₖ` of `0..b`, and the part
/// below the last digit is a uniform random tail `u`:
///
/// ```text
/// x = Σ_{k<D} σⱼ,ₖ(dₖ) b^-(k+1) + u b^-D.
/// ```
///
/// Each point is then exactly uniform on `[0, 1)^d` (so estimates are unbiased), the
/// one-point-per-interval structure is kept, and the well-known correlations between high
/// dimensions of the plain sequence are broken.
///
/// # Convergence
/// Discrepancy `O((log n)^d / n)`: error `O(n^-1 (log n)^d)` for `f` of bounded variation.
///
/// # Limits
/// `d ≤ 1000` (bases up to the 1000th prime, 7919), `n ≤ 2^32`.
///
/// # Example
/// ```
/// use mcint::sampler::{Halton, Sampler};
///
/// let s = Halton::new(2, 4, 0, false).unwrap();
/// let mut p = [0.0; 2];
/// s.point(3, &mut p);
/// assert_eq!(p, [0.75, 1.0 / 9.0]);
/// ```
#[derive(Clone, Debug)]
pub struct Halton {
    dim: usize,
    n: u64,
    radices: Vec<Radix>,
    /// The digit permutations `σⱼ,ₖ`, `[offsetⱼ + k·bⱼ + digit]`; `None` when unscrambled.
    perms: Option<Vec<u16>>,
    tail_key: u64,
}

/// What one dimension needs to take digits in its base.
#[derive(Clone, Copy, Debug)]
struct Radix {
    base: u64,
    /// `⌈2^64 / b⌉`: `i / b = (i · magic) >> 64` for `i < 2^32` (no hardware division).
    magic: u64,
    /// `D`, the digits that indices below `n` can have.
    digits: usize,
    /// `b^D` as a double (exact: below 2^53).
    scale: f64,
    /// `b^(D-1)`, the integer weight of the first digit.
    top_weight: u64,
    /// Where this dimension's permutations start.
    offset: usize,
}

impl Radix {
    #[inline(always)]
    fn div_rem(&self, i: u64) -> (u64, u64) {
        let q = ((u128::from(i) * u128::from(self.magic)) >> 64) as u64;
        (q, i - q * self.base)
    }
}

impl Halton {
    /// The largest dimension (the number of prime bases).
    pub const MAX_DIM: usize = 1000;
    /// The largest design: digits are taken of 32-bit indices.
    pub const MAX_SAMPLES: u64 = 1 << 32;

    /// The first `n` points of the `dim`-dimensional Halton sequence, digit-scrambled with
    /// `seed` when `scramble` is true (the seed is unused otherwise).
    ///
    /// # Errors
    /// [`SamplerError::DimensionTooLarge`] above [`Self::MAX_DIM`],
    /// [`SamplerError::TooManySamples`] above [`Self::MAX_SAMPLES`], and the shared checks.
    pub fn new(dim: usize, n: u64, seed: u64, scramble: bool) -> Result<Self, SamplerError> {
        check_common(SamplerKind::Halton, dim, n, Self::MAX_SAMPLES)?;
        let mut offset = 0;
        let radices: Vec<Radix> = first_primes(dim)
            .into_iter()
            .map(|base| {
                let mut digits = 1;
                let mut power = base;
                while power < n {
                    power *= base;
                    digits += 1;
                }
                let radix = Radix {
                    base,
                    magic: u64::MAX / base + 1,
                    digits,
                    scale: power as f64,
                    top_weight: power / base,
                    offset,
                };
                offset += digits * base as usize;
                radix
            })
            .collect();
        let perms = scramble.then(|| digit_permutations(&radices, StreamKey::new(seed).child(5)));
        Ok(Halton {
            dim,
            n,
            radices,
            perms,
            tail_key: StreamKey::new(seed).child(6).get(),
        })
    }

    /// The prime base of each dimension.
    pub fn bases(&self) -> impl Iterator<Item = u64> + '_ {
        self.radices.iter().map(|r| r.base)
    }

    /// Writes coordinate `j` of points `start, start + 1, …` into `out` (stride `dim`), stepping
    /// the digits of the index like an odometer: on average `b/(b-1)` digit updates per point.
    ///
    /// `sigma(k, d)` is the value of digit `d` at position `k`, `tail(i)` the fraction below the
    /// last digit of point `i`.
    #[inline(always)]
    fn fill_column(
        &self,
        j: usize,
        start: u64,
        out: &mut [f64],
        sigma: impl Fn(usize, u64) -> u64,
        tail: impl Fn(u64) -> f64,
    ) {
        let r = &self.radices[j];
        let mut digits = [0u64; 64];
        let digits = &mut digits[..r.digits];
        // value = Σ σₖ(dₖ) b^(D-1-k), an integer below b^D < 2^53.
        let mut value = 0u64;
        let mut rest = start;
        let mut weight = r.top_weight;
        for (k, d) in digits.iter_mut().enumerate() {
            let (q, digit) = r.div_rem(rest);
            *d = digit;
            value += sigma(k, digit) * weight;
            rest = q;
            weight /= r.base;
        }
        let rows = out.len() / self.dim;
        for p in 0..rows {
            let i = start + p as u64;
            out[p * self.dim + j] = ((value as f64 + tail(i)) / r.scale).min(ONE_MINUS_EPSILON);
            if p + 1 == rows {
                break;
            }
            let mut weight = r.top_weight;
            for (k, d) in digits.iter_mut().enumerate() {
                value -= sigma(k, *d) * weight;
                if *d + 1 < r.base {
                    *d += 1;
                    value += sigma(k, *d) * weight;
                    break;
                }
                *d = 0;
                value += sigma(k, 0) * weight;
                weight /= r.base;
            }
        }
    }
}

/// The digit permutations `σⱼ,ₖ` of every dimension `j` and digit position `k`, laid out as
/// [`Halton::perms`]: each a Fisher–Yates shuffle of `0..bⱼ` driven by the counter-based
/// SplitMix64 stream of `key`, so that a seed means the same permutations on every platform and
/// in every release (no generator whose algorithm may change). The index of each swap is
/// `⌊x·(i + 1)/2^64⌋` of a 64-bit hash `x` (Lemire 2019), uniform up to a bias below `2^-51`.
fn digit_permutations(radices: &[Radix], key: StreamKey) -> Vec<u16> {
    let key = key.get();
    let mut perms = Vec::with_capacity(radices.iter().map(|r| r.digits * r.base as usize).sum());
    let mut counter = 0u64;
    for r in radices {
        for _ in 0..r.digits {
            let start = perms.len();
            perms.extend(0..r.base as u16);
            let perm = &mut perms[start..];
            for i in (1..perm.len()).rev() {
                let x = splitmix(key, counter);
                counter += 1;
                let j = ((u128::from(x) * (i as u128 + 1)) >> 64) as usize;
                perm.swap(i, j);
            }
        }
    }
    perms
}

/// The first `count` primes, by trial division (the 1000th prime is 7919).
fn first_primes(count: usize) -> Vec<u64> {
    let mut primes: Vec<u64> = Vec::with_capacity(count);
    let mut candidate = 2u64;
    while primes.len() < count {
        if primes
            .iter()
            .take_while(|&&p| p * p <= candidate)
            .all(|&p| !candidate.is_multiple_of(p))
        {
            primes.push(candidate);
        }
        candidate += 1;
    }
    primes
}

impl Sampler for Halton {
    fn dim(&self) -> usize {
        self.dim
    }

    fn num_points(&self) -> u64 {
        self.n
    }

    fn point(&self, index: u64, out: &mut [f64]) {
        debug_assert!(out.len() == self.dim);
        self.fill(index, out);
    }

    fn fill(&self, start: u64, out: &mut [f64]) {
        debug_assert!(out.len().is_multiple_of(self.dim));
        debug_assert!(start + (out.len() / self.dim) as u64 <= self.n.max(1));
        for j in 0..self.dim {
            match &self.perms {
                Some(perms) => {
                    let r = self.radices[j];
                    let base = r.base as usize;
                    let key = self.tail_key;
                    let dim = self.dim as u64;
                    self.fill_column(
                        j,
                        start,
                        out,
                        |k, d| u64::from(perms[r.offset + k * base + d as usize]),
                        |i| unit_f64(splitmix(key, i * dim + j as u64)),
                    );
                }
                None => self.fill_column(j, start, out, |_, d| d, |_| 0.0),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primes_are_the_first_ones() {
        let p = first_primes(1000);
        assert_eq!(&p[..10], &[2, 3, 5, 7, 11, 13, 17, 19, 23, 29]);
        assert_eq!(p[999], 7919);
    }

    #[test]
    fn magic_division_is_exact_for_32_bit_indices() {
        for &base in &[2u64, 3, 5, 7919] {
            let r = Radix {
                base,
                magic: u64::MAX / base + 1,
                digits: 1,
                scale: 1.0,
                top_weight: 1,
                offset: 0,
            };
            for i in [0u64, 1, base - 1, base, 12345, u32::MAX as u64] {
                assert_eq!(r.div_rem(i), (i / base, i % base));
            }
        }
    }
}
