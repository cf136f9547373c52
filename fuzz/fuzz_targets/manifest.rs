//! The cargo-fuzz target of [`stationarm_fuzz::manifest`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| stationarm_fuzz::manifest::run(data));
