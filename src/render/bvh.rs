//! A bounding-volume hierarchy over shapes: median splits along the widest axis of the centroids.

use super::geometry::{Bounds, Hit, QuadFrame, QuadPacks, Ray, Shape};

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
    /// Quads prepared for intersection (`None` for other shapes).
    quads: Vec<Option<QuadFrame>>,
    /// For small scenes: every quad, packed four at a time, and the other shapes.
    packed: QuadPacks,
    rest: Vec<usize>,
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

    /// Shape `i`'s hit, through its prepared form where it has one.
    #[inline(always)]
    fn hit(&self, shapes: &[Shape], i: usize, ray: &Ray, t_max: f64) -> Option<Hit> {
        match &self.quads[i] {
            Some(q) => q.intersect(ray, t_max),
            None => shapes[i].intersect(ray, t_max),
        }
    }

    /// The nearest hit below `t_max`: `(shape index, hit)`.
    pub fn intersect(&self, shapes: &[Shape], ray: &Ray, mut t_max: f64) -> Option<(usize, Hit)> {
        if shapes.len() <= LINEAR {
            let mut best = None;
            if let Some((lane, t)) = self.packed.nearest(ray, t_max) {
                let i = self.packed.shape(lane);
                let normal = self.quads[i].expect("packed lanes are quads").normal();
                t_max = t;
                best = Some((i, Hit { t, normal }));
            }
            for &i in &self.rest {
                if let Some(h) = shapes[i].intersect(ray, t_max) {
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
                        if let Some(h) = self.hit(shapes, i, ray, t_max) {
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
