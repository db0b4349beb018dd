//! One of `N` pieces of a run.

use super::WorkError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Shard `K` of `N` (`1 ≤ K ≤ N`): the `K`-th of `N` contiguous pieces of each step's blocks,
/// blocks `⌊(K−1)·C/N⌋ .. ⌊K·C/N⌋` of a step of `C` blocks. The `N` shards cover every block
/// once; with more shards than blocks some shards are empty. Written `K/N`, numbered from 1 as
/// scheduler array indices usually are (`--array=1-N`).
///
/// # Example
/// ```
/// use mcint::work::Shard;
///
/// let s: Shard = "2/3".parse().unwrap();
/// assert_eq!(s.range(10), 3..6);
/// assert!("0/3".parse::<Shard>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    index: u64,
    count: u64,
}

impl Shard {
    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// [`WorkError::Shard`] unless `1 ≤ index ≤ count`.
    pub fn new(index: u64, count: u64) -> Result<Self, WorkError> {
        if count == 0 || index == 0 || index > count {
            return Err(WorkError::Shard {
                given: format!("{index}/{count}"),
                reason: "K/N needs 1 ≤ K ≤ N",
            });
        }
        Ok(Shard { index, count })
    }

    /// `K`, from 1.
    pub fn index(&self) -> u64 {
        self.index
    }

    /// `N`.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// This shard's blocks of a step of `blocks` blocks.
    pub fn range(&self, blocks: usize) -> Range<usize> {
        let at = |k: u64| (u128::from(k) * blocks as u128 / u128::from(self.count)) as usize;
        at(self.index - 1)..at(self.index)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = WorkError;

    fn from_str(s: &str) -> Result<Self, WorkError> {
        let bad = |reason| WorkError::Shard {
            given: s.to_owned(),
            reason,
        };
        let (k, n) = s.split_once('/').ok_or(bad("write it K/N, e.g. 2/8"))?;
        let number = |t: &str| {
            t.trim()
                .parse::<u64>()
                .map_err(|_| bad("K and N are whole numbers with 1 ≤ K ≤ N < 2^64"))
        };
        Shard::new(number(k)?, number(n)?).map_err(|_| bad("K/N needs 1 ≤ K ≤ N"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_block_once() {
        for blocks in [0, 1, 2, 3, 7, 10, 1000] {
            for n in [1, 2, 3, 7, 64] {
                let mut next = 0;
                for k in 1..=n {
                    let r = Shard::new(k, n).unwrap().range(blocks);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, blocks);
            }
        }
    }

    #[test]
    fn huge_counts_do_not_overflow() {
        let s = Shard::new(u64::MAX, u64::MAX).unwrap();
        assert_eq!(s.range(usize::MAX), usize::MAX - 1..usize::MAX);
        assert_eq!(Shard::new(1, u64::MAX).unwrap().range(5), 0..0);
    }

    #[test]
    fn bad_shards_are_refused() {
        for s in [
            "",
            "1",
            "0/1",
            "2/1",
            "1/0",
            "-1/2",
            "1.5/2",
            "1/18446744073709551616",
        ] {
            assert!(s.parse::<Shard>().is_err(), "{s}");
        }
        assert_eq!("3/3".parse::<Shard>().unwrap(), Shard::new(3, 3).unwrap());
    }
}
