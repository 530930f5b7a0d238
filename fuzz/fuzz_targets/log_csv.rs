//! cargo fuzz target `log_csv`: see lob_tests::fuzz::log_csv.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::log_csv(data));
