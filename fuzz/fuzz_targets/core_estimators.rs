//! cargo fuzz target `core_estimators`: see lob_fuzz::bodies::core_estimators.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::core_estimators(data));
