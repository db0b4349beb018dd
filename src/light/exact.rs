//! Closed-form irradiance `E(p, n) = ∫ L cos θ dω` of single lights without occluders.

use super::{AreaLight, Environment, Light};
use crate::geometry::Shape;
use glam::DVec3;
use std::f64::consts::PI;

/// See [`Light::exact_irradiance`].
pub(super) fn irradiance(light: &Light, p: DVec3, n: DVec3) -> Option<DVec3> {
    match light {
        Light::Environment(Environment::Uniform { radiance }) => Some(PI * *radiance),
        Light::Environment(Environment::Sky { radiance, power }) => {
            if *power == 0.0 {
                Some(PI * *radiance * (1.0 + n.z) / 2.0)
            } else if (n - DVec3::Z).length() < 1e-12 {
                Some(2.0 * PI * *radiance / (power + 2.0))
            } else {
                None
            }
        }
        Light::Area(a) => area(a, p, n).map(|factor| factor * a.level()),
    }
}

/// `E/L` for an area light, where a closed form applies.
fn area(light: &AreaLight, p: DVec3, n: DVec3) -> Option<f64> {
    // A one-sided flat light seen from behind its emitting face sends nothing.
    let faces =
        |normal: DVec3, on_plane: DVec3| light.two_sided() || normal.dot(p - on_plane) > 0.0;
    match *light.shape() {
        Shape::Disk {
            center,
            normal,
            radius,
        } => {
            let d = center - p;
            let h = d.length();
            let on_axis = d.cross(n).length() <= 1e-12 * h && d.dot(n) > 0.0;
            let facing = normal.dot(n).abs() >= 1.0 - 1e-12;
            if !faces(normal, center) {
                return on_axis.then_some(0.0);
            }
            (on_axis && facing).then(|| PI * radius * radius / (radius * radius + h * h))
        }
        Shape::Sphere { center, radius } => {
            let d = center - p;
            let dist = d.length();
            let (sin_a, cos_t) = (radius / dist, d.dot(n) / dist);
            (dist > radius && cos_t >= sin_a).then_some(PI * sin_a * sin_a * cos_t)
        }
        Shape::Quad {
            corner,
            edge1,
            edge2,
        } => {
            let polygon = [
                corner,
                corner + edge1,
                corner + edge1 + edge2,
                corner + edge2,
            ];
            polygon_factor(&polygon, edge1.cross(edge2), faces, p, n)
        }
        Shape::Triangle { v } => polygon_factor(&v, (v[1] - v[0]).cross(v[2] - v[0]), faces, p, n),
    }
}

/// `E/L` of a convex polygon of normal `normal` (any length): Lambert's formula after clipping to
/// the receiver's upper half-space, or 0 from behind a one-sided polygon and from its plane.
fn polygon_factor(
    polygon: &[DVec3],
    normal: DVec3,
    faces: impl Fn(DVec3, DVec3) -> bool,
    p: DVec3,
    n: DVec3,
) -> Option<f64> {
    // From behind a one-sided polygon, or from its own plane (seen edge-on), nothing arrives.
    let scale = polygon
        .iter()
        .fold(p.abs().max_element(), |m, v| m.max(v.abs().max_element()));
    let edge_on = normal.normalize().dot(p - polygon[0]).abs() <= 1e-12 * scale;
    if edge_on || !faces(normal, polygon[0]) {
        return Some(0.0);
    }
    Some(lambert(&clip_to_half_space(polygon, p, n), p, n))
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
