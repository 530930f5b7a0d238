//! cargo fuzz target `log_kraken`: see lob_fuzz::bodies::log_kraken.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::log_kraken(data));
