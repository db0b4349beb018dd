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

/// fdlibm's sine kernel coefficients `S1 … S6` (`k_sin.c`), from their bit patterns.
const S: [f64; 6] = [
    f64::from_bits(0xBFC5_5555_5555_5549),
    f64::from_bits(0x3F81_1111_1110_F8A6),
    f64::from_bits(0xBF2A_01A0_19C1_61D5),
    f64::from_bits(0x3EC7_1DE3_57B1_FE7D),
    f64::from_bits(0xBE5A_E5E6_8A2B_9CEB),
    f64::from_bits(0x3DE5_D93A_5ACF_D57C),
];
/// fdlibm's cosine kernel coefficients `C1 … C6` (`k_cos.c`), from their bit patterns.
const C: [f64; 6] = [
    f64::from_bits(0x3FA5_5555_5555_554C),
    f64::from_bits(0xBF56_C16C_16C1_5177),
    f64::from_bits(0x3EFA_01A0_19CB_1590),
    f64::from_bits(0xBE92_7E4F_809C_52AD),
    f64::from_bits(0x3E21_EE9E_BDB4_B1C4),
    f64::from_bits(0xBDA8_FAE9_BE88_38D4),
];

/// `(cos x, sin x)` for `|x| ≤ π/4`: the minimax kernels of fdlibm (`k_cos.c`, `k_sin.c`, as in
/// musl and FreeBSD), accurate to within an ulp on that interval. The concentric map only needs
/// this interval, so the range reduction and the call of a general `sin_cos` are skipped.
#[inline]
fn cos_sin_quarter(x: f64) -> (f64, f64) {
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

    /// The bit patterns are fdlibm's decimal coefficients.
    #[test]
    fn kernel_coefficients_are_fdlibms() {
        let decimal = |v: &[&str]| {
            v.iter()
                .map(|x| x.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        };
        let s = [
            "-1.66666666666666324348e-01",
            "8.33333333332248946124e-03",
            "-1.98412698298579493134e-04",
            "2.75573137070700676789e-06",
            "-2.50507602534068634195e-08",
            "1.58969099521155010221e-10",
        ];
        let c = [
            "4.16666666666666019037e-02",
            "-1.38888888888741095749e-03",
            "2.48015872894767294178e-05",
            "-2.75573143513906633035e-07",
            "2.08757232129817482790e-09",
            "-1.13596475577881948265e-11",
        ];
        assert_eq!(decimal(&s), S);
        assert_eq!(decimal(&c), C);
    }
}
