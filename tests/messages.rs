//! Messages a user understands: "did you mean" suggestions from the names at hand (keys,
//! vessels, scenarios, thrusters, fins, fleet vessels, `-p` parameters, sweep columns), YAML
//! syntax errors explained with their line and column, values named in words rather than
//! serde's types, and `vessel-sim check` printing what will run as YAML writes it.
//!
//! The expected texts are written here from the files the tests write (the line and column
//! of the offending character counted in that text), not from the code that reports them.

use std::path::{Path, PathBuf};
use std::process::Command;

use vessel_sim::config::environment::EnvironmentConfig;
use vessel_sim::config::fleet::FleetScenario;
use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::sweep::spec::Sweep;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("vessel_sim_messages_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The error of the scenario `text`, as printed.
fn refused(text: &str) -> String {
    Scenario::from_yaml_str(text, "s.yaml", &repo().join("config/scenarios"))
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

/// The 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

// --- did you mean ------------------------------------------------------------------------

#[test]
fn unknown_keys_suggest_the_key_meant() {
    let text =
        "vessel: otter\nenvironment:\n  waves:\n    spectrum: jonswap\n    hss_m: 2\n    tp_s: 8\n";
    // Waves have 15 keys: the suggestion alone.
    assert_eq!(
        refused(text),
        "s.yaml:5: environment.waves.hss_m: unknown key 'hss_m'; did you mean 'hs_m'?"
    );
    // eta has six keys (the scenario file's documented ones): listed after the suggestion.
    let text = "vessel: otter\ninitial:\n  eta: {north_m: 1, yaw_dg: 30}\n";
    assert_eq!(
        refused(text),
        "s.yaml:3: initial.eta.yaw_dg: unknown key 'yaw_dg'; did you mean 'yaw_deg'? (the keys here: [north_m, east_m, down_m, roll_deg, pitch_deg, yaw_deg])"
    );
    // Nothing close: the list.
    let text = "vessel: otter\ninitial:\n  eta: {colour: red}\n";
    assert_eq!(
        refused(text),
        "s.yaml:3: initial.eta.colour: unknown key 'colour'; the keys here: [north_m, east_m, down_m, roll_deg, pitch_deg, yaw_deg]"
    );
    // A top-level key and an enum's value.
    let e = refused("vessel: otter\nsimulaton:\n  rate_hz: 10\n");
    assert!(
        e.starts_with("s.yaml:2: simulaton: unknown key 'simulaton'; did you mean 'simulation'?"),
        "{e}"
    );
    let e = refused("vessel: otter\nsimulation:\n  mode: realtme\n");
    assert_eq!(
        e,
        "s.yaml:3: simulation.mode: unknown value 'realtme'; did you mean 'realtime'? (the values here: [realtime, faster_than_realtime, as_fast_as_possible, paused, lockstep])"
    );
}

#[test]
fn vessels_and_scenarios_suggest_the_name_meant() {
    let e = refused("vessel: oter\n");
    assert!(
        e.starts_with("s.yaml:1: vessel: 'oter' is neither a catalogue vessel nor a file ("),
        "{e}"
    );
    assert!(e.contains("; did you mean 'otter'? (the catalogue: [otter, otter_consistent, supply, remus100, remus100_consistent, torpedo, semisub, wamv])"), "{e}");
    // A vessel file one letter off, from the scenario's folder.
    let e = refused("vessel: ../vessels/otter_consistant.yaml\n");
    assert!(
        e.contains("did you mean '../vessels/otter_consistent.yaml'?"),
        "{e}"
    );
    // A scenario: the embedded default, or a file of the same folder.
    let e = Scenario::from_file(Path::new("defualt"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("defualt: cannot read: "), "{e}");
    assert!(
        e.ends_with("; did you mean 'default' (the embedded default scenario)?"),
        "{e}"
    );
    let d = temp("scenarios");
    std::fs::write(d.join("otter_waves.yaml"), "vessel: otter\n").unwrap();
    let e = FleetScenario::from_file(&d.join("otter_wave.yaml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with(&format!(
            "; did you mean '{}'?",
            d.join("otter_waves.yaml").display()
        )),
        "{e}"
    );
}

#[test]
fn thrusters_fins_and_fleet_vessels_suggest_the_name_meant() {
    let text = "vessel: otter\ncommands:\n  thruster_speed: {prt: 10}\n";
    assert_eq!(
        refused(text),
        "s.yaml:3: commands.thruster_speed.prt: no thruster named 'prt'; did you mean 'port'? (the vessel's thrusters: [port, starboard])"
    );
    let text = "vessel: otter\ntimeline:\n  - at_s: 5\n    fail_thrusters: [starbord]\n";
    assert_eq!(
        refused(text),
        "s.yaml:4: timeline[0].fail_thrusters[0]: no thruster named 'starbord'; did you mean 'starboard'? (the vessel's thrusters: [port, starboard])"
    );
    let text = "vessel: remus100\ntimeline:\n  - at_s: 5\n    fin_angle_deg: {ruder: 5}\n";
    assert_eq!(
        refused(text),
        "s.yaml:4: timeline[0].fin_angle_deg.ruder: no fin named 'ruder'; did you mean 'rudder'? (the vessel's fins: [rudder, stern_planes])"
    );
    // Nothing close: the names alone.
    let text = "vessel: otter\ncommands:\n  thruster_speed: {bow: 3}\n";
    assert_eq!(
        refused(text),
        "s.yaml:3: commands.thruster_speed.bow: no thruster named 'bow'; the vessel's thrusters: [port, starboard]"
    );
    let fleet = "vessels:\n  - {name: alpha, vessel: otter}\n  - {name: bravo, vessel: otter}\ntimeline:\n  - {at_s: 1, vessel: alpah, thruster_speed: {port: 5}}\n";
    let e = FleetScenario::from_yaml_str(fleet, "f.yaml", &repo())
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "f.yaml:5: timeline[0].vessel: no vessel named 'alpah'; did you mean 'alpha'? (the fleet: [alpha, bravo])"
    );
}

#[test]
fn parameters_suggest_the_key_meant() {
    let mut env = EnvironmentConfig::default();
    let e = env
        .set_parameter("environment.wind.sped_mps", 3.0)
        .unwrap_err();
    assert!(
        e.contains("unknown key 'sped_mps'; did you mean 'speed_mps'?"),
        "{e}"
    );
    // The section misspelt, through the command line.
    let out = Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
        .args([
            "check",
            "config/scenarios/otter_turn_calm.yaml",
            "--ros-args",
            "-p",
            "enviroment.wind.speed_mps:=3",
        ])
        .current_dir(repo())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("unknown parameter 'enviroment.wind.speed_mps'; did you mean 'environment.wind.speed_mps'?"), "{err}");
}

