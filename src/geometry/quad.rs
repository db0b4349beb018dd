//! Quads prepared for intersection, and batches of rays tested against many quads at once in
//! vector lanes: the renderer's hot loop for the box-shaped scenes of architecture.

use super::ray::{Hit, Ray};
use glam::DVec3;

/// A parallelogram prepared for intersection: its normal `n = e₁ × e₂`, and the dual vectors
/// `w₁ = (e₂ × n)/|n|²`, `w₂ = (n × e₁)/|n|²`, for which `q · w₁` and `q · w₂` are the coordinates
/// of `corner + q` in the `(e₁, e₂)` basis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct QuadFrame {
    corner: DVec3,
    n: DVec3,
    unit_n: DVec3,
    w1: DVec3,
    w2: DVec3,
}

impl QuadFrame {
    /// The frame of `corner + s·edge1 + t·edge2`.
    pub(crate) fn new(corner: DVec3, edge1: DVec3, edge2: DVec3) -> Self {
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

    /// The hit with `0 < t < t_max`, if any: the test of [`QuadPacks`] for one ray.
    #[inline(always)]
    pub(crate) fn intersect(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        let t = quad_distance(&self.row(), ray.origin.to_array(), ray.dir.to_array());
        (t < t_max).then_some(Hit {
            t,
            normal: self.unit_n,
        })
    }

    /// `[corner, n, w1, w2]` as arrays.
    #[inline(always)]
    fn row(&self) -> QuadRow {
        [self.corner, self.n, self.w1, self.w2].map(|v| v.to_array())
    }
}

/// Rays per batch: one AVX-512 register of doubles, two AVX2 ones.
const LANES: usize = 8;

/// A quad in general position: `[corner, n, w1, w2]` (see [`QuadFrame`]), each `[x, y, z]`.
type QuadRow = [[f64; 3]; 4];

/// A quad whose normal lies along coordinate axis `a` (walls, floors and ceilings, the tops of
/// boxes: most quads of architectural scenes). Its plane is `x_a = corner_a`, so the distance
/// is `(corner_a − o_a) · (1/d_a)` with the ray's reciprocal direction, computed once per ray:
/// no division per quad. The axis is not stored: [`QuadPacks`] keeps one list per axis, so that
/// the kernels index the ray components by constants.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AxisQuad {
    /// The corner's coordinates `[corner_a, corner_b, corner_c]`, `b = a + 1`, `c = a + 2`
    /// (mod 3).
    corner: [f64; 3],
    /// The dual vectors' in-plane components `[w1_b, w1_c, w2_b, w2_c]`.
    w: [f64; 4],
}

impl AxisQuad {
    /// The axis of `q`'s normal and its axis-aligned form, if the normal has two zero
    /// components.
    fn new(q: &QuadFrame) -> Option<(usize, Self)> {
        let n = q.n.to_array();
        let a = (0..3).find(|&k| n[k] != 0.0 && n[(k + 1) % 3] == 0.0 && n[(k + 2) % 3] == 0.0)?;
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let quad = AxisQuad {
            corner: [q.corner[a], q.corner[b], q.corner[c]],
            w: [q.w1[b], q.w1[c], q.w2[b], q.w2[c]],
        };
        Some((a, quad))
    }
}

/// Where the ray hits in `(t, u, v)`, as `t` if `0 < t` and `(u, v) ∈ [0, 1]²`, else `∞`.
#[inline(always)]
fn accept(t: f64, u: f64, v: f64) -> f64 {
    let inside = (0.0..=1.0).contains(&u) & (0.0..=1.0).contains(&v) & (t > 0.0);
    if inside { t } else { f64::INFINITY }
}

/// The distance along `o + t d` to the quad `q` where the ray hits it at `t > 0`, else
/// `∞` (a parallel ray gives a NaN or infinite `t`, which is refused). Branch-free, so that the
/// loop over a batch of rays vectorizes.
#[inline(always)]
fn quad_distance(q: &QuadRow, o: [f64; 3], d: [f64; 3]) -> f64 {
    let [c, n, w1, w2] = q;
    let (cx, cy, cz) = (c[0] - o[0], c[1] - o[1], c[2] - o[2]);
    let num = cx * n[0] + cy * n[1] + cz * n[2];
    let den = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    let t = num / den;
    // The hit point relative to the corner: t·d − (c − o).
    let (qx, qy, qz) = (t * d[0] - cx, t * d[1] - cy, t * d[2] - cz);
    let u = qx * w1[0] + qy * w1[1] + qz * w1[2];
    let v = qx * w2[0] + qy * w2[1] + qz * w2[2];
    accept(t, u, v)
}

