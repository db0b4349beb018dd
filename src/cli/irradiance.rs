//! `mcint irradiance`: E(p, n) = ∫ L cos θ dω for one light, by a chosen strategy.

use super::report::Report;
use super::{CliResult, SamplerArgs};
use glam::DVec3;
use mcint::experiment::irradiance::{Irradiance, Strategy};
use mcint::light::Light;
use std::time::Instant;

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
pub struct ProblemArgs {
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
    strategy: Strategy,
}

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Points per replicate.
    #[arg(long, default_value_t = 1 << 16, value_name = "N")]
    samples: u64,
    #[command(flatten)]
    sampler: SamplerArgs,
    /// Independent randomizations (default 1 for uniform, 16 for the other samplers).
    #[arg(long, value_name = "R")]
    replicates: Option<u32>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

impl ProblemArgs {
    /// The irradiance estimator these options describe.
    pub fn estimator(&self) -> Result<Irradiance, String> {
        Irradiance::new(self.light(), self.point, self.normal, self.strategy)
    }

    /// Whether the incident radiance is smooth (the sky) or has edges (area lights).
    pub fn smooth(&self) -> bool {
        matches!(self.light, LightKind::Sky)
    }

    fn light(&self) -> Light {
        let radiance = self.radiance;
        match self.light {
            LightKind::Sky => Light::Sky {
                radiance,
                power: self.power,
            },
            LightKind::Disk => Light::Disk {
                center: self.center.unwrap_or(DVec3::Z),
                normal: self.light_normal,
                radius: self.radius,
                radiance,
            },
            LightKind::Sphere => Light::Sphere {
                center: self.center.unwrap_or(2.0 * DVec3::Z),
                radius: self.radius,
                radiance,
            },
            LightKind::Quad => Light::Quad {
                corner: self.corner,
                edge1: self.edge1,
                edge2: self.edge2,
                radiance,
            },
        }
    }
}

pub fn run(args: Args) -> CliResult {
    let start = Instant::now();
    let estimator = args.problem.estimator()?;
    let integrator = args.sampler.integrator(args.samples, args.replicates);
    let r = integrator.run(&estimator)?.remove(0);
    let report = Report::new(
        &r,
        args.sampler.sampler.name(),
        args.sampler.seed,
        estimator.exact(),
        super::seconds(start),
    );
    Ok(report.print(args.json)?)
}
