//! Orthonormal frames around a normal.

use glam::DVec3;

/// An orthonormal frame `(s, t, n)`: local `+z` is the normal `n`.
///
/// Built with glam's [`DVec3::any_orthonormal_pair`] (Duff et al. 2017), continuous everywhere
/// but at one direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub s: DVec3,
    /// Second tangent.
    pub t: DVec3,
    /// The normal.
    pub n: DVec3,
}

impl Frame {
    /// The frame around the unit vector `n`.
    pub fn new(n: DVec3) -> Self {
        debug_assert!(n.is_normalized());
        let (s, t) = n.any_orthonormal_pair();
        Frame { s, t, n }
    }

    /// Local coordinates (normal along `+z`) to world.
    #[inline]
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }

    /// World to local coordinates.
    #[inline]
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }
}
