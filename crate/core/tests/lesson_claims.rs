//! The built-in lesson shows what its text claims (#28): each step is flown through one loop of
//! its script in the default scene, as the page flies it, and the claim is computed from the
//! cameras' paths — and no camera passes through the scene's geometry (the BVH distance from its
//! centre stays above a clearance) in any step.
#![allow(missing_docs, clippy::unwrap_used)]

use std::sync::Arc;

use glam::DVec3;
use physcam_core::Session;
use physcam_core::lesson::{DEFAULT_SCENE_SCALE, builtin};
use physcam_core::storage::MemoryStorage;
use physcam_dynamics::{CameraState, DistanceField};

/// The least distance (world m) a camera's centre keeps from any surface: less, and its near
/// plane cuts into the surface (or it has gone through).
const CLEARANCE: f64 = 0.25;

/// One camera's path through a step: each frame's time, world state and distance to the scene.
struct Path {
    name: String,
    samples: Vec<Sample>,
    start: DVec3,
}

struct Sample {
    t: f64,
    state: CameraState,
    distance: f64,
}

impl Sample {
    fn speed(&self) -> f64 {
        self.state.speed()
    }
}

impl Path {
    fn top_speed(&self, keep: impl Fn(&Sample) -> bool) -> f64 {
        self.samples.iter().filter(|s| keep(s)).map(Sample::speed).fold(0.0, f64::max)
    }
    fn closest(&self) -> f64 {
        self.samples.iter().map(|s| s.distance).fold(f64::INFINITY, f64::min)
    }
    fn at(&self, t: f64) -> &Sample {
        self.samples.iter().find(|s| s.t >= t - 1e-9).unwrap_or_else(|| self.samples.last().unwrap())
    }
    /// How far it is at `t` from where it started.
    fn moved(&self, t: f64) -> f64 {
        self.at(t).state.position.distance(self.start)
    }
}

/// Every step of the built-in lesson flown once through its script at 60 frames a second.
fn fly_every_step() -> Vec<(String, Vec<Path>)> {
    let scene = Arc::new(physcam_scene::load(include_bytes!("../../../web/assets/default.glb")).unwrap());
    let mut s = Session::new(Box::new(MemoryStorage::default()));
    s.show_scene(scene.clone(), physcam_scene::DEFAULT_SCENE_NAME.into(), None);
    assert!((s.cameras.selected().rig.scale() - DEFAULT_SCENE_SCALE).abs() < 0.01, "the lesson's scale is the default scene's");
    s.start_lesson(builtin());
    let mut out = Vec::new();
    for (i, step) in builtin().steps.iter().enumerate() {
        s.lesson_step(i).unwrap();
        let (_, duration) = s.classroom.script_time().unwrap();
        let mut paths: Vec<Path> = s
            .cameras
            .all()
            .iter()
            .map(|c| Path { name: c.name.clone(), samples: Vec::new(), start: c.rig.state_world().position })
            .collect();
        let frames = (duration * 60.0).floor() as usize - 1; // one loop, not into the next
        for k in 1..=frames {
            s.advance(&[], true, 1.0 / 60.0);
            for (path, c) in paths.iter_mut().zip(s.cameras.all()) {
                let state = c.rig.state_world();
                path.samples.push(Sample { t: k as f64 / 60.0, state, distance: DistanceField::distance(&*scene, state.position) });
            }
        }
        out.push((step.title.clone(), paths));
    }
    out
}

fn camera<'a>(paths: &'a [Path], name: &str) -> &'a Path {
    paths.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("no camera {name}"))
}

