//! Any text as a vessel file: an error or a vessel, never a panic; a vessel that loads has a
//! finite, positive tau_max.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::vessel::VesselConfig;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(v) = VesselConfig::from_yaml_str(text, "fuzz.yaml", Path::new("/nonexistent")) {
        assert!(
            v.tau_max.iter().all(|t| t.is_finite() && *t > 0.0),
            "{:?}",
            v.tau_max
        );
    }
});
