//! The built-in lesson: the paper's metaphors one step at a time, with the prose a lecturer reads.

use super::*;

fn view(name: &str, preset: fn() -> Params, preset_name: &str) -> LessonView {
    LessonView { name: name.to_owned(), params: preset(), preset: Some(preset_name.to_owned()) }
}

/// A segment of a scripted input: a drive held for some seconds.
type Segment = (f64, Drive);

fn push(seconds: f64, force: [f64; 3]) -> Segment {
    (seconds, Drive::new(glam::DVec3::from_array(force), glam::DVec3::ZERO))
}

fn twist(seconds: f64, force: [f64; 3], torque: [f64; 3]) -> Segment {
    (seconds, Drive::new(glam::DVec3::from_array(force), glam::DVec3::from_array(torque)))
}

fn rest(seconds: f64) -> Segment {
    (seconds, Drive::IDLE)
}

#[allow(clippy::too_many_arguments)]
fn lesson_step(
    title: &str,
    text: &str,
    views: Vec<LessonView>,
    overview: Overview,
    viewpoint: &str,
    segments: Vec<Segment>,
    highlight: &[&str],
) -> Step {
    Step {
        title: title.to_owned(),
        text: text.to_owned(),
        views,
        overview,
        viewpoint: Some(viewpoint.to_owned()),
        input: Some(Script::from_segments(segments)),
        take: None,
        highlight: highlight.iter().map(|s| (*s).to_owned()).collect(),
    }
}

/// World metres per rig metre in the default scene, for which the lesson is made (its diagonal ÷
/// [`crate::REFERENCE_SCENE_SIZE_M`]; a test checks it).
pub const DEFAULT_SCENE_SCALE: f64 = 8.67;

/// Linear friction (N·s/m) of the step's camera without the field: about the field camera's
/// within its `near` distance, so both are as slow close to a surface.
const FIELD_SLOW: f64 = 64.0;

/// The field step's camera: velocity control with a field from 3 m to 0.5 m (world, in the default
/// scene; rig units here): the ground 6 m below the viewpoint is outside it, the tower ahead not.
fn field_camera() -> Params {
    let metre = 1.0 / DEFAULT_SCENE_SCALE;
    Params {
        field: physcam_dynamics::ViscosityField {
            enabled: true,
            near: 0.5 * metre,
            far: 3.0 * metre,
            linear: FIELD_SLOW - 4.0,
            angular: 0.2,
        },
        ..presets::velocity_control()
    }
}

