//! # lob-firmware
//!
//! lob on a Cortex-M4F: the `thesis-single` mission (SPEC §8) flown by the onboard loop of
//! [`mission`], printed line by line in the format of [`report`]. The same library builds
//! for the host (`lob-firmware-host`, feature `host`), which prints the same lines with the
//! platform's float library and compares them with the firmware's output under QEMU.
//!
//! See `docs/onboard.md` for putting lob on a real board.
#![no_std]

pub mod mission;
pub mod report;

pub use lob_core::plan::Preset;

/// The presets the firmware flies, in order.
pub const PRESETS: [Preset; 2] = [Preset::Thesis, Preset::Default];

/// The mission seed (the scenario file's `seed = 1`).
pub const SEED: u64 = 1;
