//! The multivariate normal measure `N(μ, Σ)`.

use super::error::{MeasureError, finite};
use super::{Measure, check_dim};
use crate::warp::normal_quantile;
use nalgebra::{DMatrix, SymmetricEigen};

named! {
/// How a covariance `Σ` is factored as `A Aᵀ`, the matrix that takes independent standard
/// normals `z` to `μ + A z`.
///
/// The choice changes nothing in distribution; for quasi-Monte Carlo it decides which
/// coordinates of the design carry the variance: PCA puts the most in the first ones (the
/// design's best), Cholesky none in particular.
Decomposition, "decomposition" {
    /// `A = V Λ^{1/2}` from the eigen-decomposition `Σ = V Λ Vᵀ`, eigenvalues in descending
    /// order, each eigenvector's sign chosen so its first entry is `≥ 0` (QMCPy's convention,
    /// so the points match its `Gaussian(…, decomp_type='PCA')`). Takes a singular `Σ`.
    Pca => "pca",
    /// The lower-triangular Cholesky factor `L`, `Σ = L Lᵀ` (QMCPy's `'Cholesky'`). Needs a
    /// positive definite `Σ`.
    Cholesky => "cholesky",
}
}

/// The normal distribution `N(μ, Σ)` on `R^d`, reached by `T(u) = μ + A Φ⁻¹(u)` (`Φ⁻¹`
/// coordinate by coordinate, `A Aᵀ = Σ` by a [`Decomposition`]); weight 1.
///
/// # Example
/// ```
/// use mcint::estimate::{Configure, Integrator};
/// use mcint::measure::{Decomposition, Gaussian, MeasureIntegrand};
/// use mcint::sampler::SamplerKind;
///
/// // E[X₀ X₁] = Σ₀₁ = 0.6 under N(0, [[1, 0.6], [0.6, 2]]).
/// let g = Gaussian::new(&[0.0, 0.0], &[1.0, 0.6, 0.6, 2.0], Decomposition::Pca).unwrap();
/// let est = MeasureIntegrand::new(&g, 1, |t: &[f64], out: &mut [f64]| out[0] = t[0] * t[1]);
/// let r = Integrator::new(SamplerKind::Sobol, 1 << 14).seed(1).run(&est).unwrap();
/// assert!((r[0].estimate.mean - 0.6).abs() < 1e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Gaussian {
    mean: Vec<f64>,
    /// `A`, row-major `d × d`.
    factor: Vec<f64>,
    decomposition: Decomposition,
}

impl Gaussian {
    /// `N(mean, covariance)`, the covariance row-major `d × d` (`d = mean.len()`).
    ///
    /// # Errors
    /// [`MeasureError`] for a wrong length, a non-finite entry, a covariance that is not
    /// symmetric (to `10⁻¹²` relative), not positive semi-definite (an eigenvalue below
    /// `−10⁻¹⁰` of the largest), or, for [`Decomposition::Cholesky`], not positive definite;
    /// a dimension above [`MAX_DIM`](super::MAX_DIM) or past the memory budget.
    pub fn new(
        mean: &[f64],
        covariance: &[f64],
        decomposition: Decomposition,
    ) -> Result<Self, MeasureError> {
        let d = mean.len();
        check_dim(d, 4)?;
        if covariance.len() != d * d {
            return Err(MeasureError::Length {
                name: "the covariance",
                got: covariance.len(),
                want: d * d,
                dim: d,
            });
        }
        for &m in mean {
            finite("a mean", m, false)?;
        }
        for &c in covariance {
            finite("a covariance entry", c, false)?;
        }
        for i in 0..d {
            for j in 0..i {
                let (a, b) = (covariance[i * d + j], covariance[j * d + i]);
                if (a - b).abs() > 1e-12 * a.abs().max(b.abs()) {
                    return Err(MeasureError::NotSymmetric { i, j, a, b });
                }
            }
        }
        let sigma = DMatrix::from_row_slice(d, d, covariance);
        let factor = match decomposition {
            Decomposition::Pca => pca_factor(sigma)?,
            Decomposition::Cholesky => cholesky_factor(sigma)?,
        };
        Ok(Gaussian {
            mean: mean.to_vec(),
            factor,
            decomposition,
        })
    }

