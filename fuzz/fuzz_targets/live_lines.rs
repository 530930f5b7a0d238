//! cargo fuzz target `live_lines`: see lob_fuzz::bodies::live_lines.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::live_lines(data));
