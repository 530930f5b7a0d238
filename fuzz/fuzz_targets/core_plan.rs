//! cargo fuzz target `core_plan`: see lob_fuzz::bodies::core_plan.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::core_plan(data));
