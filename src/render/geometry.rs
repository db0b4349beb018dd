//! Rays, shapes and their intersections, and uniform area sampling of shapes.

use crate::warp::{Frame, square_to_uniform_disk, square_to_uniform_triangle};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A ray `o + t d`, `t ∈ (t_min, t_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

/// Offset of secondary-ray origins along the normal, against self-intersection.
pub const EPSILON: f64 = 1e-7;

/// A shape in world space.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Shape {
    /// A sphere; the normal points outward.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius.
        radius: f64,
    },
    /// The parallelogram `corner + s·edge1 + t·edge2`, `s, t ∈ [0, 1]`; normal `edge1 × edge2`.
    Quad {
        /// A corner.
        corner: DVec3,
        /// First edge.
        edge1: DVec3,
        /// Second edge.
        edge2: DVec3,
    },
    /// A disk; the normal is `normal`.
    Disk {
        /// Centre.
        center: DVec3,
        /// Unit normal.
        normal: DVec3,
        /// Radius.
        radius: f64,
    },
    /// A triangle; normal `(v1 − v0) × (v2 − v0)`.
    Triangle {
        /// Vertices.
        v: [DVec3; 3],
    },
}

/// Where a ray hit a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter.
    pub t: f64,
    /// Geometric unit normal (the shape's own orientation).
    pub normal: DVec3,
}

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower corner.
    pub lo: DVec3,
    /// Upper corner.
    pub hi: DVec3,
}

impl Bounds {
    /// The empty box.
    pub const EMPTY: Bounds = Bounds {
        lo: DVec3::INFINITY,
        hi: DVec3::NEG_INFINITY,
    };

    /// The smallest box holding both.
    pub fn union(self, o: Bounds) -> Bounds {
        Bounds {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// The centre.
    pub fn center(&self) -> DVec3 {
        0.5 * (self.lo + self.hi)
    }

    /// The slab test: whether the ray meets the box within `(0, t_max)`.
    #[inline]
    pub fn hit(&self, origin: DVec3, inv_dir: DVec3, t_max: f64) -> bool {
        let t0 = (self.lo - origin) * inv_dir;
        let t1 = (self.hi - origin) * inv_dir;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element().min(t_max);
        near <= far
    }
}

/// A parallelogram prepared for intersection: its normal `n = e₁ × e₂`, and the dual vectors
/// `w₁ = (e₂ × n)/|n|²`, `w₂ = (n × e₁)/|n|²`, for which `q · w₁` and `q · w₂` are the coordinates
/// of `corner + q` in the `(e₁, e₂)` basis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadFrame {
    corner: DVec3,
    n: DVec3,
    unit_n: DVec3,
    w1: DVec3,
    w2: DVec3,
}

impl QuadFrame {
    /// The frame of `corner + s·edge1 + t·edge2`.
    pub fn new(corner: DVec3, edge1: DVec3, edge2: DVec3) -> Self {
        let n = edge1.cross(edge2);
        let n2 = n.length_squared();
        QuadFrame {
            corner,
            n,
            unit_n: n / n2.sqrt(),
            w1: edge2.cross(n) / n2,
            w2: n.cross(edge1) / n2,
        }
    }

    /// The unit normal.
    pub fn normal(&self) -> DVec3 {
        self.unit_n
    }

    /// The hit with `EPSILON < t < t_max`, if any.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        let t = (self.corner - ray.origin).dot(self.n) / ray.dir.dot(self.n);
        // A parallel ray gives ±∞ or NaN, which fail the comparison.
        if !(t > EPSILON && t < t_max) {
            return None;
        }
        let q = ray.origin + t * ray.dir - self.corner;
        let (a, b) = (q.dot(self.w1), q.dot(self.w2));
        ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)).then_some(Hit {
            t,
            normal: self.unit_n,
        })
    }
}

/// Lanes of a [`QuadPacket`]: one AVX-512 register of doubles, two AVX2 ones.
const LANES: usize = 8;

/// Up to [`LANES`] quads stored lane-wise (`[corner, n, w1, w2]` × `[x, y, z]` × lane), so that
/// one ray meets all of them in a loop the compiler turns into vector code. Unused lanes have a
/// zero normal: their `t` is NaN and never hits.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct QuadPacket([[[f64; LANES]; 3]; 4]);

impl QuadPacket {
    fn new(quads: &[QuadFrame]) -> Self {
        let mut lanes = [[[0.0; LANES]; 3]; 4];
        for (k, q) in quads.iter().enumerate() {
            for (c, v) in [q.corner, q.n, q.w1, q.w2].into_iter().enumerate() {
                for axis in 0..3 {
                    lanes[c][axis][k] = v[axis];
                }
            }
        }
        QuadPacket(lanes)
    }

    /// Lane `k`'s quad.
    #[inline(always)]
    fn quad(&self, k: usize) -> QuadRow {
        let [c, n, w1, w2] = &self.0;
        let at = |v: &[[f64; LANES]; 3]| [v[0][k], v[1][k], v[2][k]];
        [at(c), at(n), at(w1), at(w2)]
    }

    /// The distance to the quad in lane `k` (see [`quad_distance`]).
    #[inline(always)]
    fn distance(&self, k: usize, o: [f64; 3], d: [f64; 3]) -> f64 {
        quad_distance(self.quad(k), o, d)
    }
}

/// One quad's `[corner, n, w1, w2]` (see [`QuadFrame`]), each `[x, y, z]`.
type QuadRow = [[f64; 3]; 4];

/// The distance along `o + t d` to the quad `q` where the ray hits it beyond `EPSILON`, else
/// `∞`. Branch-free, so that loops over quads or over rays vectorize; every caller gets the
/// same bits for the same quad and ray (no fused operations).
#[inline(always)]
fn quad_distance(q: QuadRow, o: [f64; 3], d: [f64; 3]) -> f64 {
    let [c, n, w1, w2] = q;
    let (cx, cy, cz) = (c[0] - o[0], c[1] - o[1], c[2] - o[2]);
    let num = cx * n[0] + cy * n[1] + cz * n[2];
    let den = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    let t = num / den;
    // The hit point relative to the corner: t·d − (c − o).
    let (qx, qy, qz) = (t * d[0] - cx, t * d[1] - cy, t * d[2] - cz);
    let u = qx * w1[0] + qy * w1[1] + qz * w1[2];
    let v = qx * w2[0] + qy * w2[1] + qz * w2[2];
    let inside = (0.0..=1.0).contains(&u) & (0.0..=1.0).contains(&v) & (t > EPSILON);
    if inside { t } else { f64::INFINITY }
}

/// Up to [`LANES`] rays with their ends `t_max`, stored component-wise for the ray-major
/// kernels (unused lanes repeat the first ray).
struct RayBatch {
    o: [[f64; LANES]; 3],
    d: [[f64; LANES]; 3],
    t_max: [f64; LANES],
}

impl RayBatch {
    fn new(rays: &[(Ray, f64)]) -> Self {
        let mut batch = RayBatch {
            o: [[0.0; LANES]; 3],
            d: [[0.0; LANES]; 3],
            t_max: [0.0; LANES],
        };
        for r in 0..LANES {
            let (ray, t_max) = rays.get(r).unwrap_or(&rays[0]);
            for axis in 0..3 {
                batch.o[axis][r] = ray.origin[axis];
                batch.d[axis][r] = ray.dir[axis];
            }
            batch.t_max[r] = *t_max;
        }
        batch
    }
}

/// Quads tested together: [`QuadPacket`]s of eight tested one after the other, without
/// branches (bounding boxes in front of the packets were measured slower for the Cornell box:
/// the box tests mispredict and serialize what the vector units would overlap).
#[derive(Clone, Debug, Default)]
pub struct QuadPacks {
    packets: Vec<QuadPacket>,
    /// The number of quads (the lanes after them are padding).
    len: usize,
    /// The caller's index and the unit normal of each lane (`8 · packet + lane`).
    lanes: Vec<(usize, DVec3)>,
}

impl QuadPacks {
    /// The most quads one set holds (lanes are numbered in the low bits of a `u64` key).
    pub const MAX: usize = 64;

    /// Packs `quads` (at most [`Self::MAX`]), each with the caller's index.
    ///
    /// # Panics
    /// With more than [`Self::MAX`] quads.
    pub fn new(quads: &[(usize, QuadFrame)]) -> Self {
        assert!(
            quads.len() <= Self::MAX,
            "at most {} packed quads",
            Self::MAX
        );
        let pad = (usize::MAX, DVec3::ZERO);
        QuadPacks {
            len: quads.len(),
            packets: quads
                .chunks(LANES)
                .map(|chunk| QuadPacket::new(&chunk.iter().map(|(_, q)| *q).collect::<Vec<_>>()))
                .collect(),
            lanes: quads
                .chunks(LANES)
                .flat_map(|chunk| {
                    chunk
                        .iter()
                        .map(|(i, q)| (*i, q.unit_n))
                        .chain(std::iter::repeat(pad))
                        .take(LANES)
                })
                .collect(),
        }
    }

    /// The nearest hit below `t_max` among the packed quads: `(caller's index, hit)`.
    #[inline]
    pub fn nearest(&self, ray: &Ray, t_max: f64) -> Option<(usize, Hit)> {
        let key = nearest_lane(
            &self.packets,
            ray.origin.to_array(),
            ray.dir.to_array(),
            t_max,
        );
        if key == u64::MAX {
            return None;
        }
        let (index, normal) = self.lanes[(key & LANE_MASK) as usize];
        let t = f64::from_bits(key & !LANE_MASK);
        Some((index, Hit { t, normal }))
    }

    /// Whether any packed quad is hit below `t_max` (a shadow ray's question).
    #[inline]
    pub fn any_hit(&self, ray: &Ray, t_max: f64) -> bool {
        any_lane(
            &self.packets,
            ray.origin.to_array(),
            ray.dir.to_array(),
            t_max,
        )
    }

    /// [`nearest`](Self::nearest) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length), eight rays at a time: the same hits, bit for bit.
    pub fn nearest_many(&self, rays: &[(Ray, f64)], out: &mut [Option<(usize, Hit)>]) {
        for (rays, out) in rays.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let keys = nearest_keys(&self.packets, self.len, &RayBatch::new(rays));
            for (key, out) in keys.into_iter().zip(out) {
                *out = (key != u64::MAX).then(|| {
                    let (index, normal) = self.lanes[(key & LANE_MASK) as usize];
                    let t = f64::from_bits(key & !LANE_MASK);
                    (index, Hit { t, normal })
                });
            }
        }
    }

    /// [`any_hit`](Self::any_hit) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length), eight rays at a time.
    pub fn any_hit_many(&self, rays: &[(Ray, f64)], out: &mut [bool]) {
        for (rays, out) in rays.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let hits = any_hits(&self.packets, self.len, &RayBatch::new(rays));
            out.copy_from_slice(&hits[..out.len()]);
        }
    }
}

