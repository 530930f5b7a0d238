//! One module per subcommand.

pub mod calibrate;
pub mod export;
pub mod live;
pub mod montecarlo;
pub mod replay;
pub mod replay_run;
pub mod run;
pub mod sweep;
pub mod validate;
