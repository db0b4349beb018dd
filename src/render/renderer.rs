//! The render loop: image rows in parallel, each pixel's paths by the wavefront, results written
//! straight into the requested images.

use super::adaptive::Adaptive;
use super::camera::CameraRays;
use super::image::Image;
use super::options::{RenderError, RenderOptions};
use super::pixel_samples::{PixelSamples, pairs};
use super::scene::Scene;
use super::wavefront::Wavefront;
use crate::estimate::MeanVar;
use crate::work::float::Float;
use crate::work::{Executor, Local, WorkError};
use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A finished render.
#[derive(Clone, Debug)]
pub struct Render {
    /// The estimate of each pixel's box-filtered radiance.
    pub image: Image,
    /// Per-pixel standard error of that estimate (iid formula over the pixel's samples), when
    /// [`RenderOptions::std_error`] asks for it.
    pub std_error: Option<Image>,
    /// The terms `Rᵏ Le`, `k = 0 … max_depth`, which sum to `image`, when
    /// [`RenderOptions::terms`] asks for them.
    pub terms: Option<Vec<Image>>,
    /// The samples each pixel took (pilot and value stage, in every channel), when
    /// [`RenderOptions::adaptive`] asks for adaptive sampling.
    pub spp_map: Option<Image>,
    /// Rays traced (camera, bounce and shadow rays).
    pub rays: u64,
}

/// What every row reads.
struct RowContext<'a> {
    scene: &'a Scene,
    opts: &'a RenderOptions,
    camera: &'a CameraRays,
    /// The pilot's and the value stage's seeds, for adaptive sampling.
    seeds: Option<[u64; 2]>,
}

impl RowContext<'_> {
    /// Renders the pixels of `row` into it; returns the rays traced.
    fn row(&self, w: &mut Worker, mut row: RowOut) -> u64 {
        let (scene, opts, camera) = (self.scene, self.opts, self.camera);
        let mut rays = 0u64;
        for x in 0..opts.width {
            let pixel = [x, row.y];
            let (spp, (r, stats)) = match (opts.adaptive, self.seeds) {
                (Some(a), Some([pilot, value])) => {
                    let at = (scene, opts, camera);
                    let (r, stats) = w.trace(at, pixel, a.min_spp as usize, pilot);
                    rays += r;
                    let n = opts.design.size_at_least(u64::from(a.plan(&stats)), 2);
                    let n = n.map_or(a.max_spp, |n| n.min(u64::from(a.max_spp)) as u32);
                    if let Some(m) = &mut row.spp_map {
                        m[x as usize] = DVec3::splat(f64::from(a.min_spp + n));
                    }
                    (n as usize, w.trace(at, pixel, n as usize, value))
                }
                _ => (
                    opts.spp as usize,
                    w.trace((scene, opts, camera), pixel, opts.spp as usize, opts.seed),
                ),
            };
            rays += r;
            let used = w.paths.used();
            for (k, a) in w.terms[..used].iter_mut().enumerate() {
                *a = w.paths.term(k).iter().fold(DVec3::ZERO, |a, t| a + *t);
            }
            let x = x as usize;
            row.image[x] = DVec3::from_array(stats.map(|m| m.mean().unwrap_or(0.0)));
            if let Some(e) = &mut row.std_error {
                e[x] = DVec3::from_array(stats.map(|m| m.std_error().unwrap_or(0.0)));
            }
            for (out, t) in row.terms.iter_mut().zip(&w.terms[..used]) {
                out[x] = *t / spp as f64;
            }
        }
        rays
    }
}

/// A row's outputs in buffers of its own, for a row computed as a block.
struct OwnedRow {
    y: u32,
    image: Vec<DVec3>,
    std_error: Option<Vec<DVec3>>,
    spp_map: Option<Vec<DVec3>>,
    terms: Vec<Vec<DVec3>>,
}

impl OwnedRow {
    fn new(opts: &RenderOptions, y: u32) -> Self {
        let row = || vec![DVec3::ZERO; opts.width as usize];
        OwnedRow {
            y,
            image: row(),
            std_error: opts.std_error.then(row),
            spp_map: opts.adaptive.is_some().then(row),
            terms: if opts.terms {
                (0..=opts.max_depth).map(|_| row()).collect()
            } else {
                Vec::new()
            },
        }
    }

