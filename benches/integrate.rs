//! The integrator: evaluations per second on the 8-D Genz Gaussian (1 thread and all), and the
//! per-sample overhead of `Integrator::integrate` on a trivial integrand against a hand-written
//! fill-and-sum loop over the same scrambled Sobol points; runs to a tolerance; the built-in test
//! functions point by point (`FnIntegrand` of `eval`) against their block form (`TestFunction`
//! as its own estimator, `src/experiment/kernels.rs`), one thread: the same bits, the ratio is
//! the kernels' gain.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mcint::estimate::Configure;
use mcint::estimate::{BoxDomain, FnIntegrand, Integrator};
use mcint::experiment::functions::{Family, TestFunction};
use mcint::experiment::threads::one_and_all_threads;
use mcint::sampler::{Sampler, SamplerKind};
use std::hint::black_box;

const N: u64 = 1 << 16;

fn genz(c: &mut Criterion) {
    let f = TestFunction::new(Family::Gaussian, 8, &[3.0], &[0.5]).unwrap();
    let cube = BoxDomain::unit(8).unwrap();
    let sobol = Integrator::new(SamplerKind::Sobol, N).replicates(2);
    let mut group = c.benchmark_group("integrate_genz_gaussian_d8");
    group.throughput(Throughput::Elements(2 * N));
    for (threads, pool) in one_and_all_threads().expect("thread pools") {
        group.bench_function(BenchmarkId::new("sobol", format!("{threads}t")), |b| {
            b.iter(|| pool.install(|| black_box(sobol.integrate(|x| f.eval(x), &cube).unwrap())))
        });
    }
    group.finish();
}

fn overhead(c: &mut Criterion) {
    let cube = BoxDomain::unit(8).unwrap();
    let sobol = Integrator::new(SamplerKind::Sobol, N).replicates(2);
    let samplers = [
        sobol.build_sampler(8, 0).unwrap(),
        sobol.build_sampler(8, 1).unwrap(),
    ];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("overhead_trivial_d8");
    group.throughput(Throughput::Elements(2 * N));
    group.bench_function("integrate", |b| {
        b.iter(|| pool.install(|| black_box(sobol.integrate(|x| x[0], &cube).unwrap())))
    });
    group.bench_function("hand_loop", |b| {
        let mut buf = vec![0.0; 256 * 8];
        b.iter(|| {
            for s in &samplers {
                let (mut sum, mut sum2) = (0.0, 0.0);
                for start in (0..N).step_by(256) {
                    s.fill(start, &mut buf);
                    for p in buf.chunks_exact(8) {
                        sum += p[0];
                        sum2 += p[0] * p[0];
                    }
                }
                black_box((sum, sum2));
            }
        })
    });
    group.finish();
}

/// Keister's integrand in d = 3 to `±10⁻³` with the `net` criterion on Sobol points (16384
/// points at seed 1; QMCPy's `CubQMCSobolG` takes 16384 as well, see
/// `scripts/qmcpy_tolerance.py`), and to `±10⁻²` with the `clt` criterion on iid points.
fn tolerance(c: &mut Criterion) {
    let f = TestFunction::new(Family::Keister, 3, &[], &[]).unwrap();
    let cube = BoxDomain::unit(3).unwrap();
    let mut group = c.benchmark_group("tolerance_keister_d3");
    for (kind, name, abs) in [
        (SamplerKind::Sobol, "net_1e-3", 1e-3),
        (SamplerKind::Uniform, "clt_1e-2", 1e-2),
    ] {
        let run = Integrator::new(kind, 1).seed(1).tolerance(abs, 0.0);
        for (threads, pool) in one_and_all_threads().expect("thread pools") {
            group.bench_function(BenchmarkId::new(name, format!("{threads}t")), |b| {
                b.iter(|| pool.install(|| black_box(run.integrate(|x| f.eval(x), &cube).unwrap())))
            });
        }
    }
    group.finish();
}

fn blocks(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("test_function_blocks");
    for (family, dim, a, n) in [
        (Family::Keister, 3, 0.0, N),
        (Family::Gaussian, 8, 10.0, N),
        (Family::Ridge, 4, 10.0, N / 16),
    ] {
        let f = TestFunction::new(family, dim, &[a], &[0.5]).unwrap();
        let point = FnIntegrand::new(dim, |x: &[f64]| f.eval(x));
        let run = Integrator::new(SamplerKind::Sobol, n).replicates(2);
        group.throughput(Throughput::Elements(2 * n));
        group.bench_function(BenchmarkId::new(family.name(), "point"), |b| {
            b.iter(|| pool.install(|| black_box(run.run(&point).unwrap())))
        });
        group.bench_function(BenchmarkId::new(family.name(), "block"), |b| {
            b.iter(|| pool.install(|| black_box(run.run(&f).unwrap())))
        });
    }
    group.finish();
}

criterion_group!(benches, genz, overhead, tolerance, blocks);
criterion_main!(benches);
