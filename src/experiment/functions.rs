//! Test integrands on `[0, 1]^d` with closed-form integrals: the six Genz (1984) families and
//! the Keister (1996) function.
//!
//! | family | `f(x)` | exact `∫_{[0,1]^d} f` |
//! |---|---|---|
//! | oscillatory | `cos(2πu₁ + Σ aᵢxᵢ)` | `Re[e^{i2πu₁} Πᵢ (e^{iaᵢ} − 1)/(iaᵢ)]` |
//! | product peak | `Πᵢ (aᵢ⁻² + (xᵢ − uᵢ)²)⁻¹` | `Πᵢ aᵢ [atan(aᵢ(1 − uᵢ)) + atan(aᵢuᵢ)]` |
//! | corner peak | `(1 + Σ aᵢxᵢ)^−(d+1)` | `(1/(d! Πaᵢ)) Σ_{S⊆{1..d}} (−1)^{|S|} / (1 + Σ_{i∈S} aᵢ)` |
//! | gaussian | `exp(−Σ aᵢ²(xᵢ − uᵢ)²)` | `Πᵢ (√π/(2aᵢ)) [erf(aᵢ(1 − uᵢ)) + erf(aᵢuᵢ)]` |
//! | continuous | `exp(−Σ aᵢ|xᵢ − uᵢ|)` | `Πᵢ (2 − e^{−aᵢuᵢ} − e^{−aᵢ(1−uᵢ)})/aᵢ` |
//! | discontinuous | `0 if x₁ > u₁ or x₂ > u₂, else exp(Σ aᵢxᵢ)` | `Πᵢ (e^{aᵢcᵢ} − 1)/aᵢ`, `cᵢ = uᵢ` for `i ≤ 2`, else 1 |
//! | keister | `π^{d/2} cos(‖y‖)`, `yᵢ = Φ⁻¹(xᵢ)/√2` | `(2π^{d/2}/Γ(d/2)) ∫₀^∞ cos(r) e^{−r²} r^{d−1} dr` |
//! | ridge | `(1/M) Σⱼ Πᵢ (aᵢ/√π) e^{−aᵢ²(xᵢ − cⱼᵢ)²}`, `cⱼᵢ = uᵢ + ½(j/(M−1) − ½)` | `(1/M) Σⱼ Πᵢ ½[erf(aᵢ(1 − cⱼᵢ)) + erf(aᵢcⱼᵢ)]` |
//!
//! The ridge is the diagonal ridge of vegas's documentation (Lepage 2021, "Adaptive
//! multidimensional integration: VEGAS enhanced"): Gaussians of width `1/(a√2)` strung along
//! the diagonal from `u − ¼` to `u + ¼`, integral ≈ 1 — `M = 100` of them where vegas uses
//! 1000 (they overlap either way: neighbours are `0.005√d` apart, the width is 0.07 at
//! `a = 10`). It is not separable, so a VEGAS map alone cannot follow it; adaptive
//! stratification can.
//!
//! The Keister function is `∫_{R^d} cos(‖t‖) e^{−‖t‖²} dt` moved to the unit cube by the normal
//! quantile; its exact value is a 1-D radial integral, evaluated here by Gauss–Legendre
//! quadrature to about 1e-14 (d = 9: −71.63323428022508, which Keister printed as
//! −71.633234291).

use crate::name::UnknownName;
use crate::warp::normal_quantile;
use libm::erf;
use statrs::function::gamma::gamma;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// The families, by CLI name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Family {
    /// `cos(2πu₁ + Σ aᵢxᵢ)`.
    Oscillatory,
    /// `Π (aᵢ⁻² + (xᵢ − uᵢ)²)⁻¹`.
    ProductPeak,
    /// `(1 + Σ aᵢxᵢ)^−(d+1)`.
    CornerPeak,
    /// `exp(−Σ aᵢ²(xᵢ − uᵢ)²)`.
    Gaussian,
    /// `exp(−Σ aᵢ|xᵢ − uᵢ|)`.
    Continuous,
    /// `exp(Σ aᵢxᵢ)` below `(u₁, u₂)`, else 0.
    Discontinuous,
    /// Keister's `π^{d/2} cos(‖Φ⁻¹(x)‖/√2)`.
    Keister,
    /// Lepage's diagonal ridge of [`RIDGE_PEAKS`] Gaussians.
    Ridge,
}

/// The Gaussians along the ridge.
pub const RIDGE_PEAKS: usize = 100;

