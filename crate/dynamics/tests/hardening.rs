//! Any finite input within the documented ranges keeps the state finite; bad documents and input
//! streams are refused with one line, never a panic.
#![cfg(feature = "serde")]
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_dynamics::{
    AxisFriction, CameraState, Drive, EmptyScene, Integrator, Locks, MAX_DRIVE, Params, PreparedStep, ViscosityField, replay,
};
use proptest::prelude::*;

/// A positive value spread evenly over the decades from `lo` to `hi`.
fn decades(lo: f64, hi: f64) -> impl Strategy<Value = f64> + Clone {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// A coefficient of the document: 0 or anywhere from 1e-6 to 1e6.
fn coefficient() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(0.0), decades(1e-6, 1e6), Just(1e6)]
}

fn triple(s: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = DVec3> {
    (s.clone(), s.clone(), s).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn friction() -> impl Strategy<Value = AxisFriction> {
    (triple(coefficient()), triple(coefficient()), triple(coefficient()), triple(coefficient()), triple(coefficient())).prop_map(
        |(viscous, static_threshold, static_speed, spring, damping)| AxisFriction {
            viscous,
            static_threshold,
            static_speed,
            spring,
            damping,
        },
    )
}

/// Every parameter set the document accepts (the field off: there is no scene here).
fn params() -> impl Strategy<Value = Params> {
    (
        prop_oneof![Just(Integrator::Stable), Just(Integrator::Paper)],
        decades(0.01, 1e6),
        triple(decades(1e-3, 1e3)),
        proptest::option::of(triple(decades(1e-6, 1e6))),
        friction(),
        friction(),
        (proptest::array::uniform3(any::<bool>()), proptest::array::uniform3(any::<bool>()), any::<bool>()),
        (decades(1.0, 1e3), any::<bool>()),
    )
        .prop_map(|(integrator, mass, size, inertia, linear, angular, (l, a, horizon), (brake, floor))| Params {
            integrator,
            mass,
            size,
            inertia,
            linear,
            angular,
            locks: Locks { linear: l, angular: a, horizon },
            brake,
            field: ViscosityField::default(),
            floor,
        })
}

/// A force or torque component anywhere in ±MAX_DRIVE, its magnitude spread over the decades.
fn drive_component() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(0.0), (decades(1e-9, MAX_DRIVE), any::<bool>()).prop_map(|(x, neg)| if neg { -x } else { x }), Just(MAX_DRIVE)]
}

fn drive() -> impl Strategy<Value = Drive> {
    (triple(drive_component()), triple(drive_component()), any::<bool>())
        .prop_map(|(force, torque, brake)| Drive { brake, ..Drive::new(force, torque) })
}

/// A start within camsim's `--start` ranges: |p| ≤ 1e9 m, |v| ≤ 1e6 m/s, |ω| ≤ 1e6 rad/s.
fn start() -> impl Strategy<Value = CameraState> {
    fn signed(hi: f64) -> impl Strategy<Value = f64> + Clone {
        (decades(1e-6, hi), any::<bool>()).prop_map(|(x, neg)| if neg { -x } else { x })
    }
    (triple(signed(1e9)), (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, 0.01..1.0f64), triple(signed(1e6)), triple(signed(1e6))).prop_map(
        |(p, (x, y, z, w), v, omega)| CameraState {
            linear_velocity: v,
            angular_velocity: omega,
            ..CameraState::at_rest(p, DQuat::from_xyzw(x, y, z, w).normalize())
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn finite_state_and_input_stay_finite(p in params(), a in drive(), b in drive(), s in start()) {
        // The stable integrator for every allowed set; the paper's scheme may diverge by design
        // (ω·Δt > 2) but never past finite numbers.
        let prepared = PreparedStep::new(&p, 1.0 / 120.0);
        let mut state = s;
        for k in 0..240 {
            let d = if k % 60 < 30 { &a } else { &b };
            prepared.step_in_place(&mut state, d, &EmptyScene);
            prop_assert!(state.is_finite(), "step {k}: {state:?}");
            let one_shot = physcam_dynamics::step(&s, &p, d, 1.0 / 120.0);
            prop_assert!(one_shot.is_finite());
        }
    }

    #[test]
    fn any_text_as_a_document_or_stream_is_refused_in_one_line(text in ".{0,300}") {
        for message in [Params::from_json(&text).err().map(|e| e.to_string()), replay::parse_csv(&text).err().map(|e| e.to_string())].into_iter().flatten() {
            prop_assert!(!message.contains('\n') && !message.contains('\r'), "{message}");
            prop_assert!(message.len() < 600, "{} bytes", message.len());
        }
    }

    #[test]
    fn documents_with_odd_keys_and_values_are_refused_in_one_line(key in "\\PC{0,80}", value in prop_oneof![
        Just(serde_json::json!(null)), any::<f64>().prop_map(|x| serde_json::json!(x)), ".{0,200}".prop_map(|s| serde_json::json!(s)),
    ]) {
        let mut doc = serde_json::json!({ "version": 1 });
        doc[key.as_str()] = value.clone();
        doc["linear"] = serde_json::json!({ key.as_str(): value });
        if let Err(e) = Params::from_value(&doc) {
            let message = e.to_string();
            prop_assert!(!message.contains('\n') && !message.contains('\r'), "{message}");
            prop_assert!(message.len() < 600, "{} bytes", message.len());
        }
    }
}

#[test]
fn a_stream_beyond_the_drive_range_is_refused() {
    let e = replay::parse_csv("t,fx,fy,fz,tx,ty,tz\n0,1e306,0,0,0,0,0\n1,0,0,0,0,0,0\n").unwrap_err().to_string();
    assert!(e.starts_with("line 2: `fx` must be within ±1000000 N"), "{e}");
    assert!(replay::parse_csv(&format!("t,fx,fy,fz,tx,ty,tz\n0,{MAX_DRIVE},0,0,0,0,-{MAX_DRIVE}\n1,0,0,0,0,0,0\n")).is_ok());
}
