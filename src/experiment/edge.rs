//! The edge scene: an emissive triangle and an emissive disk of unit radiance on black, seen
//! head-on, so that every pixel's exact value is the fraction of its area the shapes cover.
//!
//! Pixel `(i, j)` covers `[i, i+1) × [j, j+1)` in image coordinates (x right, y down). Its box-
//! filtered value is `∫_pixel L(x) dx = |pixel ∩ (triangle ∪ disk)|`, computed exactly: the
//! triangle by clipping it to the pixel (Sutherland–Hodgman) and the shoelace formula, the disk
//! from the antiderivative of its chord length. The shapes are disjoint.
//!
//! The radiance is discontinuous along the shapes' edges, the case where stratified and QMC
//! pixel sampling gain `n^-3/4` over iid's `n^-1/2`.

use crate::estimate::{BadSample, PointEstimator};
use crate::render::Image;
use glam::{DVec2, DVec3};

/// The scene: a triangle and a disk in image coordinates, and the image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeScene {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// The triangle's vertices.
    pub triangle: [DVec2; 3],
    /// The disk's centre.
    pub center: DVec2,
    /// The disk's radius.
    pub radius: f64,
}

impl Default for EdgeScene {
    /// The 64 × 64 scene: a triangle in the upper left, a disk in the lower right.
    fn default() -> Self {
        EdgeScene {
            width: 64,
            height: 64,
            triangle: [
                DVec2::new(4.3, 4.1),
                DVec2::new(36.2, 6.4),
                DVec2::new(6.1, 34.7),
            ],
            center: DVec2::new(45.6, 45.3),
            radius: 13.7,
        }
    }
}

impl EdgeScene {
    /// The radiance at image point `x`: 1 inside a shape, 0 outside.
    #[inline]
    pub fn radiance(&self, x: DVec2) -> f64 {
        let in_disk = (x - self.center).length_squared() <= self.radius * self.radius;
        if in_disk || in_triangle(x, &self.triangle) {
            1.0
        } else {
            0.0
        }
    }

    /// The exact value (covered fraction) of pixel `(i, j)`.
    pub fn coverage(&self, i: u32, j: u32) -> f64 {
        let (x0, y0) = (f64::from(i), f64::from(j));
        let square = [x0, x0 + 1.0, y0, y0 + 1.0];
        polygon_area(&clip_to_box(&self.triangle, square))
            + disk_box_area(self.center, self.radius, square)
    }

    /// The exact image: every pixel's coverage, in every channel.
    pub fn exact_image(&self) -> Image {
        let mut image = Image::new(self.width, self.height);
        for j in 0..self.height {
            for i in 0..self.width {
                image.pixels[(j * self.width + i) as usize] = DVec3::splat(self.coverage(i, j));
            }
        }
        image
    }

    /// A pixel whose value is a point estimator over `u ∈ [0, 1)²`.
    pub fn pixel(&self, i: u32, j: u32) -> EdgePixel {
        EdgePixel {
            scene: *self,
            origin: DVec2::new(f64::from(i), f64::from(j)),
        }
    }
}

/// One pixel of an [`EdgeScene`]: `g(u) = L(pixel origin + u)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgePixel {
    scene: EdgeScene,
    origin: DVec2,
}

impl EdgePixel {
    /// The exact value.
    pub fn exact(&self) -> f64 {
        self.scene
            .coverage(self.origin.x as u32, self.origin.y as u32)
    }
}

impl PointEstimator for EdgePixel {
    fn dim(&self) -> usize {
        2
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        0
    }

    #[inline]
    fn eval(&self, u: &[f64], _: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        out[0] = self.scene.radiance(self.origin + DVec2::new(u[0], u[1]));
        Ok(())
    }
}

