//! Why work could not be split, recorded, resumed or gathered.

use crate::io::{InputError, OutputError};
use std::path::PathBuf;

/// Why an [`Executor`](super::Executor) could not hand back a step's blocks.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WorkError {
    /// A shard that is not `K/N` with `1 ≤ K ≤ N`.
    #[error("shard {given:?} is not valid: {reason}")]
    Shard {
        /// What was given.
        given: String,
        /// What would be right.
        reason: &'static str,
    },
    /// Not a failure: the shard computed its share of step `step`, which other shards
    /// complete; its record holds what it computed.
    #[error(
        "shard {shard} computed its blocks of step {step}; the other shards' records complete it"
    )]
    Partial {
        /// The step (from 0).
        step: usize,
        /// The shard.
        shard: super::Shard,
    },
    /// The records replayed lack blocks of a step, so the run cannot go on without computing.
    #[error(
        "the records lack {missing} of the {count} blocks of step {step}: run the missing shards (with the records to resume from, for a run of several steps) and merge again"
    )]
    Incomplete {
        /// The step (from 0).
        step: usize,
        /// Blocks missing.
        missing: usize,
        /// Blocks of the step.
        count: usize,
    },
    /// A record of another run: an argument differs.
    #[error("{} records another run: {key} is {recorded} there, {given} here", path.display())]
    OtherRun {
        /// The record.
        path: PathBuf,
        /// The argument that differs.
        key: String,
        /// Its value in the record (`(absent)` where missing).
        recorded: String,
        /// Its value in this run.
        given: String,
    },
    /// A record whose step has another number of blocks than this run's: not this run's.
    #[error(
        "{} has {recorded} blocks in step {step}, this run {given}: it was written by another version or run",
        path.display()
    )]
    BlockCount {
        /// The record.
        path: PathBuf,
        /// The step.
        step: usize,
        /// Blocks in the record.
        recorded: usize,
        /// Blocks in this run.
        given: usize,
    },
    /// Two records give different results for one block.
    #[error("{} and an earlier record disagree on block {index} of step {step}", path.display())]
    Conflict {
        /// The later record.
        path: PathBuf,
        /// The step.
        step: usize,
        /// The block.
        index: usize,
    },
    /// A record that is not one, or is damaged.
    #[error("{} is not an mcint work record: {reason}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A recorded block that does not decode as this run's block result.
    #[error("block {index} of step {step} in the records does not decode: {reason}")]
    Decode {
        /// The step.
        step: usize,
        /// The block.
        index: usize,
        /// Why.
        reason: String,
    },
    /// A checkpoint folder that already holds records of a run, given to start a new one.
    #[error(
        "{} already holds a checkpoint; resume it, or name an empty folder for a new one",
        dir.display()
    )]
    Occupied {
        /// The folder.
        dir: PathBuf,
    },
    /// A checkpoint folder that cannot be listed.
    #[error("cannot use {} for checkpoints: {reason}", dir.display())]
    Folder {
        /// The folder.
        dir: PathBuf,
        /// Why.
        reason: String,
    },
    /// The record of the blocks' results would not fit in memory.
    #[error(
        "{0}; record fewer blocks (leave out --state-out or the checkpoint) or use fewer points"
    )]
    Memory(#[from] crate::memory::MemoryError),
    /// Reading a record failed.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Writing a record failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Another MPI rank's blocks failed; its message.
    #[error("rank {rank}: {message}")]
    Remote {
        /// The rank.
        rank: usize,
        /// Its error.
        message: String,
    },
    /// The run was asked to stop ([`interrupt`](super::interrupt)); its checkpoint holds the
    /// blocks finished before.
    #[error(
        "interrupted; the checkpoint holds every block finished so far: resume with the same arguments"
    )]
    Interrupted,
    /// A process of the run runs something else than process 0.
    #[error(
        "rank {rank} runs another command line than rank 0: {reason}; every rank must run the same one"
    )]
    Disagree {
        /// The process.
        rank: usize,
        /// The first difference.
        reason: String,
    },
    /// A message between ranks that is not one this version sends.
    #[error("rank {rank} sent a message that does not decode: {reason}")]
    Message {
        /// The rank.
        rank: usize,
        /// Why.
        reason: String,
    },
}
