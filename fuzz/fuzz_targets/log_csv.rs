//! cargo fuzz target `log_csv`: see lob_fuzz::bodies::log_csv.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| lob_fuzz::bodies::log_csv(data));
