//! Triangles.

/// Uniform barycentric coordinates `(b₀, b₁)` on a triangle by Heitz's (2019) low-distortion
/// map ("A Low-Distortion Map Between Triangle and Square", as in pbrt-v4): the point is
/// `b₀ v₀ + b₁ v₁ + (1 − b₀ − b₁) v₂`.
///
/// # Density
/// `p = 1/A` w.r.t. area on a triangle of area `A`; on the reference triangle
/// `{b₀, b₁ ≥ 0, b₀ + b₁ ≤ 1}` (area ½) that is 2.
#[inline]
pub fn square_to_uniform_triangle(u: [f64; 2]) -> [f64; 2] {
    if u[0] < u[1] {
        let b0 = u[0] / 2.0;
        [b0, u[1] - b0]
    } else {
        let b1 = u[1] / 2.0;
        [u[0] - b1, b1]
    }
}

/// The density of [`square_to_uniform_triangle`] on the reference triangle: 2 inside, 0
/// outside.
#[inline]
pub fn uniform_triangle_pdf(b: [f64; 2]) -> f64 {
    if b[0] >= 0.0 && b[1] >= 0.0 && b[0] + b[1] <= 1.0 {
        2.0
    } else {
        0.0
    }
}

/// The inverse of [`square_to_uniform_triangle`].
pub fn uniform_triangle_to_square(b: [f64; 2]) -> [f64; 2] {
    if b[0] > b[1] {
        [b[0] + b[1], 2.0 * b[1]]
    } else {
        [2.0 * b[0], b[1] + b[0]]
    }
}
