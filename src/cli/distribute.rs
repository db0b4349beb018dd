//! `--shard`, `--state-out`, `--checkpoint`, `--resume`, `--checkpoint-every`, and MPI: where
//! the blocks of a command's run are computed (see `mcint::work`).

use super::Invocation;
use mcint::work::{BlockResult, Checkpoint, Executor, Local, Record, Shard, Tracked, WorkError};
use serde::Serialize;
use std::error::Error;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The most seconds between checkpoints: about 31 years.
const MAX_CHECKPOINT_SECONDS: f64 = 1e9;
/// The fewest: each checkpoint writes the record, so more often makes a run write more than
/// it computes.
const MIN_CHECKPOINT_SECONDS: f64 = 0.01;

/// Where a run's blocks are computed and what is kept of them.
#[derive(Debug, clap::Args)]
pub struct DistributeArgs {
    /// Compute only shard K of N (1 ≤ K ≤ N) of the run's blocks, kept in --state-out FILE or in
    /// the --checkpoint/--resume folder; `mcint merge` of the N shards' records gives the
    /// unsharded run's result, bit for bit (a shard that finds the run complete prints it).
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    shard: Option<Shard>,
    /// Write the run's state here: with --shard, the shard's blocks, for `mcint merge`.
    #[arg(long, value_name = "FILE")]
    pub state_out: Option<PathBuf>,
    /// Write checkpoints of finished blocks into DIR, an existing folder that holds no
    /// checkpoint, every --checkpoint-every seconds and when the run ends (one file per
    /// process: local.json, rank-R.json, with -shard-K-of-N for a shard).
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    checkpoint: Option<PathBuf>,
    /// Resume the run checkpointed in DIR, an existing folder (the same arguments; threads,
    /// shards and ranks may differ), skipping its finished blocks, and go on checkpointing
    /// there; an empty folder starts the run.
    #[arg(long, value_name = "DIR")]
    resume: Option<PathBuf>,
    /// Seconds between checkpoints.
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    checkpoint_every: f64,
    /// Blocks to replay instead of computing (set by `mcint merge`).
    #[arg(skip)]
    pub replay: Option<Record>,
}

/// How blocks travel: this process's threads, or MPI ranks.
#[derive(Debug)]
pub enum Transport {
    /// This process.
    Local(Local),
    /// The ranks of `MPI_COMM_WORLD`.
    #[cfg(feature = "mpi")]
    Mpi(mcint::work::mpi::Mpi),
}

impl Transport {
    /// MPI's world when this process was started by an MPI launcher (and built with the `mpi`
    /// feature), else this process alone.
    fn current() -> Self {
        #[cfg(feature = "mpi")]
        if let Some(world) = super::mpi_world() {
            return Transport::Mpi(mcint::work::mpi::Mpi::new(world));
        }
        Transport::Local(Local)
    }
}

impl Executor for Transport {
    fn compute<T, E, F>(&self, todo: &[usize], f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync,
    {
        match self {
            Transport::Local(l) => l.compute(todo, f),
            #[cfg(feature = "mpi")]
            Transport::Mpi(m) => m.compute(todo, f),
        }
    }

    fn exchange(&self, mine: &[u8]) -> Result<Vec<Vec<u8>>, WorkError> {
        match self {
            Transport::Local(l) => l.exchange(mine),
            #[cfg(feature = "mpi")]
            Transport::Mpi(m) => m.exchange(mine),
        }
    }

    fn local_only(&self) -> bool {
        match self {
            Transport::Local(l) => l.local_only(),
            #[cfg(feature = "mpi")]
            Transport::Mpi(m) => m.local_only(),
        }
    }

    fn is_root(&self) -> bool {
        match self {
            Transport::Local(l) => l.is_root(),
            #[cfg(feature = "mpi")]
            Transport::Mpi(m) => m.is_root(),
        }
    }

    fn process_name(&self) -> String {
        match self {
            Transport::Local(l) => l.process_name(),
            #[cfg(feature = "mpi")]
            Transport::Mpi(m) => m.process_name(),
        }
    }
}

/// The executor every distributed command runs on.
pub type Exec = Tracked<Transport>;

/// What a shard reports instead of a result.
#[derive(Debug, Serialize)]
struct ShardDone {
    shard: String,
    step: usize,
    blocks_known: usize,
    state: Option<PathBuf>,
}

impl DistributeArgs {
    /// Whether the run is split or resumed (so that a command which cannot be can refuse).
    pub fn distributed(&self) -> bool {
        self.shard.is_some() || self.checkpoint.is_some() || self.resume.is_some()
    }

