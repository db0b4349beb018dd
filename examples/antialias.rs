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
//! Prints the RMSE of each sampler at 16 spp and writes the renders side by side, labelled, to
//! `antialias.png` in the system's temporary folder (the path is printed). Run with
//! `cargo run --release --example antialias` from anywhere.

use mcint::experiment::edge::EdgeScene;
use mcint::experiment::scenes::edge;
use mcint::plot::{Panel, image_grid};
use mcint::render::{LightStrategy, RenderOptions, render};
use mcint::sampler::SamplerKind;

fn main() {
    let e = EdgeScene::default();
    let scene = edge(&e).expect("a valid scene");
    let exact = e.exact_image();
    let (mut rmse, mut images, mut captions) = (Vec::new(), Vec::new(), Vec::new());
    for sampler in SamplerKind::ALL {
        let opts = RenderOptions {
            max_depth: 0, // emitters only: the pixel integral of Le
            design: sampler.design(),
            seed: 1,
            strategy: LightStrategy::Bsdf,
            ..RenderOptions::new(e.width, e.height, 16)
        };
        let r = render(&scene, &opts, || {}).expect("16 = 4² suits every sampler");
        let err = r.image.rmse(&exact).expect("same size");
        println!("{:<11} RMSE {err:.4e}", sampler.name());
        captions.push(format!("{sampler}: RMSE {err:.3}"));
        images.push(r.image);
        rmse.push(err);
    }
    let panels: Vec<Panel> = images
        .iter()
        .zip(&captions)
        .map(|(image, caption)| Panel { caption, image })
        .collect();
    let path = std::env::temp_dir().join("antialias.png");
    image_grid(&path, "The edge scene at 16 spp", &panels, panels.len(), 4)
        .expect("the temporary folder is writable");
    println!("wrote {}", path.display());
    // Every stratified or QMC design beats iid points on the same budget.
    assert!(rmse[1..].iter().all(|&e| e < rmse[0]));
}
