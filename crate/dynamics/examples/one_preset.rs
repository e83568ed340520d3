//! Steps one preset N times (for profilers): `one_preset NAME [STEPS]`.
#![allow(missing_docs)]

use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, preset, step};
use std::hint::black_box;

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "velocity-control".into());
    let n: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let Some(p) = preset(&name) else {
        eprintln!("no preset {name}");
        std::process::exit(2);
    };
    let params = (p.build)();
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    let mut s = CameraState::default();
    for _ in 0..n {
        s = step(black_box(&s), &params, &drive, 1.0 / 120.0);
    }
    println!("{:?}", s.position);
}