    /// The executor these options ask for, every path checked before any computing.
    pub fn executor(&self, inv: &Invocation) -> Result<Exec, Box<dyn Error>> {
        let every = self.checkpoint_every;
        if !(MIN_CHECKPOINT_SECONDS..=MAX_CHECKPOINT_SECONDS).contains(&every) {
            return Err(format!(
                "--checkpoint-every must be a number of seconds from 0.01 to 1e9, got {every:e}"
            )
            .into());
        }
        if let Some(path) = &self.state_out {
            super::output::check_distinct(&[("--state-out", path)])?;
        }
        let mut exec = Tracked::new(Transport::current(), inv.run.clone(), inv.argv.clone());
        // Under MPI: every rank parsed the same run, or none starts.
        let runs = exec.exchange(serde_json::to_string(&inv.run)?.as_bytes())?;
        for (rank, run) in runs.iter().enumerate().skip(1) {
            let theirs: mcint::work::RunId = serde_json::from_slice(run)?;
            if let Err(WorkError::OtherRun {
                key,
                recorded,
                given,
                ..
            }) = inv.run.check(&theirs, Path::new(""))
                && exec.is_root()
            {
                return Err(WorkError::Disagree {
                    rank,
                    reason: format!("{key} is {recorded} there, {given} on rank 0"),
                }
                .into());
            }
        }
        if let Some(shard) = self.shard {
            if self.state_out.is_none() && self.checkpoint.is_none() && self.resume.is_none() {
                return Err(format!(
                    "--shard {shard}: a shard's blocks must be kept for `mcint merge`; add --state-out FILE, or --resume DIR (a folder the shards share)"
                )
                .into());
            }
            exec = exec.shard(shard);
        }
        if self.state_out.is_some() {
            exec = exec.recording();
        }
        if let Some(record) = &self.replay {
            exec = exec.replay_only();
            exec.resume_from(record.clone(), Path::new("the merged parts"))?;
        }
        let checkpoint = |dir: &Path, flag: &str| {
            Checkpoint::new(dir, Duration::from_secs_f64(every)).map_err(|e| format!("{flag}: {e}"))
        };
        if let Some(dir) = &self.resume {
            // An empty folder starts the run: the first round of shards of a run of several
            // steps, each resuming from the folder the others write to.
            let records = Checkpoint::records_in(dir).map_err(|e| format!("--resume: {e}"))?;
            // The checkpoint first: a record at its path is this process's own.
            exec = exec.checkpoint(checkpoint(dir, "--resume")?);
            for (path, record) in records {
                exec.resume_from(record, &path)
                    .map_err(|e| format!("--resume: {e}"))?;
            }
        }
        if let Some(dir) = &self.checkpoint {
            let c = checkpoint(dir, "--checkpoint")?;
            if !Checkpoint::records_in(dir)?.is_empty() {
                return Err(
                    format!("--checkpoint: {}", WorkError::Occupied { dir: dir.clone() }).into(),
                );
            }
            exec = exec.checkpoint(c);
        }
        // The first checkpoint now: a folder that cannot be written fails before the work.
        if let Some(dir) = self.checkpoint.as_ref().or(self.resume.as_ref()) {
            exec.close()
                .map_err(|e| format!("checkpoints in {}: {e}", dir.display()))?;
        }
        Ok(exec)
    }

    /// The run's result where this process prints it: `None` on MPI ranks other than 0, and
    /// for a shard whose share is done (its state written and reported here).
    pub fn finish<T, E: Into<Box<dyn Error>>>(
        &self,
        exec: &Exec,
        result: Result<T, E>,
        json: bool,
    ) -> Result<Option<T>, Box<dyn Error>> {
        let partial = match result.map_err(Into::into) {
            Ok(t) => {
                exec.close()?;
                if exec.is_root()
                    && let Some(path) = &self.state_out
                {
                    // A shard's state: its own blocks; a whole run's: every block.
                    match self.shard {
                        Some(_) => exec.own_record().write(path)?,
                        None => exec.record().write(path)?,
                    }
                }
                return Ok(exec.is_root().then_some(t));
            }
            Err(e) => match work_error(e.as_ref()) {
                Some(&WorkError::Partial { step, shard }) => (step, shard),
                _ => return Err(e),
            },
        };
        if !exec.is_root() {
            return Ok(None);
        }
        let record = exec.own_record();
        if let Some(path) = &self.state_out {
            record.write(path)?;
        }
        let done = ShardDone {
            shard: partial.1.to_string(),
            step: partial.0,
            blocks_known: record.known(),
            state: self.state_out.clone(),
        };
        if json {
            println!("{}", serde_json::to_string(&done)?);
        } else {
            println!(
                "shard {}: its share of step {} is done ({} block{} in its record{}); `mcint merge` the shards' records",
                done.shard,
                done.step,
                done.blocks_known,
                if done.blocks_known == 1 { "" } else { "s" },
                self.state_out
                    .as_ref()
                    .map_or(String::new(), |p| format!(", written to {}", p.display()))
            );
        }
        Ok(None)
    }
}

/// The executor's error inside the error of a run, if that is what stopped it.
pub fn work_error<'a>(e: &'a (dyn Error + 'static)) -> Option<&'a WorkError> {
    use mcint::estimate::IntegrateError;
    use mcint::experiment::convergence::ConvergenceError;
    use mcint::experiment::variance::VarianceError;
    let integrate = |i: &'a IntegrateError| match i {
        IntegrateError::Work(w) => Some(w),
        _ => None,
    };
    if let Some(w) = e.downcast_ref::<WorkError>() {
        return Some(w);
    }
    if let Some(i) = e.downcast_ref::<IntegrateError>() {
        return integrate(i);
    }
    match e.downcast_ref::<ConvergenceError>() {
        Some(ConvergenceError::Work(w)) => return Some(w),
        Some(ConvergenceError::Integrate(i)) => return integrate(i),
        _ => {}
    }
    match e.downcast_ref::<VarianceError>() {
        Some(VarianceError::Work(w)) => return Some(w),
        Some(VarianceError::Integrate(i)) => return integrate(i),
        _ => {}
    }
    match e.downcast_ref::<mcint::render::RenderError>() {
        Some(mcint::render::RenderError::Work(w)) => Some(w),
        _ => None,
    }
}
