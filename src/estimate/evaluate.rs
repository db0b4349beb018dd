//! Evaluating a point estimator over ranges of points, in parallel, deterministically.
//!
//! Points are cut into fixed chunks of `CHUNK` points, whatever the number of threads; each chunk
//! is summarized in blocks of `BLOCK` points ([`MeanVar::from_slice`]) and the chunks of a range
//! merge pairwise in chunk order, so every result is bit-identical for any thread count. Each
//! worker keeps its buffers from chunk to chunk: nothing is allocated per point.

use super::block::{BLOCK, Failed, eval_block_under};
use super::error::IntegrateError;
use super::integrator::NonFinitePolicy;
use super::mean_var::MeanVar;
use super::point_estimator::{BadSample, PointEstimator};
use crate::sampler::Sampler;
use crate::work::{Executor, WorkError};
use rayon::prelude::*;

/// Points per parallel task: small enough that a range of `10⁵` points keeps two threads busy,
/// large enough that the task's overhead is a few per cent of its work.
pub(crate) const CHUNK: u64 = 1024;

/// What a range of one replicate's points added up to: per-output accumulators and the count of
/// non-finite values left out.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Accumulated {
    pub acc: Vec<MeanVar>,
    pub nonfinite: u64,
}

impl Accumulated {
    /// Nothing yet, for `k` outputs.
    pub fn empty(k: usize) -> Self {
        Accumulated {
            acc: vec![MeanVar::new(); k],
            nonfinite: 0,
        }
    }

    /// Adds what `other` accumulated (a later range of the same replicate).
    pub fn merge(&mut self, other: &Accumulated) {
        for (a, b) in self.acc.iter_mut().zip(&other.acc) {
            a.merge(b);
        }
        self.nonfinite += other.nonfinite;
    }

    /// The chunks' accumulators merged pairwise, in chunk order.
    fn pairwise(chunks: &[Accumulated], k: usize) -> Accumulated {
        Accumulated {
            acc: (0..k)
                .map(|j| {
                    let column: Vec<MeanVar> = chunks.iter().map(|c| c.acc[j]).collect();
                    MeanVar::merge_pairwise(&column)
                })
                .collect(),
            nonfinite: chunks.iter().map(|c| c.nonfinite).sum(),
        }
    }
}

/// One worker's buffers: a block's points and values (row-major), the values of the kept
/// points by output, and the estimator's scratch space.
struct Buffers {
    points: Vec<f64>,
    values: Vec<f64>,
    columns: Vec<f64>,
    scratch: Vec<f64>,
}

impl Buffers {
    fn new(est: &(impl PointEstimator + ?Sized)) -> Self {
        let (dim, k) = (est.dim(), est.outputs());
        Buffers {
            points: vec![0.0; BLOCK * dim],
            values: vec![0.0; BLOCK * k],
            columns: vec![0.0; BLOCK * k],
            scratch: vec![0.0; est.scratch_len()],
        }
    }
}

/// Points `start..end` of every sampler in `samplers` (one per replicate): each replicate's
/// accumulators, for each of `ranges`, the blocks computed by `exec`.
///
/// The chunks of a replicate's range are reduced by the same tree as
/// [`MeanVar::merge_pairwise`] (the left half holds `⌈c/2⌉` chunks), evaluated as it is
/// walked: the memory is the depth of the tree, not the number of chunks, so a range of any
/// length runs in constant memory per replicate and gives the same bits as merging a table of
/// every chunk. The **blocks** of the work are the tree's nodes at a depth that depends on the
/// number of trees and chunks alone ([`Plan`]): `exec` computes them wherever it computes, and
/// the top of each tree is merged here, in block order, so the bits are the same for any
/// threads, shards or ranks.
///
/// # Errors
/// The first failing point's [`IntegrateError`], in (range, replicate, chunk) order; the
/// executor's errors.
pub(crate) fn evaluate_replicates(
    est: &(impl PointEstimator + ?Sized),
    samplers: &[impl Sampler],
    ranges: &[(u64, u64)],
    policy: NonFinitePolicy,
    exec: &impl Executor,
) -> Result<Vec<Vec<Accumulated>>, IntegrateError> {
    let plan = Plan::new(ranges, samplers.len());
    let blocks: Vec<Accumulated> = exec.blocks(plan.blocks.len(), &|b| {
        let Block { tree, c0, c1 } = plan.blocks[b];
        let (range, replicate) = (tree / samplers.len(), tree % samplers.len());
        reduce_chunks(est, &samplers[replicate], ranges[range], (c0, c1), policy)
    })?;
    for (b, a) in blocks.iter().enumerate() {
        plan.check(b, a, ranges, samplers.len(), (est.outputs(), policy))?;
    }
    let mut blocks = blocks.into_iter();
    Ok(ranges
        .iter()
        .map(|&(start, end)| {
            (0..samplers.len())
                .map(|_| plan.reduce(0, chunk_count(start, end), &mut blocks))
                .collect()
        })
        .collect())
}

