//! Prints `preset integrator ns` per prepared physics step, the fastest of 5 runs of `STEPS` (env,
//! default 300 000) steps: the same loop as `physcam-dynamics`'s `steps_per_second` example, in a
//! crate without dev-dependencies so it also builds for `wasm32-wasip1` (run under Node's WASI by
//! `cargo xtask measure`, next to the native build).

use std::hint::black_box;
use std::time::Instant;

use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, EmptyScene, Integrator, PRESETS, PreparedStep};

fn main() {
    let n: u32 = std::env::var("STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(300_000);
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    for preset in PRESETS {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut params = (preset.build)();
            params.integrator = integrator;
            let prepared = PreparedStep::new(&params, 1.0 / 120.0);
            let best = (0..5)
                .map(|_| {
                    let mut s = CameraState::default();
                    let t = Instant::now();
                    for _ in 0..n {
                        black_box(&prepared).step_in_place(black_box(&mut s), black_box(&drive), &EmptyScene);
                    }
                    black_box(s);
                    t.elapsed().as_nanos() as f64 / f64::from(n)
                })
                .fold(f64::INFINITY, f64::min);
            println!("{} {} {best:.1}", preset.name, integrator.name());
        }
    }
}
