//! Partial results of test-function integrations, saved to merge later: the state-file format
//! and the rules for which parts combine.
//!
//! A state file holds the problem (function, parameters, sampler, scramble), the seed, and the
//! independent units behind the error bar ([`MeanVar`] of samples or replicate means). Parts
//! of the same problem with *different* seeds are independent and merge by Chan's update into
//! the estimate all their evidence gives; anything else is refused with the reason.

use crate::estimate::{Integral, MeanVar, Unit};
use crate::sampler::{SamplerKind, Scramble};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The `format` tag of state files.
pub const STATE_FORMAT: &str = "mcint-integral-state/1";

/// What makes two partial runs estimates of the same thing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegralProblem {
    /// The test function's name.
    pub function: String,
    /// Its dimension.
    pub dim: usize,
    /// Its parameters `a`, one per dimension.
    pub a: Vec<f64>,
    /// Its offsets `u`, one per dimension.
    pub u: Vec<f64>,
    /// The sampler.
    pub sampler: SamplerKind,
    /// Its randomization.
    pub scramble: Option<Scramble>,
}

impl IntegralProblem {
    /// The first field in which `other` differs, if any.
    pub fn differs_in(&self, other: &IntegralProblem) -> Option<&'static str> {
        [
            ("function", self.function == other.function),
            ("dimension", self.dim == other.dim),
            ("a", self.a == other.a),
            ("u", self.u == other.u),
            ("sampler", self.sampler == other.sampler),
            ("scramble", self.scramble == other.scramble),
        ]
        .into_iter()
        .find_map(|(name, same)| (!same).then_some(name))
    }
}

/// The evidence of one run: what [`Integral::from_units`] needs, no derived numbers (so that
/// nothing in the file can disagree with the rest, and nothing is NaN).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Evidence {
    units: MeanVar,
    unit: Unit,
    samples: u64,
    replicates: u32,
    nonfinite: u64,
}

/// A state file: a partial result that `merge` combines with others.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegralState {
    /// [`STATE_FORMAT`].
    pub format: String,
    /// The problem.
    pub problem: IntegralProblem,
    /// The seed of the run.
    pub seed: u64,
    /// The exact value, where known.
    pub exact: Option<f64>,
    integral: Evidence,
}

/// Why state files could not be read, written or merged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StateError {
    /// The file could not be read.
    #[error("cannot read {}: {reason}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not a state file.
    #[error("{} is not an mcint state file ({reason}); write one with `mcint integrate --state-out`", path.display())]
    NotAState {
        /// The file.
        path: PathBuf,
        /// What did not parse.
        reason: String,
    },
    /// A state file of another format version.
    #[error("{} has format '{found}', expected '{STATE_FORMAT}'", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// Its format tag.
        found: String,
    },
    /// The numbers in the file cannot come from a run.
    #[error("{} is not a valid state: {reason}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is impossible about it.
        reason: &'static str,
    },
    /// Fewer than two parts to merge.
    #[error("merging needs at least two parts")]
    TooFew,
    /// Parts of different problems.
    #[error("{} has a different {field} from {}; only runs of the same function, parameters and sampler merge", path.display(), first.display())]
    Mismatch {
        /// The part.
        path: PathBuf,
        /// The first part.
        first: PathBuf,
        /// The field that differs.
        field: &'static str,
    },
    /// Two parts share a seed: their random streams are the same.
    #[error("{} reuses seed {seed}: parts with the same seed share their random streams and are not independent; rerun it with another seed", path.display())]
    SeedReused {
        /// The part.
        path: PathBuf,
        /// The seed.
        seed: u64,
    },
    /// Two parts hold the same data under different seeds: one was copied and relabelled.
    #[error("{} holds exactly the data of {} under another seed: the same evidence would be counted twice", path.display(), other.display())]
    Duplicate {
        /// The part.
        path: PathBuf,
        /// The part it copies.
        other: PathBuf,
    },
    /// Parts whose units cannot combine.
    #[error("{} cannot merge with the others: deterministic designs have no error to combine, and replicated parts need the same number of samples", path.display())]
    Incompatible {
        /// The part.
        path: PathBuf,
    },
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] crate::io::OutputError),
}

impl IntegralState {
    /// The state of `integral`, a run of `problem` with `seed`.
    pub fn new(
        problem: IntegralProblem,
        seed: u64,
        exact: Option<f64>,
        integral: &Integral,
    ) -> Self {
        IntegralState {
            format: STATE_FORMAT.into(),
            problem,
            seed,
            exact,
            integral: Evidence {
                units: integral.units,
                unit: integral.unit,
                samples: integral.samples,
                replicates: integral.replicates,
                nonfinite: integral.nonfinite,
            },
        }
    }