/// Lane numbers live in the low bits of the search key.
const LANE_MASK: u64 = (QuadPacks::MAX - 1) as u64;

/// The key `(bits of t with the lane in the low six bits)` of the nearest hit below `t_max`;
/// `u64::MAX` for none.
///
/// Positive doubles order like their bit patterns, so the minimum key names the nearest lane
/// (of two hits within `2^-46` relative of each other, the lower lane), and its high bits are
/// `t` rounded down by less than `2^-46` relative — far below the offset of secondary rays, and
/// cheaper than computing the winner's `t` again after the reduction. One branch-free loop per
/// packet with the arg-min as a vector reduction; compiled for AVX-512 as well and chosen at
/// run time, both versions giving the same bits.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn nearest_lane(packets: &[QuadPacket], o: [f64; 3], d: [f64; 3], t_max: f64) -> u64 {
    let mut best = [u64::MAX; LANES];
    for (g, packet) in packets.iter().enumerate() {
        for (k, key) in best.iter_mut().enumerate() {
            let t = packet.distance(k, o, d);
            let lane_key = t.to_bits() & !LANE_MASK | (g * LANES + k) as u64;
            *key = (*key).min(if t < t_max { lane_key } else { u64::MAX });
        }
    }
    best.into_iter().min().unwrap_or(u64::MAX)
}

