//! Sampler throughput: block fill of 2^16 points in d = 2 and d = 16 for every sampler, and
//! random access (`point`) in a scattered order for the sequences (coherent vs incoherent
//! access, as sobol_burley benches it). Throughput is in coordinates. Also the centered
//! discrepancy of 4096 points in d = 4.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mcint::sampler::{Sampler, SamplerKind};
use std::hint::black_box;

const N: u64 = 1 << 16;

fn fill(c: &mut Criterion) {
    let mut group = c.benchmark_group("fill");
    for dim in [2usize, 16] {
        for kind in SamplerKind::ALL {
            // The stratified sampler needs n = m^d: 2^16 is a square and a 16th power.
            let sampler = kind.build(dim, N, 1).unwrap();
            let mut buf = vec![0.0; 256 * dim];
            group.throughput(Throughput::Elements(N * dim as u64));
            group.bench_function(BenchmarkId::new(kind.name(), dim), |b| {
                b.iter(|| {
                    for start in (0..N).step_by(256) {
                        sampler.fill(start, &mut buf);
                        black_box(&buf);
                    }
                })
            });
        }
    }
    group.finish();
}

fn random_access(c: &mut Criterion) {
    let mut group = c.benchmark_group("point");
    let dim = 16;
    for kind in SamplerKind::ALL {
        let sampler = kind.build(dim, N, 1).unwrap();
        let mut p = vec![0.0; dim];
        group.throughput(Throughput::Elements(4096 * dim as u64));
        group.bench_function(BenchmarkId::new(kind.name(), dim), |b| {
            b.iter(|| {
                // An odd stride visits indices in a scattered order.
                for k in 0..4096u64 {
                    sampler.point((k * 40503) % N, &mut p);
                    black_box(&p);
                }
            })
        });
    }
    group.finish();
}

fn discrepancy(c: &mut Criterion) {
    use mcint::discrepancy::{DiscrepancyKind, discrepancy};
    let s = SamplerKind::Sobol.build(4, 4096, 1).unwrap();
    let mut pts = vec![0.0; 4 * 4096];
    s.fill(0, &mut pts);
    c.bench_function("centered_discrepancy_4096_d4", |b| {
        b.iter(|| black_box(discrepancy(&pts, 4, DiscrepancyKind::Centered).unwrap()))
    });
}

criterion_group!(benches, fill, random_access, discrepancy);
criterion_main!(benches);
