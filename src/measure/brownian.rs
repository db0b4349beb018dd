//! Brownian motion at equally spaced times, by PCA, Cholesky or a Brownian bridge.

use super::error::{MeasureError, finite};
use super::gaussian::{Decomposition, Gaussian};
use super::{Measure, check_dim};
use crate::warp::normal_quantile;

named! {
/// How a Brownian path is built from independent standard normals `z₁, …, z_d`.
PathDecomposition, "decomposition" {
    /// The covariance's PCA factor ([`Decomposition::Pca`]): `z₁` carries the most variance.
    Pca => "pca",
    /// The Cholesky factor of the covariance, which for Brownian motion is the random walk
    /// `W(tⱼ) = W(tⱼ₋₁) + √(tⱼ − tⱼ₋₁) zⱼ` (the factor's entries are `√Δt` on and below the
    /// diagonal), built as that walk: `O(d)` per path.
    Cholesky => "cholesky",
    /// The Brownian bridge: `z₁` gives `W(T)`, the next ones the midpoints in van der Corput
    /// order (`T/2`, then `T/4` and `3T/4`, …), each point drawn from its law given its two
    /// built neighbours (Owen, *Monte Carlo theory, methods and examples*, 2013, §6.4,
    /// Algorithm 6.1). `O(d)` per path where the factors are `O(d²)`.
    BrownianBridge => "bridge",
}
}

/// One step of the bridge: `W(t_j) = wl·W(t_l) + wr·W(t_r) + sd·z` (an absent neighbour is
/// `W(0) = 0` on the left, nothing on the right).
#[derive(Clone, Copy, Debug, PartialEq)]
struct BridgeStep {
    j: usize,
    left: Option<usize>,
    right: Option<usize>,
    wl: f64,
    wr: f64,
    sd: f64,
}

#[derive(Clone, Debug, PartialEq)]
enum Construction {
    /// The PCA factor (with the mean and diffusion in it).
    Factor(Gaussian),
    /// The random walk's step deviations `√(tⱼ − tⱼ₋₁)`.
    Walk(Vec<f64>),
    /// The bridge's steps.
    Bridge(Vec<BridgeStep>),
}

/// Brownian motion `B(t) = drift·t + √diffusion · W(t)` (`W` standard) at the `d` times
/// `T/d, 2T/d, …, T`: the Gaussian with mean `drift·tⱼ` and covariance
/// `diffusion · min(tᵢ, tⱼ)` (QMCPy's `BrownianMotion`, initial value 0); weight 1.
///
/// # Example
/// ```
/// use mcint::estimate::Integrator;
/// use mcint::measure::{BrownianMotion, MeasureIntegrand, PathDecomposition};
/// use mcint::sampler::SamplerKind;
///
/// // E[B(T)²] = T for standard Brownian motion, whatever the construction.
/// let bm = BrownianMotion::new(8, 2.0, 0.0, 1.0, PathDecomposition::BrownianBridge).unwrap();
/// let est = MeasureIntegrand::new(&bm, 1, |w: &[f64], out: &mut [f64]| out[0] = w[7] * w[7]);
/// let r = Integrator::new(SamplerKind::Sobol, 1 << 14).run(&est).unwrap();
/// assert!((r[0].estimate.mean - 2.0).abs() < 1e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct BrownianMotion {
    times: Vec<f64>,
    drift: f64,
    diffusion: f64,
    decomposition: PathDecomposition,
    construction: Construction,
}

impl BrownianMotion {
    /// `d` steps to `t_final`, with `drift` and `diffusion` (the variance per unit time).
    ///
    /// # Errors
    /// [`MeasureError`] for `d = 0` or above [`MAX_DIM`](super::MAX_DIM), a `t_final` or
    /// `diffusion` that is not positive and finite, a drift that is not finite.
    pub fn new(
        d: usize,
        t_final: f64,
        drift: f64,
        diffusion: f64,
        decomposition: PathDecomposition,
    ) -> Result<Self, MeasureError> {
        check_dim(d, 4)?;
        let t_final = finite("t_final", t_final, true)?;
        let drift = finite("the drift", drift, false)?;
        let diffusion = finite("the diffusion", diffusion, true)?;
        let times: Vec<f64> = (1..=d).map(|j| t_final * j as f64 / d as f64).collect();
        let construction = match decomposition {
            PathDecomposition::Pca => {
                let mean: Vec<f64> = times.iter().map(|t| drift * t).collect();
                let cov: Vec<f64> = (0..d * d)
                    .map(|k| diffusion * times[k / d].min(times[k % d]))
                    .collect();
                Construction::Factor(Gaussian::new(&mean, &cov, Decomposition::Pca)?)
            }
            PathDecomposition::Cholesky => Construction::Walk(
                (0..d)
                    .map(|j| (times[j] - if j == 0 { 0.0 } else { times[j - 1] }).sqrt())
                    .collect(),
            ),
            PathDecomposition::BrownianBridge => Construction::Bridge(bridge(&times)),
        };
        Ok(BrownianMotion {
            times,
            drift,
            diffusion,
            decomposition,
            construction,
        })
    }

