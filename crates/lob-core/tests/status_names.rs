//! The status enums have one name each: the `Named` name every output writes is the serde
//! name.
#![allow(clippy::unwrap_used, missing_docs)]

use lob_core::integrity::LobStatus;
use lob_core::sim::StepStatus;
use lob_core::vocabulary::Named;

fn serde_name<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v)
        .unwrap()
        .trim_matches('"')
        .to_string()
}

#[test]
fn step_status_names_are_the_serde_names() {
    assert_eq!(StepStatus::ALL.len(), 5);
    for s in StepStatus::ALL {
        assert_eq!(s.name(), serde_name(s));
        assert_eq!(StepStatus::from_name(s.name()), Some(*s));
    }
}

#[test]
fn lob_status_names_are_the_serde_names() {
    let names: Vec<&str> = LobStatus::names().collect();
    assert_eq!(names, ["active", "rejected", "dropped"]);
    for s in LobStatus::ALL {
        assert_eq!(s.name(), serde_name(s));
    }
}
