//! cargo fuzz target `summary_json`: see lob_tests::fuzz::summary_json.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::summary_json(data));
