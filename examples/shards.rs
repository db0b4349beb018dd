//! # Shards: one integration cut into pieces any executor can run, merged to the same bits
//!
//! An integration's work is a fixed list of blocks (it depends on the problem alone), and its
//! result merges the blocks in block order. Here the 4-D Genz Gaussian to a tolerance of 1e-6
//! (a run of several doubling steps) is split into 3 shards, as 3 jobs of a scheduler's array
//! would run it: each round, every shard computes its share of the next step from the records
//! so far ([`Tracked::shard`]); a replay of the merged records ([`Tracked::replay_only`])
//! finishes the run once every step is there. The result is bit-identical to the run in one
//! process. Run with `cargo run --release --example shards` from anywhere.

use mcint::estimate::{Configure, FnIntegrand, IntegrateError, Integrator, StoppedIntegral};
use mcint::sampler::SamplerKind;
use mcint::work::{Local, Record, RunId, Shard, Tracked, WorkError};
use std::path::Path;

const SHARDS: u64 = 3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // exp(−Σ (x_i − 1/2)²) over the unit 4-cube.
    let f = FnIntegrand::new(4, |x: &[f64]| {
        (-x.iter().map(|t| (t - 0.5) * (t - 0.5)).sum::<f64>()).exp()
    });
    let run = Integrator::new(SamplerKind::Sobol, 1)
        .seed(7)
        .tolerance(1e-6, 0.0);
    let whole: StoppedIntegral = run.run(&f)?;

    // What makes records records of this run (a command line would list its arguments).
    let id = RunId::new().with("example", "shards").with("seed", "7");
    let mut merged = Record::new(id.clone(), Vec::new());
    let mut rounds = 0;
    let sharded = loop {
        // Try to finish the run from the records alone.
        let replay = Tracked::new(Local, id.clone(), Vec::new()).replay_only();
        replay.resume_from(merged.clone(), Path::new("merged records"))?;
        match run.run_with(&f, &replay) {
            Ok(r) => break r,
            Err(IntegrateError::Work(WorkError::Incomplete { .. })) => {}
            Err(e) => return Err(e.into()),
        }
        // Another round: every shard computes its share of the first step not yet recorded.
        rounds += 1;
        for k in 1..=SHARDS {
            let shard = Tracked::new(Local, id.clone(), Vec::new()).shard(Shard::new(k, SHARDS)?);
            shard.resume_from(merged.clone(), Path::new("merged records"))?;
            match run.run_with(&f, &shard) {
                Ok(_) | Err(IntegrateError::Work(WorkError::Partial { .. })) => {}
                Err(e) => return Err(e.into()),
            }
            merged.absorb(shard.record(), Path::new("shard record"))?;
        }
    };
    let (a, b) = (&whole.outputs[0].integral, &sharded.outputs[0].integral);
    println!(
        "one process: {:.15} ± {:.2e} from {} points",
        a.estimate.mean, whole.outputs[0].half_width, whole.samples_used
    );
    println!(
        "{SHARDS} shards:    {:.15} ± {:.2e} from {} points, {rounds} rounds, {} blocks recorded",
        b.estimate.mean,
        sharded.outputs[0].half_width,
        sharded.samples_used,
        merged.known()
    );
    assert_eq!(a.estimate.mean.to_bits(), b.estimate.mean.to_bits());
    assert_eq!(whole.samples_used, sharded.samples_used);
    println!("bit-identical");
    Ok(())
}