/// A block of the work: chunks `c0..c1` of one tree (a replicate's range).
#[derive(Clone, Copy, Debug)]
struct Block {
    tree: usize,
    c0: u64,
    c1: u64,
}

/// How the work of some ranges of some replicates is cut into blocks: every tree (range ×
/// replicate, range-major) is cut into the nodes of at most `most` chunks whose parents have
/// more, with `most` chosen from the total so that the run has about [`TARGET_BLOCKS`] blocks of
/// about equal work (within a factor of two), whatever the ranges' lengths. A shard or rank
/// given a contiguous run of blocks then gets its share of the work.
struct Plan {
    most: u64,
    blocks: Vec<Block>,
}

/// About how many blocks a run is cut into: enough for a thousand shards or ranks, few enough
/// that the blocks' results are a small message.
const TARGET_BLOCKS: u64 = 1024;

impl Plan {
    fn new(ranges: &[(u64, u64)], replicates: usize) -> Self {
        let total: u64 = ranges
            .iter()
            .map(|&(a, b)| chunk_count(a, b).saturating_mul(replicates as u64))
            .fold(0, u64::saturating_add);
        let most = total.div_ceil(TARGET_BLOCKS).max(1);
        let mut blocks = Vec::new();
        for (range, &(start, end)) in ranges.iter().enumerate() {
            for replicate in 0..replicates {
                let tree = range * replicates + replicate;
                Self::cut(tree, 0, chunk_count(start, end), most, &mut blocks);
            }
        }
        Plan { most, blocks }
    }

    /// The nodes of the tree of chunks `c0..c1` of at most `most` chunks whose parents have
    /// more.
    fn cut(tree: usize, c0: u64, c1: u64, most: u64, out: &mut Vec<Block>) {
        if c1 - c0 <= most {
            out.push(Block { tree, c0, c1 });
        } else {
            let mid = c0 + (c1 - c0).div_ceil(2);
            Self::cut(tree, c0, mid, most, out);
            Self::cut(tree, mid, c1, most, out);
        }
    }

    /// The top of the tree of chunks `c0..c1` merged from its blocks, taken in order.
    fn reduce(
        &self,
        c0: u64,
        c1: u64,
        blocks: &mut impl Iterator<Item = Accumulated>,
    ) -> Accumulated {
        if c1 - c0 <= self.most {
            return blocks.next().expect("one block per node");
        }
        let mid = c0 + (c1 - c0).div_ceil(2);
        let mut left = self.reduce(c0, mid, blocks);
        left.merge(&self.reduce(mid, c1, blocks));
        left
    }

    /// Checks that block `b`'s result can be this block's: one accumulator per output, each
    /// holding every point of the block not counted non-finite. A block read from a record
    /// edited by hand or written by another run is refused, not merged.
    fn check(
        &self,
        b: usize,
        a: &Accumulated,
        ranges: &[(u64, u64)],
        replicates: usize,
        (k, policy): (usize, NonFinitePolicy),
    ) -> Result<(), WorkError> {
        let Block { tree, c0, c1 } = self.blocks[b];
        let (start, end) = ranges[tree / replicates];
        let points = chunk_range(start, end, c0).0.min(end)..chunk_range(start, end, c1).0.min(end);
        let points = points.end - points.start;
        let fits = a.acc.len() == k
            && a.nonfinite <= points
            && (a.nonfinite == 0 || policy == NonFinitePolicy::Drop)
            && a.acc.iter().all(|m| m.count() == points - a.nonfinite);
        if fits {
            Ok(())
        } else {
            Err(WorkError::Decode {
                step: 0,
                index: b,
                reason: format!(
                    "it holds {} outputs of counts {:?} and {} non-finite values, for {k} outputs of a block of {points} points",
                    a.acc.len(),
                    a.acc.iter().map(MeanVar::count).collect::<Vec<_>>(),
                    a.nonfinite
                ),
            })
        }
    }
}

/// Chunks below this many are reduced on one thread, with one set of buffers.
const SERIAL_CHUNKS: u64 = 8;

