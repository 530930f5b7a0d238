//! lob-cli's output model and its finiteness gate, from the CLI's sources.

#[path = "../../crates/lob-cli/src/output/model.rs"]
pub mod model;

#[path = "../../crates/lob-cli/src/output/finite.rs"]
pub mod finite;
