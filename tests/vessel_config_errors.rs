//! Bad vessel files are refused with the file, line, key path and what was expected.

use std::path::Path;

use vessel_sim::config::vessel::{VesselConfig, CATALOGUE};
use vessel_sim::config::ConfigError;

fn otter_text() -> &'static str {
    CATALOGUE.iter().find(|(n, _)| *n == "otter").unwrap().1
}

fn load(text: &str) -> Result<(), ConfigError> {
    VesselConfig::from_yaml_str(text, "bad.yaml", Path::new(".")).map(|_| ())
}

/// The 1-based line of the first line containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn expect_err(text: &str, key_path: &str, line_needle: &str, message_part: &str) {
    let e = load(text).expect_err("the file must be refused");
    assert_eq!(e.file, "bad.yaml");
    assert_eq!(e.key_path, key_path, "{e}");
    assert_eq!(e.line, Some(line_of(text, line_needle)), "{e}");
    assert!(
        e.message.contains(message_part),
        "message `{}` lacks `{message_part}`",
        e.message
    );
    // The printed form is file:line: key.path: message.
    assert!(e
        .to_string()
        .starts_with(&format!("bad.yaml:{}: {key_path}", e.line.unwrap())));
}

#[test]
fn catalogue_vessels_load() {
    for (name, text) in CATALOGUE {
        let v = VesselConfig::from_yaml_str(text, name, Path::new(".")).unwrap();
        assert_eq!(&v.config.name, name);
    }
}

#[test]
fn unknown_key() {
    let text = otter_text().replace("  mass_kg: 80.0", "  mass_kg: 80.0\n  colour: red");
    expect_err(
        &text,
        "rigid_body.colour",
        "colour: red",
        "unknown key 'colour'",
    );
}

#[test]
fn missing_field() {
    let text = otter_text().replace("  mass_kg: 80.0\n", "");
    let e = load(&text).unwrap_err();
    assert_eq!(e.key_path, "rigid_body");
    assert!(e.message.contains("missing key 'mass_kg'"), "{e}");
    assert_eq!(e.line, Some(line_of(&text, "rigid_body:")), "{e}");
}

#[test]
fn negative_mass() {
    let text = otter_text().replace("mass_kg: 80.0", "mass_kg: -80.0");
    expect_err(
        &text,
        "rigid_body.mass_kg",
        "mass_kg: -80.0",
        "expected a finite number > 0",
    );
}

#[test]
fn wrong_type() {
    let text = otter_text().replace("mass_kg: 80.0", "mass_kg: heavy");
    expect_err(
        &text,
        "rigid_body.mass_kg",
        "mass_kg: heavy",
        "expected a number, got the text 'heavy'",
    );
}

#[test]
fn non_symmetric_inertia() {
    let text = otter_text().replace(
        "- [2.516650390625, 0.0, 15.102099609375]",
        "- [-2.516650390625, 0.0, 15.102099609375]",
    );
    expect_err(
        &text,
        "rigid_body.inertia_kg_m2",
        "inertia_kg_m2:",
        "symmetric",
    );
}

#[test]
fn non_symmetric_added_mass_matrix() {
    let text = otter_text().replace(
        "  diagonal: [5.5, 82.5, 55.0, 3.3357839218750005, 17.213359375, 25.673569335937497]",
        "  matrix:\n    - [5.5, 1, 0, 0, 0, 0]\n    - [0, 82.5, 0, 0, 0, 0]\n    - [0, 0, 55, 0, 0, 0]\n    - [0, 0, 0, 3.3, 0, 0]\n    - [0, 0, 0, 0, 17.2, 0]\n    - [0, 0, 0, 0, 0, 25.7]",
    );
    expect_err(
        &text,
        "added_mass.matrix",
        "  matrix:",
        "expected a symmetric matrix",
    );
}

