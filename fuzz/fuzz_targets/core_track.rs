//! cargo fuzz target `core_track`: see lob_fuzz::bodies::core_track.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::core_track(data));
