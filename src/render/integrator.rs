//! The path tracer: the radiance equation `L = Le + R L` solved by its Neumann series, truncated.
//!
//! A path of `k` bounces estimates the term `Rᵏ Le`; tracing up to `max_depth` bounces keeps
//! `(1 + R + … + R^max_depth) Le`. Depth 0 shows the emitters, 1 adds direct light and shadows,
//! 2 one bounce of indirect light, and so on. Each term can be written as its own image.
//!
//! At each vertex the direct light is estimated by the chosen [`LightStrategy`]: BSDF
//! (cosine) sampling only, light sampling only (next-event estimation with shadow rays), or MIS
//! of the two with the balance heuristic. All three are unbiased for the same series.
//!
//! Sampling: each pixel's `spp` samples use 2-D designs of the chosen sampler, one per pair of
//! dimensions (film, then per bounce: BSDF direction, light point, light choice and roulette),
//! every pair an independent randomization with its sample order shuffled (pbrt's padded
//! samplers). Everything is a pure function of `(seed, pixel, sample)`, so an image is
//! bit-identical for any number of threads.

use super::camera::CameraRays;
use super::geometry::{EPSILON, Hit, Ray};
use super::image::Image;
use super::scene::Scene;
use crate::estimate::{Heuristic, MeanVar};
use crate::sampler::hash::permutation;
use crate::sampler::{Sampler, SamplerError, SamplerKind, Scramble};
use crate::stream::StreamKey;
use crate::warp::{
    Frame, cosine_power_pdf, square_to_cosine_hemisphere, square_to_cosine_power,
    square_to_uniform_sphere,
};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::{FRAC_1_PI, PI};
use std::fmt;
use std::str::FromStr;

/// How direct light is estimated at each path vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightStrategy {
    /// Cosine-weighted BSDF sampling only: emitters count when a path hits them.
    Bsdf,
    /// Light sampling only (next-event estimation with a shadow ray).
    Light,
    /// Both, weighted by the balance heuristic.
    Mis,
}

impl FromStr for LightStrategy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "bsdf" => Ok(LightStrategy::Bsdf),
            "light" => Ok(LightStrategy::Light),
            "mis" => Ok(LightStrategy::Mis),
            _ => Err(format!(
                "unknown strategy '{s}'; expected one of bsdf, light, mis"
            )),
        }
    }
}

/// What to render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Bounces: the series keeps `R⁰ … R^max_depth`.
    pub max_depth: u32,
    /// The sampler for every 2-D pair.
    pub sampler: SamplerKind,
    /// Its randomization (`None`: the sampler's default).
    pub scramble: Option<Scramble>,
    /// The seed.
    pub seed: u64,
    /// Direct-light estimation.
    pub strategy: LightStrategy,
    /// Russian roulette from path vertex `k` on (`Some(k)`; the camera ray's hit is vertex 1):
    /// after the BSDF sample there, the path goes on with probability `q = min(0.95, max β)`
    /// and weight `1/q` (unbiased). `Some(5)` is Mitsuba 3's default (`rr_depth = 5`).
    pub russian_roulette: Option<u32>,
}

/// A finished render.
#[derive(Clone, Debug)]
pub struct Render {
    /// The estimate of each pixel's box-filtered radiance.
    pub image: Image,
    /// Per-pixel standard error of that estimate (iid formula over the pixel's samples).
    pub std_error: Image,
    /// The terms `Rᵏ Le`, `k = 0 … max_depth`; they sum to `image`.
    pub terms: Vec<Image>,
    /// Rays traced (camera, bounce and shadow rays).
    pub rays: u64,
}

