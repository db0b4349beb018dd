//! Shapes that emit.

use super::{LightError, LightSample, check_radiance};
use crate::geometry::{Ray, Shape};
use crate::warp::{Frame, square_to_cone, uniform_cone_pdf};
use glam::DVec3;

/// A shape emitting constant radiance `L` from the face its normal points to, or from both.
///
/// # Sampling
/// Flat shapes (quads, disks, triangles) by area, `p_A = 1/A`, converted to solid angle:
///
/// ```text
/// p_ω(w) = d² / (A |n · w|),   d = distance to the sampled point.
/// ```
///
/// Spheres seen from outside uniformly within the cone of half-angle `θ_max` they subtend,
/// `sin θ_max = r/d_c`, `p_ω = 1/(2π(1 − cos θ_max))`; from inside by area like the flat shapes
/// (pbrt-v4's `Sphere::Sample`).
///
/// # Example
/// ```
/// use glam::DVec3;
/// use mcint::geometry::Shape;
/// use mcint::light::AreaLight;
///
/// let bulb = AreaLight::new(Shape::Sphere { center: 3.0 * DVec3::Z, radius: 1.0 }, DVec3::ONE, false)?;
/// let s = bulb.sample(DVec3::ZERO, [0.5, 0.5]).unwrap();
/// // The cone of a unit sphere at distance 3: cos θ_max = √8/3.
/// let cone = 1.0 / (2.0 * std::f64::consts::PI * (1.0 - 8f64.sqrt() / 3.0));
/// assert!((s.pdf - cone).abs() < 1e-9 * cone);
/// assert_eq!(s.radiance, DVec3::ONE);
/// # Ok::<(), mcint::light::LightError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaLight {
    shape: Shape,
    radiance: DVec3,
    two_sided: bool,
    /// The shape's area, computed once.
    area: f64,
    /// A flat shape's unit normal, computed once; `None` for a sphere.
    normal: Option<DVec3>,
}

impl AreaLight {
    /// `shape` emitting `radiance`, from both faces if `two_sided`.
    ///
    /// # Errors
    /// A degenerate shape ([`Shape::validated`]) or a negative or non-finite radiance.
    pub fn new(shape: Shape, radiance: DVec3, two_sided: bool) -> Result<Self, LightError> {
        let shape = shape.validated()?;
        Ok(AreaLight {
            radiance: check_radiance(radiance)?,
            two_sided,
            area: shape.area(),
            normal: shape.flat_normal(),
            shape,
        })
    }

    /// The emitting shape.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The emitted radiance `L`.
    pub fn level(&self) -> DVec3 {
        self.radiance
    }

    /// Whether both faces emit.
    pub fn two_sided(&self) -> bool {
        self.two_sided
    }

    /// The radiance leaving a point of geometric normal `n` toward `w`: `L` on the emitting
    /// side, zero behind a one-sided light.
    #[inline]
    pub fn emitted(&self, n: DVec3, w: DVec3) -> DVec3 {
        if self.two_sided || n.dot(w) > 0.0 {
            self.radiance
        } else {
            DVec3::ZERO
        }
    }

    /// What `p` sees along the unit direction `w`, ignoring occluders: the radiance and the
    /// distance to the light (zero and infinite where the ray misses it).
    pub fn radiance(&self, p: DVec3, w: DVec3) -> (DVec3, f64) {
        match self
            .shape
            .intersect(&Ray { origin: p, dir: w }, f64::INFINITY)
        {
            Some(h) => (self.emitted(h.normal, -w), h.t),
            None => (DVec3::ZERO, f64::INFINITY),
        }
    }

    /// A direction from `p` toward the light from `u ∈ [0, 1)²` (see the type's docs); `None`
    /// where the sampled point is seen exactly edge-on or coincides with `p`.
    #[inline]
    pub fn sample(&self, p: DVec3, u: [f64; 2]) -> Option<LightSample> {
        let (point, normal) = match self.normal {
            Some(normal) => (self.shape.sample_point(u), normal),
            None => match self.cone(p) {
                Some(cone) => return Some(self.sample_cone(p, cone, u)),
                None => self.shape.sample_area(u),
            },
        };
        let to = point - p;
        let distance = to.length();
        let direction = to * (1.0 / distance);
        let cos_light = normal.dot(-direction).abs();
        if cos_light <= 0.0 || distance <= 0.0 {
            return None;
        }
        Some(LightSample {
            direction,
            pdf: distance * distance / (self.area * cos_light),
            radiance: self.emitted(normal, -direction),
            distance,
        })
    }

    /// [`sample`](Self::sample) for a sphere seen from outside: uniform within its cone
    /// `(axis, cos θ_max)`.
    fn sample_cone(&self, p: DVec3, (axis, cos_max): (DVec3, f64), u: [f64; 2]) -> LightSample {
        let direction = Frame::new(axis).to_world(square_to_cone(u, cos_max));
        let (radiance, distance) = self.radiance(p, direction);
        LightSample {
            direction,
            pdf: uniform_cone_pdf(Frame::new(axis).to_local(direction), cos_max),
            radiance,
            distance,
        }
    }

    /// The cone a sphere subtends from `p` outside it: its axis and `cos θ_max`; `None` inside.
    #[inline]
    fn cone(&self, p: DVec3) -> Option<(DVec3, f64)> {
        let Shape::Sphere { center, radius } = self.shape else {
            return None;
        };
        let to_center = center - p;
        let dist2 = to_center.length_squared();
        (dist2 > radius * radius).then(|| {
            let cos_max = (1.0 - radius * radius / dist2).max(0.0).sqrt();
            (to_center / dist2.sqrt(), cos_max)
        })
    }

    /// The solid-angle density with which [`sample`](Self::sample) picks `w` from `p` (zero for
    /// directions that miss the light).
    pub fn pdf(&self, p: DVec3, w: DVec3) -> f64 {
        if let Some((axis, cos_max)) = self.cone(p) {
            return uniform_cone_pdf(Frame::new(axis).to_local(w), cos_max);
        }
        match self
            .shape
            .intersect(&Ray { origin: p, dir: w }, f64::INFINITY)
        {
            Some(h) => self.pdf_hit(p, w, h.t, h.normal),
            None => 0.0,
        }
    }

    /// [`pdf`](Self::pdf) where the ray from `p` along `w` is known to reach the light at
    /// distance `t` on a point of normal `n` (no intersection needed).
    #[inline]
    pub fn pdf_hit(&self, p: DVec3, w: DVec3, t: f64, n: DVec3) -> f64 {
        if self.normal.is_none()
            && let Some((axis, cos_max)) = self.cone(p)
        {
            return uniform_cone_pdf(Frame::new(axis).to_local(w), cos_max);
        }
        t * t / (self.area * n.dot(w).abs())
    }
}
