//! Records of finished blocks: what checkpoints and shards write, and merges and resumes read.

use super::WorkError;
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use std::collections::BTreeMap;
use std::path::Path;

/// The `format` tag of work records.
pub const RECORD_FORMAT: &str = "mcint-work/1";

/// The most bytes a record file may hold: 1 GiB (a record of `10⁶` blocks of a few numbers
/// each holds about 100 MB).
pub const MAX_RECORD_BYTES: u64 = 1 << 30;

/// What makes two records records of the same run: every argument that decides its work, by
/// name, as text (the command, its problem, sizes, seeds; not threads, shards or paths).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct RunId(BTreeMap<String, String>);

impl RunId {
    /// An empty identity.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an argument.
    #[must_use]
    pub fn with(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.0.insert(key.into(), value.into());
        self
    }

    /// The arguments, by name.
    pub fn arguments(&self) -> &BTreeMap<String, String> {
        &self.0
    }

    /// `Ok` when `recorded` (read from `path`) is this run; otherwise the first argument, by
    /// name, that differs.
    ///
    /// # Errors
    /// [`WorkError::OtherRun`].
    pub fn check(&self, recorded: &RunId, path: &Path) -> Result<(), WorkError> {
        let absent = || "(absent)".to_owned();
        // The command and the version first: another command differs in everything.
        let first = ["command".to_owned(), "version".to_owned()];
        let keys = first.iter().chain(self.0.keys()).chain(recorded.0.keys());
        for key in keys {
            let (ours, theirs) = (self.0.get(key), recorded.0.get(key));
            if ours != theirs {
                return Err(WorkError::OtherRun {
                    path: path.to_owned(),
                    key: key.clone(),
                    recorded: theirs.cloned().unwrap_or_else(absent),
                    given: ours.cloned().unwrap_or_else(absent),
                });
            }
        }
        Ok(())
    }
}

/// The known blocks of one step.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// The step's number of blocks.
    pub count: usize,
    /// The results of the blocks known, by index, as the JSON text they were written as.
    pub blocks: BTreeMap<usize, Box<RawValue>>,
}

/// The finished blocks of a run, step by step, with the run's identity.
///
/// A record is the run's own output: its identity and shape are checked when it is read and
/// merged, and a block that two records both hold must agree; the numbers themselves are
/// trusted (a record edited by hand gives what it says).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    format: String,
    /// The run.
    pub run: RunId,
    /// How the run was started (for a command line, its arguments), so that a merge can finish
    /// it.
    pub invocation: Vec<String>,
    /// The known blocks of each step so far.
    pub steps: Vec<Step>,
}

impl Record {
    /// An empty record of `run`.
    pub fn new(run: RunId, invocation: Vec<String>) -> Self {
        Record {
            format: RECORD_FORMAT.to_owned(),
            run,
            invocation,
            steps: Vec::new(),
        }
    }

    /// Reads a record, checking its format.
    ///
    /// # Errors
    /// [`WorkError::Input`] and [`WorkError::Format`].
    pub fn read(path: &Path) -> Result<Self, WorkError> {
        Self::parse(&crate::io::read_input_text(path, MAX_RECORD_BYTES)?, path)
    }

    /// [`read`](Self::read) of a file's text already read (`path` names it in errors).
    ///
    /// # Errors
    /// [`WorkError::Format`].
    pub fn parse(text: &str, path: &Path) -> Result<Self, WorkError> {
        let format = |reason: String| WorkError::Format {
            path: path.to_owned(),
            reason,
        };
        /// The format tag alone, read before the rest.
        #[derive(Deserialize)]
        struct Tag {
            format: Option<String>,
        }
        let tag: Tag = serde_json::from_str(text).map_err(|e| format(e.to_string()))?;
        match tag.format.as_deref() {
            Some(RECORD_FORMAT) => {}
            Some(other) => return Err(format(format!("its format is {other:?}"))),
            None => return Err(format("it has no format tag".to_owned())),
        }
        let record: Record = serde_json::from_str(text).map_err(|e| format(e.to_string()))?;
        for (s, step) in record.steps.iter().enumerate() {
            if let Some((&last, _)) = step.blocks.last_key_value()
                && last >= step.count
            {
                return Err(format(format!(
                    "step {s} holds block {last} of only {} blocks",
                    step.count
                )));
            }
        }
        Ok(record)
    }