    /// The standard normal `N(0, I)` on `R^d` (`A = I`).
    ///
    /// # Errors
    /// As [`new`](Self::new), for the dimension.
    pub fn standard(d: usize) -> Result<Self, MeasureError> {
        Gaussian::iid(d, 0.0, 1.0)
    }

    /// `N(mean·1, variance·I)`: independent coordinates of one mean and variance (`A = √v I`,
    /// which either decomposition gives).
    ///
    /// # Errors
    /// As [`new`](Self::new); the variance must be positive.
    pub fn iid(d: usize, mean: f64, variance: f64) -> Result<Self, MeasureError> {
        check_dim(d, 1)?;
        finite("the mean", mean, false)?;
        let sd = finite("the variance", variance, true)?.sqrt();
        let mut factor = vec![0.0; d * d];
        for i in 0..d {
            factor[i * d + i] = sd;
        }
        Ok(Gaussian {
            mean: vec![mean; d],
            factor,
            decomposition: Decomposition::Cholesky,
        })
    }

    /// The mean `μ`.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The factor `A` (`A Aᵀ = Σ`), row-major `d × d`.
    pub fn factor(&self) -> &[f64] {
        &self.factor
    }

    /// The decomposition that gave [`factor`](Self::factor).
    pub fn decomposition(&self) -> Decomposition {
        self.decomposition
    }

    /// `μ + A z` into `t`, from standard normals `z`. A Cholesky factor's upper triangle
    /// (zero) is skipped.
    #[inline]
    pub(super) fn map_normals(&self, z: &[f64], t: &mut [f64]) {
        let d = self.mean.len();
        let lower = self.decomposition == Decomposition::Cholesky;
        for (i, (t, mu)) in t.iter_mut().zip(&self.mean).enumerate() {
            let row = &self.factor[i * d..if lower { i * d + i + 1 } else { (i + 1) * d }];
            *t = mu + row.iter().zip(z).map(|(a, z)| a * z).sum::<f64>();
        }
    }
}

/// `V Λ^{1/2}`, eigenvalues descending, each column's first entry `≥ 0`, row-major.
fn pca_factor(sigma: DMatrix<f64>) -> Result<Vec<f64>, MeasureError> {
    let d = sigma.nrows();
    let eigen = SymmetricEigen::new(sigma);
    let values = &eigen.eigenvalues;
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let lowest = values.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    if lowest < -1e-10 * largest {
        return Err(MeasureError::NotPositiveSemidefinite { eigenvalue: lowest });
    }
    let mut order: Vec<usize> = (0..d).collect();
    order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let mut factor = vec![0.0; d * d];
    for (col, &k) in order.iter().enumerate() {
        let v = eigen.eigenvectors.column(k);
        let sign = if v[0] < 0.0 { -1.0 } else { 1.0 };
        let scale = sign * values[k].max(0.0).sqrt();
        for row in 0..d {
            factor[row * d + col] = v[row] * scale;
        }
    }
    Ok(factor)
}

/// The lower Cholesky factor, row-major.
fn cholesky_factor(sigma: DMatrix<f64>) -> Result<Vec<f64>, MeasureError> {
    let d = sigma.nrows();
    let l = sigma
        .cholesky()
        .ok_or(MeasureError::NotPositiveDefinite)?
        .l();
    Ok((0..d * d).map(|k| l[(k / d, k % d)]).collect())
}

impl Measure for Gaussian {
    fn dim(&self) -> usize {
        self.mean.len()
    }

    fn scratch_len(&self) -> usize {
        self.mean.len()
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