/// The ray-major form of [`nearest_lane`]: the eight rays of `batch` in the vector lanes, one
/// quad (of the first `len`) at a time, the same keys bit for bit.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn nearest_keys(packets: &[QuadPacket], len: usize, batch: &RayBatch) -> [u64; LANES] {
    let mut best = [u64::MAX; LANES];
    let (o, d, t_max) = (&batch.o, &batch.d, &batch.t_max);
    for lane in 0..len {
        let quad = packets[lane / LANES].quad(lane % LANES);
        for r in 0..LANES {
            let t = quad_distance(
                quad,
                [o[0][r], o[1][r], o[2][r]],
                [d[0][r], d[1][r], d[2][r]],
            );
            let lane_key = t.to_bits() & !LANE_MASK | lane as u64;
            best[r] = best[r].min(if t < t_max[r] { lane_key } else { u64::MAX });
        }
    }
    best
}

/// The ray-major form of [`any_lane`] for the eight rays of `batch` (stopping once all are
/// blocked).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn any_hits(packets: &[QuadPacket], len: usize, batch: &RayBatch) -> [bool; LANES] {
    let mut hit = [false; LANES];
    let (o, d, t_max) = (&batch.o, &batch.d, &batch.t_max);
    for lane in 0..len {
        let quad = packets[lane / LANES].quad(lane % LANES);
        for r in 0..LANES {
            let t = quad_distance(
                quad,
                [o[0][r], o[1][r], o[2][r]],
                [d[0][r], d[1][r], d[2][r]],
            );
            hit[r] |= t < t_max[r];
        }
        if hit == [true; LANES] {
            break;
        }
    }
    hit
}

