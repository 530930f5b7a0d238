//! # lob-firmware
//!
//! lob on a Cortex-M4F: the `thesis-single` mission (SPEC §8) flown by the onboard loop of
//! [`onboard_loop`], printed line by line in the format of [`report`]. The same library builds
//! for the host (`lob-firmware-host`, feature `host`), which prints the same lines with the
//! platform's float library and compares them with the firmware's output under QEMU.
//!
//! See `docs/onboard.md` for putting lob on a real board.
#![no_std]

pub mod onboard_loop;
pub mod report;

pub use lob_core::plan::Preset;

/// One mission the firmware flies: `thesis-single` with a preset, optionally with injected
/// outliers (which exercise the track's integrity recovery on the target).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mission {
    /// The name printed in every line (`mission=NAME`).
    pub name: &'static str,
    /// The planner preset.
    pub preset: Preset,
    /// Probability that a LOB is an outlier (its error gets an extra
    /// U(±[`OUTLIER_MAGNITUDE_DEG`])).
    pub outlier_rate: f64,
}

/// Magnitude of an injected outlier, degrees (far beyond ε = 3°).
pub const OUTLIER_MAGNITUDE_DEG: f64 = 20.0;

/// The missions the firmware flies, in order.
pub const MISSIONS: [Mission; 3] = [
    Mission {
        name: "thesis",
        preset: Preset::Thesis,
        outlier_rate: 0.0,
    },
    Mission {
        name: "default",
        preset: Preset::Default,
        outlier_rate: 0.0,
    },
    Mission {
        name: "thesis-outliers",
        preset: Preset::Thesis,
        outlier_rate: 0.1,
    },
];

/// The mission seed (the scenario file's `seed = 1`).
pub const SEED: u64 = 1;