/// Why a render cannot start.
#[derive(Clone, Debug, PartialEq)]
pub enum RenderError {
    /// Zero width, height or spp.
    Empty,
    /// The sampler rejects the per-pixel design (e.g. stratified needs `spp = m²`).
    Sampler(SamplerError),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Empty => f.write_str("width, height and spp must be at least 1"),
            RenderError::Sampler(e) => write!(f, "per-pixel 2-D designs of spp points: {e}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// Dimensions per bounce: BSDF direction (2), light point (2), light choice and roulette (2).
const DIMS_PER_BOUNCE: usize = 6;

/// One pixel's samples: `pairs` 2-D designs of `spp` points, already shuffled, each built on
/// first use (paths that end early never pay for the dimensions of later bounces).
struct PixelSamples {
    spp: usize,
    /// `table[k · spp + s]`: pair `k`'s point for sample `s`.
    table: Vec<[f64; 2]>,
    /// One design's points in their own order.
    scratch: Vec<[f64; 2]>,
    /// The sample order of a shuffled design.
    order: Vec<u32>,
    filled: Vec<bool>,
    pixel: u64,
}

impl PixelSamples {
    fn new(pairs: usize, spp: usize) -> Self {
        PixelSamples {
            spp,
            table: vec![[0.0; 2]; pairs * spp],
            scratch: vec![[0.0; 2]; spp],
            order: vec![0; spp],
            filled: vec![false; pairs],
            pixel: 0,
        }
    }

    /// Starts a new pixel.
    fn reset(&mut self, pixel: u64) {
        self.pixel = pixel;
        self.filled.fill(false);
    }

    /// Builds pair `k`'s design for the current pixel.
    fn fill(&mut self, opts: &RenderOptions, k: usize) {
        let (spp, pairs) = (self.spp, self.filled.len());
        let scramble = opts.scramble.or(opts.sampler.default_scramble());
        let key = StreamKey::new(opts.seed)
            .child(self.pixel * pairs as u64 + k as u64)
            .get();
        let design = opts
            .sampler
            .build_scrambled(2, spp as u64, key, scramble)
            .expect("the design was checked before rendering");
        // The whole design by the fast block path, then shuffled into place: the film pair keeps
        // its order, the others are permuted against it.
        design.fill(0, self.scratch.as_flattened_mut());
        let table = &mut self.table[k * spp..(k + 1) * spp];
        if k == 0 {
            table.copy_from_slice(&self.scratch);
        } else {
            permutation(&mut self.order, key as u32);
            for (out, &i) in table.iter_mut().zip(&self.order) {
                *out = self.scratch[i as usize];
            }
        }
        self.filled[k] = true;
    }

    /// Builds the designs of `pairs` for the current pixel where they are not built yet.
    fn build(&mut self, opts: &RenderOptions, pairs: impl IntoIterator<Item = usize>) {
        for k in pairs {
            if !self.filled[k] {
                self.fill(opts, k);
            }
        }
    }

    /// Pair `k`'s design, one `[f64; 2]` per sample; [`build`](Self::build) it first.
    fn design(&self, k: usize) -> &[[f64; 2]] {
        debug_assert!(self.filled[k], "pair {k} is not built for this pixel");
        &self.table[k * self.spp..(k + 1) * self.spp]
    }
}

/// One finished image row: pixel means, standard errors, terms (`max_depth + 1` per pixel) and
/// the rays it traced.
struct Row {
    means: Vec<DVec3>,
    errors: Vec<DVec3>,
    terms: Vec<DVec3>,
    rays: u64,
}

/// Renders `scene` with `opts`; `progress` is called once per finished row.
///
/// # Errors
/// [`RenderError`] for an empty image or a design the sampler rejects.
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: impl Fn() + Sync,
) -> Result<Render, RenderError> {
    if opts.width == 0 || opts.height == 0 || opts.spp == 0 {
        return Err(RenderError::Empty);
    }
    let pairs = 1 + DIMS_PER_BOUNCE / 2 * opts.max_depth as usize;
    // Fail early on designs the sampler rejects.
    opts.sampler
        .build_scrambled(
            2,
            u64::from(opts.spp),
            0,
            opts.scramble.or(opts.sampler.default_scramble()),
        )
        .map_err(RenderError::Sampler)?;
    let camera = scene.camera.rays(opts.width, opts.height);
    let terms_n = opts.max_depth as usize + 1;
    let spp = opts.spp as usize;
    let width = opts.width as usize;
    // Each worker keeps its sample tables and path buffers from row to row.
    let buffers = || {
        let values = [vec![0.0; spp], vec![0.0; spp], vec![0.0; spp]];
        let pixel_terms = vec![DVec3::ZERO; terms_n];
        let wavefront = Wavefront::new(spp, terms_n);
        (
            PixelSamples::new(pairs, spp),
            wavefront,
            values,
            pixel_terms,
        )
    };
    let rows: Vec<Row> = (0..opts.height)
        .into_par_iter()
        .map_init(buffers, |(samples, paths, values, pixel_terms), y| {
            let (mut means, mut errors) = (Vec::with_capacity(width), Vec::with_capacity(width));
            let mut row_terms = Vec::with_capacity(width * terms_n);
            let mut rays = 0u64;
            for x in 0..opts.width {
                let pixel = u64::from(y) * u64::from(opts.width) + u64::from(x);
                samples.reset(pixel);
                rays += paths.trace(scene, opts, &camera, [x, y], samples);
                pixel_terms.fill(DVec3::ZERO);
                for (s, terms) in paths.terms.chunks_exact(terms_n).enumerate() {
                    let l: DVec3 = terms.iter().sum();
                    for (c, v) in values.iter_mut().enumerate() {
                        v[s] = l[c];
                    }
                    for (a, t) in pixel_terms.iter_mut().zip(terms) {
                        *a += *t;
                    }
                }
                let stats = values.each_ref().map(|v| MeanVar::from_slice(v));
                means.push(DVec3::from_array(stats.map(|m| m.mean().unwrap_or(0.0))));
                errors.push(DVec3::from_array(
                    stats.map(|m| m.std_error().unwrap_or(0.0)),
                ));
                row_terms.extend(pixel_terms.iter().map(|t| *t / spp as f64));
            }
            progress();
            Row {
                means,
                errors,
                terms: row_terms,
                rays,
            }
        })
        .collect();
    let mut out = Render {
        image: Image::new(opts.width, opts.height),
        std_error: Image::new(opts.width, opts.height),
        terms: vec![Image::new(opts.width, opts.height); terms_n],
        rays: 0,
    };
    for (
        y,
        Row {
            means,
            errors,
            terms: row_terms,
            rays,
        },
    ) in rows.into_iter().enumerate()
    {
        let w = opts.width as usize;
        out.image.pixels[y * w..(y + 1) * w].copy_from_slice(&means);
        out.std_error.pixels[y * w..(y + 1) * w].copy_from_slice(&errors);
        for (x, t) in row_terms.chunks_exact(terms_n).enumerate() {
            for (k, &v) in t.iter().enumerate() {
                out.terms[k].pixels[y * w + x] = v;
            }
        }
        out.rays += rays;
    }
    Ok(out)
}

/// A sampled direction toward a light: radiance, solid-angle pdf (including the choice of
/// light), direction and distance.
struct LightSample {
    radiance: DVec3,
    pdf: f64,
    dir: DVec3,
    distance: f64,
}

/// The number of lights: emissive shapes, plus the environment.
fn light_count(scene: &Scene) -> usize {
    scene.emitters.len() + usize::from(scene.environment.is_some())
}

/// Samples one light uniformly, then a point on it by area (or a direction of the environment).
#[inline]
fn sample_light(scene: &Scene, x: DVec3, choice: f64, u: [f64; 2]) -> Option<LightSample> {
    let n = light_count(scene);
    if n == 0 {
        return None;
    }
    let k = ((choice * n as f64) as usize).min(n - 1);
    let p_choice = 1.0 / n as f64;
    if k == scene.emitters.len() {
        let env = scene
            .environment
            .expect("the last light is the environment");
        let dir = if env.power == 0.0 {
            square_to_uniform_sphere(u)
        } else {
            square_to_cosine_power(u, env.power)
        };
        let pdf = environment_pdf(scene, dir) * p_choice;
        return Some(LightSample {
            radiance: env.radiance(dir),
            pdf,
            dir,
            distance: f64::INFINITY,
        });
    }
    let i = scene.emitters[k];
    let (p, normal) = scene.sample_area(i, u);
    let to = p - x;
    let distance = to.length();
    let dir = to * (1.0 / distance);
    let cos_light = normal.dot(-dir).abs();
    if cos_light <= 0.0 || distance <= 0.0 {
        return None;
    }
    let pdf = p_choice * distance * distance / (scene.area(i) * cos_light);
    Some(LightSample {
        radiance: scene.emitted(i, normal, -dir),
        pdf,
        dir,
        distance,
    })
}

/// The density with which [`sample_light`] picks the environment direction `dir`.
fn environment_pdf(scene: &Scene, dir: DVec3) -> f64 {
    match scene.environment {
        Some(e) if e.power == 0.0 => 0.25 * FRAC_1_PI,
        Some(e) => cosine_power_pdf(dir, e.power),
        None => 0.0,
    }
}

/// A path between bounces: the ray that reached its current vertex, the vertex, the path
/// throughput `β`, and what the next bounce needs from this one.
#[derive(Clone, Copy, Debug)]
struct Path {
    ray: Ray,
    shape: usize,
    hit: Hit,
    beta: DVec3,
    /// The cosine-sampling density of the ray's direction (for MIS at the hit it finds).
    p_bsdf: f64,
    /// At the current vertex: the origin of rays leaving it, and the normal on their side.
    origin: DVec3,
    n: DVec3,
}

/// What the shadow ray of sample `sample` adds to the current term when unblocked.
#[derive(Clone, Copy, Debug)]
struct Shadow {
    sample: usize,
    value: DVec3,
}

/// The `spp` paths of one pixel, traced together a bounce at a time (a wavefront): each stage
/// (intersect, shade, test shadow rays, intersect again) loops over independent paths, so the
/// processor overlaps what a single path would wait for — divisions, square roots, the quad
/// tests. Every path does the same arithmetic in the same order as if traced alone, so the
/// image does not depend on this schedule.
struct Wavefront {
    paths: Vec<Path>,
    hits: Vec<Option<(usize, Hit)>>,
    /// Samples whose path is still going, and those that continue past the current bounce.
    active: Vec<usize>,
    next: Vec<usize>,
    shadows: Vec<Shadow>,
    /// Rays to test as one batch (`(ray, t_max)`), and the answers.
    queries: Vec<(Ray, f64)>,
    found: Vec<Option<(usize, Hit)>>,
    blocked: Vec<bool>,
    /// `terms[s · (max_depth + 1) + k]`: sample `s`'s estimate of `Rᵏ Le`.
    terms: Vec<DVec3>,
    terms_n: usize,
}

impl Wavefront {
    fn new(spp: usize, terms_n: usize) -> Self {
        let ray = Ray {
            origin: DVec3::ZERO,
            dir: DVec3::Z,
        };
        let path = Path {
            ray,
            shape: 0,
            hit: Hit {
                t: 0.0,
                normal: DVec3::Z,
            },
            beta: DVec3::ONE,
            p_bsdf: 0.0,
            origin: DVec3::ZERO,
            n: DVec3::Z,
        };
        Wavefront {
            paths: vec![path; spp],
            hits: vec![None; spp],
            active: Vec::with_capacity(spp),
            next: Vec::with_capacity(spp),
            shadows: Vec::with_capacity(spp),
            queries: Vec::with_capacity(spp),
            found: vec![None; spp],
            blocked: vec![false; spp],
            terms: vec![DVec3::ZERO; spp * terms_n],
            terms_n,
        }
    }

