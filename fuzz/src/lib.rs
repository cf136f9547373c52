//! The fuzz targets of stationarm's readers of input it does not control, one module each:
//! `run` takes one input and must give a result or an error, never a panic, a hang or
//! unbounded memory.
//!
//! The cargo-fuzz targets (`fuzz_targets/`, built with the `libfuzzer` feature by `cargo
//! xtask fuzz`) each hand libFuzzer's input to one `run`. The tests here run every `run` on
//! the hand-made inputs of `fuzz/seeds/` (the shipped scenarios for `scenario`, a few seeded
//! edits for `model`), so CI builds and exercises each target's code without libFuzzer.

pub mod command_line;
pub mod manifest;
pub mod model;
pub mod runs_jsonl;
pub mod scenario;

#[cfg(test)]
mod tests;
