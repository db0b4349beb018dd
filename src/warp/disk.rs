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
    // φ = (π/4)(b/a), or φ = π/2 − ψ with ψ = (π/4)(a/b): cos φ = sin ψ, sin φ = cos ψ.
    if a.abs() > b.abs() {
        let (cos, sin) = cos_sin_quarter(FRAC_PI_4 * (b / a));
        DVec2::new(a * cos, a * sin)
    } else {
        let (cos, sin) = cos_sin_quarter(FRAC_PI_4 * (a / b));
        DVec2::new(b * sin, b * cos)
    }
}

/// `(cos x, sin x)` for `|x| ≤ π/4`: the minimax kernels of fdlibm (`k_cos.c`, `k_sin.c`, as in
/// musl and FreeBSD), accurate to within an ulp on that interval. The concentric map only needs
/// this interval, so the range reduction and the call of a general `sin_cos` are skipped.
#[inline]
fn cos_sin_quarter(x: f64) -> (f64, f64) {
    const S: [f64; 6] = [
        -1.666_666_666_666_663_243_48e-1,
        8.333_333_333_322_489_461_24e-3,
        -1.984_126_982_985_794_931_34e-4,
        2.755_731_370_707_006_767_89e-6,
        -2.505_076_025_340_686_341_95e-8,
        1.589_690_995_211_550_102_21e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_660_190_37e-2,
        -1.388_888_888_887_410_957_49e-3,
        2.480_158_728_947_672_941_78e-5,
        -2.755_731_435_139_066_330_35e-7,
        2.087_572_321_298_174_827_90e-9,
        -1.135_964_755_778_819_482_65e-11,
    ];
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    let sin = x + z * x * (S[0] + z * r);
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let (hz, one_minus_hz) = (0.5 * z, 1.0 - 0.5 * z);
    let cos = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * r);
    (cos, sin)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernels agree with the standard library's `cos` and `sin` on a dense grid of
    /// `[-π/4, π/4]`, endpoints included, to within two ulps of each value (both are within an
    /// ulp of the exact one).
    #[test]
    fn quarter_kernels_match_std() {
        let n = 100_000;
        for i in 0..=n {
            let x = FRAC_PI_4 * (2.0 * f64::from(i) / f64::from(n) - 1.0);
            let (c, s) = cos_sin_quarter(x);
            let ulps = |a: f64, b: f64| (a - b).abs() / (b.abs() * f64::EPSILON);
            assert!(ulps(c, x.cos()) <= 2.0, "cos {x}: {c} vs {}", x.cos());
            assert!(
                x == 0.0 || ulps(s, x.sin()) <= 2.0,
                "sin {x}: {s} vs {}",
                x.sin()
            );
        }
        assert_eq!(cos_sin_quarter(0.0), (1.0, 0.0));
    }
}