/// Whether `x` lies in the triangle (either orientation).
fn in_triangle(x: DVec2, t: &[DVec2; 3]) -> bool {
    let edge = |a: DVec2, b: DVec2| (b - a).perp_dot(x - a);
    let (d0, d1, d2) = (edge(t[0], t[1]), edge(t[1], t[2]), edge(t[2], t[0]));
    (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
}

/// A convex polygon clipped to the box `[x0, x1] × [y0, y1]`.
fn clip_to_box(polygon: &[DVec2], [x0, x1, y0, y1]: [f64; 4]) -> Vec<DVec2> {
    // Each half-plane as (axis, bound, keep below?).
    let planes = [(0, x0, false), (0, x1, true), (1, y0, false), (1, y1, true)];
    let mut poly = polygon.to_vec();
    for (axis, bound, below) in planes {
        let side = |p: DVec2| {
            let v = if axis == 0 { p.x } else { p.y };
            if below { bound - v } else { v - bound }
        };
        let mut out = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            let (sa, sb) = (side(a), side(b));
            if sa >= 0.0 {
                out.push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                out.push(a + (b - a) * (sa / (sa - sb)));
            }
        }
        poly = out;
        if poly.is_empty() {
            break;
        }
    }
    poly
}

/// The shoelace area of a simple polygon.
fn polygon_area(p: &[DVec2]) -> f64 {
    if p.len() < 3 {
        return 0.0;
    }
    0.5 * (0..p.len())
        .map(|k| p[k].perp_dot(p[(k + 1) % p.len()]))
        .sum::<f64>()
        .abs()
}

/// The exact area of the disk `|x − c| ≤ r` inside the box `[x0, x1] × [y0, y1]`.
///
/// Over each interval of `x` between breakpoints the covered height is
/// `min(y1, c_y + h) − max(y0, c_y − h)` with `h(x) = √(r² − (x − c_x)²)`, and
/// `∫ h dx = ½ [(x − c_x) h + r² asin((x − c_x)/r)]`.
fn disk_box_area(c: DVec2, r: f64, [x0, x1, y0, y1]: [f64; 4]) -> f64 {
    let (a, b) = (x0.max(c.x - r), x1.min(c.x + r));
    if a >= b {
        return 0.0;
    }
    // (r − |dx|)(r + |dx|) and atan2 instead of r² − dx² and asin: both stay accurate at the
    // disk's left and right ends, where asin's slope is infinite.
    let h = |x: f64| {
        let dx = (x - c.x).abs();
        ((r - dx).max(0.0) * (r + dx)).sqrt()
    };
    let antiderivative = |x: f64| 0.5 * ((x - c.x) * h(x) + r * r * (x - c.x).atan2(h(x)));
    // Where c_y ± h(x) crosses y0 or y1.
    let mut breaks = vec![a, b];
    for y in [y0, y1] {
        let dy = y - c.y;
        if dy.abs() < r {
            let w = (r * r - dy * dy).sqrt();
            breaks.extend([c.x - w, c.x + w].into_iter().filter(|&x| x > a && x < b));
        }
    }
    breaks.sort_by(f64::total_cmp);
    breaks
        .windows(2)
        .map(|w| {
            let (p, q) = (w[0], w[1]);
            let mid = 0.5 * (p + q);
            let hm = h(mid);
            if (c.y + hm).min(y1) <= (c.y - hm).max(y0) {
                return 0.0;
            }
            let dx = q - p;
            let dg = antiderivative(q) - antiderivative(p);
            // ∫ top − ∫ bottom, each either a constant bound or c_y ± h.
            let top = if c.y + hm <= y1 {
                c.y * dx + dg
            } else {
                y1 * dx
            };
            let bottom = if c.y - hm >= y0 {
                c.y * dx - dg
            } else {
                y0 * dx
            };
            top - bottom
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverages_add_up_to_the_shapes_areas() {
        let s = EdgeScene::default();
        let total: f64 = (0..s.width)
            .flat_map(|i| (0..s.height).map(move |j| (i, j)))
            .map(|(i, j)| s.coverage(i, j))
            .sum();
        let t = &s.triangle;
        let triangle = 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs();
        let disk = std::f64::consts::PI * s.radius * s.radius;
        assert!(
            (total - triangle - disk).abs() < 1e-9,
            "{total} vs {}",
            triangle + disk
        );
    }

    #[test]
    fn a_box_inside_the_disk_is_fully_covered() {
        let c = DVec2::new(0.5, 0.5);
        assert!((disk_box_area(c, 10.0, [0.0, 1.0, 0.0, 1.0]) - 1.0).abs() < 1e-12);
        // A quarter of the unit disk.
        let q = disk_box_area(DVec2::ZERO, 1.0, [0.0, 2.0, 0.0, 2.0]);
        assert!((q - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }
}