impl Family {
    /// Every family.
    pub const ALL: [Family; 8] = [
        Family::Oscillatory,
        Family::ProductPeak,
        Family::CornerPeak,
        Family::Gaussian,
        Family::Continuous,
        Family::Discontinuous,
        Family::Keister,
        Family::Ridge,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Family::Oscillatory => "oscillatory",
            Family::ProductPeak => "product-peak",
            Family::CornerPeak => "corner-peak",
            Family::Gaussian => "gaussian",
            Family::Continuous => "continuous",
            Family::Discontinuous => "discontinuous",
            Family::Keister => "keister",
            Family::Ridge => "ridge",
        }
    }

    /// Whether the function is infinite at the origin, where unscrambled Sobol and Halton
    /// sequences start, so that only randomized designs integrate it (Keister's, through
    /// `Φ⁻¹(0) = −∞`).
    pub fn infinite_at_origin(self) -> bool {
        self == Family::Keister
    }

    /// The default `a` (per dimension) when none is given: moderately hard instances.
    pub fn default_a(self) -> f64 {
        match self {
            Family::Oscillatory => 1.0,
            Family::ProductPeak => 5.0,
            Family::CornerPeak => 1.0,
            Family::Gaussian => 3.0,
            Family::Continuous => 2.0,
            Family::Discontinuous => 1.0,
            Family::Keister => 0.0,
            Family::Ridge => 10.0,
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Family {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::name::parse("function", s, &Family::ALL, Family::name)
    }
}

/// Why a test function could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FunctionError {
    /// Dimension 0.
    #[error("the dimension must be at least 1")]
    ZeroDimension,
    /// A dimension beyond [`TestFunction::MAX_DIM`].
    #[error("dimension {dim} is above the test functions' maximum of {max}")]
    DimensionTooLarge {
        /// The dimension asked for.
        dim: usize,
        /// The largest supported.
        max: usize,
    },
    /// `a` or `u` has neither 1 nor `d` entries.
    #[error("parameter {name} needs 1 value (used in every dimension) or {dim}, got {got}")]
    ParameterLength {
        /// `"a"` or `"u"`.
        name: &'static str,
        /// Entries given.
        got: usize,
        /// The dimension.
        dim: usize,
    },
    /// A parameter outside its range.
    #[error("parameter {name}: {requirement}")]
    BadParameter {
        /// `"a"` or `"u"`.
        name: &'static str,
        /// What it must satisfy.
        requirement: String,
    },
    /// The parameters make the integral infinite or undefined (an `a` so small that a Gaussian
    /// is flat to the last bit, say).
    #[error(
        "the {family} family with these parameters has no finite integral (exact value {}); choose a nearer 1",
        crate::name::number(*value)
    )]
    NoFiniteIntegral {
        /// The family.
        family: Family,
        /// The exact value computed.
        value: f64,
    },
}

/// A test function: a family with its parameters `a` and `u`, of known integral.
///
/// # Example
/// ```
/// use mcint::experiment::functions::{Family, TestFunction};
///
/// let g = TestFunction::new(Family::Gaussian, 2, &[3.0], &[0.5]).unwrap();
/// let exact = g.exact().unwrap();
/// assert!((g.eval(&[0.5, 0.5]) - 1.0).abs() < 1e-15);
/// assert!(exact > 0.0 && exact < 1.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TestFunction {
    family: Family,
    a: Vec<f64>,
    u: Vec<f64>,
    /// π^{d/2} for Keister.
    pub(super) scale: f64,
    /// The exact integral, computed once (Keister's is a quadrature of 1536 nodes).
    exact: Option<f64>,
}

/// `v` with one entry per dimension: a single value is repeated.
/// An empty `v` means `default` in every dimension.
fn per_dim(
    name: &'static str,
    v: &[f64],
    default: f64,
    dim: usize,
) -> Result<Vec<f64>, FunctionError> {
    match v.len() {
        0 => Ok(vec![default; dim]),
        1 => Ok(vec![v[0]; dim]),
        n if n == dim => Ok(v.to_vec()),
        got => Err(FunctionError::ParameterLength { name, got, dim }),
    }
}

impl TestFunction {
    /// The largest dimension: parameters are stored per dimension, and `2^16` of them is far
    /// past any use (Sobol's table ends at 21201).
    pub const MAX_DIM: usize = 1 << 16;

