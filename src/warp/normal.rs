//! The standard normal warp: `u ↦ Φ⁻¹(u)`, its density and distribution function.

use std::f64::consts::FRAC_1_SQRT_2;

/// The standard normal distribution function `Φ(x) = erfc(−x/√2)/2`, by libm's `erfc` (fdlibm,
/// below 1 ulp), accurate in relative terms far into the lower tail.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x * FRAC_1_SQRT_2)
}

/// The standard normal survival function `1 − Φ(x) = erfc(x/√2)/2`, accurate in the upper tail
/// where `1 − Φ(x)` would cancel.
pub fn normal_sf(x: f64) -> f64 {
    0.5 * libm::erfc(x * FRAC_1_SQRT_2)
}

/// The standard normal density `φ(x) = e^{−x²/2}/√(2π)`.
pub fn normal_pdf(x: f64) -> f64 {
    const INV_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
    INV_SQRT_2PI * (-0.5 * x * x).exp()
}

/// The standard normal quantile `Φ⁻¹(p)`: the warp from `U(0, 1)` to `N(0, 1)`.
///
/// Wichura's algorithm AS 241 (`PPND16`, Applied Statistics 37, 1988): a rational function of
/// degree 7 in `(p − ½)²` in the centre, `|p − ½| ≤ 0.425`, and in `r = √(−ln min(p, 1 − p))`
/// in the two tail ranges `r ≤ 5` and `r > 5`; relative error about `10⁻¹⁶`, with one `ln` and
/// one `√` in the tails and none in the centre (several times faster than inverting `erfc`
/// iteratively). `Φ⁻¹(0) = −∞`, `Φ⁻¹(1) = +∞`, NaN outside `[0, 1]`.
///
/// # Example
/// ```
/// use mcint::warp::{normal_cdf, normal_quantile};
///
/// assert_eq!(normal_quantile(0.5), 0.0);
/// assert!((normal_quantile(0.975) - 1.959963984540054).abs() < 1e-15);
/// // Deep in the tail: Φ multiplies the quantile's rounding by |x| ≈ 37 there.
/// assert!((normal_cdf(normal_quantile(1e-300)) / 1e-300 - 1.0).abs() < 1e-12);
/// ```
pub fn normal_quantile(p: f64) -> f64 {
    if !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * poly(&CENTRE_NUM, r) / poly(&CENTRE_DEN, r);
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    if tail == 0.0 {
        return if q < 0.0 {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    let r = (-tail.ln()).sqrt();
    let value = if r <= 5.0 {
        let r = r - 1.6;
        poly(&NEAR_NUM, r) / poly(&NEAR_DEN, r)
    } else {
        let r = r - 5.0;
        poly(&FAR_NUM, r) / poly(&FAR_DEN, r)
    };
    if q < 0.0 { -value } else { value }
}

/// [`normal_quantile`] of every `p` of `ps` into `out` (the shorter of the two), with the same
/// bits, a block at a time: the centre's rational function, which has no branch, `ln` or `√`,
/// is computed for every entry in one loop the compiler vectorizes (4 lanes with AVX2, 8 with
/// AVX-512, chosen at run time), and only the entries outside the centre, `|p − ½| > 0.425`
/// (or NaN), are computed again one at a time. For uniform `p` that is 15% of them.
///
/// # Example
/// ```
/// use mcint::warp::{normal_quantile, normal_quantiles};
///
/// let ps = [0.5, 0.975, 1e-12, 1.0, 0.3];
/// let mut out = [0.0; 5];
/// normal_quantiles(&ps, &mut out);
/// for (p, x) in ps.iter().zip(out) {
///     assert_eq!(x.to_bits(), normal_quantile(*p).to_bits());
/// }
/// ```
#[multiversion::multiversion(targets(
    "x86_64+avx512f+avx512vl+avx512dq+avx512bw",
    "x86_64+avx2+avx+fma"
))]
pub fn normal_quantiles(ps: &[f64], out: &mut [f64]) {
    for (&p, x) in ps.iter().zip(out.iter_mut()) {
        let q = p - 0.5;
        let r = 0.180625 - q * q;
        *x = q * poly(&CENTRE_NUM, r) / poly(&CENTRE_DEN, r);
    }
    for (&p, x) in ps.iter().zip(out.iter_mut()) {
        if (p - 0.5).abs() > 0.425 || p.is_nan() {
            *x = normal_quantile(p);
        }
    }
}

/// `Σ cₖ xᵏ` by Horner's rule, coefficients from the constant term up.
#[inline(always)]
fn poly(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * x + ck)
}

