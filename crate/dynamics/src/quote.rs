//! User text inside error messages: escaped (no line breaks or control characters reach a
//! one-line message) and shortened (a 10 MB input is not echoed back).

/// How many characters of user text a message quotes before it shortens with `…`.
pub const QUOTED_CHARS: usize = 40;

/// `text` as a message quotes it: in backticks, control characters escaped (`\n`, `\r`, `\t`,
/// `\u{…}`), at most [`QUOTED_CHARS`] characters, longer text cut with `…` and its length.
#[must_use]
pub fn quote(text: &str) -> String {
    let mut out = String::from("`");
    let total = text.chars().count();
    for c in text.chars().take(QUOTED_CHARS) {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('`');
    if total > QUOTED_CHARS {
        out.push_str(&format!("… ({total} characters)"));
    }
    out
}

/// `text` as it is when it is short and has no control characters (a file name), else [`quote`]d.
#[must_use]
pub fn shown(text: &str) -> String {
    if text.chars().count() <= QUOTED_CHARS && !text.chars().any(char::is_control) { text.to_owned() } else { quote(text) }
}

#[cfg(test)]
mod tests {
    use super::{quote, shown};

    #[test]
    fn quotes_are_one_line_and_short() {
        assert_eq!(quote("mass"), "`mass`");
        assert_eq!(quote("a\nb\r\tc\u{1}"), "`a\\nb\\r\\tc\\u{1}`");
        let long = "x".repeat(10_000_000);
        let q = quote(&long);
        assert!(q.len() < 80 && q.ends_with("(10000000 characters)"), "{q}");
        assert!(!q.contains('\n'));
        assert_eq!(shown("/tmp/a b.json"), "/tmp/a b.json");
        assert_eq!(shown("a\nb"), "`a\\nb`");
    }
}
