//! Warnings: what a result should be read with, as values a program can match.

use super::degeneracy::Degeneracy;
use serde::Serialize;
use std::fmt;

/// Something a result should be read with: it stands, but not without this.
///
/// ```
/// use mcint::estimate::Warning;
///
/// let w = Warning::DesignLimit { design: "lattice".into(), max_samples: 1 << 20 };
/// assert!(w.to_string().contains("1048576"));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
#[non_exhaustive]
pub enum Warning {
    /// A run to a tolerance stopped at the most points its design can build, before the
    /// tolerance was met (the budget alone would have allowed more).
    DesignLimit {
        /// The design's label.
        design: String,
        /// The most points one of its sets may hold.
        max_samples: u64,
    },
    /// The replicates' spread cannot be trusted as it stands ([`Degeneracy`]).
    Degenerate(Degeneracy),
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::DesignLimit {
                design,
                max_samples,
            } => write!(
                f,
                "budget exhausted at the {design} design's limit of {max_samples} points per set: the tolerance was not met"
            ),
            Warning::Degenerate(d) => f.write_str(&d.message()),
        }
    }
}
