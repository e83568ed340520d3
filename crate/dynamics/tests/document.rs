//! The parameter document: round trips, defaults, and every kind of bad input named precisely.
#![cfg(feature = "serde")]
#![allow(missing_docs, clippy::unwrap_used, clippy::field_reassign_with_default)]

use glam::DVec3;
use physcam_dynamics::{Integrator, PRESETS, Params};
use proptest::prelude::*;

fn error(text: &str) -> String {
    Params::from_json(text).unwrap_err().to_string()
}

#[test]
fn every_preset_round_trips() {
    for p in PRESETS {
        let params = (p.build)();
        let back = Params::from_json(&params.to_json()).unwrap();
        assert_eq!(back, params, "{}", p.name);
    }
    let mut with_inertia = Params::default();
    with_inertia.inertia = Some(DVec3::new(0.1, 0.2, 0.3));
    assert_eq!(Params::from_json(&with_inertia.to_json()).unwrap(), with_inertia);
}

#[test]
fn missing_keys_take_defaults() {
    assert_eq!(Params::from_json(r#"{"version": 1}"#).unwrap(), Params::default());
    let p = Params::from_json(r#"{"version": 1, "mass": 3, "linear": {"viscous": [1, 2, 3]}, "integrator": "paper"}"#).unwrap();
    assert_eq!(p.mass, 3.0);
    assert_eq!(p.linear.viscous, DVec3::new(1.0, 2.0, 3.0));
    assert_eq!(p.linear.spring, Params::default().linear.spring);
    assert_eq!(p.integrator, Integrator::Paper);
}

#[test]
fn bad_documents_name_the_key_and_the_range() {
    let cases = [
        (r#"{"mass": 1}"#, "version: missing"),
        (r#"{"version": 2}"#, "version: this document is version 2, from a newer physcam"),
        (r#"{"version": "1"}"#, "version: must be 1"),
        (r#"{"version": 1, "mas": 1}"#, "mas: unknown key in the document"),
        (r#"{"version": 1, "linear": {"visc": [0,0,0]}}"#, "linear.visc: unknown key in `linear`"),
        (r#"{"version": 1, "mass": 0}"#, "mass: must be a number from 0.01 to 1000000 (got 0)"),
        (r#"{"version": 1, "mass": -5}"#, "mass: must be a number from 0.01"),
        (r#"{"version": 1, "mass": "heavy"}"#, "mass: must be a number from 0.01 to 1000000, got a string"),
        (r#"{"version": 1, "linear": {"viscous": [1, -1, 1]}}"#, "linear.viscous[1]: must be a number from 0 to 1000000 (got -1)"),
        (r#"{"version": 1, "linear": {"viscous": [1, 1]}}"#, "linear.viscous: expected 3 values [x, y, z], got 2"),
        (r#"{"version": 1, "angular": {"spring": [1, 1, 2e6]}}"#, "angular.spring[2]: must be a number from 0 to 1000000 (got 2000000)"),
        (r#"{"version": 1, "angular": {"static_force": [1, 1, 1]}}"#, "angular.static_force: unknown key in `angular`"),
        (r#"{"version": 1, "inertia": [1, 0, 1]}"#, "inertia[1]: must be a number from 0.000001"),
        (r#"{"version": 1, "locks": {"linear": [true, 1, false]}}"#, "locks.linear[1]: expected true or false, got a number"),
        (r#"{"version": 1, "locks": {"horizon": "yes"}}"#, "locks.horizon: expected true or false, got a string"),
        (r#"{"version": 1, "integrator": "rk4"}"#, "integrator: must be \"stable\" or \"paper\""),
        (r#"{"version": 1, "brake": 0.5}"#, "brake: must be a number from 1 to 1000"),
        (r#"{"version": 1, "field": {"near": 5, "far": 1}}"#, "field.far: must be greater than near (5)"),
        (r#"{"version": 1, "size": null}"#, "size: expected an array of 3 values [x, y, z], got null"),
        (r#"[1, 2]"#, "expected an object, got an array"),
        (r#"{"version": 1, "mass": 1"#, "not a valid JSON document: EOF while parsing"),
        (r#"{"version": 1, "mass": 1e999}"#, "not a valid JSON document"),
        ("", "not a valid JSON document"),
    ];
    for (doc, want) in cases {
        let got = error(doc);
        assert!(got.starts_with(want), "for {doc}\n got: {got}\nwant: {want}");
    }
}

proptest! {
    /// Any valid document, any bounded input: the state stays finite.
    #[test]
    fn state_stays_finite_for_any_valid_document(
        mass in 0.01f64..1e6,
        visc in prop::array::uniform3(prop_oneof![Just(0.0), 0.0f64..1e6]),
        thr in prop::array::uniform3(prop_oneof![Just(0.0), Just(1e6), 0.0f64..10.0]),
        spring in prop::array::uniform3(prop_oneof![Just(0.0), Just(1e6), 0.0f64..1e3]),
        damping in prop::array::uniform3(prop_oneof![Just(0.0), 0.0f64..1e6]),
        locks in prop::array::uniform3(any::<bool>()),
        horizon in any::<bool>(),
        paper in any::<bool>(),
        force in prop::array::uniform3(-1e3f64..1e3),
        torque in prop::array::uniform3(-1e2f64..1e2),
        dt in prop_oneof![Just(1.0 / 30.0), Just(1.0 / 120.0), 1e-4f64..0.1],
    ) {
        let f = |a: [f64; 3]| serde_json::json!(a);
        let doc = serde_json::json!({
            "version": 1, "integrator": if paper { "paper" } else { "stable" }, "mass": mass,
            "linear": { "viscous": f(visc), "static_force": f(thr), "static_speed": f(thr), "spring": f(spring), "damping": f(damping) },
            "angular": { "viscous": f(visc), "static_torque": f(thr), "static_speed": f(thr), "spring": f(spring), "damping": f(damping) },
            "locks": { "linear": locks, "angular": [locks[2], locks[0], locks[1]], "horizon": horizon },
        });
        let params = Params::from_value(&doc).unwrap();
        let drive = physcam_dynamics::Drive::new(DVec3::from_array(force), DVec3::from_array(torque));
        let mut s = physcam_dynamics::CameraState::default();
        for k in 0..200 {
            let d = if k % 50 < 25 { drive } else { physcam_dynamics::Drive::IDLE };
            s = physcam_dynamics::step(&s, &params, &d, dt);
            if paper {
                // The paper's scheme may legitimately diverge (that is the lesson); it must not
                // produce NaN from finite input while it stays representable.
                if !s.is_finite() { break; }
            } else {
                prop_assert!(s.is_finite(), "step {k}: {s:?}");
                prop_assert!((s.orientation.length() - 1.0).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn the_documented_parameter_table_is_the_schema() {
    // docs/parameters.md's table is a copy of `parameter_table()`; regenerate it with
    // `cargo run -p physcam-dynamics --features serde --example parameter_table`.
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/parameters.md")).unwrap();
    let table = physcam_dynamics::document::parameter_table();
    let start = readme.find("| key | unit | range | default | meaning |").expect("docs/parameters.md has the parameter table");
    let end = readme[start..].find("\n\n").map_or(readme.len(), |n| start + n + 1);
    assert_eq!(&readme[start..end], table, "docs/parameters.md's parameter table differs from the schema");
}

#[test]
fn validation_ranges_are_the_schema_ranges() {
    // For each numeric key: the schema's bounds are accepted and a value just outside is refused
    // with the key's path, so the document and the schema cannot drift apart.
    use physcam_dynamics::schema::{KEYS, Kind};
    for key in KEYS {
        let doc = |x: f64| {
            let value = match key.kind {
                Kind::Triple => serde_json::json!([x, x, x]),
                _ => serde_json::json!(x),
            };
            let mut parts: Vec<&str> = key.path.split('.').collect();
            let last = parts.pop().unwrap();
            let mut v = serde_json::json!({ last: value });
            for p in parts.iter().rev() {
                v = serde_json::json!({ *p: v });
            }
            v["version"] = serde_json::json!(1);
            // The field's other end is put where the ordering rule (far > near) stays out of the way.
            match key.path {
                "field.near" => v["field"]["far"] = serde_json::json!(key.max),
                "field.far" => v["field"]["near"] = serde_json::json!(key.min),
                _ => {}
            }
            Params::from_value(&v)
        };
        match key.kind {
            Kind::Number | Kind::Triple => {
                if key.path != "field.far" {
                    assert!(doc(key.min).is_ok(), "{} accepts its minimum {}: {:?}", key.path, key.min, doc(key.min).err());
                }
                if key.path != "field.near" {
                    assert!(doc(key.max).is_ok(), "{} accepts its maximum {}: {:?}", key.path, key.max, doc(key.max).err());
                }
                let below = if key.min == 0.0 { -1e-9 } else { key.min * (1.0 - 1e-9) };
                let e = doc(below).unwrap_err().to_string();
                assert!(e.starts_with(key.path), "{}: {e}", key.path);
                let e = doc(key.max * (1.0 + 1e-9)).unwrap_err().to_string();
                assert!(e.starts_with(key.path), "{}: {e}", key.path);
            }
            _ => {}
        }
    }
}

#[test]
fn the_field_stays_ordered_whichever_end_moves() {
    // Whatever near or far the panel sets, the result is a field the document accepts.
    use physcam_dynamics::ViscosityField;
    for near in [1e-6, 0.5, 4.9, 5.0, 7.0, 1e6] {
        for far in [1e-6, 0.5, 5.0, 1e6] {
            for f in [
                ViscosityField { near, far, ..Default::default() }.ordered_from_near(),
                ViscosityField { near, far, ..Default::default() }.ordered_from_far(),
            ] {
                assert!(f.is_ordered(), "{near} {far}: {f:?}");
                let mut p = Params::default();
                p.field = f;
                assert_eq!(Params::from_json(&p.to_json()).unwrap(), p, "{near} {far}");
            }
        }
    }
    // The moved end keeps its value where it can.
    let f = ViscosityField { near: 7.0, far: 5.0, ..Default::default() }.ordered_from_near();
    assert_eq!(f.near, 7.0);
    let f = ViscosityField { near: 0.5, far: 0.1, ..Default::default() }.ordered_from_far();
    assert_eq!(f.far, 0.1);
}
