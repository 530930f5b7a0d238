//! cargo fuzz target `scenario_toml`: see lob_tests::fuzz::scenario_toml.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::scenario_toml(data));