/// Whether the ray hits a packed quad below `t_max` (stopping after the first packet with a
/// hit).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn any_lane(packets: &[QuadPacket], o: [f64; 3], d: [f64; 3], t_max: f64) -> bool {
    packets
        .iter()
        .any(|packet| (0..LANES).fold(false, |hit, k| hit | (packet.distance(k, o, d) < t_max)))
}

impl Shape {
    /// The nearest hit with `EPSILON < t < t_max`.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        let (o, d) = (ray.origin, ray.dir);
        let valid = |t: f64| t > EPSILON && t < t_max;
        match *self {
            Shape::Sphere { center, radius } => {
                let oc = o - center;
                let b = oc.dot(d);
                let disc = b * b - (oc.length_squared() - radius * radius);
                if disc < 0.0 {
                    return None;
                }
                let s = disc.sqrt();
                let t = [-b - s, -b + s].into_iter().find(|&t| valid(t))?;
                Some(Hit {
                    t,
                    normal: (o + t * d - center) / radius,
                })
            }
            Shape::Quad {
                corner,
                edge1,
                edge2,
            } => QuadFrame::new(corner, edge1, edge2).intersect(ray, t_max),
            Shape::Disk {
                center,
                normal,
                radius,
            } => {
                let denom = d.dot(normal);
                if denom == 0.0 {
                    return None;
                }
                let t = (center - o).dot(normal) / denom;
                (valid(t) && (o + t * d - center).length_squared() <= radius * radius)
                    .then_some(Hit { t, normal })
            }
            Shape::Triangle { v } => {
                // Möller–Trumbore.
                let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
                let p = d.cross(e2);
                let det = e1.dot(p);
                if det == 0.0 {
                    return None;
                }
                let inv = 1.0 / det;
                let s = o - v[0];
                let a = s.dot(p) * inv;
                if !(0.0..=1.0).contains(&a) {
                    return None;
                }
                let q = s.cross(e1);
                let b = d.dot(q) * inv;
                if b < 0.0 || a + b > 1.0 {
                    return None;
                }
                let t = e2.dot(q) * inv;
                valid(t).then(|| Hit {
                    t,
                    normal: e1.cross(e2).normalize(),
                })
            }
        }
    }

    /// The bounding box.
    pub fn bounds(&self) -> Bounds {
        match *self {
            Shape::Sphere { center, radius } => Bounds {
                lo: center - radius,
                hi: center + radius,
            },
            Shape::Quad {
                corner,
                edge1,
                edge2,
            } => {
                let pts = [
                    corner,
                    corner + edge1,
                    corner + edge2,
                    corner + edge1 + edge2,
                ];
                pts.iter()
                    .fold(Bounds::EMPTY, |b, &p| b.union(Bounds { lo: p, hi: p }))
            }
            Shape::Disk {
                center,
                normal,
                radius,
            } => {
                // Extent along axis k: r √(1 − n_k²).
                let e = radius * (DVec3::ONE - normal * normal).max(DVec3::ZERO).powf(0.5);
                Bounds {
                    lo: center - e,
                    hi: center + e,
                }
            }
            Shape::Triangle { v } => v
                .iter()
                .fold(Bounds::EMPTY, |b, &p| b.union(Bounds { lo: p, hi: p })),
        }
    }

    /// The surface area.
    pub fn area(&self) -> f64 {
        match *self {
            Shape::Sphere { radius, .. } => 4.0 * PI * radius * radius,
            Shape::Quad { edge1, edge2, .. } => edge1.cross(edge2).length(),
            Shape::Disk { radius, .. } => PI * radius * radius,
            Shape::Triangle { v } => 0.5 * (v[1] - v[0]).cross(v[2] - v[0]).length(),
        }
    }

    /// A uniformly distributed point on the surface (density `1/area`).
    pub fn sample_point(&self, u: [f64; 2]) -> DVec3 {
        match *self {
            Shape::Sphere { center, radius } => {
                center + radius * crate::warp::square_to_uniform_sphere(u)
            }
            Shape::Quad {
                corner,
                edge1,
                edge2,
            } => corner + u[0] * edge1 + u[1] * edge2,
            Shape::Disk {
                center,
                normal,
                radius,
            } => {
                let d = square_to_uniform_disk(u);
                let f = Frame::new(normal);
                center + radius * (d.x * f.s + d.y * f.t)
            }
            Shape::Triangle { v } => {
                let b = square_to_uniform_triangle(u);
                b[0] * v[0] + b[1] * v[1] + (1.0 - b[0] - b[1]) * v[2]
            }
        }
    }

    /// The unit normal of a flat shape (quad, disk, triangle); `None` for a sphere.
    pub fn flat_normal(&self) -> Option<DVec3> {
        match *self {
            Shape::Sphere { .. } => None,
            Shape::Quad { edge1, edge2, .. } => Some(edge1.cross(edge2).normalize()),
            Shape::Disk { normal, .. } => Some(normal),
            Shape::Triangle { v } => Some((v[1] - v[0]).cross(v[2] - v[0]).normalize()),
        }
    }

    /// A uniformly distributed point on the surface and its normal (density `1/area`).
    pub fn sample_area(&self, u: [f64; 2]) -> (DVec3, DVec3) {
        let p = self.sample_point(u);
        let normal = match *self {
            Shape::Sphere { center, radius } => (p - center) / radius,
            _ => self
                .flat_normal()
                .expect("every shape but the sphere is flat"),
        };
        (p, normal)
    }

    /// Whether the shape's parameters describe a real surface (positive size, finite values).
    pub fn is_valid(&self) -> bool {
        self.area() > 0.0
            && self.area().is_finite()
            && match *self {
                Shape::Disk { normal, .. } => (normal.length() - 1.0).abs() < 1e-9,
                _ => true,
            }
    }
}
