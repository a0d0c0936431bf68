//! Fleet scenarios (`vessels:`): the example reads, and bad input is refused as
//! `file:line: key.path: reason`, the line being that of the offending key in the file
//! (found here by searching the text, independently of the error's own lookup).

use std::path::Path;

use vessel_sim::config::fleet::{AnyScenario, FleetScenario};
use vessel_sim::config::scenario::Scenario;

fn base() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The 1-based line of the n-th (0-based) line containing `needle`.
fn line_of(text: &str, needle: &str, n: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(n)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"))
        .0
        + 1
}

fn fleet_err(text: &str) -> String {
    FleetScenario::from_yaml_str(text, "f.yaml", base())
        .unwrap_err()
        .to_string()
}

const TWO: &str = "\
simulation:
  seed: 2
vessels:
  - name: alpha
    vessel: otter_consistent
    initial:
      eta: {north_m: 10}
  - name: bravo
    vessel: otter_consistent
    commands:
      thruster_speed: {port: 50}
timeline:
  - at_s: 3
    vessel: bravo
    thruster_speed: {starboard: 20}
";

#[test]
fn the_example_fleet_reads() {
    let path = base().join("config/scenarios/fleet_crossing.yaml");
    let AnyScenario::Fleet(f) = AnyScenario::from_file(&path).unwrap() else {
        panic!("a fleet");
    };
    let names: Vec<&str> = f.members.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["alpha", "bravo", "remus"]);
    let ns: Vec<&str> = f.members.iter().map(|m| m.namespace.as_str()).collect();
    assert_eq!(ns, ["/alpha", "/bravo", "/auv/remus"]);
    assert_eq!(
        f.members.iter().map(|m| m.lockstep).collect::<Vec<_>>(),
        [true, true, false]
    );
    // The REMUS 100's cross-flow hull, a cylinder of revolution: L/2 and D/2.
    let cf = f.members[2]
        .scenario
        .vessel
        .config
        .damping
        .cross_flow
        .clone()
        .unwrap();
    let r = (0.25 * cf.length_m.powi(2) + 0.25 * cf.beam_m.unwrap().powi(2)).sqrt();
    assert!((f.members[2].bounding_radius_m - r).abs() < 1e-12);
    assert_eq!(f.members[2].scenario.timeline.len(), 2);
    assert_eq!(f.members[0].scenario.timeline.len(), 0);
    assert_eq!(f.environment_timeline.len(), 1);
    assert_eq!(f.environment_timeline[0].key_path, "timeline[2]");
    // The same file is no single-vessel scenario.
    let e = Scenario::from_file(&path).unwrap_err();
    assert_eq!(e.key_path, "vessels");
    // A single-vessel file reads as a fleet of one, in its namespace.
    let one =
        FleetScenario::from_file(&base().join("config/scenarios/otter_turn_calm.yaml")).unwrap();
    assert_eq!(one.members.len(), 1);
    assert_eq!(one.members[0].namespace, one.ros.namespace);
}

#[test]
fn per_vessel_sections_report_their_own_key_paths_and_lines() {
    let f = FleetScenario::from_yaml_str(TWO, "f.yaml", base()).unwrap();
    assert_eq!(f.members[1].scenario.timeline.len(), 1);
    assert_eq!(f.members[0].scenario.initial.eta.north_m, 10.0);

    let bad = TWO.replace("{north_m: 10}", "{north_m: 10, yaw_deg: 1000}");
    assert_eq!(
        fleet_err(&bad),
        format!(
            "f.yaml:{}: vessels[0].initial.eta.yaw_deg: {}",
            line_of(&bad, "yaw_deg", 0),
            fleet_err(&bad).split("yaw_deg: ").nth(1).unwrap()
        )
    );
    let bad = TWO.replace("{port: 50}", "{prt: 50}");
    let e = fleet_err(&bad);
    assert!(
        e.starts_with(&format!(
            "f.yaml:{}: vessels[1].commands.thruster_speed.prt: no thruster named 'prt'",
            line_of(&bad, "thruster_speed: {prt", 0)
        )),
        "{e}"
    );
    let bad = TWO.replace(
        "    vessel: otter_consistent\n    commands",
        "    vessel: otter\n    colour: red\n    commands",
    );
    let e = fleet_err(&bad);
    assert!(
        e.contains("vessels[1]") && e.contains("unknown key 'colour'"),
        "{e}"
    );
    // The timeline's thruster names are the named vessel's.
    let bad = TWO.replace("{starboard: 20}", "{stbd: 20}");
    let e = fleet_err(&bad);
    assert!(
        e.starts_with(&format!(
            "f.yaml:{}: timeline[0].thruster_speed.stbd: no thruster named",
            line_of(&bad, "thruster_speed: {stbd", 0)
        )),
        "{e}"
    );
}

