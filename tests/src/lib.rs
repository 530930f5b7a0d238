//! Cross-crate tests live in `tests/tests/`; shared helpers go here.
