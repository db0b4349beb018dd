//! What to render and how: image size, samples, depth, sampler, direct-light strategy, outputs.

use super::adaptive::{Adaptive, AdaptiveError};
use crate::memory::MemoryError;
use crate::name::UnknownName;
use crate::sampler::{Design, PixelSet, SamplerError, SamplerKind};
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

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

impl LightStrategy {
    /// Every strategy, in the order the CLI lists them.
    pub const ALL: [LightStrategy; 3] = [
        LightStrategy::Bsdf,
        LightStrategy::Light,
        LightStrategy::Mis,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            LightStrategy::Bsdf => "bsdf",
            LightStrategy::Light => "light",
            LightStrategy::Mis => "mis",
        }
    }
}

impl fmt::Display for LightStrategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for LightStrategy {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, UnknownName> {
        crate::name::parse("strategy", s, &LightStrategy::ALL, LightStrategy::name)
    }
}

/// What to render.
///
/// # Example
/// ```
/// use mcint::render::RenderOptions;
/// use mcint::sampler::SamplerKind;
///
/// let opts = RenderOptions { design: SamplerKind::Halton.design(), ..RenderOptions::new(64, 64, 16) };
/// assert_eq!((opts.max_depth, opts.terms), (7, false));
/// ```
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Bounces: the series keeps `R⁰ … R^max_depth`.
    pub max_depth: u32,
    /// The design of every pixel's 2-D point sets, one per pair of dimensions: any
    /// [`Design`], this crate's samplers or yours.
    pub design: Arc<dyn Design>,
    /// The seed.
    pub seed: u64,
    /// Direct-light estimation.
    pub strategy: LightStrategy,
    /// Russian roulette from path vertex `k` on (`Some(k)`; the camera ray's hit is vertex 1):
    /// after the BSDF sample there, the path goes on with probability `q = min(0.95, max β)`
    /// and weight `1/q` (unbiased). `Some(5)` is Mitsuba 3's default (`rr_depth = 5`).
    pub russian_roulette: Option<u32>,
    /// Also return the per-pixel standard-error image.
    pub std_error: bool,
    /// Also return each term `Rᵏ Le` as its own image.
    pub terms: bool,
    /// Adaptive sampling to a relative tolerance per pixel ([`Adaptive`]); `spp` is then unused,
    /// and the render also returns the map of the samples each pixel took.
    pub adaptive: Option<Adaptive>,
}

impl RenderOptions {
    /// A `width × height` image at `spp` samples per pixel: 7 bounces, Owen-scrambled Sobol,
    /// seed 0, MIS, no roulette, the image alone.
    pub fn new(width: u32, height: u32, spp: u32) -> Self {
        RenderOptions {
            width,
            height,
            spp,
            max_depth: 7,
            design: SamplerKind::Sobol.design(),
            seed: 0,
            strategy: LightStrategy::Mis,
            russian_roulette: None,
            std_error: false,
            terms: false,
            adaptive: None,
        }
    }

    /// The most samples one stage of a pixel takes: `spp`, or the larger of an adaptive
    /// render's pilot and maximum.
    pub(crate) fn stage_spp(&self) -> u32 {
        self.adaptive.map_or(self.spp, |a| a.min_spp.max(a.max_spp))
    }
}

impl RenderOptions {
    /// The bytes a render with these options takes on `threads` workers: 24 per pixel for each
    /// requested image (the terms are `max_depth + 1` images), each image row's handle on every
    /// image, and per worker one pixel's sample tables (16 bytes per sample and dimension pair),
    /// path states and per-sample terms. Saturates at `u64::MAX` rather than wrapping.
    pub fn memory(&self, threads: usize) -> u64 {
        let pixels = u64::from(self.width) * u64::from(self.height);
        let terms = u64::from(self.max_depth) + 1;
        let images = 1
            + u64::from(self.std_error)
            + u64::from(self.adaptive.is_some())
            + if self.terms { terms } else { 0 };
        let pairs = super::pixel_samples::pairs(self.max_depth) as u64;
        let per_worker = u64::from(self.stage_spp())
            .saturating_mul((16 * pairs).saturating_add(24 * terms).saturating_add(320))
            .saturating_add(24 * terms)
            .saturating_add(pairs);
        // A row's slice of each image (a pointer and a length), and each image's row iterator.
        let rows = u64::from(self.height)
            .saturating_mul(16 * images + 64)
            .saturating_add(32 * images);
        pixels
            .saturating_mul(24 * images)
            .saturating_add(rows)
            .saturating_add(per_worker.saturating_mul(threads as u64))
    }

    /// Checks the options before any work: a non-empty image, at least 2 samples per pixel for a
    /// standard error, a design the sampler accepts, and [`memory`](Self::memory) on `threads`
    /// workers within the memory this process may still use ([`crate::memory::check`]: the
    /// smallest of the address-space limit, the cgroup's limit and the available memory).
    ///
    /// # Errors
    /// [`RenderError`].
    pub fn check(&self, threads: usize) -> Result<(), RenderError> {
        if self.width == 0 || self.height == 0 || self.spp == 0 {
            return Err(RenderError::Empty);
        }
        if self.std_error && self.adaptive.is_none() && self.spp < 2 {
            return Err(RenderError::StdErrorSamples { spp: self.spp });
        }
        let sizes: Vec<u32> = match &self.adaptive {
            Some(a) => {
                a.check().map_err(RenderError::Adaptive)?;
                vec![a.min_spp, a.max_spp]
            }
            None => vec![self.spp],
        };
        // The last pixel's last pair: a pixel sampler's image-wide limits show there.
        let last = PixelSet {
            resolution: [self.width, self.height],
            pixel: [self.width - 1, self.height - 1],
            pair: (super::pixel_samples::pairs(self.max_depth) - 1) as u32,
            seed: self.seed,
        };
        for n in sizes {
            self.design
                .build_pixel(&last, u64::from(n))
                .map_err(RenderError::Sampler)?;
        }
        crate::memory::check(
            "the render's images and sample buffers",
            self.memory(threads),
        )
        .map_err(RenderError::TooLarge)
    }
}

/// Why a render cannot start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// Zero width, height or spp.
    #[error("width, height and spp must be at least 1")]
    Empty,
    /// A standard error asked for with fewer than 2 samples per pixel: one sample has no
    /// variance estimate.
    #[error(
        "a standard-error image needs at least 2 samples per pixel (one sample has no variance estimate), got {spp}"
    )]
    StdErrorSamples {
        /// The samples per pixel asked for.
        spp: u32,
    },
    /// Adaptive settings out of range.
    #[error("adaptive sampling: {0}")]
    Adaptive(#[source] AdaptiveError),
    /// The sampler rejects the per-pixel design (e.g. stratified needs `spp = m²`).
    #[error("per-pixel 2-D designs of spp points: {0}")]
    Sampler(SamplerError),
    /// The render would need more memory than this process may use.
    #[error(
        "the render needs {} for its images and sample buffers but {} is left under {}; lower the size, spp or depth, or ask for fewer outputs",
        crate::memory::bytes(.0.needed),
        crate::memory::bytes(.0.budget.bytes),
        .0.budget.limit
    )]
    TooLarge(MemoryError),
    /// The executor could not hand back the rows: a shard's share done, records missing or of
    /// another run, a failing rank.
    #[error(transparent)]
    Work(#[from] crate::work::WorkError),
}
