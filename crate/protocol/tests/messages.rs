//! The protocol's messages: they round-trip through JSON, arbitrary text never panics the reader,
//! and the refusals' reasons fit a WebSocket close frame.
#![allow(missing_docs, clippy::unwrap_used)]

use physcam_protocol::*;
use proptest::prelude::*;

#[test]
fn messages_round_trip_as_the_page_writes_them() {
    let hello = read_client(r#"{"type":"hello","version":1,"role":"lecturer","name":"Ada","token":"t"}"#).unwrap();
    assert_eq!(hello, ClientMessage::Hello { version: 1, role: Role::Lecturer, name: "Ada".into(), token: Some("t".into()) });
    let drive = read_client(r#"{"type":"drive","force":[0,0,-1],"torque":[0,0.5,0]}"#).unwrap();
    assert_eq!(drive, ClientMessage::Drive(Drive { force: [0.0, 0.0, -1.0], torque: [0.0, 0.5, 0.0], brake: false }));
    for m in [
        hello,
        drive,
        ClientMessage::State { state: serde_json::json!({"views": ["a"]}) },
        ClientMessage::Poses { cameras: vec![Pose { name: "c".into(), position: [1.0, 2.0, 3.0], orientation: [1.0, 0.0, 0.0, 0.0] }] },
        ClientMessage::Following { following: false },
        ClientMessage::Allow { id: 3 },
    ] {
        assert_eq!(read_client(&write(&m)).unwrap(), m);
    }
    let members = ServerMessage::Members {
        members: vec![Member { id: 1, name: "Ada".into(), role: Role::Lecturer, following: true, allowed: false }],
    };
    let text = write(&members);
    assert!(text.contains(r#""as":"lecturer""#), "{text}");
    assert_eq!(read_server(&text).unwrap(), members);
}

#[test]
fn a_message_of_another_shape_is_refused_with_the_reason() {
    for bad in ["", "null", "[]", r#"{"type":"fly"}"#, r#"{"type":"allow"}"#, r#"{"type":"allow","id":1,"extra":2}"#, "\u{0}\u{1}"] {
        let e = read_client(bad).unwrap_err();
        assert!(matches!(e, Refusal::Malformed(_)), "{bad:?}: {e:?}");
        assert!(e.reason().starts_with("not a room message: "), "{}", e.reason());
    }
}

#[test]
fn codes_use_the_unambiguous_alphabet() {
    assert!(is_code("ABCD2345"));
    for bad in ["ABCD234", "ABCD23450", "ABCD234O", "abcd2345", "ABCD 345", "ABCD234I"] {
        assert!(!is_code(bad), "{bad}");
    }
}

proptest! {
    /// Any text at all: the reader answers (a message or a refusal) and never panics; a refusal's
    /// reason fits a close frame.
    #[test]
    fn arbitrary_text_never_panics_the_reader(text in ".{0,300}") {
        if let Err(e) = read_client(&text) {
            prop_assert!(e.reason().len() <= 123);
        }
    }

    /// Arbitrary JSON objects with a known type tag but wrong fields are refused, not misread.
    #[test]
    fn arbitrary_fields_are_refused_or_read_exactly(tag in prop::sample::select(vec!["hello", "state", "poses", "following", "drive", "allow"]), key in "[a-z]{1,8}", value in any::<i64>()) {
        let text = format!(r#"{{"type":"{tag}","{key}":{value}}}"#);
        if let Ok(m) = read_client(&text) {
            // Read: then writing it gives back a message that reads the same.
            prop_assert_eq!(read_client(&write(&m)).unwrap(), m);
        }
    }
}
