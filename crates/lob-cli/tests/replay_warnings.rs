//! `lob-cli replay`: the log reader's warnings (issue 20: an ISO time without a zone, read
//! as UTC) are printed on stderr and carried in the JSON's `warnings[]`, in the same words.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod support;
use support::*;

use serde_json::Value;

#[test]
fn an_iso_time_without_a_zone_is_a_warning_on_stderr_and_in_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let text = "lat,lon,bearing_deg,time\n\
                47.0,8.0,45,2018-05-25T15:01:39\n\
                47.0,8.001,40,2018-05-25T15:01:49\n\
                47.001,8.0,50,2018-05-25T15:01:59+00:00\n\
                47.001,8.001,30,2018-05-25T15:02:09\n";
    let p = write(dir.path(), "local-times.csv", text);
    let o = lob(&["replay", &p, "--epsilon-deg", "3", "--format", "json"]);
    let v = json(&o);
    let warned: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .filter(|w| w.contains("without a zone"))
        .collect();
    assert_eq!(warned.len(), 1, "{:?}", v["warnings"]);
    let w = warned[0];
    assert_eq!(
        w,
        format!("{p}:2:13: column `time`: 3 ISO 8601 time(s) without a zone (first: row 1, `2018-05-25T15:01:39`) read as UTC; append Z or +HH:MM to each time to make its zone explicit")
    );
    let on_stderr: Vec<String> = stderr(&o)
        .lines()
        .filter(|l| l.contains("without a zone"))
        .map(String::from)
        .collect();
    assert_eq!(on_stderr, vec![format!("warning: {w}")]);

    let zoned = text
        .replace(":39\n", ":39Z\n")
        .replace(":49\n", ":49Z\n")
        .replace(":09\n", ":09Z\n");
    let p = write(dir.path(), "utc-times.csv", &zoned);
    let o = lob(&["replay", &p, "--epsilon-deg", "3", "--format", "json"]);
    let v = json(&o);
    assert!(!stderr(&o).contains("without a zone"), "{}", stderr(&o));
    assert!(!v["warnings"].to_string().contains("without a zone"));
}
