//! Prints ns per step for each preset and integrator (a quick figure; the criterion bench is the
//! careful one): `cargo run --release -p physcam-dynamics --example steps_per_second`.
#![allow(missing_docs)]

use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, Integrator, PRESETS, step};
use std::hint::black_box;

fn main() {
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    let n: u32 = std::env::var("STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    for preset in PRESETS {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut params = (preset.build)();
            params.integrator = integrator;
            let mut s = CameraState::default();
            let t = std::time::Instant::now();
            for _ in 0..n {
                s = step(black_box(&s), &params, &drive, 1.0 / 120.0);
            }
            let ns = t.elapsed().as_nanos() as f64 / f64::from(n);
            println!("{:<22} {:<6} {ns:7.1} ns/step  (finite: {})", preset.name, integrator.name(), s.is_finite());
        }
    }
}
