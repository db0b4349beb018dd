//! Every warp against its pdf (chi-square, with every sampler), pdf normalization, and inverse
//! round trips.

use glam::{DVec2, DVec3};
use mcint::sampler::SamplerKind;
use mcint::warp::chi2::{Chi2Outcome, ChiSquareTest};
use mcint::warp::*;

const N: u64 = 1 << 16;
const COS_MAX: f64 = 0.7;
const POWER: f64 = 5.0;

/// The spherical warps under test: name, warp, pdf.
type Spherical = (&'static str, fn([f64; 2]) -> DVec3, fn(DVec3) -> f64);

fn spherical_warps() -> Vec<Spherical> {
    vec![
        (
            "uniform sphere",
            square_to_uniform_sphere,
            uniform_sphere_pdf,
        ),
        (
            "uniform hemisphere",
            square_to_uniform_hemisphere,
            uniform_hemisphere_pdf,
        ),
        (
            "cosine hemisphere",
            square_to_cosine_hemisphere,
            cosine_hemisphere_pdf,
        ),
        (
            "cosine power",
            |u| square_to_cosine_power(u, POWER),
            |w| cosine_power_pdf(w, POWER),
        ),
        (
            "cone",
            |u| square_to_cone(u, COS_MAX),
            |w| uniform_cone_pdf(w, COS_MAX),
        ),
    ]
}

fn disk(u: [f64; 2]) -> DVec2 {
    square_to_uniform_disk(u)
}

fn triangle(u: [f64; 2]) -> DVec2 {
    let b = square_to_uniform_triangle(u);
    DVec2::new(b[0], b[1])
}

/// Every warp × sampler with the Šidák-corrected level for the whole family (α = 0.01).
fn all_outcomes() -> Vec<(String, Chi2Outcome)> {
    let warps = spherical_warps();
    let family = ((warps.len() + 2) * SamplerKind::ALL.len()) as u32;
    let test = ChiSquareTest::new([16, 32], N).in_family_of(family);
    let mut out = Vec::new();
    for kind in SamplerKind::ALL {
        let points = kind.build(2, N, 99).unwrap();
        for &(name, warp, pdf) in &warps {
            out.push((
                format!("{name} / {kind}"),
                test.spherical(&points, warp, pdf),
            ));
        }
        let planar = ChiSquareTest {
            bins: [24, 24],
            ..test
        };
        out.push((
            format!("disk / {kind}"),
            planar.planar(
                &points,
                disk,
                uniform_disk_pdf,
                DVec2::splat(-1.0),
                DVec2::splat(1.0),
            ),
        ));
        out.push((
            format!("triangle / {kind}"),
            planar.planar(
                &points,
                triangle,
                |b| uniform_triangle_pdf([b.x, b.y]),
                DVec2::ZERO,
                DVec2::ONE,
            ),
        ));
    }
    out
}

#[test]
fn every_warp_passes_chi_square_with_every_sampler_and_its_pdf_integrates_to_one() {
    for (name, o) in all_outcomes() {
        assert!(o.passed, "{name}: {o}");
        assert!((o.pdf_integral - 1.0).abs() < 1e-5, "{name}: {o}");
    }
}

#[test]
fn the_harness_catches_a_wrong_pdf() {
    // Cosine-distributed points judged against the uniform pdf, and a disk pdf off by a factor.
    let test = ChiSquareTest::new([16, 32], N);
    let points = SamplerKind::Uniform.build(2, N, 1).unwrap();
    let o = test.spherical(&points, square_to_cosine_hemisphere, uniform_hemisphere_pdf);
    assert!(!o.passed && o.p_value < 1e-10, "{o}");
    assert!(o.to_string().contains("worst bins"));
    let o = test.planar(
        &points,
        disk,
        |x| 1.1 * uniform_disk_pdf(x),
        DVec2::splat(-1.0),
        DVec2::ONE,
    );
    assert!(!o.passed && (o.pdf_integral - 1.1).abs() < 1e-5, "{o}");
    // Points where the pdf says none can be.
    let o = test.spherical(&points, square_to_uniform_sphere, uniform_hemisphere_pdf);
    assert!(!o.passed && o.stray > 0);
}

/// A grid of interior points of the square.
fn grid() -> impl Iterator<Item = [f64; 2]> {
    (1..40).flat_map(|i| (1..40).map(move |j| [i as f64 / 40.0 + 0.003, j as f64 / 40.0 - 0.002]))
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
}

#[test]
fn inverses_round_trip() {
    for u in grid() {
        assert!(
            close(uniform_disk_to_square(square_to_uniform_disk(u)), u),
            "disk {u:?}"
        );
        assert!(
            close(uniform_sphere_to_square(square_to_uniform_sphere(u)), u),
            "sphere {u:?}"
        );
        assert!(close(
            uniform_hemisphere_to_square(square_to_uniform_hemisphere(u)),
            u
        ));
        assert!(
            close(
                cosine_hemisphere_to_square(square_to_cosine_hemisphere(u)),
                u
            ),
            "cosine {u:?}"
        );
        assert!(close(
            cosine_power_to_square(square_to_cosine_power(u, POWER), POWER),
            u
        ));
        assert!(close(
            cone_to_square(square_to_cone(u, COS_MAX), COS_MAX),
            u
        ));
        assert!(
            close(uniform_triangle_to_square(square_to_uniform_triangle(u)), u),
            "triangle {u:?}"
        );
    }
}

#[test]
fn fixed_points_and_unit_directions() {
    assert!((square_to_cosine_hemisphere([0.5, 0.5]) - DVec3::Z).length() < 1e-12);
    assert_eq!(square_to_uniform_disk([0.5, 0.5]), DVec2::ZERO);
    assert!((square_to_uniform_sphere([0.0, 0.3]) - DVec3::Z).length() < 1e-12);
    for u in grid() {
        for (_, warp, _) in spherical_warps() {
            assert!((warp(u).length() - 1.0).abs() < 1e-12);
        }
    }
    let f = Frame::new(DVec3::new(1.0, 2.0, -0.5).normalize());
    let v = DVec3::new(0.3, -0.4, 0.8);
    assert!((f.to_local(f.to_world(v)) - v).length() < 1e-12);
    assert!((f.to_world(DVec3::Z) - f.n).length() < 1e-12);
}

/// The warps as `rand` distributions, sampled from a seeded `SmallRng`, pass the same
/// chi-square harness against their own `pdf`; and `rand_distr`'s `UnitSphere`, `UnitDisc`
/// and `UnitCircle` pass it against the uniform densities of this crate (the harness and the
/// densities agree with an independent implementation). Eleven tests, Šidák-corrected to a
/// family-wise α = 0.01.
#[test]
fn rand_distributions_follow_their_pdfs_and_agree_with_rand_distr() {
    use rand::distr::Distribution;
    use rand::{SeedableRng, rngs::SmallRng};
    let test = ChiSquareTest::new([16, 32], N).in_family_of(11);
    let planar = ChiSquareTest {
        bins: [24, 24],
        ..test
    };
    let mut rng = SmallRng::seed_from_u64(2026);
    let mut draw = |d: &dyn Fn(&mut SmallRng) -> DVec3| -> Vec<DVec3> {
        (0..N).map(|_| d(&mut rng)).collect()
    };
    let cone = UniformCone::new(COS_MAX).unwrap();
    let power = CosinePower::new(POWER).unwrap();
    type Density = Box<dyn Fn(DVec3) -> f64>;
    let spherical: Vec<(&str, Vec<DVec3>, Density)> = vec![
        (
            "UniformSphere",
            draw(&|r| UniformSphere.sample(r)),
            Box::new(|w| UniformSphere.pdf(w)),
        ),
        (
            "UniformHemisphere",
            draw(&|r| UniformHemisphere.sample(r)),
            Box::new(|w| UniformHemisphere.pdf(w)),
        ),
        (
            "CosineHemisphere",
            draw(&|r| CosineHemisphere.sample(r)),
            Box::new(|w| CosineHemisphere.pdf(w)),
        ),
        (
            "CosinePower",
            draw(&|r| power.sample(r)),
            Box::new(move |w| power.pdf(w)),
        ),
        (
            "UniformCone",
            draw(&|r| cone.sample(r)),
            Box::new(move |w| cone.pdf(w)),
        ),
        (
            "rand_distr::UnitSphere",
            draw(&|r| DVec3::from_array(rand_distr::UnitSphere.sample(r))),
            Box::new(uniform_sphere_pdf),
        ),
    ];
    for (name, points, pdf) in spherical {
        let o = test.spherical_samples(points, pdf);
        assert!(o.passed, "{name}: {o}");
    }
    let mut rng = SmallRng::seed_from_u64(2027);
    let disk: Vec<DVec2> = (0..N).map(|_| UniformDisk.sample(&mut rng)).collect();
    let theirs: Vec<DVec2> = (0..N)
        .map(|_| DVec2::from_array(rand_distr::UnitDisc.sample(&mut rng)))
        .collect();
    let tri: Vec<DVec2> = (0..N)
        .map(|_| DVec2::from_array(UniformTriangle.sample(&mut rng)))
        .collect();
    let (lo, hi) = (DVec2::splat(-1.0), DVec2::ONE);
    for (name, points) in [("UniformDisk", disk), ("rand_distr::UnitDisc", theirs)] {
        let o = planar.planar_samples(points, |x| UniformDisk.pdf(x), lo, hi);
        assert!(o.passed, "{name}: {o}");
    }
    let o = planar.planar_samples(tri, |b| UniformTriangle.pdf([b.x, b.y]), DVec2::ZERO, hi);
    assert!(o.passed, "UniformTriangle: {o}");
    // The unit circle is the boundary of the disk: its angle is uniform. Binned in φ alone (one
    // bin spanning cos θ ∈ [−1, 1]), its density over the harness's (cos θ, φ) parameters is
    // 1/(2π) in φ spread over a cos θ range of width 2.
    let circle: Vec<DVec3> = (0..N)
        .map(|_| {
            let [x, y] = rand_distr::UnitCircle.sample(&mut rng);
            DVec3::new(x, y, 0.0)
        })
        .collect();
    let ring = ChiSquareTest {
        bins: [1, 64],
        ..test
    };
    let o = ring.spherical_samples(circle, |_| 0.25 / std::f64::consts::PI);
    assert!(o.passed && o.stray == 0, "rand_distr::UnitCircle: {o}");
    // And the harness rejects a distribution judged against another's density.
    let wrong: Vec<DVec3> = (0..N).map(|_| CosineHemisphere.sample(&mut rng)).collect();
    assert!(
        !test
            .spherical_samples(wrong, |w| UniformHemisphere.pdf(w))
            .passed
    );
}
