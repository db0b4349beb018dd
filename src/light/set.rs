//! The lights of a scene, chosen among uniformly.

use super::{Light, LightSample};
use glam::DVec3;

/// Lights sampled by first choosing one uniformly, `P(k) = 1/m` for `m` lights, then sampling
/// it: the density of a direction is `p_ω = P(k) p_k(ω)` for the light it reaches.
///
/// # Example
/// ```
/// use glam::DVec3;
/// use mcint::light::{Light, LightSet};
///
/// let lights = LightSet::new(vec![
///     Light::sky(DVec3::ONE, 0.0)?,
///     Light::disk(DVec3::Z, -DVec3::Z, 0.5, DVec3::ONE)?,
/// ]);
/// assert_eq!(lights.choice_pdf(), 0.5);
/// let (k, s) = lights.sample(DVec3::ZERO, 0.7, [0.5, 0.5]).unwrap();
/// assert_eq!(k, 1);
/// assert_eq!(s.pdf, 0.5 * lights.get(1).pdf(DVec3::ZERO, s.direction));
/// # Ok::<(), mcint::light::LightError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSet {
    lights: Vec<Light>,
    choice_pdf: f64,
}

impl LightSet {
    /// The set of `lights`, in their order.
    pub fn new(lights: Vec<Light>) -> Self {
        let choice_pdf = if lights.is_empty() {
            0.0
        } else {
            1.0 / lights.len() as f64
        };
        LightSet { lights, choice_pdf }
    }

    /// The number of lights.
    pub fn len(&self) -> usize {
        self.lights.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// Light `k`.
    pub fn get(&self, k: usize) -> &Light {
        &self.lights[k]
    }

    /// Every light, in order.
    pub fn iter(&self) -> impl Iterator<Item = &Light> {
        self.lights.iter()
    }

    /// The probability `1/m` of choosing any one light.
    #[inline]
    pub fn choice_pdf(&self) -> f64 {
        self.choice_pdf
    }

    /// Light `⌊choice · m⌋` (`choice ∈ [0, 1)`), then a direction toward it from `u`; the
    /// density includes the choice. `None` without lights or where the light's sample is.
    #[inline]
    pub fn sample(&self, p: DVec3, choice: f64, u: [f64; 2]) -> Option<(usize, LightSample)> {
        let m = self.lights.len();
        if m == 0 {
            return None;
        }
        let k = ((choice * m as f64) as usize).min(m - 1);
        let mut s = self.lights[k].sample(p, u)?;
        s.pdf *= self.choice_pdf;
        Some((k, s))
    }
}
