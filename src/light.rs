//! Emitters of constant radiance for irradiance integrals: a sky, disks, spheres and quads.
//!
//! Each light answers three questions about the directions seen from a point `p`:
//! the radiance arriving along a direction ([`Light::radiance`]), a direction sampled toward the
//! light with its solid-angle density ([`Light::sample`]), and that density for any direction
//! ([`Light::pdf`]) — everything multiple importance sampling needs. Area lights are sampled
//! uniformly by area (spheres by the cone they subtend) and converted to solid angle with
//! `p_ω = d² / (A |cos θ_light|)`.

use crate::render::{Hit, Ray, Shape};
use crate::warp::{
    Frame, cosine_power_pdf, square_to_cone, square_to_cosine_power, square_to_uniform_sphere,
    uniform_cone_pdf,
};
use glam::DVec3;
use std::f64::consts::PI;
use std::fmt;

/// A light source of constant radiance `radiance` (a cosine-power falloff for the sky).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// `L cosⁿ θ_z` for directions with `z > 0` (θ_z from the world zenith +z), black below.
    Sky {
        /// `L`.
        radiance: f64,
        /// `n ≥ 0`; 0 is a uniform sky.
        power: f64,
    },
    /// A one-sided disk emitting from the face `normal` points to.
    Disk {
        /// Centre.
        center: DVec3,
        /// Unit normal of the emitting face.
        normal: DVec3,
        /// Radius.
        radius: f64,
        /// `L`.
        radiance: f64,
    },
    /// A sphere emitting outward.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius.
        radius: f64,
        /// `L`.
        radiance: f64,
    },
    /// The parallelogram `corner + s·edge1 + t·edge2`, `s, t ∈ [0, 1]`, emitting from both faces.
    Quad {
        /// A corner.
        corner: DVec3,
        /// First edge.
        edge1: DVec3,
        /// Second edge.
        edge2: DVec3,
        /// `L`.
        radiance: f64,
    },
}

/// Why a light is invalid.
#[derive(Clone, Debug, PartialEq)]
pub struct LightError(String);

impl fmt::Display for LightError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LightError {}

/// A direction sampled toward a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the receiver.
    pub direction: DVec3,
    /// Its density w.r.t. solid angle.
    pub pdf: f64,
    /// The radiance arriving along it (0 if it sees the back of a one-sided light).
    pub radiance: f64,
    /// Distance to the light point (infinite for the sky).
    pub distance: f64,
}

impl Light {
    /// Checks the parameters: finite values, `L ≥ 0`, positive radii and areas, unit-izable
    /// normals, sky power ≥ 0. Normalizes the disk normal.
    ///
    /// # Errors
    /// A [`LightError`] saying which parameter is wrong.
    pub fn validated(self) -> Result<Self, LightError> {
        let fail = |s: &str| Err(LightError(s.to_owned()));
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let radiance = match self {
            Light::Sky { radiance, .. }
            | Light::Disk { radiance, .. }
            | Light::Sphere { radiance, .. }
            | Light::Quad { radiance, .. } => radiance,
        };
        if !(radiance.is_finite() && radiance >= 0.0) {
            return fail("--radiance must be a finite number ≥ 0");
        }
        match self {
            Light::Sky { power, .. } if !(power.is_finite() && power >= 0.0) => {
                fail("--power must be a finite number ≥ 0")
            }
            Light::Disk { center, radius, .. } | Light::Sphere { center, radius, .. }
                if !(center.is_finite() && positive(radius)) =>
            {
                fail("a disk or sphere needs a finite --center and --radius > 0")
            }
            Light::Disk {
                center,
                normal,
                radius,
                radiance,
            } => match normal.try_normalize() {
                Some(normal) => Ok(Light::Disk {
                    center,
                    normal,
                    radius,
                    radiance,
                }),
                None => fail("--light-normal must be a non-zero finite vector"),
            },
            Light::Quad {
                corner,
                edge1,
                edge2,
                ..
            } => {
                if !(corner.is_finite() && edge1.is_finite() && edge2.is_finite()) {
                    fail("a quad needs finite --corner, --edge1 and --edge2")
                } else if !positive(edge1.cross(edge2).length()) {
                    fail("--edge1 and --edge2 must span a parallelogram of non-zero area")
                } else {
                    Ok(self)
                }
            }
            _ => Ok(self),
        }
    }

