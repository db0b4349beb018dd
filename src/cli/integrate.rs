//! `mcint integrate`: a test function over the unit cube.

use super::adaptive::{AdaptiveArgs, Run};
use super::args::{EstimateArgs, FunctionArgs};
use super::distribute::DistributeArgs;
use super::lattice::PeriodizeArg;
use super::report::Report;
use super::tolerance::{StoppedReport, ToleranceArgs};
use super::{CliResult, Invocation};
use mcint::estimate::Configure;
use mcint::estimate::{BoxDomain, FnIntegrand, ImportanceSampled, NonFinitePolicy};
use mcint::experiment::functions::Family;
use mcint::experiment::state::{IntegralProblem, IntegralState};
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
    #[command(flatten)]
    tolerance: ToleranceArgs,
    #[command(flatten)]
    adaptive: AdaptiveArgs,
    #[command(flatten)]
    periodize: PeriodizeArg,
    #[command(flatten)]
    pub distribute: DistributeArgs,
}

pub fn run(mut args: Args, inv: &Invocation) -> CliResult {
    let given = &inv.given[..];
    let start = Instant::now();
    let f = args.params.function(args.function)?;
    if let Some(method) = args.adaptive.method(given)? {
        if args.distribute.distributed()
            || args.distribute.state_out.is_some()
            || super::ranks() > 1
        {
            return Err(format!(
                "--method {method}: VEGAS and MISER run in one process for now, without --shard, --state-out, --checkpoint, --resume or MPI ranks; use --method plain or a tolerance to distribute"
            )
            .into());
        }
        let run = Run {
            method,
            args: &args.adaptive,
            tolerance: &args.tolerance,
            seed: args.estimate.design.seed,
            count_nonfinite: args.count_nonfinite,
            exact: f.exact(),
            json: args.estimate.output.json,
        };
        return run.run(&FnIntegrand::new(f.dim(), |x: &[f64]| f.eval(x)), start);
    }
    let cube = BoxDomain::unit(f.dim())?;
    let est = ImportanceSampled::new(|x: &[f64], out: &mut [f64]| out[0] = f.eval(x), 1, &cube);
    let mut integrator = args.estimate.integrator()?;
    if args.function.infinite_at_origin() && !integrator.design().info(1).randomized() {
        return Err("--scramble: keister maps x to Φ⁻¹(x), −∞ at the origin where unscrambled sequences start; use the default scramble (owen for sobol, permute for halton, shift for lattice)".into());
    }
    if args.count_nonfinite {
        integrator = integrator.nonfinite(NonFinitePolicy::Drop);
    }
    let exact = f.exact();
    let tolerance = args.tolerance.run(
        integrator.clone(),
        f.dim(),
        given,
        args.function == Family::Discontinuous,
    )?;
    // A plain run's --state-out alone writes a state of independent parts (`mcint merge` by
    // seeds); split or resumed runs write their blocks.
    let parts_state = if tolerance.is_none() && !args.distribute.distributed() {
        args.distribute.state_out.take()
    } else {
        None
    };
    if let Some(path) = &parts_state {
        super::output::check_distinct(&[("--state-out", path)])?;
    }
    let exec = args.distribute.executor(inv)?;
    let json = args.estimate.output.json;
    let design = &args.estimate.design;
    if let Some(run) = tolerance {
        let r = args.periodize.apply(&est, |e| run.run_with(e, &exec));
        let Some(r) = args.distribute.finish(&exec, r, json)? else {
            return Ok(());
        };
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
    if parts_state.is_some() && (design.lattice.given() || args.periodize.periodize.is_some()) {
        return Err("--state-out: a state file records the sampler and its scramble only, not --generating-vector, --lattice-order or --periodize; leave them out or leave --state-out out".into());
    }
    let r = args
        .periodize
        .apply(&est, |e| integrator.run_with(e, &exec));
    let Some(mut r) = args.distribute.finish(&exec, r, json)? else {
        return Ok(());
    };
    let r = r.remove(0);
    if let Some(path) = &parts_state {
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
    Ok(report.print(json)?)
}
