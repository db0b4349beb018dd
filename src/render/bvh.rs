//! A bounding-volume hierarchy over shapes: median splits along the widest axis of the centroids.

use super::geometry::{Bounds, Hit, Ray, Shape};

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
}

/// Shapes per leaf at most.
const LEAF: usize = 4;

/// Up to this many shapes a linear scan beats the hierarchy.
const LINEAR: usize = 32;

impl Bvh {
    /// Builds the hierarchy over `shapes`.
    pub fn new(shapes: &[Shape]) -> Self {
        let mut bvh = Bvh {
            nodes: Vec::new(),
            order: (0..shapes.len()).collect(),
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
    pub fn intersect(&self, shapes: &[Shape], ray: &Ray, mut t_max: f64) -> Option<(usize, Hit)> {
        if shapes.len() <= LINEAR {
            let mut best = None;
            for (i, p) in shapes.iter().enumerate() {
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
                        if let Some(h) = shapes[i].intersect(ray, t_max) {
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
