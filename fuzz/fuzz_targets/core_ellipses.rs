//! cargo fuzz target `core_ellipses`: see lob_tests::fuzz::core_ellipses.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::core_ellipses(data));
