//! Why an adaptive integration could not run.

/// The part of an adaptive run that needs the most memory, for [`AdaptiveError::Memory`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum MemoryPart {
    /// VEGAS's map and its training sums: increments × dimensions.
    Map,
    /// VEGAS's hypercubes: they grow with the evaluations per iteration.
    Hypercubes,
    /// Every iteration's estimate of every output: outputs × iterations.
    Outputs,
    /// MISER's regions under bisection: dimensions and outputs × the depth of the tree.
    Regions,
}

impl MemoryPart {
    /// What the part is and what makes it smaller.
    pub fn describe(self) -> &'static str {
        match self {
            MemoryPart::Map => {
                "the map and its training sums (increments × dimensions): use fewer increments"
            }
            MemoryPart::Hypercubes => "the hypercubes: use fewer evaluations per iteration",
            MemoryPart::Outputs => {
                "every iteration's estimate of every output: use fewer iterations or outputs"
            }
            MemoryPart::Regions => {
                "the regions being bisected (dimensions and outputs × depth): use fewer evaluations"
            }
        }
    }
}

/// Why an adaptive integration could not run. Messages say what was wrong and what is expected,
/// in the library's terms.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AdaptiveError {
    /// [`NonFinitePolicy::Drop`](crate::estimate::NonFinitePolicy::Drop), which VEGAS and MISER
    /// do not have.
    #[error(
        "VEGAS and MISER stop at a non-finite value or count it as 0 (their strata need a value at every point); they cannot drop it"
    )]
    UnsupportedPolicy,
    /// A map or integrand of dimension 0.
    #[error("the dimension must be at least 1")]
    Dimension,
    /// A map's dimension differs from the integrand's.
    #[error(
        "the map has {map} dimensions but the integrand {integrand}; use a map trained on this integrand"
    )]
    MapDimension {
        /// The map's dimension.
        map: usize,
        /// The integrand's.
        integrand: usize,
    },
    /// Increments per axis outside `1..=MAX_INCREMENTS`.
    #[error("{0} increments per axis: a map needs between 1 and 1048576")]
    Increments(usize),
    /// More increments on all axes together than
    /// [`MAX_MAP_INCREMENTS`](super::MAX_MAP_INCREMENTS).
    #[error(
        "a map of {increments} increments on all axes together: at most {max} are supported; use fewer increments per axis"
    )]
    MapSize {
        /// The increments asked for, summed over the axes.
        increments: u64,
        /// The most.
        max: usize,
    },
    /// A grid that is not finite and strictly increasing from 0 to 1.
    #[error("the grid of axis {axis} must rise strictly from 0 to 1")]
    BadGrid {
        /// The axis.
        axis: usize,
    },
    /// Samples for preconditioning of the wrong shape, or outside the unit cube.
    #[error(
        "{points} coordinates for {values} values in {dim} dimensions: preconditioning needs {dim} coordinates in [0, 1] per value"
    )]
    SampleLength {
        /// Coordinates given.
        points: usize,
        /// Values given.
        values: usize,
        /// The map's dimension.
        dim: usize,
    },
    /// Too few evaluations per iteration.
    #[error("{evaluations} evaluations per iteration: at least {min} are needed")]
    Evaluations {
        /// Asked for.
        evaluations: u64,
        /// The least that works.
        min: u64,
    },
    /// More evaluations than [`MAX_EVALS`](super::MAX_EVALS) (per VEGAS iteration, or for a
    /// whole MISER run).
    #[error("{evaluations} evaluations: at most {max} (2^40) are supported")]
    TooManyEvaluations {
        /// Asked for.
        evaluations: u64,
        /// The most.
        max: u64,
    },
    /// No iterations, or more than the most.
    #[error("{0} iterations: at least 1 and at most 100000 are needed")]
    Iterations(u32),
    /// More warm-up iterations than the most.
    #[error("{0} warm-up iterations: at most 100000")]
    Warmup(u32),
    /// A damping or fraction parameter outside its range.
    #[error("{name} = {value}: {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The output to adapt to does not exist.
    #[error("output {output} does not exist: the integrand has {outputs}")]
    Output {
        /// Asked for.
        output: usize,
        /// The integrand's outputs.
        outputs: usize,
    },
    /// The run's map, strata, training sums or results would not fit in the memory this
    /// process may use ([`crate::memory`]).
    #[error("{source}; most of it is for {}", part.describe())]
    Memory {
        /// The part of the run that needs the most.
        part: MemoryPart,
        /// The bytes needed and left.
        source: crate::memory::MemoryError,
    },
    /// The integrand returned a non-finite value at this point.
    #[error(
        "the integrand is {value} at x = {point:?}; it must be finite everywhere (or count non-finite values explicitly)"
    )]
    NonFinite {
        /// Where.
        point: Vec<f64>,
        /// What.
        value: f64,
    },
    /// A tolerance that is negative or not finite, or both zero.
    #[error(
        "tolerance abs = {abs}, rel = {rel}: both must be ≥ 0 and finite, rel < 1, and one > 0"
    )]
    Tolerance {
        /// The absolute tolerance.
        abs: f64,
        /// The relative tolerance.
        rel: f64,
    },
    /// A map file could not be read: missing, a folder, or larger than
    /// [`MAX_MAP_FILE_BYTES`](super::MAX_MAP_FILE_BYTES).
    #[error(transparent)]
    MapInput(#[from] crate::io::InputError),
    /// A map file is not a valid map.
    #[error("cannot read the map {}: {reason}", path.display())]
    MapFile {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// A map file could not be written.
    #[error(transparent)]
    Write(#[from] crate::io::OutputError),
}
