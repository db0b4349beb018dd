//! The π estimate: samples per second on one thread and on all threads, per sampler.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mcint::experiment::pi::count_inside;
use mcint::experiment::threads::one_and_all_threads;
use mcint::sampler::SamplerKind;
use std::hint::black_box;

fn pi(c: &mut Criterion) {
    let n = 1u64 << 20;
    let mut group = c.benchmark_group("pi");
    group.throughput(Throughput::Elements(n));
    for (threads, pool) in one_and_all_threads().expect("thread pools") {
        for kind in SamplerKind::ALL {
            let sampler = kind.build(2, n, 1).unwrap();
            group.bench_function(BenchmarkId::new(kind.name(), format!("{threads}t")), |b| {
                b.iter(|| pool.install(|| black_box(count_inside(&sampler))))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, pi);
criterion_main!(benches);
