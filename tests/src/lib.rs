//! Cross-crate tests live in `tests/tests/`; helpers they share live here.

pub mod alloc_counter;
