//! Rays and the hits they find.

use glam::DVec3;

/// A ray `o + t d`; queries accept hits with `0 < t < t_max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

/// How many units of `f64::EPSILON` (relative to the magnitudes involved) a new ray's origin is
/// moved off the surface it leaves: a margin of 2^8 over the few ulps that the intersection
/// routines can misplace a hit point across its surface.
const OFFSET_ULPS: f64 = 256.0;

impl Ray {
    /// The origin for a ray leaving surface point `p` on the side of the unit normal `n`, after
    /// pbrt-v4's `OffsetRayOrigin`: `p + δ n` with
    ///
    /// ```text
    /// δ = 2^8 · ε · (scale + |p|∞),   ε = 2^-52,
    /// ```
    ///
    /// which bounds the rounding error of a computed hit point *across* its surface (along the
    /// surface it does not matter). `scale` is the magnitude of what the hit was computed from:
    /// the shape's coordinates and the incoming ray's origin ([`Shape::magnitude`] plus
    /// `|o|∞`). The new ray then cannot hit the surface it leaves, and because queries accept
    /// any `t > 0`, not `t > ε₀` for a fixed `ε₀`, it cannot pass through a surface that starts
    /// right beside its origin (the edge of a closed box) either.
    ///
    /// [`Shape::magnitude`]: super::Shape::magnitude
    #[inline]
    pub fn offset_origin(p: DVec3, n: DVec3, scale: f64) -> DVec3 {
        p + n * (OFFSET_ULPS * f64::EPSILON * (scale + p.abs().max_element()))
    }
}

/// Where a ray hit a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter.
    pub t: f64,
    /// Geometric unit normal (the shape's own orientation).
    pub normal: DVec3,
}
