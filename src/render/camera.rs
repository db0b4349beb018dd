//! A pinhole camera.

use crate::geometry::Ray;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A pinhole camera at `origin` looking at `look_at`, with `up` roughly up and a field of
/// view of `fov` degrees along the smaller image axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// Eye position.
    pub origin: DVec3,
    /// The point at the image centre.
    pub look_at: DVec3,
    /// Up direction (need not be orthogonal to the view direction).
    pub up: DVec3,
    /// Field of view in degrees along the smaller image axis.
    pub fov: f64,
}

/// A camera prepared for one image size.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CameraRays {
    origin: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    width: f64,
    height: f64,
}

impl Camera {
    /// Whether the camera is well defined: finite, a view direction not parallel to `up`, and
    /// `0 < fov < 180`.
    pub fn is_valid(&self) -> bool {
        let f = self.look_at - self.origin;
        self.origin.is_finite()
            && self.look_at.is_finite()
            && self.up.is_finite()
            && f.cross(self.up).length() > 1e-12 * f.length() * self.up.length()
            && self.fov > 0.0
            && self.fov < 180.0
    }

    /// The ray generator for a `width × height` image.
    pub(crate) fn rays(&self, width: u32, height: u32) -> CameraRays {
        let forward = (self.look_at - self.origin).normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        let tan_half = (self.fov.to_radians() / 2.0).tan();
        let (w, h) = (f64::from(width), f64::from(height));
        let scale = tan_half / w.min(h) * 2.0;
        CameraRays {
            origin: self.origin,
            forward,
            right: right * scale,
            up: up * scale,
            width: w,
            height: h,
        }
    }
}

impl CameraRays {
    /// The ray through film point `(x, y)` in pixels (x right, y down; pixel `(i, j)` covers
    /// `[i, i+1) × [j, j+1)`).
    #[inline]
    pub(crate) fn ray(&self, x: f64, y: f64) -> Ray {
        let dx = x - 0.5 * self.width;
        let dy = 0.5 * self.height - y;
        Ray {
            origin: self.origin,
            dir: (self.forward + dx * self.right + dy * self.up).normalize(),
        }
    }
}
