//! The path tracer: the Cornell box at 64 × 64, 4 spp, 7 bounces, with MIS direct light, on one
//! thread and on all threads (throughput in pixels).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mcint::experiment::scenes;
use mcint::experiment::threads::one_and_all_threads;
use mcint::render::{RenderOptions, render};
use std::hint::black_box;

fn cornell(c: &mut Criterion) {
    let scene = scenes::cornell().unwrap();
    let opts = RenderOptions::new(64, 64, 4);
    let mut group = c.benchmark_group("render_cornell");
    group.sample_size(10);
    group.throughput(Throughput::Elements(64 * 64));
    for (threads, pool) in one_and_all_threads().expect("thread pools") {
        group.bench_function(BenchmarkId::new("sobol", format!("{threads}t")), |b| {
            b.iter(|| pool.install(|| black_box(render(&scene, &opts, || {}).unwrap())))
        });
    }
    group.finish();
}

criterion_group!(benches, cornell);
criterion_main!(benches);
