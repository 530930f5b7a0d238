//! cargo fuzz target `log_kraken`: see lob_tests::fuzz::log_kraken.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_tests::fuzz::log_kraken(data));
