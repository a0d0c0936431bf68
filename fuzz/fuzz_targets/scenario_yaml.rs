//! Any text as a scenario file, read as both forms (one craft, `vessel:`; a fleet,
//! `vessels:`): an error or a scenario, never a panic; a scenario that loads builds its
//! simulator (a fleet its World) that steps without panicking (a failed step is an error).
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::fleet::FleetScenario;
use vessel_sim::config::scenario::Scenario;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let dir = Path::new("/nonexistent");
    if let Ok(scenario) = Scenario::from_yaml_str(text, "fuzz.yaml", dir) {
        let mut sim = scenario
            .build_simulator()
            .expect("a scenario that loads builds its simulator");
        let commands = scenario.initial_commands();
        for _ in 0..3 {
            if sim.step(&commands).is_err() {
                break;
            }
        }
    }
    // The fleet loader on the same text: it refuses a single-vessel file itself.
    if let Ok(fleet) = FleetScenario::from_yaml_str(text, "fuzz.yaml", dir) {
        let mut world = fleet
            .build_world()
            .expect("a fleet scenario that loads builds its World");
        for _ in 0..3 {
            if world.step().is_err() {
                break;
            }
        }
    }
});
