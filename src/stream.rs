//! Keys of independent random streams, derived from one user seed by a path of indices.
//!
//! Every random choice in this crate is a pure function of a key and a counter, and every key
//! comes from the user's seed through [`StreamKey`]: a seed has replicates, a replicate has
//! designs, a render has pixels and each pixel its dimension pairs,
//!
//! ```text
//! seed ──new──▶ root ──replicate(r)──▶ replicate r ──child(j)──▶ …
//! ```
//!
//! Each step is one application of SplitMix64's bijective finalizer to `parent + index·γ`
//! (Steele, Lea and Flood 2014), so distinct paths give unrelated 64-bit keys, no key is shared
//! by accident between parts of a computation, and a key is computed in a few nanoseconds on any
//! thread without any state — the basis of results that are bit-identical for any number of
//! threads or processes.
//!
//! [`permutation`] is the other pure-function primitive that designs are built from: a
//! pseudo-random permutation of `0..n` chosen by a key, with no stored table.
//!
//! # Example
//! ```
//! use mcint::stream::StreamKey;
//!
//! let root = StreamKey::new(42);
//! // Replicates of one seed are distinct streams, and the path is reproducible.
//! assert_ne!(root.replicate(0).get(), root.replicate(1).get());
//! assert_eq!(root.replicate(3).child(7), StreamKey::new(42).replicate(3).child(7));
//! ```

use crate::hash::{GOLDEN_GAMMA, mix64};

/// A 64-bit key naming one random stream (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StreamKey(u64);

/// Where the replicate indices of [`StreamKey::replicate`] start among a key's children, above
/// the small indices that samplers and renderers use for their own purposes.
const REPLICATES: u64 = 1 << 32;

impl StreamKey {
    /// The root key of a user seed.
    #[inline]
    pub fn new(seed: u64) -> Self {
        StreamKey(mix64(seed ^ 0x6a09_e667_f3bc_c909))
    }

    /// Sub-stream `index` of this stream: distinct indices give unrelated keys.
    #[inline]
    #[must_use]
    pub fn child(self, index: u64) -> Self {
        StreamKey(mix64(self.0.wrapping_add(index.wrapping_mul(GOLDEN_GAMMA))))
    }

    /// The stream of independent replicate `r` (a randomization of a design).
    #[inline]
    #[must_use]
    pub fn replicate(self, r: u32) -> Self {
        self.child(REPLICATES | u64::from(r))
    }

    /// The key as a number: a seed for a sampler, or the key of a hash.
    #[inline]
    pub fn get(self) -> u64 {
        self.0
    }
}

/// Writes a pseudo-random permutation of `0..out.len()` chosen by `key` into `out`:
/// `out[i] = π(i)`, a bijection (Kensler 2013, "Correlated Multi-Jittered Sampling", a hash
/// iterated by cycle walking), computed without a table and without state, so that the same key
/// gives the same permutation everywhere. Lengths up to `2^32`.
///
/// # Example
/// ```
/// let mut order = [0u32; 5];
/// mcint::stream::permutation(&mut order, 9);
/// let mut sorted = order;
/// sorted.sort();
/// assert_eq!(sorted, [0, 1, 2, 3, 4]);
/// ```
pub fn permutation(out: &mut [u32], key: u32) {
    debug_assert!(out.len() as u64 <= 1 << 32);
    crate::hash::permutation(out, key);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The samplers' purpose streams and the integrator's replicate seeds are the keys of
    /// earlier releases: pinned, so that a seed keeps meaning the same points.
    #[test]
    fn keys_are_pinned() {
        assert_eq!(StreamKey::new(0).child(0).get(), 0x8359_fff6_2713_a185);
        assert_eq!(StreamKey::new(7).replicate(3).get(), 0x9df8_b77e_e350_54ca);
    }
}
