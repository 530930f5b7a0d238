//! Escaping text for the XML-based outputs (KML, GPX, SVG, HTML): the one implementation.

/// Text for XML content and attributes: markup characters as entities; characters XML 1.0
/// forbids even as references (C0/C1 controls but tab, newline, CR; U+FFFE, U+FFFF) as
/// visible `\u{…}` escapes, so a name cannot make the file malformed.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
                || matches!(c, '\u{fffe}' | '\u{ffff}') =>
            {
                o.push_str(&c.escape_unicode().to_string())
            }
            c => o.push(c),
        }
    }
    o
}
