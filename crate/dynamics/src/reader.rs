//! What every document reader shares — parameter documents, takes and lessons alike: one error
//! type that says where a document is wrong (`at`, a key path such as `linear.viscous[1]`, empty for
//! the document as a whole) and why, the paths themselves, and the checks each makes (an object's
//! keys, a number in its range, a value's kind for messages). Each document keeps the wording its
//! users have read so far ([`DocKind`]): a take names its key in backticks, the others before a colon.

use std::fmt;

use serde_json::{Map, Value};

/// Which document a [`DocError`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DocKind {
    /// A parameter document.
    Parameters,
    /// A take.
    Take,
    /// A lesson.
    Lesson,
}

/// Why a document was refused: where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DocError {
    /// The document it is about.
    pub kind: DocKind,
    /// The key path, e.g. `linear.viscous[1]`; empty for the document as a whole.
    pub at: String,
    /// What is wrong and what is allowed.
    pub why: String,
}

impl DocError {
    /// `why` at `at` of a `kind` document.
    pub fn new(kind: DocKind, at: impl Into<String>, why: impl Into<String>) -> Self {
        Self { kind, at: at.into(), why: why.into() }
    }

    /// The same problem, its place under `parent` (a document inside another, as a take's
    /// parameters), said the way `kind`'s messages say it.
    #[must_use]
    pub fn under(self, kind: DocKind, parent: &str) -> Self {
        Self { kind, at: child(parent, &self.at), why: self.why }
    }
}

impl fmt::Display for DocError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.at.is_empty(), self.kind) {
            (true, _) => f.write_str(&self.why),
            (false, DocKind::Take) => write!(f, "`{}` {}", self.at, self.why),
            (false, _) => write!(f, "{}: {}", self.at, self.why),
        }
    }
}

impl std::error::Error for DocError {}

/// The path of `key` inside `parent` (either may be empty; an index `[i]` joins without a dot).
#[must_use]
pub fn child(parent: &str, key: &str) -> String {
    match (parent.is_empty(), key.is_empty()) {
        (_, true) => parent.to_owned(),
        (true, false) => key.to_owned(),
        (false, false) if key.starts_with('[') => format!("{parent}{key}"),
        (false, false) => format!("{parent}.{key}"),
    }
}

/// The path of element `i` of the array at `parent`.
#[must_use]
pub fn index(parent: &str, i: usize) -> String {
    format!("{parent}[{i}]")
}

/// What kind of JSON value `v` is, for messages.
#[must_use]
pub fn value_kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// The first key of `map` that is not among `known`, if any.
#[must_use]
pub fn unknown_key<'a>(map: &'a Map<String, Value>, known: &[&str]) -> Option<&'a str> {
    map.keys().map(String::as_str).find(|k| !known.contains(k))
}

/// `v` as a number in `min..=max`, or why not, in `kind`'s words.
///
/// # Errors
/// Not a number, not finite, or out of the range.
pub fn number(kind: DocKind, v: &Value, at: &str, min: f64, max: f64) -> Result<f64, DocError> {
    let fail = |why: String| DocError::new(kind, at, why);
    let x = v.as_f64().ok_or_else(|| match kind {
        DocKind::Take => fail(format!("must be a number, got {}", value_kind(v))),
        _ => fail(format!("must be a number from {min} to {max}, got {}", value_kind(v))),
    })?;
    if !x.is_finite() {
        return Err(fail("must be a finite number".into()));
    }
    if !(min..=max).contains(&x) {
        return Err(match kind {
            DocKind::Take => fail(format!("must be within {min}…{max}, got {x}")),
            _ => fail(format!("must be a number from {min} to {max} (got {x})")),
        });
    }
    Ok(x)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_place_is_said_the_way_its_document_says_it() {
        assert_eq!(DocError::new(DocKind::Take, "steps.dt", "is missing").to_string(), "`steps.dt` is missing");
        assert_eq!(DocError::new(DocKind::Parameters, "mass", "is wrong").to_string(), "mass: is wrong");
        assert_eq!(DocError::new(DocKind::Lesson, "", "is not JSON").to_string(), "is not JSON");
        let inner = DocError::new(DocKind::Parameters, "linear.viscous[1]", "must be …");
        assert_eq!(inner.under(DocKind::Take, "layers[0].params").to_string(), "`layers[0].params.linear.viscous[1]` must be …");
    }

    #[test]
    fn paths_join_keys_with_dots_and_indices_without() {
        assert_eq!(child("", "a"), "a");
        assert_eq!(child("a", ""), "a");
        assert_eq!(child("a", "b"), "a.b");
        assert_eq!(child("a", "[2]"), "a[2]");
        assert_eq!(index("steps", 3), "steps[3]");
    }

    #[test]
    fn a_number_out_of_range_says_the_range() {
        let e = number(DocKind::Parameters, &json!(5), "x", 0.0, 1.0).unwrap_err();
        assert_eq!(e.to_string(), "x: must be a number from 0 to 1 (got 5)");
        let e = number(DocKind::Take, &json!("a"), "x", 0.0, 1.0).unwrap_err();
        assert_eq!(e.to_string(), "`x` must be a number, got a string");
        assert_eq!(number(DocKind::Lesson, &json!(0.5), "x", 0.0, 1.0), Ok(0.5));
    }
}