#[test]
fn sweep_metrics_suggest_the_column_meant() {
    let text = format!(
        "scenario: {}\nduration_s: 6\nmetrics:\n  heading: {{final: pis}}\n",
        repo()
            .join("config/scenarios/otter_turn_calm.yaml")
            .display()
    );
    let e = Sweep::from_yaml_str(&text, "s.yaml", Path::new("."))
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.yaml:4: metrics.heading: "), "{e}");
    assert!(e.contains("no column `pis`; did you mean 'psi'? (the columns: [t, N, E, D, phi, theta, psi, u, v, w, p, q, r, port_speed,"), "{e}");
}

// --- YAML syntax ---------------------------------------------------------------------------

#[test]
fn syntax_errors_are_explained_at_their_line_and_column() {
    let cases = [
        // A tab in the indentation: line 3, column 1.
        (
            "vessel: otter\nsimulation:\n\trate_hz: 10\n",
            "s.yaml:3:1: YAML syntax: a tab character: YAML indents with spaces only; replace the tab with spaces",
        ),
        // An unclosed `{`: reported at the `{` (line 3, column 8), not as the type error
        // of the value that swallowed the next line.
        (
            "vessel: otter\ninitial:\n  eta: {north_m: 1, yaw_deg: 30\nsimulation:\n  rate_hz: 50\n",
            "s.yaml:3:8: YAML syntax: this '{' is never closed: end the mapping with '}' on the same line (or give its items as lines of their own, without '{')",
        ),
        (
            "vessel: otter\ntimeline:\n  - at_s: 3\n    fail_thrusters: [port\n  - at_s: 5\n",
            "s.yaml:4:21: YAML syntax: this '[' is never closed: end the list with ']' on the same line (or give its items as lines of their own, without '[')",
        ),
        // Closed, but two items without a `,` between them.
        (
            "vessel: otter\ninitial:\n  eta: {north_m: 1 yaw_deg: 30}\n",
            "s.yaml:3:27: YAML syntax: expected ',' between the items of a mapping in '{...}' (or its closing '}')",
        ),
        // A key indented more than the one above it, which has a value.
        (
            "vessel: otter\nsimulation:\n  rate_hz: 50\n   seed: 3\n",
            "s.yaml:4:4: YAML syntax: 'seed' is indented more than 'rate_hz' on line 3, which already has a value: keys of one mapping start in the same column (column 3 here)",
        ),
        // Less.
        (
            "vessel: otter\nsimulation:\n    rate_hz: 50\n  seed: 3\n",
            "s.yaml:4:3: YAML syntax: 'seed' is indented to column 3, the keys above it to column 5 (line 3): keys of one mapping start in the same column",
        ),
        // A list item's key off its item's column.
        (
            "vessel: otter\ntimeline:\n  - at_s: 3\n   fail_thrusters: [port]\n",
            "s.yaml:4:4: YAML syntax: 'fail_thrusters' is indented to column 4, the keys of the list item on line 3 ('at_s') start in column 5: line it up with them, or start a new item with '- ' in column 3",
        ),
        // A missing `:`, first and last key of a mapping.
        (
            "vessel otter\nsimulation:\n  rate_hz: 50\n",
            "s.yaml:1:1: YAML syntax: 'vessel otter' has no ':' after its key: write 'vessel: otter'",
        ),
        (
            "vessel: otter\nsimulation:\n  seed: 3\n  rate_hz 50\n",
            "s.yaml:4:3: YAML syntax: 'rate_hz 50' has no ':' after its key: write 'rate_hz: 50'",
        ),
        (
            "vessel: \"otter\nsimulation:\n  rate_hz: 50\n",
            "s.yaml:1:9: YAML syntax: this quote is never closed: end the text with the same quote",
        ),
        (
            "vessel: otter\nsimulation:\n  rate_hz: 50\nvessel: remus100\n",
            "s.yaml:4:1: YAML syntax: key 'vessel' given twice in the same mapping",
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(refused(text), expected, "{text}");
    }
    // A vessel file goes through the same reader.
    let e = vessel_sim::config::vessel::VesselConfig::from_yaml_str(
        "name: x\nrigid_body:\n\tmass_kg: 3\n",
        "v.yaml",
        Path::new("."),
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("v.yaml:3:1: YAML syntax: a tab character"),
        "{e}"
    );
}

// --- words, not serde's types -------------------------------------------------------------

#[test]
fn values_are_described_in_words() {
    let cases = [
        (
            "simulation:\n  rate_hz: fast\n",
            "simulation.rate_hz: expected a number, got the text 'fast'",
        ),
        (
            "simulation:\n  substeps: 2.5\n",
            "simulation.substeps: expected a whole number >= 0, got 2.5",
        ),
        (
            "simulation:\n  realtime_priority: 300\n",
            "simulation.realtime_priority: expected a whole number from 0 to 255, got 300",
        ),
        (
            "ros:\n  publish_tf: maybe\n",
            "ros.publish_tf: expected true or false, got the text 'maybe'",
        ),
        (
            "ros:\n  namespace: [a]\n",
            "ros.namespace: expected text, got a list",
        ),
        (
            "timeline:\n  - at_s: 1\n    fail_thrusters: port\n",
            "timeline[0].fail_thrusters: expected a list, got the text 'port'",
        ),
        (
            "initial: 3\n",
            "initial: expected a mapping (key: value lines), got 3",
        ),
        (
            "simulation:\n  rate_hz:\n",
            "simulation.rate_hz: expected a number, got nothing (an empty value)",
        ),
    ];
    for (body, expected) in cases {
        let e = refused(&format!("vessel: otter\n{body}"));
        assert!(e.ends_with(expected), "{e}\n  expected the end: {expected}");
        for jargon in [
            "f64",
            "u32",
            "u8",
            "sequence",
            "struct ",
            "invalid type",
            "unit value",
        ] {
            assert!(!e.contains(jargon), "{e}");
        }
    }
    // A missing key at the mapping that lacks it.
    let text = "name: x\nrigid_body:\n  cg_m: [0, 0, 0]\n";
    let e = vessel_sim::config::vessel::VesselConfig::from_yaml_str(text, "v.yaml", Path::new("."))
        .map(|_| ())
        .unwrap_err();
    assert_eq!(e.line, Some(line_of(text, "rigid_body:")));
    assert!(e.message.starts_with("missing key '"), "{e}");
}

// --- check ----------------------------------------------------------------------------------

fn check(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
        .arg("check")
        .args(args)
        .current_dir(repo())
        .env_remove("ROS_DOMAIN_ID")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.trim_end().ends_with("ok"), "{stdout}");
    stdout
}

