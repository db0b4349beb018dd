//! `mcint irradiance`: E(p, n) = ∫ L cos θ dω for one light, by a chosen strategy.

use super::args::EstimateArgs;
use super::distribute::DistributeArgs;
use super::report::Report;
use super::{CliResult, Invocation};
use glam::DVec3;
use mcint::experiment::irradiance::IrradianceProblem;
use mcint::light::{Light, LightError};
use mcint::render::{IrradianceError, IrradianceStrategy};
use std::time::Instant;

/// The options of the lights (clap's argument ids): each light uses some of them.
pub const LIGHT_FLAGS: [&str; 8] = [
    "radiance",
    "power",
    "center",
    "radius",
    "light_normal",
    "corner",
    "edge1",
    "edge2",
];

/// The options of the receiver and the strategy, which every light uses.
pub const RECEIVER_FLAGS: [&str; 4] = ["light", "point", "normal", "strategy"];

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum LightKind {
    Sky,
    Disk,
    Sphere,
    Quad,
}

/// `x,y,z` as a vector.
fn vector(s: &str) -> Result<DVec3, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{x}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok(DVec3::new(x, y, z)),
        _ => Err(format!("expected three finite numbers x,y,z, got '{s}'")),
    }
}

/// The light, the receiver and the strategy: what defines an irradiance problem.
#[derive(Debug, clap::Args)]
pub struct IrradianceArgs {
    /// The light: sky, disk, sphere or quad.
    #[arg(long, value_enum, default_value = "disk")]
    light: LightKind,
    /// Radiance L of the light.
    #[arg(long, default_value_t = 1.0, value_name = "L")]
    radiance: f64,
    /// Sky: the falloff L·cosⁿ of the angle to +z.
    #[arg(long, default_value_t = 0.0, value_name = "N")]
    power: f64,
    /// Disk and sphere: the centre [default: 0,0,1 (disk), 0,0,2 (sphere)].
    #[arg(long, value_parser = vector, allow_hyphen_values = true, value_name = "X,Y,Z")]
    center: Option<DVec3>,
    /// Disk and sphere: the radius.
    #[arg(long, default_value_t = 0.5, value_name = "R")]
    radius: f64,
    /// Disk: the normal of its emitting face.
    #[arg(long, value_parser = vector, allow_hyphen_values = true, default_value = "0,0,-1", value_name = "X,Y,Z")]
    light_normal: DVec3,
    /// Quad: a corner.
    #[arg(long, value_parser = vector, allow_hyphen_values = true, default_value = "-0.5,-0.5,1", value_name = "X,Y,Z")]
    corner: DVec3,
    /// Quad: the first edge.
    #[arg(long, value_parser = vector, allow_hyphen_values = true, default_value = "1,0,0", value_name = "X,Y,Z")]
    edge1: DVec3,
    /// Quad: the second edge.
    #[arg(long, value_parser = vector, allow_hyphen_values = true, default_value = "0,1,0", value_name = "X,Y,Z")]
    edge2: DVec3,
    /// The receiver's position.
    #[arg(long, value_parser = vector, allow_hyphen_values = true, default_value = "0,0,0", value_name = "X,Y,Z")]
    point: DVec3,
    /// The receiver's normal (normalized; zero is an error).
    #[arg(long, value_parser = vector, allow_hyphen_values = true, default_value = "0,0,1", value_name = "X,Y,Z")]
    normal: DVec3,
    /// uniform, cosine, light, mis (balance heuristic) or mis-power (power heuristic, β = 2).
    #[arg(long, default_value = "mis", value_name = "NAME")]
    strategy: IrradianceStrategy,
}

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    problem: IrradianceArgs,
    #[command(flatten)]
    estimate: EstimateArgs<{ 1 << 16 }>,
    #[command(flatten)]
    pub distribute: DistributeArgs,
}

impl IrradianceArgs {
    /// The flags `--light` uses (the others are refused when given).
    pub fn light_flags(&self) -> &'static [&'static str] {
        match self.light {
            LightKind::Sky => &["radiance", "power"],
            LightKind::Disk => &["radiance", "center", "radius", "light_normal"],
            LightKind::Sphere => &["radiance", "center", "radius"],
            LightKind::Quad => &["radiance", "corner", "edge1", "edge2"],
        }
    }

    /// Refuses options of other lights given on the command line (`given`: clap's ids).
    pub fn refuse_other_lights(&self, given: &[String]) -> Result<(), String> {
        match given.iter().find(|g| {
            LIGHT_FLAGS.contains(&g.as_str()) && !self.light_flags().contains(&g.as_str())
        }) {
            Some(flag) => Err(format!(
                "--{} does not apply to this --light",
                flag.replace('_', "-")
            )),
            None => Ok(()),
        }
    }

    /// The problem these options describe; errors name the flags to change.
    pub fn problem(&self) -> Result<IrradianceProblem, String> {
        let radiance = DVec3::splat(self.radiance);
        let shape_flags = match self.light {
            LightKind::Sky => "--power",
            LightKind::Disk => "--center, --radius and --light-normal",
            LightKind::Sphere => "--center and --radius",
            LightKind::Quad => "--corner, --edge1 and --edge2",
        };
        let light = match self.light {
            LightKind::Sky => Light::sky(radiance, self.power),
            LightKind::Disk => Light::disk(
                self.center.unwrap_or(DVec3::Z),
                self.light_normal,
                self.radius,
                radiance,
            ),
            LightKind::Sphere => {
                Light::sphere(self.center.unwrap_or(2.0 * DVec3::Z), self.radius, radiance)
            }
            LightKind::Quad => Light::quad(self.corner, self.edge1, self.edge2, radiance),
        }
        .map_err(|e| match e {
            LightError::Radiance(_) => format!("--radiance: {e}"),
            _ => format!("{shape_flags}: {e}"),
        })?;
        let problem = IrradianceProblem {
            light,
            point: self.point,
            normal: self.normal,
            strategy: self.strategy,
        };
        problem.estimator().map_err(|e| match e {
            IrradianceError::Normal(_) => format!("--normal: {e}"),
            _ => format!("--point: {e}"),
        })?;
        Ok(problem)
    }
}

pub fn run(args: Args, inv: &Invocation) -> CliResult {
    let start = Instant::now();
    args.problem.refuse_other_lights(&inv.given)?;
    let problem = args.problem.problem()?;
    let estimator = problem.estimator()?;
    let integrator = args.estimate.integrator()?;
    let exec = args.distribute.executor(inv)?;
    let r = integrator.run_with(&estimator, &exec);
    let Some(mut r) = args
        .distribute
        .finish(&exec, r, args.estimate.output.json)?
    else {
        return Ok(());
    };
    let r = r.remove(0);
    let design = &args.estimate.design;
    let report = Report::new(
        &r,
        design.sampler.name(),
        design.seed,
        problem.exact(),
        super::seconds(start),
    );
    Ok(report.print(args.estimate.output.json)?)
}
