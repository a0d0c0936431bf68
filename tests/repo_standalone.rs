//! The repository stands alone: no tracked file points outside it. A clone has nothing
//! beside it, so a path to a sibling folder of the checkout (`..` + `/shared`, or its
//! `shared/` + `data`/`docs` sub-folders), the environment variable that used to name such
//! a folder, or an absolute path of one machine (a home or work folder) only works where it
//! was written.
//!
//! The files are those `git ls-files` lists; without git (an exported tree) the tree is
//! walked, leaving out what `.gitignore` leaves out (target/, the venvs, fuzz output).
//! System paths (`/usr/bin/env`, `/tmp`, `/dev/null`, `/proc`, `/opt/ros`), URLs and
//! paths inside the repository are fine. The needles are assembled from pieces so that
//! this file does not match itself.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Tracked files, relative to the repository root.
fn tracked_files(root: &Path) -> Vec<PathBuf> {
    let out = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(["ls-files", "-z"])
        .output();
    match out {
        Ok(o) if o.status.success() && !o.stdout.is_empty() => o
            .stdout
            .split(|b| *b == 0)
            .filter(|s| !s.is_empty())
            .map(|s| PathBuf::from(String::from_utf8_lossy(s).into_owned()))
            .collect(),
        _ => {
            let mut files = Vec::new();
            walk(root, Path::new(""), &mut files);
            files.sort();
            files
        }
    }
}

/// Every file under `root/rel`, less the folders `.gitignore` names.
fn walk(root: &Path, rel: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(root.join(rel)) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = rel.join(&name);
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        if name == ".git" {
            continue; // a folder, or in a worktree a file naming the main checkout's
        }
        if kind.is_dir() {
            let at_top = rel.as_os_str().is_empty();
            let in_fuzz = rel == Path::new("fuzz");
            let ignored = name == "__pycache__"
                || (at_top && (name == "target" || name == "out" || name.starts_with(".venv")))
                || (in_fuzz && ["target", "corpus", "artifacts", "coverage"].contains(&&*name));
            if !ignored {
                walk(root, &path, files);
            }
        } else if kind.is_file() && !name.ends_with(".pyc") {
            files.push(path);
        }
    }
}

/// Why `line` points outside the repository, if it does.
fn offence(line: &str) -> Option<String> {
    let dotdot = [".", ".", "/", "shared"].concat();
    let sibling_sub = ["shared/", "data"].concat();
    let sibling_docs = ["shared/", "docs"].concat();
    let var = ["VESSEL_SIM", "_SHARED"].concat();
    if let Some(i) = line.find(&dotdot) {
        let after = line[i + dotdot.len()..].chars().next();
        if !after.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            return Some(format!("`{dotdot}`: a folder beside the checkout"));
        }
    }
    for needle in [&sibling_sub, &sibling_docs] {
        if let Some(i) = line.find(needle.as_str()) {
            // The folder as a path of its own or the tail of one, not a `my_` + `shared` one.
            let before = line[..i].chars().next_back();
            if !before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '-') {
                return Some(format!("`{needle}`: the folder beside the checkout"));
            }
        }
    }
    if line.contains(&var) {
        return Some(format!("`{var}`: a variable naming a folder outside"));
    }
    // Absolute paths of one machine: a folder at the root that is a person's or a
    // workplace's, not the system's.
    for top in ["work", "root", "home", "Users", "mnt", "media"] {
        let needle = format!("/{top}");
        let mut from = 0;
        while let Some(k) = line[from..].find(&needle) {
            let i = from + k;
            from = i + needle.len();
            let mut rest = line[from..].chars();
            let after = rest.next();
            let name_goes_on = match after {
                Some(c) if c.is_alphanumeric() || c == '_' || c == '-' => true,
                Some('.') => rest.next().is_some_and(|c| c.is_alphanumeric()),
                _ => false,
            };
            if name_goes_on {
                continue; // the needle followed by more of a name (`space`, `.md`): another name
            }
            let before = line[..i].chars().next_back();
            let starts_path = match before {
                None => true,
                // After `file://` it is a local path; after a URL's host, or `a//`, it is
                // not.
                Some('/') => line[..i].ends_with("file://"),
                // After a name, `$HOME`, `~` or `./`: relative or per user.
                Some(c) => !(c.is_alphanumeric() || "_-.~$}".contains(c)),
            };
            if starts_path {
                return Some(format!("`{needle}/...`: an absolute path of one machine"));
            }
        }
    }
    for users in [[":\\", "Users\\"].concat(), [":/", "Users/"].concat()] {
        if line.contains(&users) {
            return Some("a Windows home folder".to_string());
        }
    }
    None
}