    fn out(&mut self) -> RowOut<'_> {
        RowOut {
            y: self.y,
            image: &mut self.image,
            std_error: self.std_error.as_deref_mut(),
            spp_map: self.spp_map.as_deref_mut(),
            terms: self.terms.iter_mut().map(Vec::as_mut_slice).collect(),
        }
    }

    fn result(self, rays: u64) -> RowResult {
        let flat = |v: &[DVec3]| v.iter().flat_map(|p| p.to_array()).map(Float).collect();
        RowResult {
            image: flat(&self.image),
            std_error: self.std_error.as_deref().map(flat),
            spp_map: self.spp_map.as_deref().map(flat),
            terms: self.terms.iter().map(|t| flat(t)).collect(),
            rays,
        }
    }
}

/// A row computed as a block: its outputs, three numbers a pixel, and its rays.
#[derive(Debug, Serialize, Deserialize)]
struct RowResult {
    image: Vec<Float>,
    std_error: Option<Vec<Float>>,
    spp_map: Option<Vec<Float>>,
    terms: Vec<Vec<Float>>,
    rays: u64,
}

impl RowResult {
    /// Copies the row into the images; returns its rays.
    ///
    /// # Errors
    /// [`RenderError::Work`] for a row whose shape is not this render's (a damaged record).
    fn copy_into(self, row: RowOut) -> Result<u64, RenderError> {
        let y = row.y;
        let bad = |reason: String| {
            RenderError::Work(WorkError::Decode {
                step: 0,
                index: y as usize,
                reason,
            })
        };
        let copy = |dst: &mut [DVec3], src: &[Float]| {
            if src.len() != 3 * dst.len() {
                return Err(bad(format!(
                    "{} numbers for a row of {} pixels",
                    src.len(),
                    dst.len()
                )));
            }
            for (d, s) in dst.iter_mut().zip(src.chunks_exact(3)) {
                *d = DVec3::new(s[0].0, s[1].0, s[2].0);
            }
            Ok(())
        };
        copy(row.image, &self.image)?;
        for (dst, src) in [(row.std_error, self.std_error), (row.spp_map, self.spp_map)] {
            match (dst, src) {
                (Some(d), Some(s)) => copy(d, &s)?,
                (None, None) => {}
                _ => return Err(bad("its outputs are not this render's".to_owned())),
            }
        }
        if row.terms.len() != self.terms.len() {
            return Err(bad(format!(
                "{} terms for a render of {}",
                self.terms.len(),
                row.terms.len()
            )));
        }
        for (d, s) in row.terms.into_iter().zip(&self.terms) {
            copy(d, s)?;
        }
        Ok(self.rays)
    }
}

/// One image row's share of every requested output.
struct RowOut<'a> {
    y: u32,
    image: &'a mut [DVec3],
    std_error: Option<&'a mut [DVec3]>,
    spp_map: Option<&'a mut [DVec3]>,
    terms: Vec<&'a mut [DVec3]>,
}

/// One worker's buffers, kept from row to row: one pixel's sample tables, its paths, each
/// sample's value per channel, and the pixel's terms.
struct Worker {
    samples: PixelSamples,
    paths: Wavefront,
    values: [Vec<f64>; 3],
    terms: Vec<DVec3>,
}

impl Worker {
    fn new(opts: &RenderOptions) -> Self {
        let spp = opts.stage_spp() as usize;
        let terms_n = opts.max_depth as usize + 1;
        Worker {
            samples: PixelSamples::new(pairs(opts.max_depth), spp),
            paths: Wavefront::new(spp, terms_n),
            values: [vec![0.0; spp], vec![0.0; spp], vec![0.0; spp]],
            terms: vec![DVec3::ZERO; terms_n],
        }
    }

