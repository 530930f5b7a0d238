//! cargo fuzz target `core_plan`: see lob_tests::fuzz::core_plan.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::core_plan(data));
