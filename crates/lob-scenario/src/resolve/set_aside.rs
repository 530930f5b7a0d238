//! The first pass over a scenario file: the text into [`ScenarioFile`], with every unknown
//! key and wrongly typed value reported and set aside, so that one run names them all.

use super::did_you_mean;
use crate::error::{Problem, ProblemKind};
use crate::schema::ScenarioFile;
use std::ops::Range;

/// The value span of the key whose span is `key` anywhere in the document.
fn value_span_of(t: &toml::de::DeTable<'_>, key: &Range<usize>) -> Option<(Range<usize>, bool)> {
    fn in_value(v: &toml::de::DeValue<'_>, key: &Range<usize>) -> Option<(Range<usize>, bool)> {
        match v {
            toml::de::DeValue::Table(t) => value_span_of(t, key),
            toml::de::DeValue::Array(a) => a.iter().find_map(|x| in_value(x.get_ref(), key)),
            _ => None,
        }
    }
    for (k, v) in t.iter() {
        if k.span() == *key {
            let is_table = matches!(v.get_ref(), toml::de::DeValue::Table(_))
                || matches!(v.get_ref(), toml::de::DeValue::Array(a)
                    if a.iter().any(|x| matches!(x.get_ref(), toml::de::DeValue::Table(_))));
            return Some((v.span(), is_table));
        }
        if let Some(r) = in_value(v.get_ref(), key) {
            return Some(r);
        }
    }
    None
}

/// Blanks `key = value` (and a comma after it) with spaces, keeping every byte offset and
/// line of the text, so that later errors still point into the original file.
fn blank_key(text: &mut [u8], key: &Range<usize>, value: &Range<usize>) {
    let end = value.end.min(text.len());
    for b in text.iter_mut().take(end).skip(key.start) {
        if *b != b'\n' {
            *b = b' ';
        }
    }
    let mut i = end;
    while i < text.len() && (text[i] == b' ' || text[i] == b'\t') {
        i += 1;
    }
    if i < text.len() && text[i] == b',' {
        text[i] = b' ';
    }
}

/// The fields listed by serde's "unknown field `x`, expected one of `a`, `b`" message.
fn expected_fields(message: &str) -> Vec<&str> {
    message
        .split_once("expected")
        .map(|(_, list)| list.split('`').skip(1).step_by(2).collect())
        .unwrap_or_default()
}

/// A one-token TOML value of the type a serde "invalid type: …, expected T" message names,
/// to stand in for a wrongly typed value so that the rest of the file is still checked;
/// `None` for a type without one (a table, an array, a vocabulary word).
fn stand_in(message: &str) -> Option<&'static str> {
    let expected = message.rsplit_once("expected ")?.1.trim();
    let integer = |e: &str| {
        e.len() > 1
            && (e.starts_with('u') || e.starts_with('i'))
            && e[1..].bytes().all(|b| b.is_ascii_digit())
    };
    Some(match expected {
        // A TOML integer reads as a float too.
        "f64" | "f32" => "0",
        "a boolean" => "true",
        "a string" | "a borrowed string" => "''",
        e if integer(e) => "0",
        _ => return None,
    })
}

/// The span in the file of `span` in a working copy into which `inserted` bytes were put
/// ((offset in the copy as it is now, count)).
pub(super) fn to_file_span(inserted: &[(usize, usize)], span: &Range<usize>) -> Range<usize> {
    let before = |at: usize| -> usize {
        inserted
            .iter()
            .filter(|(offset, _)| *offset <= at)
            .map(|(_, count)| count)
            .sum()
    };
    span.start.saturating_sub(before(span.start))..span.end.saturating_sub(before(span.end))
}

/// Most problems set aside (unknown keys, wrongly typed values) before the file is resolved.
const MAX_SET_ASIDE: usize = 64;

/// The first pass over a file: what could be read, and what was set aside on the way.
pub(super) struct SetAside {
    /// The file as read (with stand-ins for wrongly typed values); `None` when the text
    /// could not be read past a problem.
    pub raw: Option<ScenarioFile>,
    /// The unknown keys, wrongly typed values and syntax errors found, in file order of
    /// discovery.
    pub problems: Vec<Problem>,
    /// The file spans of the values a stand-in replaced: a later problem there is about
    /// the stand-in, not the file, and is not reported.
    pub stand_ins: Vec<Range<usize>>,
    /// Bytes inserted into the text that `raw` was read from ((offset there, count)): its
    /// spans map back to the file through [`to_file_span`].
    pub inserted: Vec<(usize, usize)>,
}