    /// Traces `spp` samples of `pixel` from the streams of `seed`; returns the rays and each
    /// channel's statistics (the samples' terms stay in `paths`).
    fn trace(
        &mut self,
        (scene, opts, camera): (&Scene, &RenderOptions, &CameraRays),
        pixel: [u32; 2],
        spp: usize,
        seed: u64,
    ) -> (u64, [MeanVar; 3]) {
        self.samples.reset(opts, pixel, spp, seed);
        let rays = self
            .paths
            .trace(scene, opts, camera, pixel, &mut self.samples);
        // Only the terms some path reached: the rest are zero.
        let used = self.paths.used();
        for s in 0..spp {
            let l: DVec3 = (0..used).map(|k| self.paths.term(k)[s]).sum();
            for (c, v) in self.values.iter_mut().enumerate() {
                v[s] = l[c];
            }
        }
        let stats = self
            .values
            .each_ref()
            .map(|v| MeanVar::from_slice(&v[..spp]));
        (rays, stats)
    }
}

/// Renders `scene` with `opts`; `progress` is called once per finished row.
///
/// Every pixel takes `spp` samples, or with [`RenderOptions::adaptive`] a pilot and then as
/// many fresh samples as its tolerance asks for ([`Adaptive`](super::Adaptive)): the value, its
/// standard error and its terms come from the fresh samples alone, and
/// [`Render::spp_map`] holds the samples each pixel took in all.
///
/// Memory: the requested images (24 bytes a pixel each) and, per worker thread, one pixel's
/// sample tables and paths; nothing per pixel besides.
///
/// # Errors
/// [`RenderError`] for an empty image, a standard error from one sample per pixel, adaptive
/// settings out of range, a design the sampler rejects, or a render beyond the memory this
/// process may use ([`RenderOptions::check`]).
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: impl Fn() + Sync,
) -> Result<Render, RenderError> {
    render_with(scene, opts, progress, &Local)
}

/// [`render`] with its rows (one block each) computed by `exec`: shards, replays, MPI ranks;
/// the same pixels every way. Rows computed here and kept nowhere are written straight into the
/// images; others are handed back and copied in.
///
/// # Errors
/// As for [`render`]; the executor's ([`RenderError::Work`]).
pub fn render_with(
    scene: &Scene,
    opts: &RenderOptions,
    progress: impl Fn() + Sync,
    exec: &impl Executor,
) -> Result<Render, RenderError> {
    opts.check(rayon::current_num_threads())?;
    let camera = scene.camera.rays(opts.width, opts.height);
    let terms_n = opts.max_depth as usize + 1;
    let width = opts.width as usize;
    let new_image = || Image::new(opts.width, opts.height);
    let mut image = new_image();
    let mut std_error = opts.std_error.then(new_image);
    let mut spp_map = opts.adaptive.is_some().then(new_image);
    let mut terms = opts.terms.then(|| vec![new_image(); terms_n]);
    let mut std_rows = std_error.as_mut().map(|i| i.pixels.chunks_mut(width));
    let mut spp_rows = spp_map.as_mut().map(|i| i.pixels.chunks_mut(width));
    let mut term_rows: Vec<_> = terms
        .iter_mut()
        .flatten()
        .map(|i| i.pixels.chunks_mut(width))
        .collect();
    let rows: Vec<RowOut> = image
        .pixels
        .chunks_mut(width)
        .zip(0..)
        .map(|(image, y)| RowOut {
            y,
            image,
            std_error: std_rows.as_mut().and_then(Iterator::next),
            spp_map: spp_rows.as_mut().and_then(Iterator::next),
            terms: term_rows.iter_mut().filter_map(Iterator::next).collect(),
        })
        .collect();
    let cx = RowContext {
        scene,
        opts,
        camera: &camera,
        seeds: opts.adaptive.map(|_| Adaptive::seeds(opts.seed)),
    };
    let rays = if exec.local_only() {
        rows.into_par_iter()
            .map_init(
                || Worker::new(opts),
                |w, row| {
                    let rays = cx.row(w, row);
                    progress();
                    rays
                },
            )
            .sum()
    } else {
        let done: Vec<RowResult> = exec.blocks(rows.len(), &|y| {
            let mut owned = OwnedRow::new(opts, y as u32);
            let rays = cx.row(&mut Worker::new(opts), owned.out());
            progress();
            Ok::<_, RenderError>(owned.result(rays))
        })?;
        let mut rays = 0;
        for (row, r) in rows.into_iter().zip(done) {
            rays += r.copy_into(row)?;
        }
        rays
    };
    Ok(Render {
        image,
        std_error,
        terms,
        spp_map,
        rays,
    })
}
