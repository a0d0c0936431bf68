//! Any bytes as a WAMIT excitation (.3) or mean-drift (.9) file, read the way a vessel
//! file's `waves: {format: wamit}` reads it: an error or a table, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::rao_files::{load_vessel_raos_with_text, VesselWaveConfig};

fuzz_target!(|data: &[u8]| {
    let Some((&which, body)) = data.split_first() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("vessel-sim-fuzz-wamit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The excitation is the input, or a fixed valid one with the input as the drift file.
    let fixed = "5.0 0.0 1 1.0 0.0 1.0 0.0\n10.0 0.0 1 1.0 0.0 1.0 0.0\n";
    let (excitation, drift) = if which & 1 == 0 {
        (body, None)
    } else {
        (fixed.as_bytes(), Some(body))
    };
    std::fs::write(dir.join("f.3"), excitation).unwrap();
    let mut yaml = format!(
        "waves: {{format: wamit, excitation: {}, ulen_m: 1.0, rho_kg_m3: 1025.0, g_mps2: 9.81",
        dir.join("f.3").display()
    );
    if let Some(d) = drift {
        std::fs::write(dir.join("f.9"), d).unwrap();
        yaml.push_str(&format!(", drift: {}", dir.join("f.9").display()));
    }
    yaml.push('}');
    let cfg = VesselWaveConfig::from_yaml(&yaml, "fuzz.yaml").expect("a valid waves: section");
    let _ = load_vessel_raos_with_text(&cfg, &dir, "fuzz.yaml", &yaml);
});
