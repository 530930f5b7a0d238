//! cargo fuzz target `core_ellipses`: see lob_fuzz::bodies::core_ellipses.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::core_ellipses(data));