/// The value after `label: ` on the line that starts with it (indentation aside).
fn field<'a>(out: &'a str, label: &str) -> &'a str {
    out.lines()
        .map(str::trim_start)
        .find_map(|l| l.strip_prefix(&format!("{label}: ")))
        .unwrap_or_else(|| panic!("no `{label}:` line in\n{out}"))
}

/// Every number in `text` (runs of digits, `.`, `e`, `-`) that has more significant digits
/// than `max`.
fn long_numbers(text: &str, max: usize) -> Vec<String> {
    text.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .filter(|w| w.parse::<f64>().is_ok() && w.chars().any(|c| c.is_ascii_digit()))
        .filter(|w| {
            let mantissa = w.split('e').next().unwrap();
            mantissa
                .trim_start_matches(['-', '0', '.'])
                .chars()
                .filter(char::is_ascii_digit)
                .count()
                > max
        })
        .map(String::from)
        .collect()
}

#[test]
fn check_prints_what_will_run_as_yaml_writes_it() {
    let d = temp("check");
    let scenario = d.join("s.yaml");
    std::fs::write(
        &scenario,
        format!(
            "simulation:\n  mode: as_fast_as_possible\n  rate_hz: 50\n  duration_s: 30\nvessel: {}\n\
             environment:\n  ramp_s: 10\n  wind: {{speed_mps: 8, direction_from_deg: 45}}\n  waves: {{spectrum: jonswap, hs_m: 1.5, tp_s: 8, direction_from_deg: 30}}\n  current: {{speed_mps: 0.5, direction_to_deg: 90}}\n\
             commands:\n  thruster_speed: {{port: 80, starboard: 60}}\n  tau: {{x_n: 10}}\n\
             ros:\n  namespace: /boat\n  publish_rate_hz: 50\n",
            repo().join("config/vessels/otter.yaml").display()
        ),
    )
    .unwrap();
    let params = d.join("p.yaml");
    std::fs::write(
        &params,
        "/**:\n  ros__parameters:\n    environment:\n      current:\n        speed_mps: 0.25\n",
    )
    .unwrap();
    let out = check(&[
        scenario.to_str().unwrap(),
        "--ros-args",
        "-p",
        "environment.wind.speed_mps:=7",
        "--params-file",
        params.to_str().unwrap(),
    ]);
    // The mode as the YAML writes it; no Rust forms.
    assert!(
        field(&out, "simulation").starts_with(
            "as_fast_as_possible at 50 Hz (1 substep), seed 1, for 30 s, 0 timeline events"
        ),
        "{out}"
    );
    for rust in ["AsFastAsPossible", "Realtime", "Some(", "[\""] {
        assert!(!out.contains(rust), "`{rust}` in\n{out}");
    }
    // The environment in force at start: the overrides applied (wind 7, current 0.25).
    assert_eq!(
        field(&out, "environment"),
        "wind 7 m/s from 45 deg; waves jonswap hs 1.5 m tp 8 s from 30 deg, 200 frequency components; current 0.25 m/s to 90 deg; ramp 10 s"
    );
    // Each command with the vessel's limit: otter.yaml's shaft speeds (rad/s), six digits.
    assert_eq!(
        field(&out, "thruster port"),
        "80 rad/s (limits [-101.737, 103.931] rad/s)"
    );
    assert_eq!(
        field(&out, "thruster starboard"),
        "60 rad/s (limits [-101.737, 103.931] rad/s)"
    );
    // tau_max: the weight m g = 80 kg * 9.81 m/s^2 = 784.8 N, not 784.8000000000001.
    assert!(
        field(&out, "tau").starts_with(
            "{x_n: 10, y_n: 0, z_n: 0, k_nm: 0, m_nm: 0, n_nm: 0} (limits +-784.8 N, +-"
        ),
        "{out}"
    );
    // The node, its frames in its namespace, its topics.
    assert!(
        out.contains("  node /boat/vessel_sim on DDS domain 0 "),
        "{out}"
    );
    assert_eq!(
        field(&out, "frames"),
        "world -> boat/base_link (REP 103 ENU/FLU; NED/FRD as world_ned and boat/base_link_frd on /tf_static)"
    );
    assert_eq!(
        field(&out, "topics"),
        "state /boat/odom (nav_msgs/Odometry), /tf, /clock; commands /boat/cmd_wrench, /boat/thrusters/cmd"
    );
    // Every override: name, value, source.
    assert_eq!(
        field(&out, "overrides"),
        format!("environment.wind.speed_mps: 7 (-p), environment.current.speed_mps: 0.25 (--params-file {})", params.display())
    );
    assert!(
        long_numbers(&out, 12).is_empty(),
        "{:?}",
        long_numbers(&out, 12)
    );
}

#[test]
fn check_names_each_crafts_frames_and_namespace_in_a_fleet() {
    let out = check(&["config/scenarios/fleet_crossing.yaml"]);
    let text =
        std::fs::read_to_string(repo().join("config/scenarios/fleet_crossing.yaml")).unwrap();
    let fleet =
        FleetScenario::from_yaml_str(&text, "f.yaml", &repo().join("config/scenarios")).unwrap();
    assert!(fleet.members.len() >= 2);
    let frames: Vec<&str> = out
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("frames: "))
        .collect();
    assert_eq!(frames.len(), fleet.members.len(), "{out}");
    for (m, f) in fleet.members.iter().zip(&frames) {
        let ns = m.namespace.trim_matches('/');
        assert!(f.starts_with(&format!("world -> {ns}/base_link (")), "{f}");
        assert!(out.contains(&format!("    {}: ", m.name)), "{out}");
        assert!(out.contains(&format!("state /{ns}/odom ")), "{out}");
    }
    // No craft is the bare base_link of a single node.
    assert!(!out.contains("-> base_link"), "{out}");
    assert!(out.contains("  environment: wind "), "{out}");
    assert!(
        long_numbers(&out, 12).is_empty(),
        "{:?}",
        long_numbers(&out, 12)
    );
}
