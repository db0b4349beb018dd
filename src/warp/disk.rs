//! The unit disk.

use glam::DVec2;
use std::f64::consts::{FRAC_PI_4, PI};

/// Uniform point on the unit disk by Shirley and Chiu's (1997) concentric map, which takes
/// squares around the centre to rings and keeps strata compact (low distortion).
///
/// # Density
/// `p(x) = 1/π` w.r.t. area on `|x| ≤ 1`.
#[inline]
pub fn square_to_uniform_disk(u: [f64; 2]) -> DVec2 {
    let (a, b) = (2.0 * u[0] - 1.0, 2.0 * u[1] - 1.0);
    if a == 0.0 && b == 0.0 {
        return DVec2::ZERO;
    }
    let (r, phi) = if a.abs() > b.abs() {
        (a, FRAC_PI_4 * (b / a))
    } else {
        (b, 2.0 * FRAC_PI_4 - FRAC_PI_4 * (a / b))
    };
    DVec2::new(r * phi.cos(), r * phi.sin())
}

/// The density of [`square_to_uniform_disk`]: `1/π` inside the unit disk, 0 outside.
#[inline]
pub fn uniform_disk_pdf(x: DVec2) -> f64 {
    if x.length_squared() <= 1.0 {
        1.0 / PI
    } else {
        0.0
    }
}

/// The inverse of [`square_to_uniform_disk`].
pub fn uniform_disk_to_square(x: DVec2) -> [f64; 2] {
    let r = x.length();
    if r == 0.0 {
        return [0.5, 0.5];
    }
    let mut phi = x.y.atan2(x.x);
    if phi < -FRAC_PI_4 {
        phi += 2.0 * PI;
    }
    // The four wedges of the concentric map.
    let (a, b) = if phi < FRAC_PI_4 {
        (r, r * phi / FRAC_PI_4)
    } else if phi < 3.0 * FRAC_PI_4 {
        (-r * (phi - 2.0 * FRAC_PI_4) / FRAC_PI_4, r)
    } else if phi < 5.0 * FRAC_PI_4 {
        (-r, -r * (phi - 4.0 * FRAC_PI_4) / FRAC_PI_4)
    } else {
        (r * (phi - 6.0 * FRAC_PI_4) / FRAC_PI_4, -r)
    };
    [(a + 1.0) / 2.0, (b + 1.0) / 2.0]
}