    /// Traces pixel `[x, y]`'s paths, leaving each sample's terms in `self.terms`; returns the
    /// rays traced.
    fn trace(
        &mut self,
        scene: &Scene,
        opts: &RenderOptions,
        camera: &CameraRays,
        [x, y]: [u32; 2],
        samples: &mut PixelSamples,
    ) -> u64 {
        let terms_n = self.terms_n;
        let spp = self.paths.len();
        self.terms.fill(DVec3::ZERO);
        samples.build(opts, [0]);
        let film = samples.design(0);
        for (path, film) in self.paths.iter_mut().zip(film) {
            path.ray = camera.ray(f64::from(x) + film[0], f64::from(y) + film[1]);
        }
        self.queries.clear();
        self.queries
            .extend(self.paths.iter().map(|p| (p.ray, f64::INFINITY)));
        scene.intersect_many(&self.queries, &mut self.hits);
        let mut rays = spp as u64;
        self.active.clear();
        for (s, path) in self.paths.iter_mut().enumerate() {
            let dir = path.ray.dir;
            self.terms[s * terms_n] += match self.hits[s] {
                None => scene.environment.map_or(DVec3::ZERO, |e| e.radiance(dir)),
                Some((shape, hit)) => {
                    (path.shape, path.hit, path.beta) = (shape, hit, DVec3::ONE);
                    self.active.push(s);
                    scene.emitted(shape, hit.normal, -dir)
                }
            };
        }
        for bounce in 1..terms_n {
            if self.active.is_empty() {
                break;
            }
            self.shade(scene, opts, bounce, samples);
            rays += (self.shadows.len() + self.next.len()) as u64;
            // The shadow rays (queued by `shade`), as one batch.
            let blocked = &mut self.blocked[..self.shadows.len()];
            scene.occluded_many(&self.queries, blocked);
            for (sh, &blocked) in self.shadows.iter().zip(&*blocked) {
                if !blocked {
                    self.terms[sh.sample * terms_n + bounce] += sh.value;
                }
            }
            // The continuing rays, as one batch.
            self.queries.clear();
            let paths = &self.paths;
            self.queries
                .extend(self.next.iter().map(|&s| (paths[s].ray, f64::INFINITY)));
            let found = &mut self.found[..self.next.len()];
            scene.intersect_many(&self.queries, found);
            for (&s, &hit) in self.next.iter().zip(&*found) {
                self.hits[s] = hit;
            }
            self.gather(scene, opts, bounce);
        }
        rays
    }

