//! Any bytes as a WAMIT excitation (.2/.3) or mean-drift (.8/.9) file, parsed in memory
//! by the readers a vessel file's `waves: {format: wamit}` goes through: an error or a
//! table, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::rao_files::{
    parse_wamit_drift, parse_wamit_excitation, FirstColumn, WamitScaling,
};

fuzz_target!(|data: &[u8]| {
    let Some((&which, body)) = data.split_first() else {
        return;
    };
    // Files that are not UTF-8 are refused when read, before any parsing.
    let Ok(text) = std::str::from_utf8(body) else {
        return;
    };
    let scaling = WamitScaling {
        ulen_m: 1.0,
        rho_kg_m3: 1025.0,
        g_mps2: 9.81,
        first_column: if which & 2 == 0 {
            FirstColumn::PeriodS
        } else {
            FirstColumn::OmegaRadS
        },
    };
    if which & 1 == 0 {
        let _ = parse_wamit_excitation(text, "fuzz.3", &scaling);
    } else {
        let _ = parse_wamit_drift(text, "fuzz.9", &scaling);
    }
});