    /// `family` in `dim` dimensions with parameters `a` and `u`, each 1 value (for every
    /// dimension), `dim` values, or none for the defaults ([`Family::default_a`], `u = ½`).
    ///
    /// # Errors
    /// Dimension 0 or above [`Self::MAX_DIM`], parameter lists of the wrong length, non-finite
    /// parameters, `u` outside `[0, 1]`, `a ≤ 0` where the family needs `a > 0` (product peak,
    /// corner peak, gaussian, continuous), or parameters whose exact integral is not finite.
    pub fn new(family: Family, dim: usize, a: &[f64], u: &[f64]) -> Result<Self, FunctionError> {
        if dim == 0 {
            return Err(FunctionError::ZeroDimension);
        }
        if dim > Self::MAX_DIM {
            return Err(FunctionError::DimensionTooLarge {
                dim,
                max: Self::MAX_DIM,
            });
        }
        let a = per_dim("a", a, family.default_a(), dim)?;
        let u = per_dim("u", u, 0.5, dim)?;
        let bad = |name, requirement: &str| FunctionError::BadParameter {
            name,
            requirement: requirement.to_owned(),
        };
        if a.iter().any(|x| !x.is_finite()) {
            return Err(bad("a", "must be finite"));
        }
        if u.iter().any(|&x| !(0.0..=1.0).contains(&x)) {
            return Err(bad("u", "must lie in [0, 1] in every dimension"));
        }
        let positive = matches!(
            family,
            Family::ProductPeak
                | Family::CornerPeak
                | Family::Gaussian
                | Family::Continuous
                | Family::Ridge
        );
        if positive && a.iter().any(|&x| x <= 0.0) {
            return Err(bad(
                "a",
                &format!("the {family} family needs a > 0 in every dimension"),
            ));
        }
        let f = TestFunction {
            family,
            a,
            u,
            scale: PI.powf(dim as f64 / 2.0),
            exact: None,
        };
        match f.compute_exact() {
            Some(value) if !value.is_finite() => {
                Err(FunctionError::NoFiniteIntegral { family, value })
            }
            exact => Ok(TestFunction { exact, ..f }),
        }
    }

    /// The family.
    pub fn family(&self) -> Family {
        self.family
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.a.len()
    }

    /// The parameters `a`, one per dimension.
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// The offsets `u`, one per dimension.
    pub fn u(&self) -> &[f64] {
        &self.u
    }

