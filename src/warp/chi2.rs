//! A chi-square goodness-of-fit harness for warps, usable on warps of your own.
//!
//! The test (after Mitsuba 3's `chi2.py` and pbrt's `bsdfs_test.cpp`) bins the warp's domain,
//! integrates the claimed density over every bin numerically (adaptive Gauss–Legendre), and
//! compares the expected counts with the histogram of `n` warped sample points:
//!
//! ```text
//! χ² = Σ_bins (Oᵢ − Eᵢ)² / Eᵢ,     Eᵢ = n ∫_binᵢ p,
//! ```
//!
//! pooling bins with `Eᵢ < 5` into one, with `bins − 1` degrees of freedom. A warp whose points
//! do not follow its pdf (a wrong Jacobian, a missing factor, a seam) gives a tiny p-value. When
//! `m` tests run together (every warp × sampler, say) each is held to the Šidák-corrected level
//! `1 − (1 − α)^(1/m)`, so the whole family fails wrongly with probability `α`.
//!
//! Points from stratified and QMC samplers are *more* uniform than iid ones; they give small
//! statistics and pass, which is what a correct warp must do with them too.
//!
//! Spherical domains are binned in `(cos θ, φ)`, where `dω = d(cos θ) dφ`, so every bin's
//! solid angle is its parameter area; planar domains in a bounding rectangle.
//!
//! # Example
//! ```
//! use mcint::sampler::SamplerKind;
//! use mcint::warp::chi2::ChiSquareTest;
//! use mcint::warp::{cosine_hemisphere_pdf, square_to_cosine_hemisphere, uniform_hemisphere_pdf};
//!
//! let test = ChiSquareTest::new([10, 20], 100_000);
//! let points = SamplerKind::Uniform.build(2, 100_000, 1).unwrap();
//! let good = test.spherical(&points, square_to_cosine_hemisphere, cosine_hemisphere_pdf);
//! assert!(good.passed, "{good}");
//! // The same points judged against the wrong pdf fail.
//! let bad = test.spherical(&points, square_to_cosine_hemisphere, uniform_hemisphere_pdf);
//! assert!(!bad.passed);
//! ```

use crate::sampler::Sampler;
use glam::{DVec2, DVec3};
use statrs::distribution::{ChiSquared, ContinuousCDF};
use std::f64::consts::PI;
use std::fmt;

/// Bins, sample count and significance of a chi-square test.
#[derive(Clone, Copy, Debug)]
pub struct ChiSquareTest {
    /// Bins along the two parameter axes (for spheres: `cos θ`, then `φ`).
    pub bins: [usize; 2],
    /// Points drawn.
    pub samples: u64,
    /// The family-wise significance α (default 0.01).
    pub significance: f64,
    /// Tests in the family, for the Šidák correction (default 1).
    pub tests: u32,
    /// Bins expecting fewer points than this are pooled (default 5).
    pub min_expected: f64,
}

/// One bin in a failure report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BinReport {
    /// The bin's centre in parameter coordinates.
    pub center: [f64; 2],
    /// Points observed.
    pub observed: u64,
    /// Points expected from the pdf.
    pub expected: f64,
}

/// The outcome of a test.
#[derive(Clone, Debug, PartialEq)]
pub struct Chi2Outcome {
    /// The χ² statistic.
    pub statistic: f64,
    /// Degrees of freedom after pooling.
    pub dof: usize,
    /// `P(χ²_dof ≥ statistic)`.
    pub p_value: f64,
    /// The per-test level after the Šidák correction.
    pub level: f64,
    /// Whether `p_value ≥ level` and no point fell where the pdf is zero or outside the domain.
    pub passed: bool,
    /// The numerically integrated pdf over the whole domain (1 for a normalized density).
    pub pdf_integral: f64,
    /// Points that landed outside the domain or in bins of zero density.
    pub stray: u64,
    /// The bins contributing most to the statistic, worst first.
    pub worst: Vec<BinReport>,
}

impl fmt::Display for Chi2Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "χ² = {:.2} with {} dof, p = {:.3e} (level {:.3e}): {}; pdf integrates to {:.6}",
            self.statistic,
            self.dof,
            self.p_value,
            self.level,
            if self.passed { "pass" } else { "FAIL" },
            self.pdf_integral
        )?;
        if self.stray > 0 {
            write!(
                f,
                "; {} points outside the domain or where the pdf is 0",
                self.stray
            )?;
        }
        if !self.passed {
            write!(f, "; worst bins:")?;
            for b in &self.worst {
                write!(
                    f,
                    " ({:.3}, {:.3}) observed {} expected {:.1};",
                    b.center[0], b.center[1], b.observed, b.expected
                )?;
            }
        }
        Ok(())
    }
}

