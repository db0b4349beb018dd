//! VEGAS, VEGAS+ and MISER: evaluations per second on the 8-D Gaussian peak of the vegas
//! comparison (`scripts/vegas_side_by_side.py`), one iteration of 10⁵ evaluations after the map
//! is trained, on one thread and all; MISER on the same peak.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mcint::adaptive::{Miser, Vegas};
use mcint::estimate::FnIntegrand;
use mcint::experiment::functions::{Family, TestFunction};
use mcint::experiment::threads::one_and_all_threads;
use std::hint::black_box;

const EVALS: u64 = 100_000;

fn peak(c: &mut Criterion) {
    let f = TestFunction::new(Family::Gaussian, 8, &[10.0], &[0.5]).unwrap();
    let est = FnIntegrand::new(8, |x: &[f64]| f.eval(x));
    let mut group = c.benchmark_group("adaptive_gaussian_peak_d8");
    group.sample_size(20);
    for (name, beta) in [("vegas", 0.0), ("vegas+", 0.75)] {
        // One kept iteration through a map trained by five warm-up iterations.
        let map = Vegas::new(EVALS)
            .beta(beta)
            .warmup(5)
            .iterations(1)
            .run(&est)
            .unwrap()
            .map;
        let one = Vegas::new(EVALS)
            .beta(beta)
            .warmup(0)
            .iterations(1)
            .map(map);
        let evals = one.run(&est).unwrap().evaluations;
        group.throughput(Throughput::Elements(evals));
        for (threads, pool) in one_and_all_threads().expect("thread pools") {
            group.bench_function(BenchmarkId::new(name, format!("{threads}t")), |b| {
                b.iter(|| pool.install(|| black_box(one.run(&est).unwrap())))
            });
        }
    }
    let miser = Miser::new(10 * EVALS);
    group.throughput(Throughput::Elements(10 * EVALS));
    for (threads, pool) in one_and_all_threads().expect("thread pools") {
        group.bench_function(BenchmarkId::new("miser", format!("{threads}t")), |b| {
            b.iter(|| pool.install(|| black_box(miser.run(&est).unwrap())))
        });
    }
    group.finish();
}

criterion_group!(benches, peak);
criterion_main!(benches);