    /// `f(x)` for `x ∈ [0, 1]^d`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        let (a, u) = (&self.a, &self.u);
        let dot = || x.iter().zip(a).map(|(x, a)| x * a).sum::<f64>();
        match self.family {
            Family::Oscillatory => (2.0 * PI * u[0] + dot()).cos(),
            Family::ProductPeak => x
                .iter()
                .zip(a.iter().zip(u))
                .map(|(&x, (&a, &u))| 1.0 / (a.powi(-2) + (x - u).powi(2)))
                .product(),
            Family::CornerPeak => (1.0 + dot()).powi(-(x.len() as i32 + 1)),
            Family::Gaussian => (-x
                .iter()
                .zip(a.iter().zip(u))
                .map(|(&x, (&a, &u))| a * a * (x - u).powi(2))
                .sum::<f64>())
            .exp(),
            Family::Continuous => (-x
                .iter()
                .zip(a.iter().zip(u))
                .map(|(&x, (&a, &u))| a * (x - u).abs())
                .sum::<f64>())
            .exp(),
            Family::Discontinuous => {
                if x[0] > u[0] || (x.len() > 1 && x[1] > u[1]) {
                    0.0
                } else {
                    dot().exp()
                }
            }
            Family::Keister => {
                let r2: f64 = x
                    .iter()
                    .map(|&x| {
                        let y = normal_quantile(x) * std::f64::consts::FRAC_1_SQRT_2;
                        y * y
                    })
                    .sum();
                self.scale * r2.sqrt().cos()
            }
            Family::Ridge => {
                let norm: f64 = a.iter().map(|a| a / PI.sqrt()).product();
                let sum: f64 = (0..RIDGE_PEAKS)
                    .map(|j| {
                        let t = ridge_offset(j);
                        let r2: f64 = x
                            .iter()
                            .zip(a.iter().zip(u))
                            .map(|(&x, (&a, &u))| (a * (x - u - t)).powi(2))
                            .sum();
                        (-r2).exp()
                    })
                    .sum();
                norm * sum / RIDGE_PEAKS as f64
            }
        }
    }

    /// Bounds `[lo, hi]` of every finite value [`eval`](Self::eval) takes on `[0, 1)^d`, so
    /// of every mean of such values (up to rounding): `[−1, 1]` for the oscillatory family,
    /// `[0, Π aᵢ²]` for the product peak, `[0, 1]` for the corner peak, gaussian and continuous
    /// families, `[0, exp(Σ max(aᵢcᵢ, 0))]` for the discontinuous one (`cᵢ` as in its integral),
    /// `±π^{d/2}` for Keister's and `[0, Π aᵢ/√π]` for the ridge. Not tight in general; `hi`
    /// may be infinite where the bound overflows.
    ///
    /// # Example
    /// ```
    /// use mcint::experiment::functions::{Family, TestFunction};
    ///
    /// let f = TestFunction::new(Family::ProductPeak, 2, &[2.0], &[0.5]).unwrap();
    /// assert_eq!(f.range(), (0.0, 16.0));
    /// assert!(f.eval(&[0.5, 0.5]) <= 16.0);
    /// ```
    pub fn range(&self) -> (f64, f64) {
        let (a, u) = (&self.a, &self.u);
        match self.family {
            Family::Oscillatory => (-1.0, 1.0),
            Family::ProductPeak => (0.0, a.iter().map(|a| a * a).product()),
            Family::CornerPeak | Family::Gaussian | Family::Continuous => (0.0, 1.0),
            Family::Discontinuous => {
                let exponent: f64 = a
                    .iter()
                    .enumerate()
                    .map(|(i, &a)| (a * if i < 2 { u[i] } else { 1.0 }).max(0.0))
                    .sum();
                (0.0, exponent.exp())
            }
            Family::Keister => (-self.scale, self.scale),
            Family::Ridge => (0.0, a.iter().map(|a| a / PI.sqrt()).product()),
        }
    }

    /// The exact integral over `[0, 1]^d`. The corner peak's `2^d`-term alternating sum is
    /// used up to 20 dimensions where it keeps its precision; elsewhere (small `a`, more
    /// dimensions) a 1-D quadrature of its Laplace transform, up to 1000 dimensions
    /// (`None` above).
    pub fn exact(&self) -> Option<f64> {
        self.exact
    }

    /// [`exact`](Self::exact), computed.
    fn compute_exact(&self) -> Option<f64> {
        let (a, u) = (&self.a, &self.u);
        let d = self.dim();
        let per = |g: &dyn Fn(f64, f64) -> f64| a.iter().zip(u).map(|(&a, &u)| g(a, u)).product();
        Some(match self.family {
            Family::Oscillatory => {
                // Re[e^{iθ} Π (e^{ia} − 1)/(ia)], with (e^{ia} − 1)/(ia) = (sin a + i(1 − cos a))/a.
                let (mut re, mut im) = ((2.0 * PI * u[0]).cos(), (2.0 * PI * u[0]).sin());
                for &a in a {
                    let (fr, fi) = if a == 0.0 {
                        (1.0, 0.0)
                    } else {
                        (a.sin() / a, (1.0 - a.cos()) / a)
                    };
                    (re, im) = (re * fr - im * fi, re * fi + im * fr);
                }
                re
            }
            Family::ProductPeak => per(&|a, u| a * ((a * (1.0 - u)).atan() + (a * u).atan())),
            Family::CornerPeak => {
                if d > 20 {
                    return super::genz::corner_peak_by_quadrature(a);
                }
                let (mut sum, mut size) = (0.0, 0.0);
                for s in 0u32..1 << d {
                    let sub: f64 = (0..d).filter(|&i| s >> i & 1 == 1).map(|i| a[i]).sum();
                    let sign = if s.count_ones() % 2 == 0 { 1.0 } else { -1.0 };
                    sum += sign / (1.0 + sub);
                    size += 1.0 / (1.0 + sub);
                }
                // Inclusion–exclusion cancels: terms of size `size` sum to `sum`. Where the
                // rounding left in the sum could reach 10⁻¹² of it (small `a`), the quadrature
                // is used instead.
                if size * f64::EPSILON * (2 * d) as f64 > 1e-12 * sum.abs() {
                    return super::genz::corner_peak_by_quadrature(a);
                }
                let factorial: f64 = (1..=d).map(|k| k as f64).product();
                sum / (factorial * a.iter().product::<f64>())
            }
            // For tiny `a` the factors are 1 − a²((1 − u)³ + u³)/3 + O(a⁴) (erf's Taylor series),
            // where √π/(2a) would overflow.
            Family::Gaussian => per(&|a, u| {
                if a.abs() < 1e-8 {
                    1.0 - a * a * ((1.0 - u).powi(3) + u.powi(3)) / 3.0
                } else {
                    PI.sqrt() / (2.0 * a) * (erf(a * (1.0 - u)) + erf(a * u))
                }
            }),
            // (2 − e^{−au} − e^{−a(1−u)})/a through expm1: no cancellation for small `a`.
            // Below 10⁻⁸, 1 − a(u² + (1 − u)²)/2 + O(a²) (expm1 of a subnormal loses digits).
            Family::Continuous => per(&|a, u| {
                if a.abs() < 1e-8 {
                    1.0 - a * (u * u + (1.0 - u) * (1.0 - u)) / 2.0
                } else {
                    -((-a * u).exp_m1() + (-a * (1.0 - u)).exp_m1()) / a
                }
            }),
            Family::Discontinuous => a
                .iter()
                .enumerate()
                .map(|(i, &a)| {
                    let c = if i < 2 { u[i] } else { 1.0 };
                    if a == 0.0 { c } else { (a * c).exp_m1() / a }
                })
                .product(),
            Family::Keister => keister_exact(d),
            Family::Ridge => {
                (0..RIDGE_PEAKS)
                    .map(|j| {
                        let t = ridge_offset(j);
                        per(&|a, u| 0.5 * (erf(a * (1.0 - u - t)) + erf(a * (u + t))))
                    })
                    .sum::<f64>()
                    / RIDGE_PEAKS as f64
            }
        })
    }
}