    /// The geometry of an area light, as the renderer's shape (`None` for the sky).
    pub fn shape(&self) -> Option<Shape> {
        match *self {
            Light::Sky { .. } => None,
            Light::Disk {
                center,
                normal,
                radius,
                ..
            } => Some(Shape::Disk {
                center,
                normal,
                radius,
            }),
            Light::Sphere { center, radius, .. } => Some(Shape::Sphere { center, radius }),
            Light::Quad {
                corner,
                edge1,
                edge2,
                ..
            } => Some(Shape::Quad {
                corner,
                edge1,
                edge2,
            }),
        }
    }

    /// The light's radiance `L`.
    fn level(&self) -> f64 {
        match *self {
            Light::Sky { radiance, .. }
            | Light::Disk { radiance, .. }
            | Light::Sphere { radiance, .. }
            | Light::Quad { radiance, .. } => radiance,
        }
    }

    /// Where the ray from `p` along `w` meets the light's surface, seen from its emitting side
    /// (a disk emits toward its normal only).
    fn hit(&self, p: DVec3, w: DVec3) -> Option<Hit> {
        let hit = self
            .shape()?
            .intersect(&Ray { origin: p, dir: w }, f64::INFINITY)?;
        match self {
            Light::Disk { normal, .. } if w.dot(*normal) >= 0.0 => None,
            _ => Some(hit),
        }
    }

    /// The radiance arriving at `p` from direction `w` (unit), and the distance to the light
    /// along it (infinite when missed or for the sky).
    pub fn radiance(&self, p: DVec3, w: DVec3) -> (f64, f64) {
        match *self {
            Light::Sky { radiance, power } if w.z > 0.0 => {
                (radiance * w.z.powf(power), f64::INFINITY)
            }
            Light::Sky { .. } => (0.0, f64::INFINITY),
            _ => self
                .hit(p, w)
                .map_or((0.0, f64::INFINITY), |h| (self.level(), h.t)),
        }
    }

    /// A direction from `p` toward the light, from `u ∈ [0, 1)²`.
    pub fn sample(&self, p: DVec3, u: [f64; 2]) -> LightSample {
        match (*self, self.shape()) {
            (Light::Sky { radiance, power }, _) => {
                let w = square_to_cosine_power(u, power);
                LightSample {
                    direction: w,
                    pdf: cosine_power_pdf(w, power),
                    radiance: radiance * w.z.max(0.0).powf(power),
                    distance: f64::INFINITY,
                }
            }
            (Light::Sphere { center, radius, .. }, _) => {
                let to_center = center - p;
                let dist2 = to_center.length_squared();
                let w = if dist2 <= radius * radius {
                    // Inside: the light fills every direction.
                    square_to_uniform_sphere(u)
                } else {
                    let cos_max = (1.0 - radius * radius / dist2).max(0.0).sqrt();
                    Frame::new(to_center / dist2.sqrt()).to_world(square_to_cone(u, cos_max))
                };
                let (l, t) = self.radiance(p, w);
                LightSample {
                    direction: w,
                    pdf: self.pdf(p, w),
                    radiance: l,
                    distance: t,
                }
            }
            (_, Some(shape)) => {
                // Uniform area sampling converted to solid angle: p_ω = d²/(A |cos θ_light|).
                let (x, normal) = shape.sample_area(u);
                let to = x - p;
                let dist = to.length();
                let w = to / dist;
                let cos_light = w.dot(normal).abs();
                let pdf = if cos_light > 0.0 {
                    dist * dist / (shape.area() * cos_light)
                } else {
                    0.0
                };
                let radiance = if pdf > 0.0 {
                    self.radiance(p, w).0
                } else {
                    0.0
                };
                LightSample {
                    direction: w,
                    pdf,
                    radiance,
                    distance: dist,
                }
            }
            (_, None) => unreachable!("every light but the sky has a shape"),
        }
    }

