//! Any bytes as an MSS vessel JSON, parsed in memory by the reader a vessel file's
//! `waves: {format: mss_json}` goes through: an error or a table, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vessel_sim::config::rao_files::parse_mss_json;

fuzz_target!(|data: &[u8]| {
    // Files that are not UTF-8 are refused when read, before any parsing.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = parse_mss_json(text, "fuzz.json");
});
