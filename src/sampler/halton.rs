//! The Halton sequence, optionally scrambled by random digit permutations.

use super::{ONE_MINUS_EPSILON, Sampler, SamplerError, SamplerKind, Scramble};
use crate::hash::splitmix;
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
/// With `scramble = true` every digit position `k` of every dimension gets its own uniformly
/// random permutation `σⱼ,ₖ` of `0..b` (Owen's random digit scramble, without nesting):
///
/// ```text
/// x = Σₖ σⱼ,ₖ(dₖ) b^-(k+1),
/// ```
///
/// the digits beyond those of `i` (all zero) contributing `σⱼ,ₖ(0)`, down to the last bit of
/// a double. Each point is then exactly uniform on `[0, 1)^d` (so estimates are unbiased), the
/// one-point-per-interval structure is kept, and the well-known correlations between high
/// dimensions of the plain sequence are broken. Every `σⱼ,ₖ` is a pure function of
/// `(seed, j, k)`: `σ(0)` a uniform digit, the other images a Fisher–Yates shuffle of the rest,
/// from the crate's counter-based hash.
///
/// # Extensible
/// Point `i` does not depend on `n`, bit for bit: a design of `2n` points starts with the
/// design of `n` ([`Growth::Extensible`](super::Growth)).
///
/// # Convergence
/// Discrepancy `O((log n)^d / n)`: error `O(n^-1 (log n)^d)` for `f` of bounded variation.
///
/// # Limits
/// `d ≤ 1000` (bases up to the 1000th prime, 7919), `n ≤ 2^32`.
///
/// # Example
/// ```
/// use mcint::sampler::{Halton, Sampler, Scramble};
///
/// let s = Halton::new(2, 4, 0, Scramble::None).unwrap();
/// let mut p = [0.0; 2];
/// s.point(3, &mut p);
/// assert_eq!(p, [0.75, 1.0 / 9.0]);
/// ```
#[derive(Clone, Debug)]
pub struct Halton {
    dim: usize,
    n: u64,
    radices: Vec<Radix>,
    /// The digit permutations `σⱼ,ₖ` of the digits indices below `n` can have,
    /// `[offsetⱼ + k·bⱼ + digit]`; `None` when unscrambled.
    perms: Option<Vec<u16>>,
}

/// What one dimension needs to take digits in its base.
#[derive(Clone, Copy, Debug)]
struct Radix {
    base: u64,
    /// `⌈2^64 / b⌉`: `i / b = (i · magic) >> 64` for `i < 2^32` (no hardware division).
    magic: u64,
    /// `D`, the digits that indices below `n` can have.
    digits: usize,
    /// `b^E` as a double, `E` the digits of indices below `2^32`: exact, below `2^53`.
    scale: f64,
    /// `b^(E-1)`, the integer weight of the first digit.
    top_weight: u64,
    /// `Σ_{D ≤ k < E} σₖ(0) b^(E-1-k)`: the digits `D … E−1`, zero in every index below `n`.
    fixed: u64,
    /// `Σ_{k ≥ E} σₖ(0) b^(E-1-k)` in `[0, 1)`: the scrambled digits below the last.
    tail: f64,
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

/// The digit permutation `σⱼ,ₖ` of base `b` from its stream (see [`Halton`]): `σ(0)` a uniform
/// digit, then the other digits shuffled into `σ(1) … σ(b−1)` by Fisher–Yates. A uniformly
/// random permutation (the image of 0 uniform, the rest uniform given it), with `σ(0)` known
/// without the shuffle. Each draw is `⌊x·m/2^64⌋` of a 64-bit hash `x` (Lemire 2019), uniform up
/// to a bias below `2^-51`.
fn digit_permutation(key: StreamKey, base: usize, out: &mut [u16]) {
    let key = key.get();
    let draw =
        |counter: u64, m: usize| ((u128::from(splitmix(key, counter)) * m as u128) >> 64) as usize;
    let zero = draw(0, base);
    out[0] = zero as u16;
    let rest = &mut out[1..];
    for (slot, d) in rest.iter_mut().zip((0..base).filter(|&d| d != zero)) {
        *slot = d as u16;
    }
    for i in (1..rest.len()).rev() {
        rest.swap(i, draw(i as u64, i + 1));
    }
}

/// `σⱼ,ₖ(0)` alone: the first draw of [`digit_permutation`].
fn image_of_zero(key: StreamKey, base: u64) -> u64 {
    ((u128::from(splitmix(key.get(), 0)) * u128::from(base)) >> 64) as u64
}

/// Points per block of [`Halton::fill`]: each block is filled column by column, so that its
/// rows stay in cache.
const BLOCK: usize = 256;

impl Halton {
    /// The largest dimension (the number of prime bases).
    pub const MAX_DIM: usize = 1000;
    /// The largest design: digits are taken of 32-bit indices.
    pub const MAX_SAMPLES: u64 = 1 << 32;

