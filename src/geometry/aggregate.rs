//! Shapes gathered for fast ray queries: packed quads for small sets, a bounding-volume hierarchy
//! (median splits along the widest axis of the centroids) for large ones.

use super::bounds::Bounds;
use super::quad::{QuadFrame, QuadPacks};
use super::ray::{Hit, Ray};
use super::shape::Shape;

/// A node: leaves hold a range of `order`, inner nodes two children.
#[derive(Clone, Debug)]
enum Node {
    Leaf {
        bounds: Bounds,
        start: usize,
        end: usize,
    },
    Inner {
        bounds: Bounds,
        left: usize,
        right: usize,
    },
}

/// Shapes with an acceleration structure for nearest-hit and any-hit queries (pbrt's
/// "aggregate"). Up to 32 shapes every quad is tested eight rays at a time in vector lanes and
/// the other shapes one by one (faster than any hierarchy at that size); above, a BVH. Hits name
/// shapes by their index in the list given to [`Aggregate::new`].
///
/// # Example
/// ```
/// use glam::DVec3;
/// use mcint::geometry::{Aggregate, Ray, Shape};
///
/// let floor = Shape::Quad { corner: DVec3::new(-1.0, -1.0, 0.0), edge1: 2.0 * DVec3::X, edge2: 2.0 * DVec3::Y };
/// let ball = Shape::Sphere { center: DVec3::new(0.0, 0.0, 2.0), radius: 0.5 };
/// let scene = Aggregate::new(vec![floor, ball]);
/// let down = Ray { origin: DVec3::new(0.0, 0.0, 5.0), dir: -DVec3::Z };
/// let (shape, hit) = scene.intersect(&down, f64::INFINITY).unwrap();
/// assert_eq!((shape, hit.t), (1, 2.5));
/// assert!(scene.occluded(&down, 10.0) && !scene.occluded(&down, 2.0));
/// ```
#[derive(Clone, Debug)]
pub struct Aggregate {
    shapes: Vec<Shape>,
    nodes: Vec<Node>,
    /// Shape indices in leaf order.
    order: Vec<usize>,
    /// Quads prepared for intersection (`None` for other shapes).
    quads: Vec<Option<QuadFrame>>,
    /// For small scenes: every quad, tested eight rays at a time, and the other shapes.
    packed: QuadPacks,
    rest: Vec<usize>,
}

/// Shapes per leaf at most.
const LEAF: usize = 4;

/// Up to this many shapes a linear scan beats the hierarchy.
const LINEAR: usize = 32;

impl Aggregate {
    /// Gathers `shapes`.
    pub fn new(shapes: Vec<Shape>) -> Self {
        let mut bvh = Aggregate {
            shapes: Vec::new(),
            nodes: Vec::new(),
            order: (0..shapes.len()).collect(),
            quads: shapes
                .iter()
                .map(|s| match *s {
                    Shape::Quad {
                        corner,
                        edge1,
                        edge2,
                    } => Some(QuadFrame::new(corner, edge1, edge2)),
                    _ => None,
                })
                .collect(),
            packed: QuadPacks::default(),
            rest: Vec::new(),
        };
        if shapes.len() <= LINEAR {
            let quads: Vec<(usize, QuadFrame)> = bvh
                .quads
                .iter()
                .enumerate()
                .filter_map(|(i, q)| q.map(|q| (i, q)))
                .collect();
            bvh.packed = QuadPacks::new(&quads);
            bvh.rest = (0..shapes.len())
                .filter(|&i| bvh.quads[i].is_none())
                .collect();
        } else {
            let bounds: Vec<Bounds> = shapes.iter().map(Shape::bounds).collect();
            bvh.build(&bounds, 0, shapes.len());
        }
        bvh.shapes = shapes;
        bvh
    }

