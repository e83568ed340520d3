//! ns per physics step, for each preset and both integrators.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, Integrator, PRESETS, step};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    for preset in PRESETS.iter().filter(|p| ["velocity-control", "hand-held", "walkthrough"].contains(&p.name)) {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut params = (preset.build)();
            params.integrator = integrator;
            let mut s = CameraState::default();
            c.bench_function(&format!("step/{}/{}", preset.name, integrator.name()), |b| {
                b.iter(|| {
                    s = step(black_box(&s), black_box(&params), black_box(&drive), 1.0 / 120.0);
                    if !s.is_finite() || s.position.length() > 1e6 {
                        s = CameraState::default();
                    }
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
