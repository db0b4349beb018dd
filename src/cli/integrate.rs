//! `mcint integrate`: a test function over the unit cube, or an option's price.

use super::adaptive::{AdaptiveArgs, Run};
use super::args::{EstimateArgs, FunctionArgs};
use super::distribute::DistributeArgs;
use super::lattice::PeriodizeArg;
use super::option::{Integrand, OptionArgs};
use super::report::Report;
use super::tolerance::{StoppedReport, ToleranceArgs};
use super::{CliResult, Invocation};
use mcint::estimate::Configure;
use mcint::estimate::{NonFinitePolicy, PointEstimator};
use mcint::experiment::functions::Family;
use mcint::experiment::state::{IntegralProblem, IntegralState};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// oscillatory, product-peak, corner-peak, gaussian, continuous, discontinuous, keister or
    /// ridge; or an option priced under geometric Brownian motion on D monitoring times
    /// (`--dim D`): european, asian, barrier, lookback or digital.
    #[arg(long, value_name = "NAME")]
    function: Integrand,
    #[command(flatten)]
    params: FunctionArgs,
    #[command(flatten)]
    option: OptionArgs,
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

/// What the shared part of a run needs to know of its integrand.
struct Problem {
    dim: usize,
    exact: Option<f64>,
    /// `Φ⁻¹` of a coordinate: −∞ at the origin, where unscrambled sequences start.
    infinite_at_origin: bool,
    /// An indicator or a jump: the `net` criterion's bound does not hold.
    discontinuous: bool,
    /// What `--state-out` records (test functions only).
    state: Option<IntegralProblem>,
}

pub fn run(mut args: Args, inv: &Invocation) -> CliResult {
    let given = &inv.given[..];
    let start = Instant::now();
    // A plain run's --state-out alone writes a state of independent parts (`mcint merge` by
    // seeds); split, resumed or stepped runs write their blocks.
    let stepped = args.tolerance.abs_tol.is_some() || args.tolerance.rel_tol.is_some();
    let parts_state = if stepped || args.distribute.distributed() {
        None
    } else {
        args.distribute.state_out.take()
    };
    args.option.refuse_unused(args.function, given)?;
    let family = match args.function {
        Integrand::Test(family) => family,
        Integrand::Option(kind) => {
            for (id, flag) in [("a", "--a"), ("u", "--u"), ("kind_coeff", "--kind-coeff")] {
                if given.iter().any(|g| g == id) {
                    return Err(format!(
                        "{flag} applies to test functions, not to --function {kind}; leave it out"
                    )
                    .into());
                }
            }
            if parts_state.is_some() {
                return Err(format!("--state-out: a state file of independent parts records a test function, not --function {kind}; leave --state-out out (or give --shard)").into());
            }
            let option = args.option.option(kind, args.params.dim)?;
            let problem = Problem {
                dim: args.params.dim,
                exact: option.exact(),
                infinite_at_origin: true,
                discontinuous: option.discontinuous(),
                state: None,
            };
            return integrate(
                &option.integrand(),
                problem,
                &args,
                (inv, parts_state),
                start,
            );
        }
    };
    let f = args.params.function(family)?;
    let problem = Problem {
        dim: f.dim(),
        exact: f.exact(),
        infinite_at_origin: family.infinite_at_origin(),
        discontinuous: family == Family::Discontinuous,
        state: Some(IntegralProblem {
            function: family.to_string(),
            dim: f.dim(),
            a: f.a().to_vec(),
            u: f.u().to_vec(),
            sampler: args.estimate.design.sampler,
            scramble: args.estimate.design.scramble(),
        }),
    };
    // A test function is its own estimator on the unit cube, evaluated a block at a time.
    integrate(&f, problem, &args, (inv, parts_state), start)
}

/// `est` by the method, design and stopping rule `args` ask for, printed.
fn integrate(
    est: &impl PointEstimator,
    problem: Problem,
    args: &Args,
    (inv, parts_state): (&Invocation, Option<PathBuf>),
    start: Instant,
) -> CliResult {
    let given = &inv.given[..];
    if let Some(path) = &parts_state {
        super::output::check_distinct(&[("--state-out", path)])?;
    }
    let exact = problem.exact;
    if let Some(method) = args.adaptive.method(given)? {
        if args.distribute.distributed()
            || args.distribute.state_out.is_some()
            || super::ranks() > 1
        {
            return Err(format!(
                "--method {method}: VEGAS and MISER run in one process for now, without --shard, --state-out, --checkpoint, --resume or MPI ranks; use --method plain to distribute"
            )
            .into());
        }
        let run = Run {
            method,
            args: &args.adaptive,
            tolerance: &args.tolerance,
            seed: args.estimate.design.seed,
            count_nonfinite: args.count_nonfinite,
            exact,
            json: args.estimate.output.json,
        };
        return run.run(est, start);
    }
    let mut integrator = args.estimate.integrator()?;
    if problem.infinite_at_origin && !integrator.design().info(1).randomized() {
        return Err(format!("--scramble: {} maps x to Φ⁻¹(x), −∞ at the origin where unscrambled sequences start; use the default scramble (owen for sobol, permute for halton, shift for lattice)", args.function).into());
    }
    if args.count_nonfinite {
        integrator = integrator.nonfinite(NonFinitePolicy::Drop);
    }
    let design = &args.estimate.design;
    let tolerance = args.tolerance.run(
        integrator.clone(),
        problem.dim,
        given,
        problem.discontinuous,
    )?;
    let exec = args.distribute.executor(inv)?;
    let json = args.estimate.output.json;
    if let Some(run) = tolerance {
        let r = args.periodize.apply(est, |e| run.run_with(e, &exec));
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
        return Ok(
            StoppedReport::new(&r, &args.tolerance, problem.discontinuous, report).print(json)?,
        );
    }
    if parts_state.is_some() && (design.lattice.given() || args.periodize.periodize.is_some()) {
        return Err("--state-out: a state file records the sampler and its scramble only, not --generating-vector, --lattice-order or --periodize; leave them out or leave --state-out out".into());
    }
    let r = args.periodize.apply(est, |e| integrator.run_with(e, &exec));
    let Some(mut r) = args.distribute.finish(&exec, r, json)? else {
        return Ok(());
    };
    let r = r.remove(0);
    if let (Some(path), Some(state)) = (&parts_state, problem.state) {
        IntegralState::new(state, design.seed, exact, &r)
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
