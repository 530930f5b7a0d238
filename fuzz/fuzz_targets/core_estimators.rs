//! cargo fuzz target `core_estimators`: see lob_tests::fuzz::core_estimators.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::core_estimators(data));
