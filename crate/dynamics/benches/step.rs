//! ns per physics step, for each preset and both integrators: `prepared` is a step as the viewer
//! and camsim take it (coefficients prepared once per parameter change), `one-shot` is [`step`],
//! which also computes them.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, EmptyScene, Integrator, PRESETS, PreparedStep, step};
use std::hint::black_box;

const DT: f64 = 1.0 / 120.0;

/// Restarts a run that has flown off (or diverged: any NaN reaches the position within a step).
/// One comparison, so the figure is the step's and not the harness's.
fn keep_bounded(s: &mut CameraState) {
    let r2 = s.position.length_squared();
    if r2.is_nan() || r2 > 1e12 {
        *s = CameraState::default();
    }
}

fn bench(c: &mut Criterion) {
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    for preset in PRESETS.iter().filter(|p| ["velocity-control", "hand-held", "walkthrough"].contains(&p.name)) {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut params = (preset.build)();
            params.integrator = integrator;
            let prepared = PreparedStep::new(&params, DT);
            let mut s = CameraState::default();
            c.bench_function(&format!("step/{}/{}/prepared", preset.name, integrator.name()), |b| {
                b.iter(|| {
                    black_box(&prepared).step_in_place(black_box(&mut s), black_box(&drive), &EmptyScene);
                    keep_bounded(&mut s);
                })
            });
            let mut s = CameraState::default();
            c.bench_function(&format!("step/{}/{}/one-shot", preset.name, integrator.name()), |b| {
                b.iter(|| {
                    s = step(black_box(&s), black_box(&params), black_box(&drive), DT);
                    keep_bounded(&mut s);
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
