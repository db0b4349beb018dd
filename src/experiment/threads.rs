//! Thread pools for speed experiments that report one thread against all of them.

use rayon::{ThreadPool, ThreadPoolBuildError, ThreadPoolBuilder};

/// Rayon pools of one thread and of as many threads as the current pool has (just the first
/// when that is one), each with its thread count: the two columns of a scaling figure.
///
/// ```
/// let pools = mcint::experiment::threads::one_and_all_threads()?;
/// assert_eq!(pools[0].0, 1);
/// assert_eq!(pools.last().unwrap().0, rayon::current_num_threads());
/// # Ok::<(), rayon::ThreadPoolBuildError>(())
/// ```
///
/// # Errors
/// When rayon cannot start a pool.
pub fn one_and_all_threads() -> Result<Vec<(usize, ThreadPool)>, ThreadPoolBuildError> {
    let all = rayon::current_num_threads();
    let mut counts = vec![1];
    if all > 1 {
        counts.push(all);
    }
    counts
        .into_iter()
        .map(|threads| {
            Ok((
                threads,
                ThreadPoolBuilder::new().num_threads(threads).build()?,
            ))
        })
        .collect()
}