#[test]
fn fleet_errors_name_file_line_and_key() {
    // Duplicate names.
    let bad = TWO.replace("name: bravo", "name: alpha");
    assert_eq!(
        fleet_err(&bad),
        format!(
            "f.yaml:{}: vessels[1].name: duplicate vessel name `alpha` (also vessels[0])",
            line_of(&bad, "name: alpha", 1)
        )
    );
    // An unknown vessel in the timeline.
    let bad = TWO.replace("vessel: bravo", "vessel: charlie");
    assert_eq!(
        fleet_err(&bad),
        format!(
            "f.yaml:{}: timeline[0].vessel: no vessel named 'charlie'; the fleet: [alpha, bravo]",
            line_of(&bad, "vessel: charlie", 0)
        )
    );
    // A command event that names no vessel.
    let bad = TWO.replace("    vessel: bravo\n", "");
    let e = fleet_err(&bad);
    assert!(
        e.starts_with(&format!(
            "f.yaml:{}: timeline[0]: commands, wrenches and faults act on one vessel",
            line_of(&bad, "at_s: 3", 0)
        )),
        "{e}"
    );
    // Both forms.
    let bad = format!("vessel: otter\n{TWO}");
    assert_eq!(
        fleet_err(&bad),
        format!(
            "f.yaml:{}: vessels: `vessel:` and `vessels:` both given: one craft or a fleet, not both",
            line_of(&bad, "vessels:", 0)
        )
    );
    let e = Scenario::from_yaml_str(&bad, "f.yaml", base()).unwrap_err();
    assert!(e.to_string().contains("both given"), "{e}");
    // Top-level per-vessel sections.
    let bad = format!("{TWO}commands: {{tau: {{x_n: 1}}}}\n");
    assert_eq!(
        fleet_err(&bad),
        format!(
            "f.yaml:{}: commands: in a fleet scenario `commands:` belongs under each vessel (vessels[i].commands)",
            line_of(&bad, "commands: {tau", 0)
        )
    );
    // Names and namespaces.
    let bad = TWO.replace("name: bravo", "name: 2nd");
    assert!(fleet_err(&bad).contains("vessels[1].name: `2nd` is not a vessel name"));
    let bad = TWO.replace(
        "    vessel: otter_consistent\n    commands",
        "    vessel: otter_consistent\n    namespace: /alpha\n    commands",
    );
    assert_eq!(
        fleet_err(&bad),
        format!(
            "f.yaml:{}: vessels[1].namespace: namespace /alpha is also vessel `alpha`'s",
            line_of(&bad, "namespace: /alpha", 0)
        )
    );
    // Lockstep with nobody to wait for.
    let bad = TWO.replace("  seed: 2", "  seed: 2\n  mode: lockstep");
    assert!(fleet_err(&bad).contains("simulation.mode: lockstep needs at least one vessel"));
    let ok = bad.replace(
        "    vessel: otter_consistent\n    initial",
        "    vessel: otter_consistent\n    lockstep: true\n    initial",
    );
    FleetScenario::from_yaml_str(&ok, "f.yaml", base()).unwrap();
    // A bounding radius out of range, and an environment event that does not validate.
    let bad = TWO.replace("    initial:", "    bounding_radius_m: -1\n    initial:");
    assert!(fleet_err(&bad).contains("bounding_radius_m: expected a radius in (0, 1000] m, got -1"));
    let bad = format!("{TWO}  - {{at_s: 4, waves: {{spectrum: jonswap, hs_m: -2, tp_s: 8}}}}\n");
    let e = fleet_err(&bad);
    assert!(e.contains("timeline[1]"), "{e}");
    // A single-vessel scenario names no vessel in its timeline.
    let single = "vessel: otter\ntimeline:\n  - {at_s: 1, vessel: otter, tau: {x_n: 1}}\n";
    let e = Scenario::from_yaml_str(single, "s.yaml", base()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "s.yaml:3: timeline[0].vessel: only a scenario with `vessels:` names vessels in its timeline"
    );
}
