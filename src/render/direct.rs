//! Direct light at a surface point: the two estimators that MIS combines, shared by the path
//! tracer's next-event estimation and the irradiance estimator.
//!
//! At a point `x` with normal `n`, `E = ∫ L cos θ dω` is estimated from a light sample `ω_l ~ p_l`
//! as `L cos θ / p_l`, and from a cosine-sampled direction `ω_b ~ p_b = cos θ/π` as `π L`; with
//! MIS each is weighted by `w_l = h(p_l)/(h(p_l) + h(p_b))` and `w_b = h(p_b)/(h(p_l) + h(p_b))`
//! (balance `h(p) = p`, power `h(p) = p²`).

use super::scene::Scene;
use crate::estimate::Heuristic;
use crate::geometry::{Hit, Ray};
use glam::DVec3;
use std::f64::consts::FRAC_1_PI;

/// A light sample's contribution before its shadow ray is traced.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LightContribution {
    /// The shadow ray toward the light point.
    pub shadow: Ray,
    /// How far the shadow ray must be clear: just short of the light point.
    pub t_max: f64,
    /// `w_l L cos θ / p_l`, counted where the shadow ray is clear.
    pub value: DVec3,
}

/// A light sample from `origin` (already moved off the surface) with normal `n`: light
/// `⌊choice · m⌋` and its point from `u`, weighted against cosine sampling by `mis` (`None`: no
/// MIS). `None` where the sample contributes nothing (below the horizon, black, or of no
/// density).
#[inline(always)]
pub(crate) fn sample_light(
    scene: &Scene,
    origin: DVec3,
    n: DVec3,
    choice: f64,
    u: [f64; 2],
    mis: Option<Heuristic>,
) -> Option<LightContribution> {
    let (_, ls) = scene.lights().sample(origin, choice, u)?;
    let cos = ls.direction.dot(n);
    if !(cos > 0.0 && ls.pdf > 0.0 && ls.radiance.max_element() > 0.0) {
        return None;
    }
    let w = mis.map_or(1.0, |h| h.weight(0, &[ls.pdf, cos * FRAC_1_PI]));
    Some(LightContribution {
        shadow: Ray {
            origin,
            dir: ls.direction,
        },
        t_max: ls.distance * (1.0 - 1e-9),
        value: ls.radiance * (cos * w / ls.pdf),
    })
}

/// What a ray from `origin` along `dir` finds where it ends (`hit`, or the environment when it
/// escapes): the emitted radiance, and the density `P(light) p_l(dir)` with which light sampling
/// would have chosen that direction (for MIS; 0 where nothing emits).
#[inline(always)]
pub(crate) fn found_light(
    scene: &Scene,
    origin: DVec3,
    dir: DVec3,
    hit: Option<(usize, Hit)>,
) -> (DVec3, f64) {
    let lights = scene.lights();
    match hit {
        None => scene.environment().map_or((DVec3::ZERO, 0.0), |env| {
            (env.radiance(dir), lights.choice_pdf() * env.pdf(dir))
        }),
        Some((shape, hit)) => match scene.light_of(shape) {
            None => (DVec3::ZERO, 0.0),
            Some(k) => {
                let le = scene.emitted(shape, hit.normal, -dir);
                if le.max_element() <= 0.0 {
                    return (DVec3::ZERO, 0.0);
                }
                let crate::light::Light::Area(area) = lights.get(k) else {
                    unreachable!("shape lights are area lights")
                };
                (
                    le,
                    lights.choice_pdf() * area.pdf_hit(origin, dir, hit.t, hit.normal),
                )
            }
        },
    }
}

/// The MIS weight of a cosine-sampled direction of density `p_bsdf` found by light sampling
/// with density `p_light` (`None`: no MIS, weight 1).
#[inline(always)]
pub(crate) fn bsdf_weight(mis: Option<Heuristic>, p_light: f64, p_bsdf: f64) -> f64 {
    mis.map_or(1.0, |h| h.weight(1, &[p_light, p_bsdf]))
}
