//! cargo fuzz target `summary_json`: see lob_fuzz::bodies::summary_json.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::summary_json(data));