    /// The times `T/d, …, T`.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The construction.
    pub fn decomposition(&self) -> PathDecomposition {
        self.decomposition
    }

    /// The matrix `A` (row-major `d × d`) with `B = drift·t + A z`: the factor for PCA and
    /// Cholesky, the bridge applied to each unit vector for the bridge. `A Aᵀ` is the
    /// covariance `diffusion · min(tᵢ, tⱼ)` for every construction.
    pub fn factor(&self) -> Vec<f64> {
        let d = self.times.len();
        let mut a = vec![0.0; d * d];
        let (mut z, mut w) = (vec![0.0; d], vec![0.0; d]);
        for k in 0..d {
            z.fill(0.0);
            z[k] = 1.0;
            self.map_normals(&z, &mut w);
            for (row, (&w, t)) in w.iter().zip(&self.times).enumerate() {
                a[row * d + k] = w - self.drift * t;
            }
        }
        a
    }

    /// The path from standard normals `z` into `w`.
    #[inline]
    pub(super) fn map_normals(&self, z: &[f64], w: &mut [f64]) {
        match &self.construction {
            Construction::Factor(g) => return g.map_normals(z, w),
            Construction::Walk(sd) => {
                let mut sum = 0.0;
                for ((w, sd), z) in w.iter_mut().zip(sd).zip(z) {
                    sum += sd * z;
                    *w = sum;
                }
            }
            Construction::Bridge(steps) => {
                for (s, &z) in steps.iter().zip(z) {
                    let left = s.left.map_or(0.0, |l| w[l]);
                    let right = s.right.map_or(0.0, |r| w[r]);
                    w[s.j] = s.wl * left + s.wr * right + s.sd * z;
                }
            }
        }
        let scale = self.diffusion.sqrt();
        for (w, t) in w.iter_mut().zip(&self.times) {
            *w = self.drift * t + scale * *w;
        }
    }
}

/// The bridge's steps for a standard Brownian motion at `times`: the last time first, then
/// breadth-first bisection of the index intervals (for `d = 2^m`, van der Corput order).
fn bridge(times: &[f64]) -> Vec<BridgeStep> {
    let d = times.len();
    let mut steps = Vec::with_capacity(d);
    steps.push(BridgeStep {
        j: d - 1,
        left: None,
        right: None,
        wl: 0.0,
        wr: 0.0,
        sd: times[d - 1].sqrt(),
    });
    // Intervals of built indices (None: time 0), breadth-first.
    let mut queue = std::collections::VecDeque::from([(None, d - 1)]);
    while let Some((left, right)) = queue.pop_front() {
        let lo = left.map_or(0, |l: usize| l + 1);
        if lo >= right {
            continue;
        }
        let j = lo + (right - lo) / 2;
        let tl = left.map_or(0.0, |l| times[l]);
        let (tj, tr) = (times[j], times[right]);
        steps.push(BridgeStep {
            j,
            left,
            right: Some(right),
            wl: (tr - tj) / (tr - tl),
            wr: (tj - tl) / (tr - tl),
            sd: ((tj - tl) * (tr - tj) / (tr - tl)).sqrt(),
        });
        queue.push_back((left, j));
        queue.push_back((Some(j), right));
    }
    steps
}

impl Measure for BrownianMotion {
    fn dim(&self) -> usize {
        self.times.len()
    }

    fn scratch_len(&self) -> usize {
        self.times.len()
    }

    #[inline]
    fn transform(&self, u: &[f64], scratch: &mut [f64], t: &mut [f64]) -> f64 {
        let z = &mut scratch[..u.len()];
        for (z, &u) in z.iter_mut().zip(u) {
            *z = normal_quantile(u);
        }
        self.map_normals(z, t);
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bridge_of_eight_steps_runs_in_van_der_corput_order() {
        let times: Vec<f64> = (1..=8).map(f64::from).collect();
        let order: Vec<usize> = bridge(&times).iter().map(|s| s.j + 1).collect();
        assert_eq!(order, [8, 4, 2, 6, 1, 3, 5, 7]);
    }

    #[test]
    fn every_index_is_built_once_after_its_neighbours() {
        for d in 1..40 {
            let times: Vec<f64> = (1..=d).map(|j| j as f64 / d as f64).collect();
            let mut built = vec![false; d];
            for s in bridge(&times) {
                assert!(!built[s.j]);
                assert!(s.left.is_none_or(|l| built[l]) && s.right.is_none_or(|r| built[r]));
                built[s.j] = true;
            }
            assert!(built.iter().all(|&b| b), "d = {d}");
        }
    }
}
