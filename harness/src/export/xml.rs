//! Writing XML text by hand, safely: attribute values escaped, comments that cannot end
//! early, numbers in the shortest form that reads back to the same f64.

use std::fmt::Write as _;

/// `s` as the value of an attribute in double quotes.
pub fn attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// `text` as an XML comment, one `<!-- … -->` block with every line indented by
/// `indent`; "--" (which would end or break a comment) is written "- -".
pub fn comment(indent: &str, text: &str) -> String {
    let mut safe = text.to_string();
    while safe.contains("--") {
        safe = safe.replace("--", "- -");
    }
    let safe = safe.trim_end_matches('-');
    let mut out = format!("{indent}<!--\n");
    for line in safe.lines() {
        if line.is_empty() {
            out.push('\n');
        } else {
            let _ = writeln!(out, "{indent}  {line}");
        }
    }
    let _ = writeln!(out, "{indent}-->");
    out
}

/// A number in the shortest form that reads back to the same f64 (Rust's `Display`:
/// `0.1`, `1e-7`); `-0` is written `0`.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x}")
    }
}

/// Numbers separated by spaces.
pub fn nums(xs: &[f64]) -> String {
    xs.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_comment_cannot_be_closed_by_its_text() {
        let c = comment("", "a --> b ---- c-");
        let inner = &c["<!--".len()..c.len() - "-->\n".len()];
        assert!(!inner.contains("--"), "{c}");
        assert!(roxmltree::Document::parse(&format!("<r>{c}</r>")).is_ok());
    }

    #[test]
    fn attributes_are_escaped() {
        assert_eq!(attr(r#"a<b&"c'"#), "a&lt;b&amp;&quot;c&apos;");
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.1, 1e-7, -2.5e300, 0.557e-2, -0.0] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(num(-0.0), "0");
    }
}
