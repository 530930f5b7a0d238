//! lob-cli's output model and its finiteness gate, compiled from the CLI's sources for the
//! fuzz bodies (the CLI is a binary crate; see [`crate::fuzz`]).
#![allow(missing_docs)]

#[path = "../../crates/lob-cli/src/output/model.rs"]
pub mod model;

#[path = "../../crates/lob-cli/src/output/finite.rs"]
pub mod finite;
