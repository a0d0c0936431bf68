//! Any bytes as an MSS vessel JSON, read the way a vessel file's
//! `waves: {format: mss_json}` reads it: an error or a table, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::rao_files::{load_vessel_raos_with_text, VesselWaveConfig};

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("vessel-sim-fuzz-mss-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("v.json");
    std::fs::write(&path, data).unwrap();
    let yaml = format!("waves: {{format: mss_json, file: {}}}", path.display());
    let cfg = VesselWaveConfig::from_yaml(&yaml, "fuzz.yaml").expect("a valid waves: section");
    let _ = load_vessel_raos_with_text(&cfg, &dir, "fuzz.yaml", &yaml);
});