impl ChiSquareTest {
    /// A test with `bins` bins and `samples` points, α = 0.01, one test, pooling below 5.
    pub fn new(bins: [usize; 2], samples: u64) -> Self {
        ChiSquareTest {
            bins,
            samples,
            significance: 0.01,
            tests: 1,
            min_expected: 5.0,
        }
    }

    /// The same test as one of a family of `tests` (Šidák correction).
    #[must_use]
    pub fn in_family_of(mut self, tests: u32) -> Self {
        self.tests = tests.max(1);
        self
    }

    /// Tests a warp to the plane, binned in the rectangle `[lo, hi]` (which must contain the
    /// warp's range), against `pdf` w.r.t. area. `points` supplies `samples` points in 2-D.
    pub fn planar(
        &self,
        points: &impl Sampler,
        warp: impl Fn([f64; 2]) -> DVec2,
        pdf: impl Fn(DVec2) -> f64,
        lo: DVec2,
        hi: DVec2,
    ) -> Chi2Outcome {
        self.planar_samples(sampler_points(points, self.samples).map(warp), pdf, lo, hi)
    }

    /// Tests a warp to the unit sphere of directions against `pdf` w.r.t. solid angle.
    pub fn spherical(
        &self,
        points: &impl Sampler,
        warp: impl Fn([f64; 2]) -> DVec3,
        pdf: impl Fn(DVec3) -> f64,
    ) -> Chi2Outcome {
        self.spherical_samples(sampler_points(points, self.samples).map(warp), pdf)
    }

    /// [`planar`](Self::planar) for points from any source — a `rand` distribution, say:
    /// `samples` of them are taken from `points`.
    pub fn planar_samples(
        &self,
        points: impl IntoIterator<Item = DVec2>,
        pdf: impl Fn(DVec2) -> f64,
        lo: DVec2,
        hi: DVec2,
    ) -> Chi2Outcome {
        self.run(
            points.into_iter().map(|x| [x.x, x.y]),
            [[lo.x, hi.x], [lo.y, hi.y]],
            |p| pdf(DVec2::new(p[0], p[1])),
        )
    }

    /// [`spherical`](Self::spherical) for directions from any source: `samples` of them are
    /// taken from `directions`.
    pub fn spherical_samples(
        &self,
        directions: impl IntoIterator<Item = DVec3>,
        pdf: impl Fn(DVec3) -> f64,
    ) -> Chi2Outcome {
        self.run(
            directions.into_iter().map(|w| {
                let phi = w.y.atan2(w.x);
                [w.z, if phi < 0.0 { phi + 2.0 * PI } else { phi }]
            }),
            [[-1.0, 1.0], [0.0, 2.0 * PI]],
            |p| {
                let r = (1.0 - p[0] * p[0]).max(0.0).sqrt();
                pdf(DVec3::new(r * p[1].cos(), r * p[1].sin(), p[0]))
            },
        )
    }

