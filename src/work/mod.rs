//! Work split into blocks, and where the blocks run: in this process, as shards any scheduler
//! can run, or over MPI — with the same bits.
//!
//! A run (an integration, a study, a render) cuts its work into **blocks** whose number and
//! contents depend on the problem alone — never on threads, shards or ranks — and reduces the
//! blocks' results in block order. An [`Executor`] decides where the blocks of each *step* of a
//! run are computed and hands every block's result back, in order, to the code that reduces
//! them; so a run gives the same bits wherever its blocks ran:
//!
//! * [`Local`] computes them on this process's threads (rayon);
//! * [`Tracked`] wraps another executor with a [`Record`] of the blocks already known: it
//!   replays them instead of computing them again (a checkpoint to resume, shards to merge),
//!   computes only its [`Shard`]'s share, and writes checkpoints as blocks finish;
//! * `mpi::Mpi` (feature `mpi`) shares each step's blocks out to the ranks of an MPI
//!   communicator and gathers their results on every rank.
//!
//! A run with several steps (a run to a tolerance doubles its points; VEGAS iterates) asks its
//! executor for each step's blocks in turn and takes its decisions on their merged results, so
//! every rank takes the same decisions. Nothing here reduces floating-point numbers: `MPI_Reduce`
//! sums in an order its implementation chooses, so results are gathered and merged by the run.
//!
//! # Example
//! ```
//! use mcint::work::{Executor, Local, WorkError};
//!
//! // Four blocks, each a pure function of its index; reduced in block order.
//! let squares: Vec<u64> = Local
//!     .blocks(4, &|i| Ok::<_, WorkError>((i * i) as u64))
//!     .unwrap();
//! assert_eq!(squares, [0, 1, 4, 9]);
//! ```

mod error;
pub mod float;
mod local;
#[cfg(feature = "mpi")]
pub mod mpi;
mod record;
mod shard;
mod tracked;

pub use error::WorkError;
pub use local::Local;
pub use record::{MAX_RECORD_BYTES, RECORD_FORMAT, Record, RunId, Step};
pub use shard::Shard;
pub use tracked::{Checkpoint, Tracked};

use serde::Serialize;
use serde::de::DeserializeOwned;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by [`interrupt`].
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Set once a [`Tracked`] executor writes checkpoints in this process.
static CHECKPOINTING: AtomicBool = AtomicBool::new(false);

/// Asks every checkpointing run of this process to stop: no new block starts, the blocks
/// finished so far are written to the checkpoint, and the run ends with
/// [`WorkError::Interrupted`]. Returns `false` (and asks nothing) when no run checkpoints, so
/// that a signal handler can end the process at once instead. Safe to call from any thread.
pub fn interrupt() -> bool {
    if CHECKPOINTING.load(Ordering::SeqCst) {
        INTERRUPTED.store(true, Ordering::SeqCst);
        true
    } else {
        false
    }
}

/// Whether [`interrupt`] was called.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// A block's result: what a run keeps of one block, sent between processes and written to
/// records as JSON (`serde_json` with exact round trips of `f64`).
pub trait BlockResult: Serialize + DeserializeOwned + Send {}

impl<T: Serialize + DeserializeOwned + Send> BlockResult for T {}

/// Where the blocks of a run's steps are computed.
///
/// `compute` is the one required method; `blocks` asks for every block of the next step. An
/// executor may compute a block on another thread or process, so `f` must be a pure function
/// of the block's index (and of what the run decided in earlier steps).
pub trait Executor {
    /// The results of blocks `todo` (indices into the current step), in the order of `todo`,
    /// on this process — wherever they were computed.
    ///
    /// # Errors
    /// The error of the first failing block in `todo`'s order, or the executor's own
    /// ([`WorkError`], converted).
    fn compute<T, E, F>(&self, todo: &[usize], f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync;

    /// The results of blocks `0..count` of the run's next step, in block order.
    ///
    /// # Errors
    /// As for [`compute`](Self::compute); [`Tracked`] also stops a shard after its share
    /// ([`WorkError::Partial`]) and a replay that lacks blocks ([`WorkError::Incomplete`]).
    fn blocks<T, E, F>(&self, count: usize, f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync,
    {
        let todo: Vec<usize> = (0..count).collect();
        self.compute(&todo, f)
    }

    /// Every process's `mine`, in process order (one process: `mine` alone): how processes
    /// check, before any block, that they run the same thing — processes that disagree would
    /// merge blocks of different runs.
    ///
    /// # Errors
    /// The transport's.
    fn exchange(&self, mine: &[u8]) -> Result<Vec<Vec<u8>>, WorkError> {
        Ok(vec![mine.to_vec()])
    }

    /// Whether every block is computed on this process and nothing is kept of it, so that a
    /// run may write the blocks' results in place rather than have them handed back (the
    /// same bits either way).
    fn local_only(&self) -> bool {
        false
    }

    /// Whether this process prints and writes the run's results (rank 0 under MPI; always in
    /// one process).
    fn is_root(&self) -> bool {
        true
    }

    /// A name for this process's records (`rank-3`), unique among the processes of one run.
    fn process_name(&self) -> String {
        "local".to_owned()
    }
}
