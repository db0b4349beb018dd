//! `mcint demo`: the tour, written under one folder.

use super::pi::{PiReport, report};
use super::{CliResult, SamplerArgs};
use mcint::sampler::SamplerKind;
use std::fs;
use std::io::Write;
use std::path::PathBuf;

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
    println!(
        "π from N = 2^20 points of the unit square (seed {}):\n",
        args.seed
    );
    println!(
        "{:<11} {:>14} {:>11} {:>11} {:>9}",
        "sampler", "estimate", "abs error", "std error", "seconds"
    );
    let mut rows: Vec<PiReport> = Vec::new();
    for kind in SamplerKind::ALL {
        let sampler = SamplerArgs {
            sampler: kind,
            seed: args.seed,
            scramble: None,
        };
        let r = report(&sampler, PI_SAMPLES)?;
        println!(
            "{:<11} {:>14.10} {:>11.3e} {:>11.3e} {:>9.4}",
            r.sampler, r.estimate, r.abs_error, r.std_error, r.elapsed_s
        );
        rows.push(r);
    }
    println!(
        "\n(std error is the iid formula; for stratified and QMC designs it overstates the error.)"
    );
    let csv_path = args.out.join("pi.csv");
    let mut csv = fs::File::create(&csv_path)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    writeln!(
        csv,
        "sampler,samples,seed,estimate,std_error,ci_low,ci_high,exact,abs_error,elapsed_s"
    )?;
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            r.sampler,
            r.samples,
            r.seed,
            r.estimate,
            r.std_error,
            r.ci_low,
            r.ci_high,
            r.exact,
            r.abs_error,
            r.elapsed_s
        )?;
    }
    let json_path = args.out.join("pi.json");
    fs::write(&json_path, serde_json::to_string_pretty(&rows)? + "\n")
        .map_err(|e| format!("cannot write {}: {e}", json_path.display()))?;
    if !quiet {
        println!("\nwrote {}", csv_path.display());
        println!("wrote {}", json_path.display());
    }
    Ok(())
}