/// AS 241's coefficients, constant term first: the centre, `|p − ½| ≤ 0.425`.
const CENTRE_NUM: [f64; 8] = [
    3.387_132_872_796_366_5,
    133.141_667_891_784_38,
    1_971.590_950_306_551_4,
    13_731.693_765_509_46,
    45_921.953_931_549_87,
    67_265.770_927_008_7,
    33_430.575_583_588_13,
    2_509.080_928_730_122_7,
];
const CENTRE_DEN: [f64; 8] = [
    1.0,
    42.313_330_701_600_91,
    687.187_007_492_057_9,
    5_394.196_021_424_751,
    21_213.794_301_586_597,
    39_307.895_800_092_71,
    28_729.085_735_721_943,
    5_226.495_278_852_546,
];
/// The near tail, `r = √(−ln min(p, 1 − p)) ≤ 5`, in `r − 1.6`.
const NEAR_NUM: [f64; 8] = [
    1.423_437_110_749_683_5,
    4.630_337_846_156_546,
    5.769_497_221_460_691,
    3.647_848_324_763_204_5,
    1.270_458_252_452_368_4,
    0.241_780_725_177_450_6,
    0.022_723_844_989_269_184,
    7.745_450_142_783_414e-4,
];
const NEAR_DEN: [f64; 8] = [
    1.0,
    2.053_191_626_637_759,
    1.676_384_830_183_803_8,
    0.689_767_334_985_1,
    0.148_103_976_427_480_08,
    0.015_198_666_563_616_457,
    5.475_938_084_995_345e-4,
    1.050_750_071_644_416_8e-9,
];
/// The far tail, `r > 5`, in `r − 5`.
const FAR_NUM: [f64; 8] = [
    6.657_904_643_501_103,
    5.463_784_911_164_114,
    1.784_826_539_917_291_3,
    0.296_560_571_828_504_9,
    0.026_532_189_526_576_124,
    0.001_242_660_947_388_078_4,
    2.711_555_568_743_487_6e-5,
    2.010_334_399_292_288_1e-7,
];
const FAR_DEN: [f64; 8] = [
    1.0,
    0.599_832_206_555_888,
    0.136_929_880_922_735_8,
    0.014_875_361_290_850_615,
    7.868_691_311_456_133e-4,
    1.846_318_317_510_054_8e-5,
    1.421_511_758_316_446e-7,
    2.044_263_103_389_939_7e-15,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Quantiles against 50-digit values across the centre, both tail ranges and the far tail,
    /// to a few ulps; and the round trip through `Φ`.
    #[test]
    fn quantiles_match_50_digit_values() {
        for (p, want) in REFERENCE {
            let got = normal_quantile(p);
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want.abs().max(1e-300),
                "Φ⁻¹({p}) = {got}, scipy {want}"
            );
        }
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_quantile(1.0), f64::INFINITY);
        assert!(normal_quantile(-0.1).is_nan() && normal_quantile(f64::NAN).is_nan());
        for k in 1..1000 {
            let p = k as f64 / 1000.0;
            let back = if p < 0.5 {
                normal_cdf(normal_quantile(p))
            } else {
                1.0 - normal_sf(normal_quantile(p))
            };
            assert!((back - p).abs() <= 8.0 * f64::EPSILON, "{p}: {back}");
        }
    }

    /// The block form has the scalar form's bits everywhere: the centre, both tails, the
    /// boundaries of the centre, 0, 1, outside [0, 1] and NaN, in blocks of every length
    /// mod 8 (the vector loop's remainders).
    #[test]
    fn the_block_quantile_has_the_scalar_bits() {
        let mut ps: Vec<f64> = REFERENCE.iter().map(|r| r.0).collect();
        ps.extend([
            0.0,
            1.0,
            -0.1,
            1.1,
            f64::NAN,
            0.075,
            0.925,
            0.5,
            f64::INFINITY,
        ]);
        ps.extend([
            0.075f64.next_down(),
            0.925f64.next_up(),
            1e-320,
            1.0 - 1e-16,
        ]);
        ps.extend((0..2000).map(|i| crate::hash::unit_f64(crate::hash::splitmix(7, i))));
        for len in [0, 1, 3, 7, 8, 9, 15, 16, 17, ps.len()] {
            let mut out = vec![0.0; len];
            normal_quantiles(&ps[..len], &mut out);
            for (p, x) in ps.iter().zip(&out) {
                assert_eq!(x.to_bits(), normal_quantile(*p).to_bits(), "p = {p}");
            }
        }
    }

    /// `(p, Φ⁻¹(p))`, solved from mpmath's `ncdf` at 50 digits (for `p > ½` from the
    /// upper tail), rounded to `f64`.
    const REFERENCE: [(f64, f64); 24] = [
        (1e-300, -37.0470962993612),
        (1e-100, -21.273453560965326),
        (1e-20, -9.262340089798407),
        (1e-10, -6.361340902404057),
        (1e-05, -4.264890793922825),
        (0.001, -3.0902323061678136),
        (0.01, -2.326347874040841),
        (0.02425, -1.972961051311885),
        (0.05, -1.6448536269514726),
        (0.074, -1.4466320671589785),
        (0.075, -1.439531470938456),
        (0.1, -1.2815515655446004),
        (0.2, -0.8416212335729142),
        (0.3, -0.5244005127080408),
        (0.4, -0.2533471031357997),
        (0.6, 0.2533471031357997),
        (0.75, 0.6744897501960817),
        (0.9, 1.2815515655446006),
        (0.925, 1.4395314709384561),
        (0.976, 1.9773684281819464),
        (0.99, 2.3263478740408408),
        (0.999999, 4.753424308817087),
        (0.999999999999, 7.0344869100478356),
        (0.9999999999999999, 8.209536151601387),
    ];
}
