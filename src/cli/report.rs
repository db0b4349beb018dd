//! The result object printed by `pi`, `integrate` and `merge`.

use mcint::estimate::Integral;
use serde::Serialize;

/// `x` to `digits` significant digits: fixed notation for magnitudes in `[10⁻⁴, 10¹⁰)`,
/// scientific otherwise, so that tiny estimates do not print as zeros.
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-4..10).contains(&magnitude) {
        let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.prec$e}", prec = digits - 1)
    }
}

/// One estimate as the CLI prints it; with `--json` exactly these keys.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub estimate: f64,
    /// NaN (printed as null) for deterministic designs.
    pub std_error: Option<f64>,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    /// Points per replicate.
    pub samples: u64,
    pub replicates: u32,
    pub sampler: String,
    pub seed: u64,
    pub exact: Option<f64>,
    pub abs_error: Option<f64>,
    pub elapsed_s: f64,
    /// Samples left out as non-finite (only with `--count-nonfinite`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonfinite: Option<u64>,
    /// What makes the interval doubtful (replicates that collapsed or did not vary).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// The warning for an estimate whose error bar should exist but does not: the spread of its
/// values overflowed (or the mean itself did), so no standard error could be computed.
fn spread_overflowed(r: &Integral) -> Option<String> {
    (r.unit != mcint::estimate::Unit::Deterministic && !r.estimate.std_error.is_finite()).then(|| {
        "the spread of the values overflowed f64: there is no error estimate, and the estimate itself may be far off (the integrand's values reach beyond 1e154)".to_owned()
    })
}

impl Report {
    pub fn new(r: &Integral, sampler: &str, seed: u64, exact: Option<f64>, elapsed_s: f64) -> Self {
        let e = r.estimate;
        let finite = |x: f64| x.is_finite().then_some(x);
        let (lo, hi) = if e.std_error.is_finite() {
            e.interval(0.95)
        } else {
            (f64::NAN, f64::NAN)
        };
        Report {
            estimate: e.mean,
            std_error: finite(e.std_error),
            ci_low: finite(lo),
            ci_high: finite(hi),
            samples: r.samples,
            replicates: r.replicates,
            sampler: sampler.to_owned(),
            seed,
            exact,
            abs_error: exact.map(|x| (e.mean - x).abs()),
            elapsed_s,
            nonfinite: (r.nonfinite > 0).then_some(r.nonfinite),
            warnings: r
                .degeneracy
                .iter()
                .map(|d| d.message())
                .chain(spread_overflowed(r))
                .collect(),
        }
    }

    /// Prints the report: one JSON object, or aligned text.
    pub fn print(&self, json: bool) -> Result<(), serde_json::Error> {
        self.print_with_confidence(json, 0.95)
    }

    /// [`print`](Self::print) with the interval's confidence named in the text.
    pub fn print_with_confidence(
        &self,
        json: bool,
        confidence: f64,
    ) -> Result<(), serde_json::Error> {
        if json {
            println!("{}", serde_json::to_string(self)?);
            return Ok(());
        }
        let opt = |x: Option<f64>| x.map_or("n/a".to_owned(), |v| significant(v, 11));
        let opt_e =
            |x: Option<f64>| x.map_or("n/a (no error estimate)".to_owned(), |v| format!("{v:.3e}"));
        println!("estimate   {}", significant(self.estimate, 11));
        println!("std error  {}", opt_e(self.std_error));
        let level = format!("{:.0}% CI", confidence * 100.0);
        println!("{level:<10} [{}, {}]", opt(self.ci_low), opt(self.ci_high));
        if let Some(exact) = self.exact {
            println!(
                "exact      {}  (abs error {})",
                significant(exact, 11),
                opt_e(self.abs_error)
            );
        }
        println!(
            "samples    {} × {} replicate{}",
            self.samples,
            self.replicates,
            if self.replicates == 1 { "" } else { "s" }
        );
        println!("sampler    {}", self.sampler);
        println!("seed       {}", self.seed);
        if let Some(k) = self.nonfinite {
            println!("nonfinite  {k} samples left out");
        }
        println!("seconds    {:.4}", self.elapsed_s);
        for w in &self.warnings {
            println!("warning    {w}");
        }
        Ok(())
    }
}