#[test]
fn non_positive_definite_mass() {
    // A negative added mass in heave larger than the rigid-body mass: M33 < 0.
    let text = otter_text().replace(
        "diagonal: [5.5, 82.5, 55.0,",
        "diagonal: [5.5, 82.5, -200.0,",
    );
    expect_err(&text, "added_mass", "added_mass:", "positive definite");
    // A non-positive-definite inertia.
    let text = otter_text().replace(
        "- [0.0, 21.51669921875, 0.0]",
        "- [0.0, -21.51669921875, 0.0]",
    );
    expect_err(
        &text,
        "rigid_body.inertia_kg_m2",
        "inertia_kg_m2:",
        "positive definite",
    );
}

#[test]
fn wrong_matrix_size() {
    let text = otter_text().replace(
        "- [2.516650390625, 0.0, 15.102099609375]",
        "- [2.516650390625, 0.0, 15.102099609375, 1.0]",
    );
    expect_err(
        &text,
        "rigid_body.inertia_kg_m2",
        "inertia_kg_m2:",
        "expected a 3x3 matrix",
    );
    let text = otter_text().replace(
        "diagonal: [5.5, 82.5, 55.0, 3.3357839218750005, 17.213359375, 25.673569335937497]",
        "diagonal: [5.5, 82.5, 55.0]",
    );
    let e = load(&text).unwrap_err();
    assert_eq!(e.key_path, "added_mass.diagonal", "{e}");
    assert_eq!(
        e.line,
        Some(line_of(&text, "diagonal: [5.5, 82.5, 55.0]")),
        "{e}"
    );
}

#[test]
fn bad_thruster_entries() {
    let text = otter_text().replacen("name: starboard", "name: port", 1);
    let e = load(&text).unwrap_err();
    assert_eq!(e.key_path, "thrusters[1].name", "{e}");
    let second = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("- name: port"))
        .nth(1);
    assert_eq!(e.line, second.map(|(i, _)| i + 1), "{e}");
    assert!(e.message.contains("duplicate"), "{e}");
    let text = otter_text().replacen(
        "thrust: {k_ahead: 0.01108, k_astern: 0.006445}",
        "thrust: {k_ahead: -0.01108, k_astern: 0.006445}",
        1,
    );
    let e = load(&text).unwrap_err();
    assert_eq!(e.key_path, "thrusters[0].thrust.k_ahead", "{e}");
    assert!(e.line.is_some());
}

fn remus_text() -> &'static str {
    CATALOGUE.iter().find(|(n, _)| *n == "remus100").unwrap().1
}

#[test]
fn bad_fins() {
    // Lift along the span (a rudder cannot lift vertically).
    let text = remus_text().replacen(
        "lift_direction: [0.0, -1.0, 0.0]",
        "lift_direction: [0.0, 0.2, 1.0]",
        1,
    );
    expect_err(
        &text,
        "fins[0].lift_direction",
        "lift_direction: [0.0, 0.2, 1.0]",
        "normal to span_axis",
    );
    // Lift along the flow.
    let text = remus_text().replacen(
        "lift_direction: [0.0, -1.0, 0.0]",
        "lift_direction: [1.0, 0.0, 0.0]",
        1,
    );
    expect_err(
        &text,
        "fins[0].lift_direction",
        "lift_direction: [1.0, 0.0, 0.0]",
        "normal to body x",
    );
    let text = remus_text().replacen("max_angle_deg: 15", "max_angle_deg: 120", 1);
    expect_err(
        &text,
        "fins[0].max_angle_deg",
        "max_angle_deg: 120",
        "0 < max_angle_deg <= 90",
    );
    let text = remus_text().replacen("area_m2: 0.0133", "area_m2: -0.0133", 1);
    expect_err(&text, "fins[0].area_m2", "area_m2: -0.0133", "");
    let text = remus_text().replace("name: stern_planes", "name: rudder");
    let e = load(&text).unwrap_err();
    assert_eq!(e.key_path, "fins[1].name", "{e}");
    assert!(e.message.contains("duplicate fin name `rudder`"), "{e}");
    let second = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("- name: rudder"))
        .nth(1);
    assert_eq!(e.line, second.map(|(i, _)| i + 1), "{e}");
}
