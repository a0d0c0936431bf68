//! One rule for the commands a file gives: a scenario's `commands:` and `initial:` shaft
//! speeds, its timeline's events and a sweep's axes and draws beyond the vessel's limits
//! (from its vessel file) are refused by `check`, `run`, `batch` and `sweep` with the file,
//! line, key, the limit and, for a likely unit mistake, a hint; a command at the limit loads.

use std::path::{Path, PathBuf};
use std::process::Command;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::config::ConfigError;
use vessel_sim::io::sweep::spec::Sweep;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scenario(text: &str) -> Result<Scenario, ConfigError> {
    Scenario::from_yaml_str(text, "s.yaml", &repo().join("config/scenarios"))
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

/// The speed limits and fin limit as the catalogue's vessel files give them (the
/// independent value the messages must name).
fn file_value(vessel: &str, key: &str) -> String {
    let text =
        std::fs::read_to_string(repo().join(format!("config/vessels/{vessel}.yaml"))).unwrap();
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{key}:")))
        .unwrap();
    line.split(':').nth(1).unwrap().trim().to_string()
}

fn refused(text: &str, key: &str, needle: &str) -> ConfigError {
    let e = scenario(text).expect_err(text);
    assert_eq!(e.key_path, key, "{e}");
    assert_eq!(e.line, Some(line_of(text, needle)), "{e}");
    e
}

const RPM_HINT: &str = "rpm given where rad/s is expected?";

#[test]
fn an_otter_speed_in_rpm_is_refused_with_the_limit_and_the_hint() {
    let text = "vessel: otter\ncommands:\n  thruster_speed: {port: 1500}\n";
    let e = refused(text, "commands.thruster_speed.port", "port: 1500");
    let max = file_value("otter", "speed_max");
    assert!(e.message.contains(&format!("<= {max} rad/s")), "{e}");
    assert!(e.message.contains("got 1500"), "{e}");
    assert!(e.message.contains(RPM_HINT), "{e}");
    // 1500 rpm is 157.1 rad/s: said, so that the user sees it is still too fast.
    assert!(e.message.contains("1500 rpm = 157.1 rad/s"), "{e}");
    // An overshoot in rad/s is refused without the hint.
    let e = refused(
        "vessel: otter\ncommands:\n  thruster_speed: {port: 120}\n",
        "commands.thruster_speed.port",
        "port: 120",
    );
    assert!(!e.message.contains("rpm"), "{e}");
    // Astern, against speed_min; and an initial shaft speed is held to the same range.
    let min = file_value("otter", "speed_min");
    let e = refused(
        "vessel: otter\ninitial:\n  thruster_speed: {starboard: -1000}\n",
        "initial.thruster_speed.starboard",
        "starboard",
    );
    assert!(
        e.message.contains(&format!(">= {min} and")) && e.message.contains(RPM_HINT),
        "{e}"
    );
}

#[test]
fn a_remus_propeller_in_rpm_is_refused_with_the_hint() {
    let text = "vessel: remus100\ncommands:\n  thruster_speed: {propeller: 1525}\n";
    let e = refused(text, "commands.thruster_speed.propeller", "propeller");
    let max = file_value("remus100", "speed_max");
    assert!(e.message.contains(&format!("<= {max} rad/s")), "{e}");
    assert!(
        e.message.contains(RPM_HINT) && e.message.contains("1525 rpm = 159.7 rad/s"),
        "{e}"
    );
}

#[test]
fn a_fin_beyond_its_deflection_limit_is_refused() {
    let max = file_value("remus100", "max_angle_deg");
    let text = "vessel: remus100\ncommands:\n  fin_angle_deg: {rudder: 20}\n";
    let e = refused(text, "commands.fin_angle_deg.rudder", "rudder");
    assert!(
        e.message
            .contains(&format!("<= {max} deg (the fin's max_angle_deg"))
            && e.message.contains("got 20"),
        "{e}"
    );
    // In degrees already: no degree-for-radian hint where degrees are asked for.
    assert!(!e.message.contains("radians are expected"), "{e}");
}

#[test]
fn a_timeline_command_beyond_the_limit_is_refused_at_the_event() {
    let text = "vessel: otter\ntimeline:\n  - at_s: 5\n    thruster_speed: {port: 50}\n  - at_s: 9\n    thruster_speed: {starboard: 990}\n";
    let e = refused(
        text,
        "timeline[1].thruster_speed.starboard",
        "starboard: 990",
    );
    assert!(e.message.contains(RPM_HINT), "{e}");
    let text = "vessel: remus100\ntimeline:\n  - at_s: 2\n    fin_angle_deg: {stern_planes: -16}\n";
    refused(
        text,
        "timeline[0].fin_angle_deg.stern_planes",
        "stern_planes",
    );
}

#[test]
fn commands_at_the_limits_load() {
    let (max, min) = (
        file_value("otter", "speed_max"),
        file_value("otter", "speed_min"),
    );
    let text = format!(
        "vessel: otter\ninitial:\n  thruster_speed: {{port: {max}}}\ncommands:\n  thruster_speed: {{port: {max}, starboard: {min}}}\ntimeline:\n  - at_s: 1\n    thruster_speed: {{port: {min}}}\n"
    );
    let s = scenario(&text).unwrap();
    let c = s.initial_commands();
    assert_eq!(
        c.thruster_speed,
        vec![max.parse::<f64>().unwrap(), min.parse::<f64>().unwrap()]
    );
    let text = "vessel: remus100\ncommands:\n  fin_angle_deg: {rudder: 15, stern_planes: -15}\n";
    let s = scenario(text).unwrap();
    let fin = VesselConfig::from_catalogue("remus100")
        .unwrap()
        .unwrap()
        .fins[0]
        .max_angle_rad;
    assert_eq!(
        s.initial_commands().fin_angle_rad,
        vec![15f64.to_radians(), -15f64.to_radians()]
    );
    assert!((fin - 15f64.to_radians()).abs() < 1e-15);
}

#[test]
fn a_sweep_axis_or_draw_beyond_the_limit_is_refused_at_its_line() {
    let base = repo().join("config/scenarios/otter_turn_calm.yaml");
    let text = format!(
        "scenario: {}\nduration_s: 5\naxes:\n  commands.thruster_speed.port: [50, 100, 1200]\n",
        base.display()
    );
    let e = Sweep::from_yaml_str(&text, "sw.yaml", Path::new(".")).unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    assert_eq!(e.key_path, "axes.commands.thruster_speed.port", "{e}");
    assert!(
        e.message.contains("the value 1200 is refused") && e.message.contains(RPM_HINT),
        "{e}"
    );
    let text = format!(
        "scenario: {}\nduration_s: 5\nrandom:\n  commands.thruster_speed.port: {{uniform: [80, 110]}}\n",
        base.display()
    );
    let e = Sweep::from_yaml_str(&text, "sw.yaml", Path::new(".")).unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    assert!(e.message.contains("the value 110 is refused"), "{e}");
    // Within the limits: the sweep loads.
    let text = format!(
        "scenario: {}\nduration_s: 5\naxes:\n  commands.thruster_speed.port: [50, 103.9]\n",
        base.display()
    );
    Sweep::from_yaml_str(&text, "sw.yaml", Path::new(".")).unwrap();
}

#[test]
fn check_and_batch_refuse_with_exit_status_2() {
    let dir =
        std::env::temp_dir().join(format!("vessel_sim_command_limits_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rpm.yaml");
    std::fs::write(
        &path,
        "simulation: {duration_s: 1}\nvessel: otter\ncommands:\n  thruster_speed: {port: 1500, starboard: 1500}\n",
    )
    .unwrap();
    for args in [vec!["check"], vec!["batch"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_vessel-sim"))
            .args(&args)
            .arg(&path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(&format!(
                "{}:4: commands.thruster_speed.port:",
                path.display()
            )) && stderr.contains(RPM_HINT),
            "{args:?}: {stderr}"
        );
        assert!(
            !String::from_utf8_lossy(&out.stdout).contains("ok"),
            "{args:?}"
        );
    }
}
