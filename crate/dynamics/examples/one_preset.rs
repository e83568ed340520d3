//! Steps one preset N times with a prepared step (for profilers):
//! `one_preset NAME [STEPS] [one-shot]`.
#![allow(missing_docs)]

use glam::DVec3;
use physcam_dynamics::{CameraState, Drive, EmptyScene, PreparedStep, preset, step};
use std::hint::black_box;

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "velocity-control".into());
    let n: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let one_shot = args.next().is_some_and(|a| a == "one-shot");
    let Some(p) = preset(&name) else {
        eprintln!("no preset {name}");
        std::process::exit(2);
    };
    let params = (p.build)();
    let dt = 1.0 / 120.0;
    let prepared = PreparedStep::new(&params, dt);
    let drive = Drive::new(DVec3::new(0.3, 0.1, -1.0), DVec3::new(0.02, 0.05, -0.01));
    let mut s = CameraState::default();
    for _ in 0..n {
        if one_shot {
            s = step(black_box(&s), &params, &drive, dt);
        } else {
            prepared.step_in_place(black_box(&mut s), &drive, &EmptyScene);
        }
    }
    println!("{:?}", s.position);
}