/// The file's text as a [`ScenarioFile`], with the problems set aside on the way: unknown
/// keys (each with "did you mean" when one is close) are blanked and the text parsed again,
/// and a wrongly typed number, integer, boolean or string gets a stand-in of its type, so
/// that the rest of the file is still read and its values still checked.
pub(super) fn parse_setting_aside(file: &str, text: &str) -> SetAside {
    let mut work: Vec<u8> = text.as_bytes().to_vec();
    // Bytes inserted into `work` by stand-ins longer than the value they replace: (offset in
    // `work`, count). Spans in `work` map back to the file through them.
    let mut inserted: Vec<(usize, usize)> = Vec::new();
    let mut early: Vec<Problem> = Vec::new();
    let mut stand_ins: Vec<Range<usize>> = Vec::new();
    let raw: Option<ScenarioFile> = loop {
        let current = String::from_utf8_lossy(&work).into_owned();
        let e = match toml::from_str::<ScenarioFile>(&current) {
            Ok(raw) => break Some(raw),
            Err(e) => e,
        };
        let work_span = e.span().unwrap_or(0..0);
        let span = to_file_span(&inserted, &work_span);
        let message = e.message().trim().to_string();
        let kind = if message.starts_with("unknown field") {
            ProblemKind::UnknownKey
        } else if message.starts_with("invalid type")
            || message.starts_with("missing field")
            || message.starts_with("invalid length")
            || message.starts_with("invalid value")
        {
            ProblemKind::Type
        } else {
            ProblemKind::Syntax
        };
        let label = match kind {
            ProblemKind::UnknownKey => "unknown key",
            ProblemKind::Type => "wrong type or missing key",
            _ => "here",
        };
        let help = match kind {
            ProblemKind::UnknownKey => {
                let key = text
                    .get(span.clone())
                    .unwrap_or("")
                    .trim_matches(['"', '\'']);
                Some(match did_you_mean(key, &expected_fields(&message)) {
                    Some(m) => {
                        format!("did you mean `{m}`? (docs/scenario-format.md lists every key)")
                    }
                    None => "see docs/scenario-format.md for every key of each table".to_string(),
                })
            }
            _ => None,
        };
        let replacement = (kind == ProblemKind::Type)
            .then(|| stand_in(&message))
            .flatten();
        early.push(Problem::at(
            kind,
            file,
            text,
            span.clone(),
            message,
            label,
            help,
        ));
        if early.len() >= MAX_SET_ASIDE {
            break None;
        }
        match kind {
            // Set the unknown key aside and parse again; stop where that is not possible.
            ProblemKind::UnknownKey => {
                let Ok(doc) = toml::de::DeTable::parse(&current) else {
                    break None;
                };
                match value_span_of(doc.get_ref(), &work_span) {
                    Some((value, false)) => blank_key(&mut work, &work_span, &value),
                    _ => break None,
                }
            }
            // A value of the wrong type (the span is the value): a stand-in of the expected
            // type, padded with spaces (or, when longer, with the extra bytes noted), and
            // parse again for the file's other type errors and unknown keys. The other
            // values are then checked as usual; no problem at a stand-in is reported.
            ProblemKind::Type => {
                let slot = work_span.clone();
                let fits_on_its_line = !slot.is_empty()
                    && slot.end <= work.len()
                    && !work[slot.clone()].contains(&b'\n');
                match replacement.filter(|_| fits_on_its_line) {
                    Some(v) => {
                        let mut value = v.as_bytes().to_vec();
                        if value.len() < slot.len() {
                            value.resize(slot.len(), b' ');
                        } else if value.len() > slot.len() {
                            let count = value.len() - slot.len();
                            // Earlier insertions after this one move along with the text.
                            for (offset, _) in &mut inserted {
                                if *offset > slot.end {
                                    *offset += count;
                                }
                            }
                            inserted.push((slot.end, count));
                        }
                        work.splice(slot, value);
                        stand_ins.push(span.clone());
                    }
                    None => break None,
                }
            }
            _ => break None,
        }
    };
    SetAside {
        raw,
        problems: early,
        stand_ins,
        inserted,
    }
}