    /// At the vertices of the active paths: the light sample and its shadow ray (queued in
    /// `shadows` and `queries`), and the continuation by cosine sampling, then Russian roulette
    /// if asked for (the paths that go on, in `next`).
    fn shade(
        &mut self,
        scene: &Scene,
        opts: &RenderOptions,
        bounce: usize,
        samples: &mut PixelSamples,
    ) {
        self.shadows.clear();
        self.queries.clear();
        self.next.clear();
        let base = 1 + (bounce - 1) * 3;
        // The third pair (light choice, roulette) is read only with several lights or with
        // roulette; unread designs are not built.
        let misc_read = light_count(scene) > 1 || opts.russian_roulette.is_some();
        samples.build(opts, base..base + 2 + usize::from(misc_read));
        let (bsdf, light) = (samples.design(base), samples.design(base + 1));
        let misc = misc_read.then(|| samples.design(base + 2));
        // Two passes over the paths, each short enough for several iterations to be in flight.
        for &s in &self.active {
            let path = &mut self.paths[s];
            let (ray, hit) = (path.ray, path.hit);
            let x = ray.origin + hit.t * ray.dir;
            let n = if hit.normal.dot(ray.dir) < 0.0 {
                hit.normal
            } else {
                -hit.normal
            };
            let albedo = scene.materials[path.shape].albedo;
            let u_light = light[s];
            // With one light (or none) the choice is not needed: light 0.
            let choice = misc.map_or(0.0, |m| m[s][0]);
            let origin = x + n * EPSILON * (1.0 + x.abs().max_element());
            (path.origin, path.n) = (origin, n);
            // Next-event estimation.
            if opts.strategy != LightStrategy::Bsdf {
                if let Some(ls) = sample_light(scene, origin, choice, u_light) {
                    let cos = ls.dir.dot(n);
                    if cos > 0.0 && ls.pdf > 0.0 && ls.radiance.max_element() > 0.0 {
                        let w = if opts.strategy == LightStrategy::Mis {
                            Heuristic::Balance.weight(0, &[ls.pdf, cos * FRAC_1_PI])
                        } else {
                            1.0
                        };
                        let shadow = Ray {
                            origin,
                            dir: ls.dir,
                        };
                        self.queries.push((shadow, ls.distance * (1.0 - 1e-9)));
                        self.shadows.push(Shadow {
                            sample: s,
                            value: path.beta
                                * albedo
                                * FRAC_1_PI
                                * ls.radiance
                                * (cos * w / ls.pdf),
                        });
                    }
                }
            }
        }
        // Continue by cosine sampling: f cos / p = albedo.
        for &s in &self.active {
            let path = &mut self.paths[s];
            let (origin, n) = (path.origin, path.n);
            let dir = Frame::new(n).to_world(square_to_cosine_hemisphere(bsdf[s]));
            let cos = dir.dot(n);
            if cos <= 0.0 {
                continue;
            }
            path.beta *= scene.materials[path.shape].albedo;
            if opts.russian_roulette.is_some_and(|k| bounce >= k as usize) {
                let q = path.beta.max_element().min(0.95);
                let u = misc.expect("built for roulette")[s][1];
                if u >= q {
                    continue;
                }
                path.beta /= q;
            }
            path.ray = Ray { origin, dir };
            path.p_bsdf = cos * FRAC_1_PI;
            self.next.push(s);
        }
    }