    /// The solid-angle density with which [`sample`](Self::sample) picks `w` from `p`.
    pub fn pdf(&self, p: DVec3, w: DVec3) -> f64 {
        match (*self, self.shape()) {
            (Light::Sky { power, .. }, _) => cosine_power_pdf(w, power),
            (Light::Sphere { center, radius, .. }, _) => {
                let to_center = center - p;
                let dist2 = to_center.length_squared();
                if dist2 <= radius * radius {
                    return 0.25 / PI;
                }
                let cos_max = (1.0 - radius * radius / dist2).max(0.0).sqrt();
                uniform_cone_pdf(Frame::new(to_center / dist2.sqrt()).to_local(w), cos_max)
            }
            (_, Some(shape)) => match shape.intersect(&Ray { origin: p, dir: w }, f64::INFINITY) {
                Some(h) => h.t * h.t / (shape.area() * w.dot(h.normal).abs()),
                None => 0.0,
            },
            (_, None) => unreachable!("every light but the sky has a shape"),
        }
    }

    /// The exact irradiance `E(p, n) = ∫ L cos θ dω` where a closed form applies:
    ///
    /// * sky, `n = 0`: `πL (1 + n_z)/2` (any normal); sky, `n > 0`, normal `+z`: `2πL/(n + 2)`;
    /// * disk seen on-axis (normal toward the centre, disk facing back): `πL r²/(r² + h²)`;
    /// * sphere fully above the horizon: `πL (r/d)² cos θ`;
    /// * quad: Lambert's polygon formula after clipping the quad to the upper half-space,
    ///   `E = (L/2) |Σᵢ Θᵢ (n · γ̂ᵢ)|`.
    ///
    /// `None` where none of these applies.
    pub fn exact_irradiance(&self, p: DVec3, n: DVec3) -> Option<f64> {
        match *self {
            Light::Sky { radiance, power } => {
                if power == 0.0 {
                    Some(PI * radiance * (1.0 + n.z) / 2.0)
                } else if (n - DVec3::Z).length() < 1e-12 {
                    Some(2.0 * PI * radiance / (power + 2.0))
                } else {
                    None
                }
            }
            Light::Disk {
                center,
                normal,
                radius,
                radiance,
            } => {
                let d = center - p;
                let h = d.length();
                let on_axis = d.cross(n).length() <= 1e-12 * h && d.dot(n) > 0.0;
                (on_axis && normal.dot(n) <= -1.0 + 1e-12)
                    .then(|| PI * radiance * radius * radius / (radius * radius + h * h))
            }
            Light::Sphere {
                center,
                radius,
                radiance,
            } => {
                let d = center - p;
                let dist = d.length();
                let (sin_a, cos_t) = (radius / dist, d.dot(n) / dist);
                (dist > radius && cos_t >= sin_a).then_some(PI * radiance * sin_a * sin_a * cos_t)
            }
            Light::Quad {
                corner,
                edge1,
                edge2,
                radiance,
            } => {
                let polygon = [
                    corner,
                    corner + edge1,
                    corner + edge1 + edge2,
                    corner + edge2,
                ];
                let clipped = clip_to_half_space(&polygon, p, n);
                Some(radiance * lambert(&clipped, p, n))
            }
        }
    }
}

/// The part of a convex polygon with `n · (x − p) ≥ 0` (Sutherland–Hodgman).
fn clip_to_half_space(polygon: &[DVec3], p: DVec3, n: DVec3) -> Vec<DVec3> {
    let side = |x: DVec3| n.dot(x - p);
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        let (sa, sb) = (side(a), side(b));
        if sa >= 0.0 {
            out.push(a);
        }
        if (sa >= 0.0) != (sb >= 0.0) {
            out.push(a + (b - a) * (sa / (sa - sb)));
        }
    }
    out
}

/// Lambert's formula: the irradiance at `p` (normal `n`) from a polygon of unit radiance,
/// `(1/2) |Σᵢ Θᵢ n · normalize(vᵢ × vᵢ₊₁)|` with `vᵢ` the unit vectors to the vertices.
fn lambert(polygon: &[DVec3], p: DVec3, n: DVec3) -> f64 {
    if polygon.len() < 3 {
        return 0.0;
    }
    let dirs: Vec<DVec3> = polygon.iter().map(|&x| (x - p).normalize()).collect();
    let sum: f64 = (0..dirs.len())
        .map(|i| {
            let (a, b) = (dirs[i], dirs[(i + 1) % dirs.len()]);
            let theta = a.dot(b).clamp(-1.0, 1.0).acos();
            let cross = a.cross(b);
            if cross.length() == 0.0 {
                0.0
            } else {
                theta * n.dot(cross.normalize())
            }
        })
        .sum();
    0.5 * sum.abs()
}
