//! Prints ns per step for each preset and integrator, prepared (as the viewer and camsim step) and
//! one-shot ([`physcam_dynamics::step`]), the fastest of `RUNS` (5) runs of `STEPS` (1e6) steps;
//! a quick figure, the criterion bench is the careful one:
//! `cargo run --release -p physcam-dynamics --example steps_per_second`.
#![allow(missing_docs)]

use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, EmptyScene, Integrator, PRESETS, PreparedStep, step};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    let n: u32 = std::env::var("STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    // The fastest of several runs: on a shared machine the neighbours only ever add time.
    let runs: u32 = std::env::var("RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(5).max(1);
    let dt = 1.0 / 120.0;
    println!("{:<22} {:<6} {:>9} {:>9}  (ns/step, best of {runs})", "preset", "", "prepared", "one-shot");
    for preset in PRESETS {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut params = (preset.build)();
            params.integrator = integrator;
            let prepared = PreparedStep::new(&params, dt);
            let time = |one_shot: bool| {
                (0..runs)
                    .map(|_| {
                        let mut s = CameraState::default();
                        let t = Instant::now();
                        for _ in 0..n {
                            if one_shot {
                                s = step(black_box(&s), black_box(&params), black_box(&drive), dt);
                            } else {
                                black_box(&prepared).step_in_place(black_box(&mut s), black_box(&drive), &EmptyScene);
                            }
                        }
                        black_box(s);
                        t.elapsed().as_nanos() as f64 / f64::from(n)
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            println!("{:<22} {:<6} {:9.1} {:9.1}", preset.name, integrator.name(), time(false), time(true));
        }
    }
}
