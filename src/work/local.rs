//! Blocks computed on this process's threads.

use super::{BlockResult, Executor, WorkError};
use rayon::prelude::*;

/// Computes every block on this process, in parallel on rayon's threads; the results come back
/// in block order whatever the number of threads.
#[derive(Clone, Copy, Debug, Default)]
pub struct Local;

impl Executor for Local {
    fn compute<T, E, F>(&self, todo: &[usize], f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync,
    {
        let results: Vec<Result<T, E>> = todo.par_iter().map(|&i| f(i)).collect();
        results.into_iter().collect()
    }

    fn local_only(&self) -> bool {
        true
    }
}