    /// The test in parameter coordinates: `params` are the points' parameters (up to
    /// `samples` of them are used), `density` is the pdf w.r.t. parameter area.
    fn run(
        &self,
        params: impl Iterator<Item = [f64; 2]>,
        bounds: [[f64; 2]; 2],
        density: impl Fn([f64; 2]) -> f64,
    ) -> Chi2Outcome {
        let [nx, ny] = self.bins;
        let [[x0, x1], [y0, y1]] = bounds;
        let (hx, hy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
        // Observed counts.
        let mut observed = vec![0u64; nx * ny];
        let mut stray = 0u64;
        let mut n = 0u64;
        for p in params.take(usize::try_from(self.samples).unwrap_or(usize::MAX)) {
            n += 1;
            let (i, j) = (((p[0] - x0) / hx).floor(), ((p[1] - y0) / hy).floor());
            // Points exactly on the upper edge belong to the last bin.
            let i = if p[0] == x1 { nx as f64 - 1.0 } else { i };
            let j = if p[1] == y1 { ny as f64 - 1.0 } else { j };
            if i >= 0.0 && j >= 0.0 && (i as usize) < nx && (j as usize) < ny {
                observed[i as usize * ny + j as usize] += 1;
            } else {
                stray += 1;
            }
        }
        // Expected counts.
        let tol = 1e-9 / (nx * ny) as f64;
        let mut expected = vec![0.0; nx * ny];
        for i in 0..nx {
            for j in 0..ny {
                let (a, c) = (x0 + i as f64 * hx, y0 + j as f64 * hy);
                expected[i * ny + j] = integrate_cell(&density, [a, a + hx], [c, c + hy], tol, 10);
            }
        }
        let pdf_integral: f64 = expected.iter().sum();
        // Points in bins of zero density are impossible under the pdf.
        for (o, e) in observed.iter_mut().zip(&expected) {
            if *e <= 0.0 && *o > 0 {
                stray += *o;
                *o = 0;
            }
        }
        let scale = n as f64;
        let mut statistic = 0.0;
        let mut dof_bins = 0usize;
        let (mut pooled_o, mut pooled_e) = (0.0, 0.0);
        let mut contributions = Vec::new();
        for (k, (&o, &e)) in observed.iter().zip(&expected).enumerate() {
            let e = e * scale;
            if e < self.min_expected {
                pooled_o += o as f64;
                pooled_e += e;
                continue;
            }
            let c = (o as f64 - e).powi(2) / e;
            statistic += c;
            dof_bins += 1;
            contributions.push((c, k, o, e));
        }
        if pooled_e > 0.0 {
            statistic += (pooled_o - pooled_e).powi(2) / pooled_e;
            dof_bins += 1;
        }
        let dof = dof_bins.saturating_sub(1).max(1);
        let p_value = ChiSquared::new(dof as f64)
            .map(|d| d.sf(statistic))
            .unwrap_or(0.0);
        let level = 1.0 - (1.0 - self.significance).powf(1.0 / f64::from(self.tests));
        contributions.sort_by(|a, b| b.0.total_cmp(&a.0));
        let worst = contributions
            .iter()
            .take(5)
            .map(|&(_, k, o, e)| BinReport {
                center: [
                    x0 + (k / ny) as f64 * hx + hx / 2.0,
                    y0 + (k % ny) as f64 * hy + hy / 2.0,
                ],
                observed: o,
                expected: e,
            })
            .collect();
        Chi2Outcome {
            statistic,
            dof,
            p_value,
            level,
            passed: p_value >= level && stray == 0,
            pdf_integral,
            stray,
            worst,
        }
    }
}

/// The first `n` points of a 2-D design, filled block by block.
fn sampler_points(points: &impl Sampler, n: u64) -> impl Iterator<Item = [f64; 2]> + '_ {
    let n = n.min(points.num_points());
    (0..n.div_ceil(1024)).flat_map(move |b| {
        let start = b * 1024;
        let m = 1024.min(n - start) as usize;
        let mut buf = vec![0.0; 2 * m];
        points.fill(start, &mut buf);
        (0..m).map(move |k| [buf[2 * k], buf[2 * k + 1]])
    })
}

/// Gauss–Legendre nodes and weights on [−1, 1], 4 points.
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// `∫∫ f` over a cell by 4 × 4 Gauss–Legendre.
fn gauss_cell(f: &impl Fn([f64; 2]) -> f64, x: [f64; 2], y: [f64; 2]) -> f64 {
    let (cx, rx, cy, ry) = (
        (x[0] + x[1]) / 2.0,
        (x[1] - x[0]) / 2.0,
        (y[0] + y[1]) / 2.0,
        (y[1] - y[0]) / 2.0,
    );
    let mut s = 0.0;
    for (tx, wx) in GL4 {
        for (ty, wy) in GL4 {
            s += wx * wy * f([cx + rx * tx, cy + ry * ty]);
        }
    }
    s * rx * ry
}

/// Whether `f` is zero at some and non-zero at other points of a 5 × 5 grid over the cell
/// (corners included): the cell straddles the edge of the support.
fn straddles_support(f: &impl Fn([f64; 2]) -> f64, x: [f64; 2], y: [f64; 2]) -> bool {
    let (mut zero, mut nonzero) = (false, false);
    for i in 0..5 {
        for j in 0..5 {
            let v = f([
                x[0] + (x[1] - x[0]) * i as f64 / 4.0,
                y[0] + (y[1] - y[0]) * j as f64 / 4.0,
            ]);
            if v == 0.0 {
                zero = true
            } else {
                nonzero = true
            }
        }
    }
    zero && nonzero
}

/// `∫∫ f` over a cell, splitting it in four while two levels disagree by more than `tol` or the
/// cell straddles the edge of the support (pdfs jump there, and Gauss–Legendre nodes, all
/// interior, can miss a clipped corner), down to `depth` more levels.
fn integrate_cell(
    f: &impl Fn([f64; 2]) -> f64,
    x: [f64; 2],
    y: [f64; 2],
    tol: f64,
    depth: u32,
) -> f64 {
    let whole = gauss_cell(f, x, y);
    let (mx, my) = ((x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0);
    let quads = [
        ([x[0], mx], [y[0], my]),
        ([mx, x[1]], [y[0], my]),
        ([x[0], mx], [my, y[1]]),
        ([mx, x[1]], [my, y[1]]),
    ];
    let parts: f64 = quads.iter().map(|&(a, b)| gauss_cell(f, a, b)).sum();
    if depth == 0 || ((whole - parts).abs() <= tol && !straddles_support(f, x, y)) {
        return parts;
    }
    quads
        .iter()
        .map(|&(a, b)| integrate_cell(f, a, b, tol / 4.0, depth - 1))
        .sum()
}
