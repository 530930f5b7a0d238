//! cargo fuzz target `core_track`: see lob_tests::fuzz::core_track.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::core_track(data));
