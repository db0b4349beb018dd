//! `mcint integrate`: a test function over the unit cube.

use super::CliResult;
use super::adaptive::{AdaptiveArgs, Run};
use super::args::{EstimateArgs, FunctionArgs};
use super::lattice::PeriodizeArg;
use super::report::Report;
use super::tolerance::{StoppedReport, ToleranceArgs};
use mcint::estimate::Configure;
use mcint::estimate::NonFinitePolicy;
use mcint::experiment::functions::Family;
use mcint::experiment::state::{IntegralProblem, IntegralState};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// oscillatory, product-peak, corner-peak, gaussian, continuous, discontinuous, keister or
    /// ridge.
    #[arg(long, value_name = "NAME")]
    function: Family,
    #[command(flatten)]
    params: FunctionArgs,
    #[command(flatten)]
    estimate: EstimateArgs<4096>,
    /// Report NaN/infinite values instead of stopping at them: plain runs leave them out of the
    /// average, VEGAS and MISER count them as 0 (default: error).
    #[arg(long)]
    count_nonfinite: bool,
    /// Write the accumulated state here, for `mcint merge`.
    #[arg(long, value_name = "FILE")]
    state_out: Option<PathBuf>,
    #[command(flatten)]
    tolerance: ToleranceArgs,
    #[command(flatten)]
    adaptive: AdaptiveArgs,
    #[command(flatten)]
    periodize: PeriodizeArg,
}

pub fn run(args: Args, given: &[String]) -> CliResult {
    let start = Instant::now();
    let f = args.params.function(args.function)?;
    if let Some(path) = &args.state_out {
        super::output::check_distinct(&[("--state-out", path)])?;
    }
    if let Some(method) = args.adaptive.method(given)? {
        let run = Run {
            method,
            args: &args.adaptive,
            tolerance: &args.tolerance,
            seed: args.estimate.design.seed,
            count_nonfinite: args.count_nonfinite,
            exact: f.exact(),
            json: args.estimate.output.json,
        };
        return run.run(&f, start);
    }
    // A test function is its own estimator on the unit cube, evaluated a block at a time.
    let est = &f;
    let mut integrator = args.estimate.integrator()?;
    if args.function.infinite_at_origin() && !integrator.design().info(1).randomized() {
        return Err("--scramble: keister maps x to Φ⁻¹(x), −∞ at the origin where unscrambled sequences start; use the default scramble (owen for sobol, permute for halton, shift for lattice)".into());
    }
    if args.count_nonfinite {
        integrator = integrator.nonfinite(NonFinitePolicy::Drop);
    }
    let exact = f.exact();
    let design = &args.estimate.design;
    if let Some(run) = args.tolerance.run(
        integrator.clone(),
        f.dim(),
        given,
        args.function == Family::Discontinuous,
    )? {
        if args.state_out.is_some() {
            return Err("--state-out: a run to a tolerance has no mergeable state (its steps depend on the data); leave --state-out out or give --samples".into());
        }
        let r = args.periodize.apply(&est, |e| run.run(e))?;
        let report = Report::new(
            &r.outputs[0].integral,
            design.sampler.name(),
            design.seed,
            exact,
            super::seconds(start),
        );
        return Ok(StoppedReport::new(
            &r,
            &args.tolerance,
            args.function == Family::Discontinuous,
            report,
        )
        .print(args.estimate.output.json)?);
    }
    if args.state_out.is_some() && (design.lattice.given() || args.periodize.periodize.is_some()) {
        return Err("--state-out: a state file records the sampler and its scramble only, not --generating-vector, --lattice-order or --periodize; leave them out or leave --state-out out".into());
    }
    let r = args.periodize.apply(&est, |e| integrator.run(e))?.remove(0);
    if let Some(path) = &args.state_out {
        let problem = IntegralProblem {
            function: args.function.to_string(),
            dim: f.dim(),
            a: f.a().to_vec(),
            u: f.u().to_vec(),
            sampler: design.sampler,
            scramble: design.scramble(),
        };
        IntegralState::new(problem, design.seed, exact, &r)
            .write(path)
            .map_err(|e| format!("--state-out: {e}"))?;
    }
    let report = Report::new(
        &r,
        design.sampler.name(),
        design.seed,
        exact,
        super::seconds(start),
    );
    Ok(report.print(args.estimate.output.json)?)
}