/// The built-in lesson: the paper's metaphors, one step each, every step with its input (forces
/// in rig newtons, felt at the reference scene size), so it runs with no input device. The
/// forces are chosen from the presets' own thresholds, so "below" and "above" stay true if a
/// preset is retuned.
#[must_use]
pub fn builtin() -> Lesson {
    use presets as p;
    let hand = p::hand_held();
    let (below, above) = (hand.linear.static_threshold.z * 0.5, hand.linear.static_threshold.z * 2.0);
    let steps = vec![
        lesson_step(
            "Acceleration vs velocity control",
            "The same pushes move both cameras: forward, then as long back. Without friction (left) the camera keeps its speed after the push ends, until the push back stops it: force sets acceleration. With viscous friction (right) it stops soon after each push: force sets speed. (§3.1–3.2)",
            vec![
                view("acceleration control", p::acceleration_control, "acceleration-control"),
                view("velocity control", p::velocity_control, "velocity-control"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.0, [0.0, 0.0, -0.4]), rest(1.5), push(1.0, [0.0, 0.0, 0.4]), rest(2.5)],
            &["mass", "linear.viscous"],
        ),
        lesson_step(
            "Static friction and position control",
            "A spring holds the position-control camera to where it rests: while pushed it moves a little, and when the push ends it springs back. The velocity-control camera moves on and stays where it stopped. (§3.3)",
            vec![
                view("position control", p::position_control, "position-control"),
                view("velocity control", p::velocity_control, "velocity-control"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(2.0, [0.0, 0.0, -1.5]), rest(3.0), twist(1.5, [0.0, 0.0, 0.0], [0.0, 0.04, 0.0]), rest(3.0)],
            &["linear.static_force", "linear.spring", "linear.damping"],
        ),
        lesson_step(
            "Flying vehicle and walkthrough",
            "The flying vehicle moves only forward and back and turns to go elsewhere, like a plane. The walkthrough camera stays at eye height with a level horizon, like a person walking. (§3.4)",
            vec![view("flying vehicle", p::flying_vehicle, "flying-vehicle"), view("walkthrough", p::walkthrough, "walkthrough")],
            Overview::TopDown,
            "gallery doorway",
            vec![twist(3.0, [0.0, 0.0, -0.5], [0.06, 0.03, 0.0]), rest(3.0)],
            &["locks.linear", "locks.angular", "locks.horizon"],
        ),
        lesson_step(
            "Tripod, dolly and rail",
            "Locks make the mounts of film cameras: the tripod only turns, the dolly rolls on the ground and turns, the rail only slides along one line. The same push and twist drive all three. (§2)",
            vec![view("tripod", p::tripod, "tripod"), view("dolly", p::dolly, "dolly"), view("rail", p::rail, "rail")],
            Overview::TopDown,
            "colonnade",
            vec![twist(2.0, [0.3, 0.0, -0.6], [0.0, 0.03, 0.0]), rest(4.0)],
            &["locks.linear", "locks.angular"],
        ),
        lesson_step(
            "Hand-held",
            "Static friction and a soft spring: a small push (first) stays below the threshold, so the camera wobbles and returns, like a steady hand. A large push (second) breaks away and moves it. (§3.3)",
            vec![view("hand-held", p::hand_held, "hand-held"), view("velocity control", p::velocity_control, "velocity-control")],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.5, [below, 0.0, 0.0]), rest(2.5), push(0.8, [above, 0.0, 0.0]), rest(2.5)],
            &["linear.static_force", "linear.static_speed", "linear.spring"],
        ),
        lesson_step(
            "The blend",
            "One slider moves between two presets (§4: a continuously variable set of behaviours). Here: acceleration control, the middle of the blend, and velocity control, under a push forward and, later, one as long back. The middle coasts a few seconds after each.",
            vec![
                view("acceleration control", p::acceleration_control, "acceleration-control"),
                LessonView {
                    name: "halfway".into(),
                    params: {
                        let (a, b) = (p::acceleration_control(), p::velocity_control());
                        physcam_dynamics::blend(&a, &b, physcam_dynamics::felt_fraction(&a, &b, 0.5))
                    },
                    preset: None,
                },
                view("velocity control", p::velocity_control, "velocity-control"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.0, [0.0, 0.0, -0.3]), rest(2.5), push(1.0, [0.0, 0.0, 0.3]), rest(2.5)],
            &["linear.viscous"],
        ),
        lesson_step(
            "The brake",
            "Holding the brake multiplies the friction: the coasting camera stops where the brake goes on (after the push, two seconds in). (§4)",
            vec![
                view("acceleration control", p::acceleration_control, "acceleration-control"),
                view("flying vehicle", p::flying_vehicle, "flying-vehicle"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.0, [0.0, 0.0, -0.6]), rest(1.0), (2.0, Drive { brake: true, ..Drive::IDLE }), rest(2.0)],
            &["brake"],
        ),
        lesson_step(
            "The viscosity field",
            "Extra friction near the scene's surfaces: with the field (right) the camera flies fast through open space and slows as it nears the tower, stopping before it. Without the field (left), a camera slow enough to stop safely near surfaces is that slow everywhere. The blue tint shows where the field acts: the deeper the blue, the more friction. (§4)",
            vec![
                LessonView {
                    name: "without the field".into(),
                    params: physcam_dynamics::Params {
                        linear: physcam_dynamics::AxisFriction::viscous(FIELD_SLOW),
                        ..p::velocity_control()
                    },
                    preset: None,
                },
                LessonView { name: "with the field".into(), params: field_camera(), preset: None },
            ],
            Overview::TopDown,
            "before a tower",
            vec![push(6.5, [0.0, 0.0, -2.0]), rest(1.5)],
            &["field.enabled", "field.near", "field.far", "field.linear"],
        ),
    ];
    Lesson { title: "The physical camera (Turner et al. 1991)".into(), steps }
}
