//! `mcint demo`: the tour, written under one folder.

use super::pi::report;
use super::report::Report;
use super::{CliResult, SamplerArgs};
use mcint::estimate::{BoxDomain, Integral, Integrator, Proposal};
use mcint::experiment::peak::{gaussian_peak, gaussian_peak_exact, gaussian_peak_proposal};
use mcint::sampler::SamplerKind;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder for everything the demo writes.
    #[arg(long, default_value = "mcint-demo", value_name = "DIR")]
    out: PathBuf,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
}

/// Points per sampler in the π table.
const PI_SAMPLES: u64 = 1 << 20;

pub fn run(args: Args, quiet: bool) -> CliResult {
    fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create output folder {}: {e}", args.out.display()))?;
    let mut written = vec![pi_table(&args)?];
    written.push(peak_table(&args)?);
    if !quiet {
        println!();
        for path in written.iter().flatten() {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn create(path: &Path) -> Result<fs::File, String> {
    fs::File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Optional numbers as CSV cells (empty when absent).
fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:?}"))
}

/// π with every sampler: `pi.csv` and `pi.json`.
fn pi_table(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    println!(
        "π from N = 2^20 points of the unit square (seed {}):\n",
        args.seed
    );
    println!(
        "{:<11} {:>14} {:>11} {:>11} {:>9}",
        "sampler", "estimate", "abs error", "std error", "seconds"
    );
    let mut rows: Vec<Report> = Vec::new();
    for kind in SamplerKind::ALL {
        let sampler = SamplerArgs {
            sampler: kind,
            seed: args.seed,
            scramble: None,
        };
        let r = report(&sampler, PI_SAMPLES, None)?;
        println!(
            "{:<11} {:>14.10} {:>11.3e} {:>11.3e} {:>9.4}",
            r.sampler,
            r.estimate,
            r.abs_error.unwrap_or(f64::NAN),
            r.std_error.unwrap_or(f64::NAN),
            r.elapsed_s
        );
        rows.push(r);
    }
    println!(
        "\n(uniform: one design, Bernoulli std error; the others: 16 independent randomizations of\n 2^20 points each, std error of their mean from the spread of the 16.)"
    );
    let csv_path = args.out.join("pi.csv");
    let mut csv = create(&csv_path)?;
    writeln!(
        csv,
        "sampler,samples,replicates,seed,estimate,std_error,ci_low,ci_high,exact,abs_error,elapsed_s"
    )?;
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{},{:?},{},{},{},{},{},{:?}",
            r.sampler,
            r.samples,
            r.replicates,
            r.seed,
            r.estimate,
            cell(r.std_error),
            cell(r.ci_low),
            cell(r.ci_high),
            cell(r.exact),
            cell(r.abs_error),
            r.elapsed_s
        )?;
    }
    let json_path = args.out.join("pi.json");
    fs::write(&json_path, serde_json::to_string_pretty(&rows)? + "\n")
        .map_err(|e| format!("cannot write {}: {e}", json_path.display()))?;
    Ok(vec![csv_path, json_path])
}

/// The 8-D Gaussian peak, plain and importance-sampled: `peak.csv`.
fn peak_table(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let dim = 8;
    let exact = gaussian_peak_exact(dim);
    println!(
        "\n8-D Gaussian peak ∫ Π (10/√π) exp(−100 (xᵢ − ½)²) dx = erf(5)^8 = {exact:.12},\n2^16 points × 8 replicates (scipy's qmc_quad on this budget: 0.55 ± 0.09):\n"
    );
    println!(
        "{:<11} {:<22} {:>12} {:>11} {:>10} {:>7}",
        "sampler", "method", "estimate", "std error", "rel error", "covers"
    );
    let cube = BoxDomain::unit(dim)?;
    let proposal = gaussian_peak_proposal(dim, 1.2)?;
    let methods: [(&str, &dyn Proposal); 2] =
        [("plain", &cube), ("IS truncated normal", &proposal)];
    let path = args.out.join("peak.csv");
    let mut csv = create(&path)?;
    writeln!(
        csv,
        "sampler,method,samples,replicates,estimate,std_error,rel_error,covers,exact"
    )?;
    for kind in [SamplerKind::Uniform, SamplerKind::Sobol] {
        for (method, p) in methods {
            let r: Integral = Integrator::new(kind, 1 << 16)
                .replicates(8)
                .seed(args.seed)
                .integrate(gaussian_peak, p)?;
            let e = r.estimate;
            let (lo, hi) = e.interval(0.95);
            let covers = lo <= exact && exact <= hi;
            let rel = (e.mean / exact - 1.0).abs();
            println!(
                "{:<11} {:<22} {:>12.8} {:>11.3e} {:>10.2e} {:>7}",
                kind.name(),
                method,
                e.mean,
                e.std_error,
                rel,
                if covers { "yes" } else { "no" }
            );
            writeln!(
                csv,
                "{},{method},{},{},{:?},{:?},{rel:?},{covers},{exact:?}",
                kind.name(),
                r.samples,
                r.replicates,
                e.mean,
                e.std_error
            )?;
        }
    }
    Ok(vec![path])
}
