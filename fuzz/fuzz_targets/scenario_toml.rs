//! cargo fuzz target `scenario_toml`: see lob_fuzz::bodies::scenario_toml.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::scenario_toml(data));