    /// Whether `text` is a work record's (by its format tag), not another kind of file's.
    pub fn is_record(text: &str) -> bool {
        /// The format tag alone: the rest is skipped, not built into values.
        #[derive(Deserialize)]
        struct Tag<'a> {
            #[serde(borrow)]
            format: Option<std::borrow::Cow<'a, str>>,
        }
        serde_json::from_str::<Tag>(text).is_ok_and(|t| t.format.as_deref() == Some(RECORD_FORMAT))
    }

    /// Writes the record atomically.
    ///
    /// # Errors
    /// [`WorkError::Output`].
    pub fn write(&self, path: &Path) -> Result<(), WorkError> {
        crate::io::write_atomic(path, |w| {
            serde_json::to_writer(&mut *w, self)?;
            w.write_all(b"\n")
        })?;
        Ok(())
    }

    /// The number of blocks known in all.
    pub fn known(&self) -> usize {
        self.steps.iter().map(|s| s.blocks.len()).sum()
    }

    /// The bytes of the blocks' results held, as JSON text.
    pub fn bytes(&self) -> u64 {
        self.steps
            .iter()
            .flat_map(|s| s.blocks.values())
            .map(|v| v.get().len() as u64)
            .sum()
    }

    /// The result of block `index` of step `step`, if known.
    pub fn get(&self, step: usize, index: usize) -> Option<&RawValue> {
        self.steps
            .get(step)
            .and_then(|s| s.blocks.get(&index))
            .map(AsRef::as_ref)
    }

    /// The step `step` of `count` blocks, made if new.
    ///
    /// # Errors
    /// [`WorkError::BlockCount`] when the record has that step with another count (`path`
    /// names the record in the message).
    pub fn step_mut(
        &mut self,
        step: usize,
        count: usize,
        path: &Path,
    ) -> Result<&mut Step, WorkError> {
        while self.steps.len() <= step {
            self.steps.push(Step {
                count,
                blocks: BTreeMap::new(),
            });
        }
        let s = &mut self.steps[step];
        if s.count != count {
            return Err(WorkError::BlockCount {
                path: path.to_owned(),
                step,
                recorded: s.count,
                given: count,
            });
        }
        Ok(s)
    }

    /// This record with only the blocks `keep(step, index)` keeps (every step, perhaps empty).
    pub fn only(&self, keep: impl Fn(usize, usize) -> bool) -> Record {
        Record {
            format: self.format.clone(),
            run: self.run.clone(),
            invocation: self.invocation.clone(),
            steps: self
                .steps
                .iter()
                .enumerate()
                .map(|(s, step)| Step {
                    count: step.count,
                    blocks: step
                        .blocks
                        .iter()
                        .filter(|(i, _)| keep(s, **i))
                        .map(|(i, v)| (*i, v.clone()))
                        .collect(),
                })
                .collect(),
        }
    }

    /// Adds the blocks of `other` (read from `path`), which must be a record of the same run
    /// agreeing with this one on every block both hold.
    ///
    /// # Errors
    /// [`WorkError::OtherRun`], [`WorkError::BlockCount`], [`WorkError::Conflict`].
    pub fn absorb(&mut self, other: Record, path: &Path) -> Result<(), WorkError> {
        self.run.check(&other.run, path)?;
        for (s, step) in other.steps.into_iter().enumerate() {
            let mine = self.step_mut(s, step.count, path)?;
            for (index, value) in step.blocks {
                match mine.blocks.get(&index) {
                    Some(v) if v.get() != value.get() => {
                        return Err(WorkError::Conflict {
                            path: path.to_owned(),
                            step: s,
                            index,
                        });
                    }
                    Some(_) => {}
                    None => {
                        mine.blocks.insert(index, value);
                    }
                }
            }
        }
        Ok(())
    }
}
