//! # lob-scenario
//!
//! The lob scenario file format (TOML): the schema ([`schema`]), every default in one place
//! ([`defaults`]), and resolution into a checked, local-frame [`Scenario`] whose errors say
//! what is wrong and where (file:line:column, with the offending text; SPEC §6). Shared by
//! the CLI and the Python bindings; free of CLI concerns.
//!
//! ```
//! let text = r#"
//! [agent]
//! start = [-2000.0, -2000.0]
//! [[targets]]
//! xy = [0.0, 0.0]
//! "#;
//! let s = lob_scenario::parse_str("example.toml", text).unwrap();
//! assert_eq!(s.agent.speed_mps, lob_scenario::defaults::SPEED_MPS);
//!
//! let bad = "[agent]\nstart = [0.0, 0.0]\nspeed = 3\n[[targets]]\nxy = [1.0, 0.0]\n";
//! let err = lob_scenario::parse_str("bad.toml", bad).unwrap_err();
//! assert!(err.to_string().starts_with("bad.toml:3:1: unknown field `speed`"));
//! assert_eq!(err.problems()[0].help.as_deref().map(|h| h.starts_with("did you mean `speed_mps`?")), Some(true));
//! ```

pub mod defaults;
pub mod error;
pub mod file_form;
pub mod geo;
pub mod limits;
pub mod mission_config;
pub mod model;
pub mod resolve;
pub mod schema;
pub mod time;

pub use error::{Problem, ProblemKind, ScenarioError};
pub use geo::GeoFrame;
pub use model::*;
pub use resolve::{load, parse_str, ScenarioWarning, WarningKind};