/// The offset of the ridge's Gaussian `j` from its centre along every axis.
pub(super) fn ridge_offset(j: usize) -> f64 {
    0.5 * (j as f64 / (RIDGE_PEAKS - 1) as f64 - 0.5)
}

/// `(2π^{d/2}/Γ(d/2)) ∫₀^∞ cos(r) e^{−r²} r^{d−1} dr` by composite Gauss–Legendre on [0, 12]
/// (the integrand is below e^{-140} beyond).
fn keister_exact(d: usize) -> f64 {
    let (nodes, weights) = gauss_legendre(32);
    let panels = 48;
    let h = 12.0 / panels as f64;
    let mut radial = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        for (&t, &w) in nodes.iter().zip(&weights) {
            let r = mid + 0.5 * h * t;
            radial += 0.5 * h * w * r.cos() * (-r * r).exp() * r.powi(d as i32 - 1);
        }
    }
    2.0 * PI.powf(d as f64 / 2.0) / gamma(d as f64 / 2.0) * radial
}

/// Nodes and weights of the `n`-point Gauss–Legendre rule on [−1, 1] (Newton on `P_n`).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                (p0, p1) = (p1, p2);
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / dp;
            x -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        nodes[i] = x;
        weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    (nodes, weights)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::{ONE_MINUS_EPSILON, Sampler, SamplerKind};

    /// Every value of every family, at random points and at the corners of the cube, lies in
    /// its `range` (up to rounding).
    #[test]
    fn ranges_bound_every_value() {
        for family in Family::ALL {
            for dim in [1, 2, 3] {
                let spread = |lo: f64, step: f64| (0..dim).map(|j| lo + step * j as f64).collect();
                let params: [(Vec<f64>, Vec<f64>); 5] = [
                    (vec![], vec![]),
                    (vec![20.0], vec![0.0]),
                    (vec![3.0], vec![1.0]),
                    (vec![-2.0], vec![0.7]),
                    (spread(0.5, 3.0), spread(0.1, 0.4)),
                ];
                for (a, u) in &params {
                    let Ok(f) = TestFunction::new(family, dim, a, u) else {
                        continue;
                    };
                    let (lo, hi) = f.range();
                    assert!(lo <= hi, "{family} {a:?} {u:?}");
                    let slack = 1e-12 * lo.abs().max(hi.abs());
                    let points = SamplerKind::Uniform.build(dim, 4096, 1).unwrap();
                    let mut x = vec![0.0; dim];
                    for i in 0..4096 {
                        points.point(i, &mut x);
                        if i < 1 << dim {
                            // The corners, 0 and 1 − ε in each coordinate.
                            for (j, x) in x.iter_mut().enumerate() {
                                *x = if i >> j & 1 == 1 {
                                    ONE_MINUS_EPSILON
                                } else {
                                    0.0
                                };
                            }
                        }
                        let v = f.eval(&x);
                        assert!(
                            !v.is_finite() || (lo - slack <= v && v <= hi + slack),
                            "{family} {a:?} {u:?} at {x:?}: {v} outside [{lo}, {hi}]"
                        );
                    }
                }
            }
        }
    }
}
