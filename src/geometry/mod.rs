//! Rays, shapes and their intersections, and uniform area sampling of shapes: the geometry that
//! lights and the renderer are built on.
//!
//! * [`Ray`] and [`Hit`]; [`offset_origin`](Ray::offset_origin) moves a new ray's origin off the
//!   surface it leaves;
//! * [`Shape`] — spheres, quads, disks and triangles, each with intersection, bounds, area and a
//!   uniform sample of its surface;
//! * [`Aggregate`] — shapes gathered for fast nearest-hit and any-hit queries, one ray at a time
//!   or in batches;
//! * [`Bounds`] — axis-aligned boxes.

mod aggregate;
mod bounds;
mod quad;
mod ray;
mod shape;

pub use aggregate::Aggregate;
pub use bounds::Bounds;
pub use ray::{Hit, Ray};
pub use shape::{Shape, ShapeError};