#[test]
fn every_step_shows_its_claim_and_no_camera_goes_through_the_scene() {
    let steps = fly_every_step();
    for (title, paths) in &steps {
        for p in paths {
            assert!(p.closest() > CLEARANCE, "{title}: {} comes {:.3} m from a surface (less than {CLEARANCE})", p.name, p.closest());
        }
    }
    let step = |n: usize| &steps[n].1;

    // 1 (push 0–1 s, back 2.5–3.5 s): acceleration control coasts between the pushes and the
    // push back stops it; velocity control has stopped a second after the push.
    let (acc, vel) = (camera(step(0), "acceleration control"), camera(step(0), "velocity control"));
    assert!(acc.at(2.4).speed() > 0.95 * acc.top_speed(|s| s.t <= 1.0), "acceleration control coasts");
    assert!(acc.at(4.0).speed() < 0.02 * acc.top_speed(|_| true), "the push back stops it");
    assert!(vel.at(2.0).speed() < 0.02 * vel.top_speed(|s| s.t <= 1.0), "velocity control has stopped");

    // 2 (push 0–2 s, rest to 5 s): position control springs back towards where it rested,
    // velocity control stays where it stopped.
    let (pos, vel) = (camera(step(1), "position control"), camera(step(1), "velocity control"));
    assert!(pos.moved(4.9) < 0.25 * pos.moved(2.0), "position control springs back: {} of {}", pos.moved(4.9), pos.moved(2.0));
    assert!(vel.moved(4.9) > 0.95 * vel.moved(2.5), "velocity control stays");

    // 3: the flying vehicle moves only along its view (no sideways or vertical body velocity)
    // and turns; the walkthrough stays at eye height with a level horizon.
    let (plane, walk) = (camera(step(2), "flying vehicle"), camera(step(2), "walkthrough"));
    for s in &plane.samples {
        let body = s.state.orientation.inverse() * s.state.linear_velocity;
        // (To within the turn of one physics step: the velocity is along the rail the step began on.)
        assert!(body.x.abs() + body.y.abs() < 1e-2 * body.z.abs() + 1e-9, "the flying vehicle slides: {body:?}");
    }
    assert!(plane.samples.last().unwrap().state.orientation.angle_between(plane.samples[0].state.orientation) > 0.2, "it turns");
    for s in &walk.samples {
        assert!((s.state.position.y - walk.start.y).abs() < 1e-9, "walkthrough leaves eye height");
        assert!((s.state.orientation * DVec3::X).y.abs() < 1e-9, "walkthrough's horizon tilts");
    }
    assert!(walk.moved(6.0) > 1.0);

    // 4: the tripod only turns, the dolly stays on the ground's plane, the rail moves on one line.
    let (tripod, dolly, rail) = (camera(step(3), "tripod"), camera(step(3), "dolly"), camera(step(3), "rail"));
    assert!(tripod.samples.iter().all(|s| s.state.position == tripod.start));
    assert!(tripod.samples.last().unwrap().state.orientation.angle_between(tripod.samples[0].state.orientation) > 0.05);
    assert!(dolly.samples.iter().all(|s| (s.state.position.y - dolly.start.y).abs() < 1e-9) && dolly.moved(5.9) > 1.0);
    let line = (rail.at(5.9).state.position - rail.start).normalize();
    assert!(rail.moved(5.9) > 1.0);
    for s in &rail.samples {
        let off = s.state.position - rail.start;
        assert!((off - line * off.dot(line)).length() < 1e-6, "the rail leaves its line");
    }

    // 5 (a push below the static threshold 0–1.5 s, rest to 4 s, one above 4–4.8 s): hand-held
    // returns after the small push and moves on after the large one.
    let hand = camera(step(4), "hand-held");
    let peak = hand.samples.iter().filter(|s| s.t <= 1.5).map(|s| s.state.position.distance(hand.start)).fold(0.0, f64::max);
    assert!(hand.moved(3.9) < 0.3 * peak, "hand-held returns after the small push: {} of {peak}", hand.moved(3.9));
    assert!(hand.moved(7.2) > 1.0, "hand-held moves after the large push: {}", hand.moved(7.2));

    // 6 (push 0–1 s, back 3.5–4.5 s): the middle of the blend still coasts 1.5 s after the push,
    // velocity control has stopped, acceleration control keeps its speed.
    let (acc, mid, vel) = (camera(step(5), "acceleration control"), camera(step(5), "halfway"), camera(step(5), "velocity control"));
    let after = |p: &Path| p.at(2.5).speed() / p.top_speed(|s| s.t <= 1.0);
    assert!(after(acc) > 0.95 && after(mid) > 0.1 && after(mid) < 0.9 && after(vel) < 0.02, "{} {} {}", after(acc), after(mid), after(vel));

    // 7 (push 0–1 s, coast, brake 2–4 s): the coasting camera stops where the brake goes on.
    let acc = camera(step(6), "acceleration control");
    assert!(acc.at(1.9).speed() > 0.95 * acc.top_speed(|_| true));
    assert!(acc.at(3.9).speed() < 0.01 * acc.top_speed(|_| true), "the brake stops it");

    // 8: the field camera is fast in open space (no surface within the field's far distance,
    // 3 m) and slow within a metre of the tower it flies to, and it stops before it; the camera
    // without the field is as slow everywhere as the field camera is close to the tower.
    let field = camera(step(7), "with the field");
    let open = field.top_speed(|s| s.distance > 3.0);
    let close = field.top_speed(|s| s.distance < 1.0);
    assert!(field.samples.iter().any(|s| s.distance < 1.0), "the field camera comes within a metre of the scene");
    assert!(open > 4.0 * close, "open space {open:.3} m/s vs {close:.3} m/s within a metre");
    assert!(field.samples.last().unwrap().speed() < 1e-6, "it stops");
    let slow = camera(step(7), "without the field");
    assert!(slow.top_speed(|_| true) < 1.2 * close, "the camera without the field is as slow everywhere");
}