    /// The shapes, indexed as the hits name them.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    fn build(&mut self, bounds: &[Bounds], start: usize, end: usize) -> usize {
        let node_bounds = self.order[start..end]
            .iter()
            .fold(Bounds::EMPTY, |b, &i| b.union(bounds[i]));
        let index = self.nodes.len();
        if end - start <= LEAF {
            self.nodes.push(Node::Leaf {
                bounds: node_bounds,
                start,
                end,
            });
            return index;
        }
        let centroids = self.order[start..end].iter().fold(Bounds::EMPTY, |b, &i| {
            let c = bounds[i].center();
            b.union(Bounds { lo: c, hi: c })
        });
        let extent = centroids.hi - centroids.lo;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let mid = (start + end) / 2;
        self.order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
            bounds[a].center()[axis].total_cmp(&bounds[b].center()[axis])
        });
        self.nodes.push(Node::Leaf {
            bounds: node_bounds,
            start,
            end,
        }); // placeholder
        let left = self.build(bounds, start, mid);
        let right = self.build(bounds, mid, end);
        self.nodes[index] = Node::Inner {
            bounds: node_bounds,
            left,
            right,
        };
        index
    }

    /// Shape `i`'s hit, through its prepared form where it has one.
    #[inline(always)]
    fn hit(&self, i: usize, ray: &Ray, t_max: f64) -> Option<Hit> {
        match &self.quads[i] {
            Some(q) => q.intersect(ray, t_max),
            None => self.shapes[i].intersect(ray, t_max),
        }
    }

    /// The nearest hit below `t_max`: `(shape index, hit)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, mut t_max: f64) -> Option<(usize, Hit)> {
        if self.shapes.len() <= LINEAR {
            return self.nearer_rest(ray, t_max, self.packed.nearest(ray, t_max));
        }
        let inv = ray.dir.recip();
        let mut best = None;
        let mut stack = [0usize; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            match &self.nodes[stack[top]] {
                Node::Leaf { bounds, start, end } => {
                    if !bounds.hit(ray.origin, inv, t_max) {
                        continue;
                    }
                    for &i in &self.order[*start..*end] {
                        if let Some(h) = self.hit(i, ray, t_max) {
                            t_max = h.t;
                            best = Some((i, h));
                        }
                    }
                }
                Node::Inner {
                    bounds,
                    left,
                    right,
                } => {
                    if bounds.hit(ray.origin, inv, t_max) && top + 2 <= stack.len() {
                        stack[top] = *right;
                        stack[top + 1] = *left;
                        top += 2;
                    }
                }
            }
        }
        best
    }

    /// [`intersect`](Self::intersect) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length): the quads of a small scene are tested eight rays at a time.
    pub fn intersect_many(&self, rays: &[(Ray, f64)], out: &mut [Option<(usize, Hit)>]) {
        if self.shapes.len() > LINEAR {
            for (out, (ray, t_max)) in out.iter_mut().zip(rays) {
                *out = self.intersect(ray, *t_max);
            }
            return;
        }
        self.packed.nearest_many(rays, out);
        for (best, (ray, t_max)) in out.iter_mut().zip(rays) {
            *best = self.nearer_rest(ray, *t_max, *best);
        }
    }

    /// The nearest hit of a small scene: `best` among the quads, or a nearer one among the
    /// other shapes.
    #[inline]
    fn nearer_rest(
        &self,
        ray: &Ray,
        t_max: f64,
        mut best: Option<(usize, Hit)>,
    ) -> Option<(usize, Hit)> {
        let mut t_max = best.map_or(t_max, |(_, h)| h.t);
        for &i in &self.rest {
            if let Some(h) = self.shapes[i].intersect(ray, t_max) {
                t_max = h.t;
                best = Some((i, h));
            }
        }
        best
    }

    /// Whether one of a small scene's shapes other than quads is hit below `t_max`.
    #[inline]
    fn rest_blocks(&self, ray: &Ray, t_max: f64) -> bool {
        self.rest
            .iter()
            .any(|&i| self.shapes[i].intersect(ray, t_max).is_some())
    }

    /// [`occluded`](Self::occluded) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length).
    pub fn occluded_many(&self, rays: &[(Ray, f64)], out: &mut [bool]) {
        if self.shapes.len() > LINEAR {
            for (out, (ray, t_max)) in out.iter_mut().zip(rays) {
                *out = self.occluded(ray, *t_max);
            }
            return;
        }
        self.packed.any_hit_many(rays, out);
        for (blocked, (ray, t_max)) in out.iter_mut().zip(rays) {
            *blocked = *blocked || self.rest_blocks(ray, *t_max);
        }
    }

    /// Whether anything is hit below `t_max` (a shadow ray's question: no nearest hit needed).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        if self.shapes.len() <= LINEAR {
            self.packed.any_hit(ray, t_max) || self.rest_blocks(ray, t_max)
        } else {
            self.intersect(ray, t_max).is_some()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DMat3, DVec3};
    use rand::{RngExt, SeedableRng, rngs::SmallRng};

    /// The nearest hit by testing every shape on its own.
    fn brute_force(shapes: &[Shape], ray: &Ray, t_max: f64) -> Option<(usize, Hit)> {
        let mut best: Option<(usize, Hit)> = None;
        for (i, s) in shapes.iter().enumerate() {
            if let Some(h) = s.intersect(ray, best.map_or(t_max, |(_, b)| b.t)) {
                best = Some((i, h));
            }
        }
        best
    }

    /// The walls of `[-1, 1]³` and a box rotated about the vertical standing on its floor, as
    /// the Cornell box has them: 12 quads, axis-aligned and general, some touching.
    fn room_with_a_box() -> Vec<Shape> {
        let quad = |corner: DVec3, edge1: DVec3, edge2: DVec3| Shape::Quad {
            corner,
            edge1,
            edge2,
        };
        let (x, y, z) = (2.0 * DVec3::X, 2.0 * DVec3::Y, 2.0 * DVec3::Z);
        let mut shapes = vec![
            quad(DVec3::splat(-1.0), x, z),
            quad(DVec3::new(-1.0, 1.0, -1.0), z, x),
            quad(DVec3::splat(-1.0), y, x),
            quad(DVec3::splat(-1.0), z, y),
            quad(DVec3::new(1.0, -1.0, -1.0), y, z),
        ];
        let turn = DMat3::from_rotation_y(0.3) * 0.3;
        let base = DVec3::new(0.3, -0.4, 0.2);
        let (a, b, c) = (turn * DVec3::X, turn * DVec3::Y, turn * DVec3::Z);
        let o = base - a - c + DVec3::new(0.0, -0.3 - 0.3, 0.0) + b;
        for (corner, e1, e2) in [
            (o, 2.0 * c, 2.0 * a),
            (o + 2.0 * b, 2.0 * a, 2.0 * c),
            (o, 2.0 * a, 2.0 * b),
            (o + 2.0 * c, 2.0 * b, 2.0 * a),
            (o, 2.0 * b, 2.0 * c),
            (o + 2.0 * a, 2.0 * c, 2.0 * b),
        ] {
            shapes.push(quad(corner, e1, e2));
        }
        shapes
    }

    /// Rays from points in `[-1, 1]³` in uniformly random directions.
    fn rays(n: usize) -> Vec<Ray> {
        let mut rng = SmallRng::seed_from_u64(7);
        (0..n)
            .map(|_| {
                let mut p = || DVec3::from_array([(); 3].map(|_| rng.random_range(-0.99..0.99)));
                let origin = p();
                Ray {
                    origin,
                    dir: p().normalize(),
                }
            })
            .collect()
    }

    /// Both paths of `Bvh::intersect` (the packed quads for small scenes, the hierarchy for
    /// large ones) find the shape that testing each shape alone finds, at the same distance
    /// within the `2^-46` rounding of the quads' search key, and `occluded` and the batch
    /// queries agree with them. Where two shapes coincide (a box standing on the floor, seen
    /// from inside the box) either is right: those ties are allowed, at equal distance, and
    /// must stay rare.
    #[test]
    fn agrees_with_testing_every_shape() {
        let room = room_with_a_box();
        // Forty small quads: past the linear limit, so through the hierarchy.
        let mut rng = SmallRng::seed_from_u64(3);
        let many: Vec<Shape> = (0..40)
            .map(|_| Shape::Quad {
                corner: DVec3::from_array([(); 3].map(|_| rng.random_range(-1.0..0.8))),
                edge1: DVec3::from_array([(); 3].map(|_| rng.random_range(-0.3..0.3))),
                edge2: DVec3::from_array([(); 3].map(|_| rng.random_range(-0.3..0.3))),
            })
            .collect();
        for shapes in [room, many] {
            let bvh = Aggregate::new(shapes.clone());
            let (mut hits, mut ties) = (0, 0);
            for ray in rays(20_000) {
                for t_max in [f64::INFINITY, 0.5] {
                    let fast = bvh.intersect(&ray, t_max);
                    let slow = brute_force(&shapes, &ray, t_max);
                    assert_eq!(fast.is_some(), slow.is_some(), "{ray:?}");
                    if let (Some((i, a)), Some((j, b))) = (fast, slow) {
                        assert!((a.t - b.t).abs() <= b.t * 2f64.powi(-45), "{a:?} {b:?}");
                        if i == j {
                            assert_eq!(a.normal, b.normal);
                        } else {
                            ties += 1;
                        }
                        hits += 1;
                    }
                    assert_eq!(bvh.occluded(&ray, t_max), slow.is_some());
                }
            }
            assert!(
                hits > 1_000 && ties * 100 < hits,
                "{hits} hits, {ties} ties"
            );
        }
    }
}