    /// The run's integral, rebuilt from its units.
    pub fn integral(&self) -> Integral {
        let e = self.integral;
        Integral::from_units(e.units, e.unit, e.samples, e.replicates, e.nonfinite)
    }

    /// Writes the state as pretty JSON, atomically.
    ///
    /// # Errors
    /// [`StateError::Write`].
    pub fn write(&self, path: &Path) -> Result<(), StateError> {
        let text = serde_json::to_string_pretty(self).expect("a state serializes") + "\n";
        Ok(crate::io::write_atomic(path, |w| {
            w.write_all(text.as_bytes())
        })?)
    }

    /// Reads and checks a state file.
    ///
    /// # Errors
    /// [`StateError`]: unreadable, not a state file, another format, or numbers no run could
    /// produce (no units, a negative sum of squares, a count that disagrees with the design).
    pub fn read(path: &Path) -> Result<Self, StateError> {
        let text = std::fs::read_to_string(path).map_err(|e| StateError::Read {
            path: path.to_owned(),
            reason: e.to_string(),
        })?;
        let state: IntegralState =
            serde_json::from_str(&text).map_err(|e| StateError::NotAState {
                path: path.to_owned(),
                reason: e.to_string(),
            })?;
        if state.format != STATE_FORMAT {
            return Err(StateError::Format {
                path: path.to_owned(),
                found: state.format,
            });
        }
        state.check().map_err(|reason| StateError::Invalid {
            path: path.to_owned(),
            reason,
        })?;
        Ok(state)
    }

    /// Whether the evidence is something a run produces.
    fn check(&self) -> Result<(), &'static str> {
        let e = self.integral;
        let u = e.units;
        if u.count() == 0 {
            return Err("it holds no units (count 0)");
        }
        if !(u.m2().is_finite() && u.m2() >= 0.0) {
            return Err("its sum of squared deviations m2 is negative or not finite");
        }
        if !u.mean().is_some_and(f64::is_finite) {
            return Err("its mean is not finite");
        }
        if e.samples == 0 || e.replicates == 0 {
            return Err("it has no samples or no replicates");
        }
        let (problem_dim, a, uu) = (self.problem.dim, &self.problem.a, &self.problem.u);
        if problem_dim == 0 || a.len() != problem_dim || uu.len() != problem_dim {
            return Err("its problem needs one a and one u per dimension");
        }
        let consistent = match e.unit {
            Unit::Replicates => u.count() == u64::from(e.replicates) && e.replicates >= 2,
            Unit::Samples | Unit::Deterministic => {
                e.replicates == 1 && e.samples.checked_sub(e.nonfinite) == Some(u.count())
            }
        };
        if !consistent {
            return Err("its unit count does not match its samples and replicates");
        }
        Ok(())
    }
}

/// The merged result of several parts.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The combined integral.
    pub integral: Integral,
    /// Each part's seed, in order.
    pub seeds: Vec<u64>,
}

/// Merges independent parts (`(path, state)`, the path for messages) of one problem.
///
/// # Errors
/// [`StateError`]: fewer than two parts, parts of different problems, a reused seed, data
/// copied under another seed, or units that cannot combine.
pub fn merge(parts: &[(PathBuf, IntegralState)]) -> Result<Merged, StateError> {
    let [(first_path, first), rest @ ..] = parts else {
        return Err(StateError::TooFew);
    };
    if rest.is_empty() {
        return Err(StateError::TooFew);
    }
    let mut seeds = vec![first.seed];
    let mut total = first.integral();
    for (k, (path, s)) in rest.iter().enumerate() {
        if let Some(field) = first.problem.differs_in(&s.problem) {
            return Err(StateError::Mismatch {
                path: path.clone(),
                first: first_path.clone(),
                field,
            });
        }
        if seeds.contains(&s.seed) {
            return Err(StateError::SeedReused {
                path: path.clone(),
                seed: s.seed,
            });
        }
        total = total
            .merge(&s.integral())
            .ok_or_else(|| StateError::Incompatible { path: path.clone() })?;
        if let Some((other, _)) = parts[..=k].iter().find(|(_, o)| o.integral == s.integral) {
            return Err(StateError::Duplicate {
                path: path.clone(),
                other: other.clone(),
            });
        }
        seeds.push(s.seed);
    }
    Ok(Merged {
        integral: total,
        seeds,
    })
}
