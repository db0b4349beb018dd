//! An executor that remembers: replays known blocks, computes a shard's share, checkpoints.

use super::{BlockResult, Executor, Record, RunId, Shard, WorkError};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// A folder of checkpoint records, written every `every` and when the run ends.
///
/// Each process writes its own record there (`local.json`, `rank-3.json`, with
/// `-shard-K-of-N` for a shard), holding every block it knows; resuming reads them all, so a
/// run may resume with another number of threads, ranks or shards.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    dir: PathBuf,
    every: Duration,
}

impl Checkpoint {
    /// Checkpoints in `dir`, an existing folder, every `every`.
    ///
    /// # Errors
    /// [`WorkError::Folder`] when `dir` is not a folder that can be listed.
    pub fn new(dir: &Path, every: Duration) -> Result<Self, WorkError> {
        Self::records_in(dir)?;
        Ok(Checkpoint {
            dir: dir.to_owned(),
            every,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The work records in `dir` (its `.json` files with the record format tag), by name.
    ///
    /// # Errors
    /// [`WorkError::Folder`]; [`WorkError::Input`] and [`WorkError::Format`] for a record that
    /// cannot be read.
    pub fn records_in(dir: &Path) -> Result<Vec<(PathBuf, Record)>, WorkError> {
        let folder = |e: std::io::Error| WorkError::Folder {
            dir: dir.to_owned(),
            reason: e.to_string(),
        };
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(folder)?
            .map(|e| e.map(|e| e.path()))
            .collect::<Result<_, _>>()
            .map_err(folder)?;
        paths.retain(|p| p.extension().is_some_and(|e| e == "json") && p.is_file());
        paths.sort();
        let mut out = Vec::new();
        for path in paths {
            let text = crate::io::read_input_text(&path, super::MAX_RECORD_BYTES)?;
            // A file named as the processes name theirs, or that begins as a record does, must
            // be one: a damaged or foreign file there is refused, never skipped (and later
            // overwritten). Other JSON files are left alone.
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let ours = name.starts_with("local") || name.starts_with("rank-");
            let looks = text.trim_start().starts_with("{\"format\":\"mcint-work");
            if ours || looks || Record::is_record(&text) {
                let record = Record::parse(&text, &path)?;
                out.push((path, record));
            }
        }
        Ok(out)
    }
}

/// An [`Executor`] over another (`X`, which computes) that keeps a [`Record`] of the blocks:
///
/// * blocks already in the record (read from checkpoints or shards' records) are replayed, not
///   computed;
/// * with a [`Shard`], only the shard's share of a step's missing blocks is computed; when other
///   blocks of the step are still missing the run stops with [`WorkError::Partial`] and
///   [`record`](Self::record) holds what it computed. A shard whose records already hold the
///   rest of a step goes on to the next step, so a run of several steps is driven by rerunning
///   its shards with the merged records until a merge completes it;
/// * [`replay_only`](Self::replay_only) computes nothing: a merge, which stops with
///   [`WorkError::Incomplete`] where blocks are missing;
/// * with a [`Checkpoint`], the record is written every so often as blocks finish, when a
///   shard's share is done, and at [`close`](Self::close).
///
/// Without a shard, a checkpoint or [`recording`](Self::recording) it records nothing and
/// costs nothing.
#[derive(Debug)]
pub struct Tracked<X> {
    inner: X,
    shard: Option<Shard>,
    compute: bool,
    step: AtomicUsize,
    book: Book,
}

/// What a [`Tracked`] executor keeps, shared by the threads that compute blocks.
#[derive(Debug)]
struct Book {
    recording: bool,
    checkpoint: Option<Checkpoint>,
    /// This process's checkpoint file name, without the folder.
    file_name: String,
    record: Mutex<Record>,
    /// The bytes of results recorded here (not those read in).
    bytes: Mutex<u64>,
    /// The blocks this process computed, by (step, index).
    own: Mutex<BTreeSet<(usize, usize)>>,
    last_save: Mutex<Instant>,
}

impl<X: Executor> Tracked<X> {
    /// Blocks of `run` computed by `inner`; `invocation` says how the run was started.
    pub fn new(inner: X, run: RunId, invocation: Vec<String>) -> Self {
        let file_name = inner.process_name();
        Tracked {
            inner,
            shard: None,
            compute: true,
            step: AtomicUsize::new(0),
            book: Book {
                recording: false,
                checkpoint: None,
                file_name,
                record: Mutex::new(Record::new(run, invocation)),
                bytes: Mutex::new(0),
                own: Mutex::new(BTreeSet::new()),
                last_save: Mutex::new(Instant::now()),
            },
        }
    }

    /// Computes only `shard`'s share of each step.
    #[must_use]
    pub fn shard(mut self, shard: Shard) -> Self {
        self.shard = Some(shard);
        self.book.recording = true;
        self.book.file_name += &format!("-shard-{}-of-{}", shard.index(), shard.count());
        self
    }

    /// Computes nothing: every block must come from the records.
    #[must_use]
    pub fn replay_only(mut self) -> Self {
        self.compute = false;
        self
    }

    /// Keeps every block computed in the record.
    #[must_use]
    pub fn recording(mut self) -> Self {
        self.book.recording = true;
        self
    }

    /// Writes checkpoints.
    #[must_use]
    pub fn checkpoint(mut self, checkpoint: Checkpoint) -> Self {
        super::CHECKPOINTING.store(true, std::sync::atomic::Ordering::SeqCst);
        self.book.checkpoint = Some(checkpoint);
        self.book.recording = true;
        self
    }

    /// Adds the blocks of `record` (read from `path`) to those known.
    ///
    /// # Errors
    /// As for [`Record::absorb`].
    ///
    /// A record at this process's own checkpoint path (its earlier checkpoint) counts as its
    /// own: its blocks stay in the checkpoints and [`own_record`](Self::own_record) it writes.
    pub fn resume_from(&self, record: Record, path: &Path) -> Result<(), WorkError> {
        let mine = self.book.checkpoint.as_ref().is_some_and(|_| {
            path.file_name().and_then(|n| n.to_str())
                == Some(&format!("{}.json", self.book.file_name))
        });
        if mine {
            let mut own = self.book.own.lock().unwrap_or_else(|e| e.into_inner());
            for (s, step) in record.steps.iter().enumerate() {
                own.extend(step.blocks.keys().map(|&i| (s, i)));
            }
        }
        self.book.lock().absorb(record, path)
    }

    /// Every block known: those read in and those computed (under MPI, every rank's).
    pub fn record(&self) -> Record {
        self.book.lock().clone()
    }

    /// The blocks this process computed (and those of its own earlier checkpoint): what its
    /// checkpoints and a shard's state hold, so that the shards' and ranks' files do not each
    /// repeat what the others hold.
    pub fn own_record(&self) -> Record {
        self.book.own_record(&self.book.lock())
    }

    /// Writes the checkpoint (if any) now: at the end of a run.
    ///
    /// # Errors
    /// [`WorkError::Output`].
    pub fn close(&self) -> Result<(), WorkError> {
        let record = self.book.lock();
        self.book.save(&record)
    }

    /// The executor that computes.
    pub fn inner(&self) -> &X {
        &self.inner
    }
}

impl Book {
    fn lock(&self) -> std::sync::MutexGuard<'_, Record> {
        self.record.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Writes the checkpoint now.
    /// The blocks of `record` this process computed.
    fn own_record(&self, record: &Record) -> Record {
        let own = self.own.lock().unwrap_or_else(|e| e.into_inner());
        record.only(|step, index| own.contains(&(step, index)))
    }

    fn save(&self, record: &Record) -> Result<(), WorkError> {
        if let Some(c) = &self.checkpoint {
            self.own_record(record)
                .write(&c.dir.join(format!("{}.json", self.file_name)))?;
            *self.last_save.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
        }
        Ok(())
    }

    /// Records block `index` of `step` and writes the checkpoint if it is due.
    fn note<T: BlockResult>(&self, step: usize, index: usize, t: &T) -> Result<(), WorkError> {
        if !self.recording {
            return Ok(());
        }
        let value = encode(step, index, t)?;
        let mut record = self.lock();
        self.account(value.get().len())?;
        record.steps[step].blocks.insert(index, value);
        self.own
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert((step, index));
        self.save_if_due(&record)
    }

    /// Counts `bytes` more of recorded results against the memory budget.
    fn account(&self, bytes: usize) -> Result<(), WorkError> {
        let mut held = self.bytes.lock().unwrap_or_else(|e| e.into_inner());
        *held += bytes as u64;
        // A record is held as its text, and written as a copy of it.
        crate::memory::check("the record of the blocks' results", held.saturating_mul(2))?;
        Ok(())
    }

    /// Writes the checkpoint if the last one is `every` old.
    fn save_if_due(&self, record: &Record) -> Result<(), WorkError> {
        let due = self.checkpoint.as_ref().is_some_and(|c| {
            self.last_save
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .elapsed()
                >= c.every
        });
        if due { self.save(record) } else { Ok(()) }
    }
}

impl<X: Executor> Executor for Tracked<X> {
    fn compute<T, E, F>(&self, todo: &[usize], f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync,
    {
        self.inner.compute(todo, f)
    }

    fn blocks<T, E, F>(&self, count: usize, f: &F) -> Result<Vec<T>, E>
    where
        T: BlockResult,
        E: From<WorkError> + Send + std::fmt::Display,
        F: Fn(usize) -> Result<T, E> + Sync,
    {
        let step = self.step.fetch_add(1, Ordering::SeqCst);
        let book = &self.book;
        let missing: Vec<usize> = {
            let mut record = book.lock();
            let s = record.step_mut(step, count, Path::new("the records"))?;
            (0..count).filter(|i| !s.blocks.contains_key(i)).collect()
        };
        if !self.compute && !missing.is_empty() {
            return Err(WorkError::Incomplete {
                step,
                missing: missing.len(),
                count,
            }
            .into());
        }
        let todo: Vec<usize> = match self.shard {
            Some(shard) => {
                let mine = shard.range(count);
                missing
                    .iter()
                    .copied()
                    .filter(|i| mine.contains(i))
                    .collect()
            }
            None => missing,
        };
        let noted = |i: usize| -> Result<T, E> {
            // Asked to stop (SIGTERM, SIGINT): no new block starts.
            if book.checkpoint.is_some() && super::interrupted() {
                return Err(WorkError::Interrupted.into());
            }
            let t = f(i)?;
            book.note(step, i, &t)?;
            Ok(t)
        };
        let computed = match self.inner.compute(&todo, &noted) {
            Ok(c) => c,
            Err(e) => {
                // What finished before the stop is kept.
                if book.checkpoint.is_some() && super::interrupted() {
                    book.save(&book.lock())?;
                }
                return Err(e);
            }
        };
        if book.recording {
            // Blocks computed by other processes come back here; record them too.
            let mut record = book.lock();
            for (&i, t) in todo.iter().zip(&computed) {
                if record.get(step, i).is_none() {
                    let value = encode(step, i, t)?;
                    book.account(value.get().len())?;
                    record.steps[step].blocks.insert(i, value);
                }
            }
        }
        let record = book.lock();
        let complete = record.steps[step].blocks.len() == count;
        if let Some(shard) = self.shard
            && !complete
        {
            book.save(&record)?;
            return Err(WorkError::Partial { step, shard }.into());
        }
        let mut computed = todo.iter().copied().zip(computed).peekable();
        let mut out = Vec::with_capacity(count);
        for i in 0..count {
            match computed.next_if(|(j, _)| *j == i) {
                Some((_, t)) => out.push(t),
                None => {
                    let value = record.get(step, i).ok_or(WorkError::Decode {
                        step,
                        index: i,
                        reason: "it was neither computed nor recorded (do the processes run the same command line?)".to_owned(),
                    })?;
                    let t = T::deserialize(value).map_err(|e| WorkError::Decode {
                        step,
                        index: i,
                        reason: e.to_string(),
                    })?;
                    out.push(t);
                }
            }
        }
        book.save_if_due(&record)?;
        Ok(out)
    }

    fn exchange(&self, mine: &[u8]) -> Result<Vec<Vec<u8>>, WorkError> {
        self.inner.exchange(mine)
    }

    fn local_only(&self) -> bool {
        self.inner.local_only()
            && self.compute
            && self.shard.is_none()
            && !self.book.recording
            && self.book.lock().known() == 0
    }

    fn is_root(&self) -> bool {
        self.inner.is_root()
    }

    fn process_name(&self) -> String {
        self.inner.process_name()
    }
}

/// A block's result as JSON text.
fn encode<T: BlockResult>(
    step: usize,
    index: usize,
    t: &T,
) -> Result<Box<serde_json::value::RawValue>, WorkError> {
    serde_json::value::to_raw_value(t).map_err(|e| WorkError::Decode {
        step,
        index,
        reason: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::Local;
    use super::*;

    fn run() -> RunId {
        RunId::new().with("command", "test").with("n", "10")
    }

    /// A two-step run: step 1's blocks depend on step 0's sum.
    fn two_steps(exec: &impl Executor) -> Result<u64, WorkError> {
        let first: Vec<u64> = exec.blocks(5, &|i| Ok::<_, WorkError>(i as u64 + 1))?;
        let sum: u64 = first.iter().sum();
        let second: Vec<u64> = exec.blocks(3, &|i| Ok::<_, WorkError>(sum * i as u64))?;
        Ok(second.iter().sum())
    }

    #[test]
    fn shards_and_a_replay_give_the_whole_run() {
        let whole = two_steps(&Local).unwrap();
        assert_eq!(whole, 45);
        for n in [1, 2, 3, 7] {
            // Each round: every shard from the merged records, until a replay completes.
            let mut merged = Record::new(run(), vec![]);
            let result = loop {
                let replay = Tracked::new(Local, run(), vec![]).replay_only();
                replay.resume_from(merged.clone(), Path::new("m")).unwrap();
                match two_steps(&replay) {
                    Ok(v) => break v,
                    Err(WorkError::Incomplete { .. }) => {}
                    Err(e) => panic!("{e}"),
                }
                for k in 1..=n {
                    let shard = Tracked::new(Local, run(), vec![]).shard(Shard::new(k, n).unwrap());
                    shard.resume_from(merged.clone(), Path::new("m")).unwrap();
                    match two_steps(&shard) {
                        Err(WorkError::Partial { .. }) | Ok(_) => {}
                        Err(e) => panic!("{e}"),
                    }
                    merged.absorb(shard.own_record(), Path::new("s")).unwrap();
                }
            };
            assert_eq!(result, whole, "{n} shards");
        }
    }

    #[test]
    fn a_record_of_another_run_is_refused_by_name() {
        let t = Tracked::new(Local, run(), vec![]);
        let other = Record::new(run().with("n", "11"), vec![]);
        let e = t.resume_from(other, Path::new("cp.json")).unwrap_err();
        assert!(e.to_string().contains("n is 11 there, 10 here"), "{e}");
    }

    #[test]
    fn conflicting_blocks_are_refused() {
        let a = Tracked::new(Local, run(), vec![]).recording();
        two_steps(&a).unwrap();
        let mut bad = a.record();
        bad.steps[0]
            .blocks
            .insert(2, serde_json::value::to_raw_value(&99).unwrap());
        let mut merged = a.record();
        let e = merged.absorb(bad, Path::new("bad.json")).unwrap_err();
        assert!(
            matches!(
                e,
                WorkError::Conflict {
                    step: 0,
                    index: 2,
                    ..
                }
            ),
            "{e}"
        );
    }
}
