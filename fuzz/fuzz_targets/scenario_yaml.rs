//! Any text as a scenario file: an error or a scenario, never a panic; a scenario that
//! loads builds a simulator that steps without panicking (a failed step is an error).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::scenario::Scenario;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scenario) = Scenario::from_yaml_str(text, "fuzz.yaml", Path::new("/nonexistent")) else {
        return;
    };
    let mut sim = scenario
        .build_simulator()
        .expect("a scenario that loads builds its simulator");
    let commands = scenario.initial_commands();
    for _ in 0..3 {
        if sim.step(&commands).is_err() {
            break;
        }
    }
});