/// [`quad_distance`] for an [`AxisQuad`] with normal along axis `A`, for each ray of `batch`.
#[inline(always)]
fn axis_quad_distances<const A: usize>(q: &AxisQuad, batch: &RayBatch) -> [f64; LANES] {
    let (b, c) = ((A + 1) % 3, (A + 2) % 3);
    let [ca, cb, cc] = q.corner;
    let mut out = [0.0; LANES];
    for (r, out) in out.iter_mut().enumerate() {
        let (o, d) = (&batch.o, &batch.d);
        let t = (ca - o[A][r]) * batch.inv_d[A][r];
        let (qb, qc) = (t * d[b][r] - (cb - o[b][r]), t * d[c][r] - (cc - o[c][r]));
        let u = qb * q.w[0] + qc * q.w[1];
        let v = qb * q.w[2] + qc * q.w[3];
        *out = accept(t, u, v);
    }
    out
}

/// [`quad_distance`] for each ray of `batch`.
#[inline(always)]
fn quad_distances(q: &QuadRow, batch: &RayBatch) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for (r, out) in out.iter_mut().enumerate() {
        let [o, d] = batch.ray(r);
        *out = quad_distance(q, o, d);
    }
    out
}

/// Up to [`LANES`] rays with their ends `t_max`, stored component-wise so that one quad meets
/// all of them in vector lanes (unused lanes repeat the first ray).
struct RayBatch {
    o: [[f64; LANES]; 3],
    d: [[f64; LANES]; 3],
    inv_d: [[f64; LANES]; 3],
    t_max: [f64; LANES],
}

impl RayBatch {
    fn new(rays: &[(Ray, f64)]) -> Self {
        let mut batch = RayBatch {
            o: [[0.0; LANES]; 3],
            d: [[0.0; LANES]; 3],
            inv_d: [[0.0; LANES]; 3],
            t_max: [0.0; LANES],
        };
        for r in 0..LANES {
            let (ray, t_max) = rays.get(r).unwrap_or(&rays[0]);
            let (o, d) = (ray.origin.to_array(), ray.dir.to_array());
            for axis in 0..3 {
                batch.o[axis][r] = o[axis];
                batch.d[axis][r] = d[axis];
                batch.inv_d[axis][r] = 1.0 / d[axis];
            }
            batch.t_max[r] = *t_max;
        }
        batch
    }

    /// Ray `r`'s origin and direction.
    #[inline(always)]
    fn ray(&self, r: usize) -> [[f64; 3]; 2] {
        let at = |v: &[[f64; LANES]; 3]| [v[0][r], v[1][r], v[2][r]];
        [at(&self.o), at(&self.d)]
    }
}

/// Quads tested together, rays in the vector lanes: each batch of eight rays meets every quad
/// in turn, branch-free (bounding boxes in front of groups of quads were measured slower for
/// the Cornell box: the box tests mispredict and serialize what the vector units overlap).
/// Axis-aligned quads take the division-free [`AxisQuad`] test.
#[derive(Clone, Debug, Default)]
pub(crate) struct QuadPacks {
    /// The axis-aligned quads, by the axis of their normal.
    axis: [Vec<AxisQuad>; 3],
    general: Vec<QuadRow>,
    /// The caller's index and the unit normal of each quad, numbered as the kernels number
    /// them: along x, y, z, then general.
    quads: Vec<(usize, DVec3)>,
}

impl QuadPacks {
    /// The most quads one set holds (quads are numbered in the low bits of a `u64` key).
    pub(crate) const MAX: usize = 64;

    /// Packs `quads` (at most [`Self::MAX`]), each with the caller's index.
    ///
    /// # Panics
    /// With more than [`Self::MAX`] quads.
    pub(crate) fn new(quads: &[(usize, QuadFrame)]) -> Self {
        assert!(
            quads.len() <= Self::MAX,
            "at most {} packed quads",
            Self::MAX
        );
        let mut packs = QuadPacks::default();
        for a in 0..3 {
            for (i, q) in quads {
                if let Some((axis, quad)) = AxisQuad::new(q).filter(|(axis, _)| *axis == a) {
                    packs.axis[axis].push(quad);
                    packs.quads.push((*i, q.unit_n));
                }
            }
        }
        for (i, q) in quads {
            if AxisQuad::new(q).is_none() {
                packs.general.push(q.row());
                packs.quads.push((*i, q.unit_n));
            }
        }
        packs
    }

