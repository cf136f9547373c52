//! Scenario parsing and validation on arbitrary text (`Scenario::parse`, then
//! `config::validate` on what it accepts): a scenario or an error naming the file, never a
//! panic, a hang or unbounded memory. The error's message is rendered too, since locating the
//! key and the line in the text is part of the parser.

use std::path::Path;

use stationarm::config::{validate, Scenario};

/// One input: a result or an error, never a panic (the target's contract above).
pub fn run(data: &[u8]) {
    // A scenario file that is not UTF-8 is refused before it is parsed (`Scenario::load`).
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scenario::parse(text, Path::new("scenarios/fuzz.toml")) {
        Ok(scenario) => {
            let _ = validate(&scenario.walk).map_err(|e| e.to_string());
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
}
