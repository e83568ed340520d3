//! Figures for takes: the document's size per minute and the time to seek in a 10-minute take.
//! `cargo run --release -p physcam-dynamics --features serde --example take_figures`
//! (`cargo xtask measure` runs it).

use std::collections::BTreeMap;
use std::time::Instant;

use glam::DVec3;
use physcam_dynamics::take::{Player, Recorder, SceneRef};
use physcam_dynamics::{CameraState, Drive, EmptyScene, FixedStepper, presets};

fn main() {
    let params = presets::walkthrough();
    // Ten minutes at 60 frames/s: a 3D mouse held off centre, a new drive on six axes each frame
    // (the worst case for size), and keyboard flying (a key changes every two seconds).
    for (what, every_frame) in [("3D mouse, new drive every frame", true), ("keyboard, a key change every 2 s", false)] {
        let mut recorder = Recorder::new(&CameraState::default(), &params);
        let mut live = FixedStepper::new(*recorder.start(), 1.0 / 120.0);
        for i in 0..36_000u32 {
            let x = f64::from(i) * 0.001;
            let drive = if every_frame {
                Drive::new(DVec3::new(x.sin(), 0.3 * x.cos(), -1.0 - x.sin()), DVec3::new(0.01 * x.cos(), 0.02 * x.sin(), 0.003))
            } else {
                Drive::new(DVec3::new(0.0, 0.0, if (i / 120) % 2 == 0 { -4.0 } else { 0.0 }), DVec3::ZERO)
            };
            live.advance(&params, &drive, 1.0 / 60.0, &EmptyScene, |h, _| recorder.step(h, &drive));
        }
        let take =
            recorder.finish("ten minutes".into(), BTreeMap::new(), SceneRef { name: "x".into(), url: None, scale: 1.0 }, &EmptyScene);
        let bytes = take.to_json().len() as f64;
        println!("take size, {what}: {:.2} MB per minute, {:.2} MB for 10 minutes", bytes / 10.0 / 1e6, bytes / 1e6);
        if every_frame {
            let t = Instant::now();
            let mut player = Player::new(&take);
            player.prepare(&take, &EmptyScene);
            let prepare = t.elapsed().as_secs_f64() * 1e3;
            let mut worst: f64 = 0.0;
            for k in [take.steps.count(), take.steps.count() - 255, 40_000, 3, take.steps.count() - 1] {
                let t = Instant::now();
                player.seek(&take, &EmptyScene, k);
                worst = worst.max(t.elapsed().as_secs_f64() * 1e3);
            }
            println!("10-minute take: opening (replay + kept states) {prepare:.1} ms, worst seek {worst:.3} ms (target 50 ms)");
        }
    }
}