    /// The nearest hit below `t_max` among the packed quads: `(caller's index, hit)`.
    #[inline]
    pub(crate) fn nearest(&self, ray: &Ray, t_max: f64) -> Option<(usize, Hit)> {
        let mut out = [None];
        self.nearest_many(&[(*ray, t_max)], &mut out);
        out[0]
    }

    /// Whether any packed quad is hit below `t_max` (a shadow ray's question).
    #[inline]
    pub(crate) fn any_hit(&self, ray: &Ray, t_max: f64) -> bool {
        let mut out = [false];
        self.any_hit_many(&[(*ray, t_max)], &mut out);
        out[0]
    }

    /// [`nearest`](Self::nearest) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length), eight rays at a time.
    pub(crate) fn nearest_many(&self, rays: &[(Ray, f64)], out: &mut [Option<(usize, Hit)>]) {
        for (rays, out) in rays.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let keys = nearest_keys(&self.axis, &self.general, &RayBatch::new(rays));
            for (key, out) in keys.into_iter().zip(out) {
                *out = (key != u64::MAX).then(|| {
                    let (index, normal) = self.quads[(key & QUAD_MASK) as usize];
                    let t = f64::from_bits(key & !QUAD_MASK);
                    (index, Hit { t, normal })
                });
            }
        }
    }

    /// [`any_hit`](Self::any_hit) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length), eight rays at a time.
    pub(crate) fn any_hit_many(&self, rays: &[(Ray, f64)], out: &mut [bool]) {
        for (rays, out) in rays.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let hits = any_hits(&self.axis, &self.general, &RayBatch::new(rays));
            out.copy_from_slice(&hits[..out.len()]);
        }
    }
}

/// Quad numbers live in the low bits of the search key.
const QUAD_MASK: u64 = (QuadPacks::MAX - 1) as u64;

/// Folds the hit at `t` on quad `quad` into a ray's search key: `(bits of t with the quad in the
/// low six bits)`, or `u64::MAX` for none.
///
/// Positive doubles order like their bit patterns, so the least key names the nearest quad (of
/// two hits within `2^-46` relative of each other, the lower-numbered), and its high bits are
/// `t` rounded down by less than `2^-46` relative — far below the offset of secondary rays, and
/// cheaper than computing the winner's `t` again after the search.
#[inline(always)]
fn fold_key(key: &mut u64, t: f64, t_max: f64, quad: usize) {
    let quad_key = t.to_bits() & !QUAD_MASK | quad as u64;
    *key = (*key).min(if t < t_max { quad_key } else { u64::MAX });
}

/// The search keys (see [`fold_key`]) of the nearest hits of the eight rays of `batch` among
/// the quads, numbered as [`QuadPacks`] numbers them. Compiled for AVX-512 as well and chosen
/// at run time; both versions give the same bits (no fused operations).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn nearest_keys(axis: &[Vec<AxisQuad>; 3], general: &[QuadRow], batch: &RayBatch) -> [u64; LANES] {
    let mut best = [u64::MAX; LANES];
    let mut k = 0;
    let mut fold = |t: [f64; LANES]| {
        for (r, key) in best.iter_mut().enumerate() {
            fold_key(key, t[r], batch.t_max[r], k);
        }
        k += 1;
    };
    axis[0]
        .iter()
        .for_each(|q| fold(axis_quad_distances::<0>(q, batch)));
    axis[1]
        .iter()
        .for_each(|q| fold(axis_quad_distances::<1>(q, batch)));
    axis[2]
        .iter()
        .for_each(|q| fold(axis_quad_distances::<2>(q, batch)));
    general.iter().for_each(|q| fold(quad_distances(q, batch)));
    best
}

/// Whether each of the eight rays of `batch` hits a quad below its `t_max` (stopping once all
/// are blocked).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn any_hits(axis: &[Vec<AxisQuad>; 3], general: &[QuadRow], batch: &RayBatch) -> [bool; LANES] {
    let mut hit = [false; LANES];
    let mut fold = |t: [f64; LANES]| {
        for (r, hit) in hit.iter_mut().enumerate() {
            *hit |= t[r] < batch.t_max[r];
        }
        hit.iter().fold(true, |all, &h| all & h)
    };
    // Each `any` stops at the quad after which every ray is blocked, and skips the rest.
    let _ = axis[0]
        .iter()
        .any(|q| fold(axis_quad_distances::<0>(q, batch)))
        || axis[1]
            .iter()
            .any(|q| fold(axis_quad_distances::<1>(q, batch)))
        || axis[2]
            .iter()
            .any(|q| fold(axis_quad_distances::<2>(q, batch)))
        || general.iter().any(|q| fold(quad_distances(q, batch)));
    hit
}
