//! # Pixel antialiasing: stratified and QMC samples beat random ones
//!
//! A pixel's value is the integral of radiance over its area (a box filter):
//!
//! ```text
//! I_pixel = ∫_{[0,1)²} L(x + u) du  ≈  (1/n) Σᵢ L(x + uᵢ).
//! ```
//!
//! In the edge scene — an emissive triangle and disk on black, seen head-on — that integral is
//! the covered fraction of the pixel, known exactly. The radiance jumps at the edges, where
//! stratified and QMC samples reduce the error from `n^-1/2` toward `n^-3/4`.
//!
//! Writes `target/antialias-<sampler>.png` and prints the RMSE of each sampler at 16 spp. Run
//! with `cargo run --release --example antialias`.

use glam::DVec3;
use mcint::experiment::edge::EdgeScene;
use mcint::render::{Image, LightStrategy, RenderOptions, edge, render};
use mcint::sampler::SamplerKind;

fn main() {
    let e = EdgeScene::default();
    let scene = edge(&e).expect("a valid scene");
    let mut exact = Image::new(e.width, e.height);
    for j in 0..e.height {
        for i in 0..e.width {
            exact.pixels[(j * e.width + i) as usize] = DVec3::splat(e.coverage(i, j));
        }
    }
    let mut rmse = Vec::new();
    for sampler in SamplerKind::ALL {
        let opts = RenderOptions {
            width: e.width,
            height: e.height,
            spp: 16,
            max_depth: 0, // emitters only: the pixel integral of Le
            sampler,
            scramble: None,
            seed: 1,
            strategy: LightStrategy::Bsdf,
            russian_roulette: None,
        };
        let r = render(&scene, &opts, || {}).expect("16 = 4² suits every sampler");
        let err = r.image.rmse(&exact).expect("same size");
        println!("{:<11} RMSE {err:.4e}", sampler.name());
        r.image
            .upscaled(4)
            .write(std::path::Path::new(&format!(
                "target/antialias-{sampler}.png"
            )))
            .expect("target/ is writable");
        rmse.push(err);
    }
    // Every stratified or QMC design beats iid points on the same budget.
    assert!(rmse[1..].iter().all(|&e| e < rmse[0]));
}
