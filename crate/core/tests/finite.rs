//! The page's physics stays finite for every allowed document (#30): not only the dynamics' step
//! (`physcam-dynamics`'s hardening test) but the path the page runs — the document's text imported
//! into a `Session`, the default scene's rig scale and distance field, the frame stepper under the
//! page's uneven frame times, the keys held and released.
#![allow(missing_docs, clippy::unwrap_used)]

use std::sync::{Arc, OnceLock};

use glam::DVec3;
use physcam_core::Session;
use physcam_core::storage::MemoryStorage;
use physcam_dynamics::{Integrator, PRESETS, Params};
use physcam_input::keyboard::Key;
use proptest::prelude::*;

fn scene() -> Arc<physcam_scene::Scene> {
    static SCENE: OnceLock<Arc<physcam_scene::Scene>> = OnceLock::new();
    SCENE.get_or_init(|| Arc::new(physcam_scene::load(include_bytes!("../../../web/assets/default.glb")).unwrap())).clone()
}

/// The ends of the document's ranges and a value between: where a step is most likely to break.
fn extreme(lo: f64, hi: f64) -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(lo), Just(hi), Just((lo * hi).sqrt()), (lo.ln()..=hi.ln()).prop_map(f64::exp)]
}

fn coefficient() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(0.0), extreme(1e-6, 1e6)]
}

fn triple(s: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = DVec3> {
    (s.clone(), s.clone(), s).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// A preset with its mass, inertia, friction and springs, floor, field and integrator replaced by
/// any allowed values.
fn params() -> impl Strategy<Value = Params> {
    (
        0..PRESETS.len(),
        extreme(0.01, 1e6),
        proptest::option::of(triple(extreme(1e-6, 1e6))),
        (triple(coefficient()), triple(coefficient()), triple(coefficient()), triple(coefficient())),
        (triple(coefficient()), triple(coefficient()), triple(coefficient()), triple(coefficient())),
        (any::<bool>(), any::<bool>(), any::<bool>()),
    )
        .prop_map(|(preset, mass, inertia, (lv, lt, ls, lk), (av, at, as_, ak), (floor, field, paper))| {
            let mut p = (PRESETS[preset].build)();
            p.mass = mass;
            p.inertia = inertia;
            (p.linear.viscous, p.linear.static_threshold, p.linear.static_speed, p.linear.spring) = (lv, lt, ls, lk);
            (p.angular.viscous, p.angular.static_threshold, p.angular.static_speed, p.angular.spring) = (av, at, as_, ak);
            p.floor = floor;
            p.field.enabled = field;
            if paper {
                p.integrator = Integrator::Paper;
            }
            p
        })
}

/// Frame times a page sees: 240 Hz to a stalled tab's quarter second.
fn frame_dt() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1.0 / 240.0), Just(1.0 / 60.0), Just(1.0 / 30.0), Just(0.25), 0.001..0.25f64]
}

const KEYS: [Key; 6] = [Key::Forward, Key::Left, Key::Up, Key::YawLeft, Key::PitchUp, Key::RollRight];

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn the_page_path_stays_finite_at_rest_and_under_the_keys(p in params(), keys in proptest::bits::u8::masked(0b11_1111), dts in proptest::collection::vec(frame_dt(), 40)) {
        let mut s = Session::new(Box::new(MemoryStorage::default()));
        s.show_scene(scene(), physcam_scene::DEFAULT_SCENE_NAME.into(), None);
        // As the page takes a document: its text, validated.
        s.import_params(&p.to_json());
        prop_assert_eq!(s.cameras.params(), &p, "the document round-trips");
        let lost = |s: &Session| s.messages().all().any(|m| m.text.contains("stopped being finite"));
        // At rest first (no input), then with the keys held, then released.
        for (k, dt) in dts.iter().enumerate() {
            for (i, key) in KEYS.iter().enumerate() {
                s.live.keyboard.set(*key, (10..25).contains(&k) && keys >> i & 1 == 1);
            }
            s.advance(&[], true, *dt);
            prop_assert!(s.cameras.selected().rig.state().is_finite(), "frame {}: {:?}", k, s.cameras.selected().rig.state());
            prop_assert!(!lost(&s), "frame {}: the camera was put back home (not finite)", k);
        }
        prop_assert!(s.cameras.selected().rig.state().time > 0.0, "it stepped");
    }
}

#[test]
fn the_issues_small_inertia_document_stays_at_rest_in_the_page_path() {
    // #30's document: inertia 1e-6 on every axis, frictionless or with springs of 1e6. With no
    // input and the camera at rest no force acts, so it stays exactly where the scene put it.
    for springs in [false, true] {
        let mut s = Session::new(Box::new(MemoryStorage::default()));
        s.show_scene(scene(), physcam_scene::DEFAULT_SCENE_NAME.into(), None);
        let mut p = s.cameras.params().clone();
        p.inertia = Some(DVec3::splat(1e-6));
        p.angular.viscous = DVec3::ZERO;
        p.linear.viscous = DVec3::ZERO;
        if springs {
            p.angular.spring = DVec3::splat(1e6);
            p.angular.static_threshold = DVec3::splat(1e6);
            p.angular.static_speed = DVec3::splat(1e6);
        }
        s.import_params(&p.to_json());
        let home = *s.cameras.selected().rig.state();
        for _ in 0..120 {
            s.advance(&[], true, 1.0 / 60.0);
        }
        let now = s.cameras.selected().rig.state();
        assert!((now.time - 2.0).abs() < 1e-9, "two seconds stepped: t = {}", now.time);
        assert_eq!(now.position, home.position);
        assert_eq!(now.orientation, home.orientation);
        assert!(!s.messages().all().any(|m| m.text.contains("finite")));
    }
}