/// Chunks `c0..c1` of `range`, reduced by [`MeanVar::merge_pairwise`]'s tree.
fn reduce_chunks(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    range: (u64, u64),
    (c0, c1): (u64, u64),
    policy: NonFinitePolicy,
) -> Result<Accumulated, IntegrateError> {
    if c1 - c0 <= SERIAL_CHUNKS {
        let mut buffers = Buffers::new(est);
        return reduce_serial(est, sampler, range, (c0, c1), policy, &mut buffers);
    }
    let mid = c0 + (c1 - c0).div_ceil(2);
    let (left, right) = rayon::join(
        || reduce_chunks(est, sampler, range, (c0, mid), policy),
        || reduce_chunks(est, sampler, range, (mid, c1), policy),
    );
    let mut left = left?;
    left.merge(&right?);
    Ok(left)
}

/// [`reduce_chunks`] on the calling thread.
fn reduce_serial(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    range: (u64, u64),
    (c0, c1): (u64, u64),
    policy: NonFinitePolicy,
    buffers: &mut Buffers,
) -> Result<Accumulated, IntegrateError> {
    match c1 - c0 {
        0 => Ok(Accumulated::empty(est.outputs())),
        1 => {
            let (a, b) = chunk_range(range.0, range.1, c0);
            run_chunk(est, sampler, a, b, policy, buffers)
        }
        n => {
            let mid = c0 + n.div_ceil(2);
            let mut left = reduce_serial(est, sampler, range, (c0, mid), policy, buffers)?;
            left.merge(&reduce_serial(
                est,
                sampler,
                range,
                (mid, c1),
                policy,
                buffers,
            )?);
            Ok(left)
        }
    }
}

/// The values of the points of a Gray-code-ordered base-2 digital sequence (point `i` is the
/// net's point `gray(i) = i ⊕ (i >> 1)`, as [`Sobol`](crate::sampler::Sobol)) that form the
/// net points `start..start + len` in natural order, in parallel. `start` is 0 or a power of
/// two at least `len`, and `len` a power of two, so that those points are the sequence's points
/// `start..start + len` too.
///
/// The values are laid out in blocks of `B = min(CHUNK, len)` net points: block `b` holds
/// output `j` of net point `start + b·B + t` at `out[b·B·k + j·B + t]` (for one output, plain
/// natural order). Block `b` is the Gray image of the sequence's chunk `gray⁻¹(start/B + b)`:
/// the workers write disjoint blocks, with no scatter pass and no copy.
///
/// # Errors
/// The first failing point's [`IntegrateError`], in block order.
pub(crate) fn evaluate_natural(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    start: u64,
    out: &mut [f64],
    exec: &impl Executor,
) -> Result<(), IntegrateError> {
    let k = est.outputs();
    let len = out.len() / k;
    debug_assert!(len.is_power_of_two() && (start == 0 || start as usize >= len));
    let block = (CHUNK as usize).min(len);
    if exec.local_only() {
        // Every block here: written in place.
        let results: Vec<Result<(), IntegrateError>> = out
            .par_chunks_mut(block * k)
            .enumerate()
            .map_init(
                || Buffers::new(est),
                |b, (rel, values)| natural_block(est, sampler, start, rel, values, b),
            )
            .collect();
        return results.into_iter().collect();
    }
    let blocks: Vec<Vec<f64>> = exec.blocks(len / block, &|rel| {
        let mut values = vec![0.0; block * k];
        natural_block(
            est,
            sampler,
            start,
            rel,
            &mut values,
            &mut Buffers::new(est),
        )?;
        Ok::<_, IntegrateError>(values)
    })?;
    for (dst, src) in out.chunks_exact_mut(block * k).zip(&blocks) {
        dst.copy_from_slice(src);
    }
    Ok(())
}

/// Block `rel` of [`evaluate_natural`]'s layout into `values` (`B·k` of them).
fn natural_block(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    start: u64,
    rel: usize,
    values: &mut [f64],
    b: &mut Buffers,
) -> Result<(), IntegrateError> {
    let (dim, k) = (est.dim(), est.outputs());
    let block = values.len() / k;
    let bits = block.trailing_zeros();
    let chunk = inverse_gray((start >> bits) + rel as u64);
    let first = chunk << bits;
    // Bit `bits − 1` of the Gray code mixes in the chunk's lowest bit.
    let flip = ((chunk & 1) as usize) << (bits.max(1) - 1) & (block - 1);
    let mut t = 0;
    while t < block {
        let m = BLOCK.min(block - t);
        let pts = &mut b.points[..m * dim];
        sampler.fill(first + t as u64, pts);
        let vals = &mut b.values[..m * k];
        eval_block_under(
            est,
            pts,
            &mut b.scratch,
            vals,
            NonFinitePolicy::Error,
            &mut 0,
        )
        .map_err(failed)?;
        for (p, row) in vals.chunks_exact(k).enumerate() {
            let local = t + p;
            let place = (local ^ (local >> 1)) ^ flip;
            for (j, &v) in row.iter().enumerate() {
                values[j * block + place] = v;
            }
        }
        t += m;
    }
    Ok(())
}

