//! Blocks shared out to the ranks of an MPI communicator (feature `mpi`, the `mpi` crate over
//! the system's MPI).
//!
//! Each step's blocks are cut into as many contiguous pieces as there are ranks
//! ([`Shard`](super::Shard)'s rule); each rank computes its piece on its own threads, and the
//! pieces' results are gathered on every rank (`MPI_Allgatherv` of their bytes), so every rank
//! holds every block's result in block order and takes the same decisions. Nothing is reduced by
//! MPI: the run merges the results in its own fixed order, so the bits are the same for any
//! number of ranks. A failing block's error travels as its message; every rank returns the
//! error of the lowest failing rank.

use super::{BlockResult, Executor, Local, Shard, WorkError};
use mpi::datatype::PartitionMut;
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, CommunicatorCollectives};
use std::sync::atomic::{AtomicU64, Ordering};

/// The blocks of a step computed by the ranks of `world`, gathered on every rank.
///
/// # Example
/// ```no_run
/// use mcint::work::{Executor, WorkError, mpi::Mpi};
///
/// let universe = mpi::initialize().unwrap();
/// let exec = Mpi::new(universe.world());
/// let squares: Vec<u64> = exec.blocks(8, &|i| Ok::<_, WorkError>((i * i) as u64)).unwrap();
/// if exec.is_root() {
///     println!("{squares:?}");
/// }
/// ```
pub struct Mpi {
    world: SimpleCommunicator,
    gathered: AtomicU64,
}

/// The first byte of a rank's message: its blocks' results follow.
const OK: u8 = b'O';
/// The first byte of a rank's message: a block's error message follows.
const FAILED: u8 = b'E';

impl std::fmt::Debug for Mpi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpi")
            .field("rank", &self.rank())
            .field("size", &self.size())
            .finish()
    }
}

impl Mpi {
    /// Blocks over the ranks of `world`.
    pub fn new(world: SimpleCommunicator) -> Self {
        Mpi {
            world,
            gathered: AtomicU64::new(0),
        }
    }

    /// This rank.
    pub fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    /// The number of ranks.
    pub fn size(&self) -> usize {
        self.world.size() as usize
    }

    /// Bytes this rank has received from all ranks' gathers so far (its own included): the
    /// communication volume of the run.
    pub fn bytes_gathered(&self) -> u64 {
        self.gathered.load(Ordering::Relaxed)
    }

    /// Every rank's message, gathered on every rank.
    fn all_gather(&self, mine: &[u8]) -> Result<Vec<Vec<u8>>, WorkError> {
        let size = self.size();
        let len = i32::try_from(mine.len()).map_err(|_| WorkError::Message {
            rank: self.rank(),
            reason: format!(
                "{} bytes of block results, more than one MPI message holds (2^31 − 1)",
                mine.len()
            ),
        })?;
        let mut lens = vec![0i32; size];
        self.world.all_gather_into(&len, &mut lens[..]);
        let mut displs = Vec::with_capacity(size);
        let mut total: i64 = 0;
        for &l in &lens {
            displs.push(i32::try_from(total).map_err(|_| WorkError::Message {
                rank: self.rank(),
                reason: "the ranks' results together pass 2^31 − 1 bytes".to_owned(),
            })?);
            total += i64::from(l);
        }
        let total = usize::try_from(total).expect("a sum of non-negative lengths");
        crate::memory::check("the ranks' gathered results", total as u64).map_err(|e| {
            WorkError::Message {
                rank: self.rank(),
                reason: e.to_string(),
            }
        })?;
        let mut buffer = vec![0u8; total];
        {
            let mut partition = PartitionMut::new(&mut buffer[..], &lens[..], &displs[..]);
            self.world.all_gather_varcount_into(mine, &mut partition);
        }
        self.gathered.fetch_add(total as u64, Ordering::Relaxed);
        Ok(lens
            .iter()
            .zip(&displs)
            .map(|(&l, &d)| buffer[d as usize..(d + l) as usize].to_vec())
            .collect())
    }
}

impl Executor for Mpi {
    fn exchange(&self, mine: &[u8]) -> Result<Vec<Vec<u8>>, WorkError> {
        self.all_gather(mine)
    }

    fn compute<T, E, F>(&self, todo: &[usize], f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync,
    {
        let (rank, size) = (self.rank(), self.size());
        // Every rank must be at the same step of the same run: the steps' sizes agree.
        let sizes = self.all_gather(&(todo.len() as u64).to_le_bytes())?;
        if let Some(other) = sizes.iter().position(|s| *s != sizes[0]) {
            return Err(WorkError::Disagree {
                rank: other,
                reason: "its step has another number of blocks".to_owned(),
            }
            .into());
        }
        let piece = Shard::new(rank as u64 + 1, size as u64)
            .expect("a rank is below the size")
            .range(todo.len());
        let (message, own_error) = match Local.compute(&todo[piece], f) {
            Ok(results) => {
                let mut m = vec![OK];
                serde_json::to_writer(&mut m, &results).map_err(|e| WorkError::Message {
                    rank,
                    reason: e.to_string(),
                })?;
                (m, None)
            }
            Err(e) => {
                let mut m = vec![FAILED];
                m.extend_from_slice(e.to_string().as_bytes());
                (m, Some(e))
            }
        };
        let messages = self.all_gather(&message)?;
        let mut out = Vec::with_capacity(todo.len());
        let mut own_error = own_error;
        for (from, m) in messages.iter().enumerate() {
            let bad = |reason: String| WorkError::Message { rank: from, reason };
            match m.split_first() {
                Some((&OK, body)) => {
                    let results: Vec<T> =
                        serde_json::from_slice(body).map_err(|e| bad(e.to_string()))?;
                    out.extend(results);
                }
                Some((&FAILED, _)) if from == rank => {
                    return Err(own_error.take().expect("this rank's error"));
                }
                Some((&FAILED, body)) => {
                    return Err(WorkError::Remote {
                        rank: from,
                        message: String::from_utf8_lossy(body).into_owned(),
                    }
                    .into());
                }
                _ => return Err(bad("no message tag".to_owned()).into()),
            }
        }
        Ok(out)
    }

    fn is_root(&self) -> bool {
        self.rank() == 0
    }

    fn process_name(&self) -> String {
        format!("rank-{}", self.rank())
    }
}