    /// The first `n` points of the `dim`-dimensional Halton sequence, digit-scrambled with
    /// `seed` for [`Scramble::Permute`] (the seed is unused for [`Scramble::None`]).
    ///
    /// # Errors
    /// [`SamplerError::ScrambleUnsupported`] for [`Scramble::Owen`],
    /// [`SamplerError::DimensionTooLarge`] above [`Self::MAX_DIM`],
    /// [`SamplerError::TooManySamples`] above [`Self::MAX_SAMPLES`], and the shared checks.
    pub fn new(dim: usize, n: u64, seed: u64, scramble: Scramble) -> Result<Self, SamplerError> {
        let scramble = match scramble {
            Scramble::None => false,
            Scramble::Permute => true,
            s => {
                return Err(SamplerError::ScrambleUnsupported {
                    sampler: SamplerKind::Halton,
                    scramble: s,
                });
            }
        };
        SamplerKind::Halton.check_size(dim, n)?;
        let digits_below = |bound: u64, base: u64| {
            let (mut digits, mut power) = (1, base);
            while power < bound {
                power *= base;
                digits += 1;
            }
            (digits, power)
        };
        let stream = StreamKey::new(seed).child(5);
        let mut offset = 0;
        let mut perms = Vec::new();
        let mut scratch = Vec::new();
        let radices: Vec<Radix> = first_primes(dim)
            .into_iter()
            .enumerate()
            .map(|(j, base)| {
                let (digits, _) = digits_below(n, base);
                let (all, power) = digits_below(Self::MAX_SAMPLES, base);
                let key = |k: usize| stream.child(j as u64).child(k as u64);
                let (mut fixed, mut tail) = (0, 0.0);
                if scramble {
                    let mut weight = power / base;
                    for k in 0..all {
                        if k >= digits {
                            fixed += image_of_zero(key(k), base) * weight;
                        }
                        weight /= base;
                    }
                    // Digits below the last, while they still change a double.
                    let mut scale = 1.0 / base as f64;
                    let mut k = all;
                    while scale > f64::EPSILON * 0.25 {
                        tail += image_of_zero(key(k), base) as f64 * scale;
                        scale /= base as f64;
                        k += 1;
                    }
                    scratch.resize(base as usize, 0);
                    for k in 0..digits {
                        digit_permutation(key(k), base as usize, &mut scratch);
                        perms.extend_from_slice(&scratch);
                    }
                }
                let radix = Radix {
                    base,
                    magic: u64::MAX / base + 1,
                    digits,
                    scale: power as f64,
                    top_weight: power / base,
                    fixed,
                    tail,
                    offset,
                };
                offset += digits * base as usize;
                radix
            })
            .collect();
        Ok(Halton {
            dim,
            n,
            radices,
            perms: scramble.then_some(perms),
        })
    }

    /// The prime base of each dimension.
    pub fn bases(&self) -> impl Iterator<Item = u64> + '_ {
        self.radices.iter().map(|r| r.base)
    }

    /// Writes coordinate `j` of points `start, start + 1, …` into `out` (stride `dim`), stepping
    /// the digits of the index like an odometer: on average `b/(b-1)` digit updates per point.
    ///
    /// `sigma(k, d)` is the value of digit `d` at position `k`.
    #[inline(always)]
    fn fill_column(
        &self,
        j: usize,
        start: u64,
        out: &mut [f64],
        sigma: impl Fn(usize, u64) -> u64,
    ) {
        let r = &self.radices[j];
        let mut digits = [0u64; 64];
        let digits = &mut digits[..r.digits];
        // value = Σ σₖ(dₖ) b^(E-1-k) over all E digits, an integer below b^E < 2^53.
        let mut value = r.fixed;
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
            out[p * self.dim + j] = ((value as f64 + r.tail) / r.scale).min(ONE_MINUS_EPSILON);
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
        for (b, block) in out.chunks_mut(BLOCK * self.dim).enumerate() {
            let first = start + (b * BLOCK) as u64;
            for j in 0..self.dim {
                match &self.perms {
                    Some(perms) => {
                        let r = self.radices[j];
                        let base = r.base as usize;
                        self.fill_column(j, first, block, |k, d| {
                            u64::from(perms[r.offset + k * base + d as usize])
                        });
                    }
                    None => self.fill_column(j, first, block, |_, d| d),
                }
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
                fixed: 0,
                tail: 0.0,
                offset: 0,
            };
            for i in [0u64, 1, base - 1, base, 12345, u32::MAX as u64] {
                assert_eq!(r.div_rem(i), (i / base, i % base));
            }
        }
    }
}
