//! Data files the binary carries, so that catalogue vessels (whose files are embedded
//! too) find their RAO tables wherever the binary runs.

use std::path::{Component, Path, PathBuf};

/// (path relative to the crate root, contents).
const FILES: &[(&str, &str)] = &[(
    "config/raos/supply_mss_vessel.json",
    include_str!("../../config/raos/supply_mss_vessel.json"),
)];

/// `path` with `.` and `..` resolved lexically (the file need not exist).
fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// The file's text from disk or, failing that, from the embedded copy of the same
/// path in the source tree the binary was built from.
pub fn read_to_string(path: &Path) -> std::io::Result<String> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(text),
        Err(e) => {
            let wanted = normalize(path);
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            FILES
                .iter()
                .find(|(rel, _)| normalize(&root.join(rel)) == wanted)
                .map(|(_, text)| text.to_string())
                .ok_or(e)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_copy_is_found_through_dotdot_and_equals_the_file() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let via = root.join("config/vessels/../raos/supply_mss_vessel.json");
        let on_disk = std::fs::read_to_string(root.join(FILES[0].0)).unwrap();
        assert_eq!(read_to_string(&via).unwrap(), on_disk);
        assert!(read_to_string(&root.join("config/raos/none.json")).is_err());
    }
}
