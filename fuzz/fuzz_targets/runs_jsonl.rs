//! The cargo-fuzz target of [`stationarm_fuzz::runs_jsonl`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| stationarm_fuzz::runs_jsonl::run(data));
