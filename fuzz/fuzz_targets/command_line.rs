//! The cargo-fuzz target of [`stationarm_fuzz::command_line`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| stationarm_fuzz::command_line::run(data));