    /// Emission found by the continuing paths' BSDF samples (weighted against light sampling)
    /// and their new vertices; those paths become the active ones.
    fn gather(&mut self, scene: &Scene, opts: &RenderOptions, bounce: usize) {
        let n_lights = light_count(scene) as f64;
        self.active.clear();
        for &s in &self.next {
            let path = &mut self.paths[s];
            let dir = path.ray.dir;
            let weight = |p_light: f64| match opts.strategy {
                LightStrategy::Bsdf => 1.0,
                LightStrategy::Light => 0.0,
                LightStrategy::Mis => Heuristic::Balance.weight(1, &[p_light, path.p_bsdf]),
            };
            let term = &mut self.terms[s * self.terms_n + bounce];
            let Some((shape, hit)) = self.hits[s] else {
                if let Some(env) = scene.environment {
                    let p_light = environment_pdf(scene, dir) / n_lights;
                    *term += path.beta * env.radiance(dir) * weight(p_light);
                }
                continue;
            };
            let le = scene.emitted(shape, hit.normal, -dir);
            if le.max_element() > 0.0 {
                let cos_light = hit.normal.dot(dir).abs();
                let p_light = hit.t * hit.t / (scene.area(shape) * cos_light * n_lights);
                *term += path.beta * le * weight(p_light);
            }
            (path.shape, path.hit) = (shape, hit);
            self.active.push(s);
        }
    }
}

/// `E(p, n)` at a surface point of `scene` with visibility, by the renderer's own light
/// sampling or cosine sampling: the irradiance integral of the warps issue inside a scene.
///
/// Returns the estimate from `samples` 5-D points of `sampler` (light point, light choice, cosine
/// direction) and the iid standard error of their mean — an honest error bar for
/// `SamplerKind::Uniform`; for QMC designs replicate with several seeds instead.
///
/// # Errors
/// A design the sampler rejects.
pub fn irradiance_at(
    scene: &Scene,
    p: DVec3,
    n: DVec3,
    strategy: LightStrategy,
    sampler: SamplerKind,
    samples: u64,
    seed: u64,
) -> Result<(f64, f64), SamplerError> {
    let design = sampler.build(5, samples, seed)?;
    let frame = Frame::new(n);
    let origin = p + n * 1e-9;
    let mut u = [0.0; 5];
    let values: Vec<f64> = (0..samples)
        .map(|i| {
            design.point(i, &mut u);
            let mut e = 0.0;
            if strategy != LightStrategy::Bsdf {
                if let Some(ls) = sample_light(scene, origin, u[2], [u[0], u[1]]) {
                    let cos = ls.dir.dot(n);
                    let shadow = Ray {
                        origin,
                        dir: ls.dir,
                    };
                    let visible = !scene.occluded(&shadow, ls.distance * (1.0 - 1e-9));
                    if cos > 0.0 && ls.pdf > 0.0 && visible {
                        let w = if strategy == LightStrategy::Mis {
                            Heuristic::Balance.weight(0, &[ls.pdf, cos / PI])
                        } else {
                            1.0
                        };
                        e += ls.radiance.x * cos * w / ls.pdf;
                    }
                }
            }
            if strategy != LightStrategy::Light {
                let dir = frame.to_world(square_to_cosine_hemisphere([u[3], u[4]]));
                let cos = dir.dot(n);
                if let Some((s, h)) = scene.intersect(&Ray { origin, dir }, f64::INFINITY) {
                    let le = scene.emitted(s, h.normal, -dir).x;
                    if le > 0.0 && cos > 0.0 {
                        let p_light = h.t * h.t
                            / (scene.area(s) * h.normal.dot(dir).abs())
                            / light_count(scene) as f64;
                        let w = if strategy == LightStrategy::Mis {
                            Heuristic::Balance.weight(1, &[p_light, cos / PI])
                        } else {
                            1.0
                        };
                        e += PI * le * w;
                    }
                }
            }
            e
        })
        .collect();
    let acc = MeanVar::from_slice(&values);
    Ok((acc.mean().unwrap_or(0.0), acc.std_error().unwrap_or(0.0)))
}
