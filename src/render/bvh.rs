//! A bounding-volume hierarchy over shapes: median splits along the widest axis of the centroids.

use super::geometry::{Bounds, Hit, Ray, Shape};
use glam::DVec3;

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

/// A BVH over a list of shapes (indices into the caller's list).
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Shape indices in leaf order.
    order: Vec<usize>,
    /// The shapes prepared for intersection, in the caller's order.
    prims: Vec<Prim>,
}

/// Shapes per leaf at most.
const LEAF: usize = 4;

/// Up to this many shapes a linear scan beats the hierarchy.
const LINEAR: usize = 32;

/// A shape with what its intersection test needs precomputed.
#[derive(Clone, Copy, Debug)]
enum Prim {
    /// A parallelogram: `n = e₁ × e₂`, and dual vectors with `q · w₁`, `q · w₂` the coordinates of
    /// a point `corner + q` in the `(e₁, e₂)` basis.
    Quad {
        corner: DVec3,
        n: DVec3,
        unit_n: DVec3,
        w1: DVec3,
        w2: DVec3,
    },
    /// Any other shape, tested as is.
    Other(Shape),
}

impl Prim {
    fn new(s: &Shape) -> Prim {
        match *s {
            Shape::Quad {
                corner,
                edge1,
                edge2,
            } => {
                let n = edge1.cross(edge2);
                let n2 = n.length_squared();
                Prim::Quad {
                    corner,
                    n,
                    unit_n: n / n2.sqrt(),
                    w1: edge2.cross(n) / n2,
                    w2: n.cross(edge1) / n2,
                }
            }
            other => Prim::Other(other),
        }
    }

    #[inline(always)]
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        match self {
            Prim::Quad {
                corner,
                n,
                unit_n,
                w1,
                w2,
            } => {
                let denom = ray.dir.dot(*n);
                let t = (*corner - ray.origin).dot(*n) / denom;
                // NaN (a parallel ray) fails every comparison.
                if !(t > super::geometry::EPSILON && t < t_max) {
                    return None;
                }
                let q = ray.origin + t * ray.dir - *corner;
                let (a, b) = (q.dot(*w1), q.dot(*w2));
                ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b))
                    .then_some(Hit { t, normal: *unit_n })
            }
            Prim::Other(s) => s.intersect(ray, t_max),
        }
    }
}

impl Bvh {
    /// Builds the hierarchy over `shapes`.
    pub fn new(shapes: &[Shape]) -> Self {
        let mut bvh = Bvh {
            nodes: Vec::new(),
            order: (0..shapes.len()).collect(),
            prims: shapes.iter().map(Prim::new).collect(),
        };
        if !shapes.is_empty() {
            let bounds: Vec<Bounds> = shapes.iter().map(Shape::bounds).collect();
            bvh.build(&bounds, 0, shapes.len());
        }
        bvh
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

    /// The nearest hit below `t_max`: `(shape index, hit)`.
    pub fn intersect(&self, ray: &Ray, mut t_max: f64) -> Option<(usize, Hit)> {
        if self.prims.len() <= LINEAR {
            let mut best = None;
            for (i, p) in self.prims.iter().enumerate() {
                if let Some(h) = p.intersect(ray, t_max) {
                    t_max = h.t;
                    best = Some((i, h));
                }
            }
            return best;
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
                        if let Some(h) = self.prims[i].intersect(ray, t_max) {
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
}
