//! The `walk` binary's command line (`src/bin/walk/cli.rs`, clap) on arbitrary argument
//! vectors, the input split on NUL bytes into arguments (not UTF-8 where it is not): a parsed
//! command line or clap's error, rendered as the binary renders it, never a panic, a hang or
//! unbounded memory. A sweep's `--shard`/`--shards` are resolved as `walk sweep` resolves them
//! (with no scheduler variables): a valid shard or an error.
//!
//! The binary's own `cli.rs` is compiled into this target (`#[path]`): it depends only on clap
//! and the library, so the target parses exactly what `walk` parses. In debug builds (and
//! `cargo fuzz`'s, which keep debug assertions) clap also checks the command's definition.

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;

use clap::Parser;
use stationarm::sweep::Shard;

// The binary reads every field; this target reads few of them.
#[allow(dead_code)]
#[path = "../../src/bin/walk/cli.rs"]
mod cli;

/// One input: a result or an error, never a panic (the target's contract above).
pub fn run(data: &[u8]) {
    let args: Vec<OsString> = if data.is_empty() {
        Vec::new()
    } else {
        data.split(|&b| b == 0)
            .map(|a| OsString::from_vec(a.to_vec()))
            .collect()
    };
    match cli::Cli::try_parse_from(std::iter::once(OsString::from("walk")).chain(args)) {
        Ok(cli) => {
            if let Some(cli::Command::Sweep(sweep)) = cli.command {
                if let Ok(shard) = Shard::resolve(sweep.shard.as_deref(), sweep.shards, |_| None) {
                    assert!(shard.is_valid(), "{shard:?} accepted");
                }
            }
        }
        // An error as `walk` prints it: one line, with clap's tips (help and version aside).
        Err(e) => {
            let line = cli::usage_error(&e.render().to_string());
            assert!(!line.contains('\n'), "{line:?} is not one line");
        }
    }
}
