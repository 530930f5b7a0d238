//! Integrity: inconsistent LOBs, their detection and recovery (SPEC §6).
