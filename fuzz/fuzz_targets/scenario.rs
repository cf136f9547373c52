//! The cargo-fuzz target of [`stationarm_fuzz::scenario`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| stationarm_fuzz::scenario::run(data));