/// The index whose Gray code is `g`: the prefix XOR `g ⊕ g>>1 ⊕ g>>2 ⊕ …`.
fn inverse_gray(mut g: u64) -> u64 {
    let mut shift = 1;
    while shift < 64 {
        g ^= g >> shift;
        shift <<= 1;
    }
    g
}

/// Evaluates every point of one design on the calling thread: per-output accumulators (chunks
/// merged pairwise, exactly as the integrator merges them) and the non-finite count.
///
/// The building block for studies that run many small designs in parallel (one per task),
/// such as convergence sweeps.
///
/// # Errors
/// [`IntegrateError::NonFinite`] and [`IntegrateError::ZeroPdf`] as for
/// [`Integrator::run`](super::Integrator::run).
pub fn evaluate_design(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    policy: NonFinitePolicy,
) -> Result<(Vec<MeanVar>, u64), IntegrateError> {
    let n = sampler.num_points();
    let mut buffers = Buffers::new(est);
    let parts = (0..chunk_count(0, n))
        .map(|c| {
            let (a, b) = chunk_range(0, n, c);
            run_chunk(est, sampler, a, b, policy, &mut buffers)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let total = Accumulated::pairwise(&parts, est.outputs());
    Ok((total.acc, total.nonfinite))
}

/// The chunks of `start..end`.
fn chunk_count(start: u64, end: u64) -> u64 {
    (end - start).div_ceil(CHUNK)
}

/// Chunk `c` of `start..end`.
fn chunk_range(start: u64, end: u64, c: u64) -> (u64, u64) {
    let a = start + c * CHUNK;
    (a, (a + CHUNK).min(end))
}

/// The error of a bad sample, naming its point.
fn failed(Failed { point, sample }: Failed) -> IntegrateError {
    match sample {
        BadSample::NonFinite(value) => IntegrateError::NonFinite { point, value },
        BadSample::ZeroPdf { f } => IntegrateError::ZeroPdf { point, f },
    }
}

/// Evaluates points `start..end` of `sampler`: per-output accumulators and the non-finite count.
///
/// Values are evaluated a block of [`BLOCK`] points at a time
/// ([`PointEstimator::eval_block`]), summarized exactly by two passes per output
/// ([`MeanVar::from_slice`]) and merged into the chunk's accumulators: no division and no
/// allocation per sample.
fn run_chunk(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    start: u64,
    end: u64,
    policy: NonFinitePolicy,
    b: &mut Buffers,
) -> Result<Accumulated, IntegrateError> {
    let dim = est.dim();
    let k = est.outputs();
    let mut total = Accumulated::empty(k);
    let mut i = start;
    while i < end {
        let m = (BLOCK as u64).min(end - i) as usize;
        let pts = &mut b.points[..m * dim];
        sampler.fill(i, pts);
        let vals = &mut b.values[..m * k];
        let finite =
            eval_block_under(est, pts, &mut b.scratch, vals, policy, &mut 0).map_err(failed)?;
        // Under the drop policy the rows left NaN are left out; the others are summarized
        // by output in their order.
        if k == 1 && finite {
            total.acc[0].merge(&MeanVar::from_slice(vals));
        } else {
            let mut kept = 0;
            for row in vals.chunks_exact(k) {
                if row.iter().all(|v| v.is_finite()) {
                    for (j, &v) in row.iter().enumerate() {
                        b.columns[j * BLOCK + kept] = v;
                    }
                    kept += 1;
                } else {
                    total.nonfinite += 1;
                }
            }
            for (j, a) in total.acc.iter_mut().enumerate() {
                a.merge(&MeanVar::from_slice(
                    &b.columns[j * BLOCK..j * BLOCK + kept],
                ));
            }
        }
        i += m as u64;
    }
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_gray_inverts_gray() {
        for i in [0u64, 1, 2, 3, 1023, 1024, 123_456_789, u64::MAX] {
            assert_eq!(inverse_gray(i ^ (i >> 1)), i);
        }
    }
}