#[test]
fn no_tracked_file_points_outside_the_repository() {
    let root = repo();
    let files = tracked_files(&root);
    assert!(
        files.iter().any(|f| f == Path::new("Cargo.toml")),
        "the file list of {} has no Cargo.toml",
        root.display()
    );
    let mut found = Vec::new();
    let mut scanned = 0;
    for f in &files {
        let Ok(bytes) = std::fs::read(root.join(f)) else {
            continue; // listed but deleted in the work tree
        };
        if bytes.contains(&0) {
            continue; // binary
        }
        scanned += 1;
        let text = String::from_utf8_lossy(&bytes);
        for (n, line) in text.lines().enumerate() {
            if let Some(why) = offence(line) {
                let shown: String = line.trim().chars().take(120).collect();
                found.push(format!("{}:{}: {why}: {shown}", f.display(), n + 1));
            }
        }
    }
    println!("{scanned} text files scanned");
    assert!(
        found.is_empty(),
        "{} line(s) point outside the repository (a clone has nothing beside it; \
         point at tests/data/reference/... or docs/... instead):\n{}",
        found.len(),
        found.join("\n")
    );
}

/// The matcher itself: what it must flag and what it must leave alone.
#[test]
fn the_matcher_flags_outside_paths_and_spares_system_paths_and_urls() {
    let s = |parts: &[&str]| parts.concat();
    let bad = [
        s(&["see ", "..", "/shared", "/docs/physics.md"]),
        s(&["read ", "..", "/shared"]),
        s(&["`", "..", "/shared`"]),
        s(&["//! The format notes are in ", "shared/", "data/raos/X.md."]),
        s(&["path = ", "\"", "/", "work", "/shared", "/data\""]),
        s(&["cd ", "/", "root", "/ws"]),
        s(&["cd ", "/", "root"]),
        s(&["it lives in ", "/", "work", "."]),
        s(&["/", "home", "/alice/ros2_ws/install/setup.bash"]),
        s(&["open('", "/", "Users", "/bob/x.csv')"]),
        s(&["file://", "/", "work", "/x.html"]),
        s(&["from ", "$", "VESSEL_SIM", "_SHARED", "/data"]),
        s(&["C:", "\\", "Users", "\\eve\\data"]),
    ];
    for line in &bad {
        assert!(offence(line).is_some(), "not flagged: {line}");
    }
    // Built from pieces like the bad ones, so that no literal outside path stands in this file.
    let good = [
        s(&["#!/usr/bin/env bash"]),
        s(&["exec 2>/dev/null; ls /proc/self/task; mktemp -p /tmp"]),
        s(&["source /opt/ros/jazzy/setup.bash"]),
        s(&["https://github.com/cybergalactic/MSS/tree/master/HYDRO"]),
        s(&["https://example.org", "/", "home", "/index.html"]),
        s(&["tests/data/reference/fossen/otter_matrices_pvs.json"]),
        s(&["mod reference_data; // tests/reference_data/mod.rs"]),
        s(&["let shared = Shared::new(2, 0); // shared between tasks"]),
        s(&[
            "my_",
            "shared/",
            "data and tests",
            "/",
            "work",
            "/x and ~/",
            "work and $HOME/",
            "work",
        ]),
        s(&[
            "/",
            "work",
            "space/x and ./",
            "home",
            "/y and ",
            "/",
            "home",
            ".md",
        ]),
        s(&["USERID_PATH=C:\\WAMITv63"]),
    ];
    for line in &good {
        assert_eq!(offence(line), None, "flagged: {line}");
    }
}

/// The walk that stands in for git finds the same files git tracks (less none that
/// matter): a tree exported without .git is checked as thoroughly.
#[test]
fn the_walk_without_git_covers_every_tracked_file() {
    let root = repo();
    let mut walked = Vec::new();
    walk(&root, Path::new(""), &mut walked);
    let walked: std::collections::HashSet<PathBuf> = walked.into_iter().collect();
    let tracked = tracked_files(&root);
    let missing: Vec<String> = tracked
        .iter()
        .filter(|f| root.join(f).is_file() && !walked.contains(*f))
        .map(|f| f.display().to_string())
        .collect();
    assert!(missing.is_empty(), "tracked but not walked: {missing:?}");
}
