//! The cargo-fuzz target of [`stationarm_fuzz::model`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| stationarm_fuzz::model::run(data));
