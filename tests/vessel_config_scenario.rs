//! Scenario files: defaults, vessel resolution (catalogue, path, inline), initial state
//! and commands at the config boundary, and errors with file, line and key path.

use std::path::Path;

use vessel_sim::config::fleet::AnyScenario;
use vessel_sim::config::scenario::{Mode, Scenario};
use vessel_sim::io::fleet_batch::{self, FleetPaths};
use vessel_sim::io::output::Format;

fn parse(text: &str) -> Result<Scenario, vessel_sim::config::ConfigError> {
    Scenario::from_yaml_str(text, "s.yaml", Path::new(env!("CARGO_MANIFEST_DIR")))
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn defaults_and_boundary_units() {
    let text = "vessel: otter\ninitial:\n  eta: {north_m: 3.0, yaw_deg: 90.0}\n  nu: {u_mps: 1.0, r_deg_s: 10.0}\ncommands:\n  thruster_speed: {starboard: 50.0}\n  tau: {n_nm: 2.0}\n";
    let s = parse(text).unwrap();
    assert_eq!(s.simulation.rate_hz, 100.0);
    assert_eq!(s.simulation.mode, Mode::Realtime);
    assert_eq!(s.simulation.real_time_factor, 1.0);
    assert_eq!(s.simulation.seed, 1);
    assert_eq!(s.simulation.lockstep_timeout_s, 1.0);
    assert_eq!(s.simulation.duration_s, None);
    assert!((s.step_s() - 0.01).abs() < 1e-15);
    let st = s.initial_state();
    assert_eq!(st.eta[0], 3.0);
    assert!((st.eta[5] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((st.nu[5] - 10f64.to_radians()).abs() < 1e-15);
    let c = s.initial_commands();
    assert_eq!(c.thruster_speed, vec![0.0, 50.0]);
    assert_eq!(c.tau_body[5], 2.0);
    let sim = s.build_simulator().unwrap();
    assert_eq!(sim.state().eta, st.eta);
    assert_eq!(sim.thrusters().len(), 2);
}

#[test]
fn vessel_by_path_and_inline() {
    let s = parse("vessel: config/vessels/remus100.yaml\n").unwrap();
    assert_eq!(s.vessel_name(), "remus100");
    let otter = vessel_sim::config::vessel::catalogue("otter").unwrap();
    let inline: String = otter.lines().map(|l| format!("  {l}\n")).collect();
    let s = parse(&format!("simulation:\n  rate_hz: 50\nvessel:\n{inline}")).unwrap();
    assert_eq!(s.thruster_names(), vec!["port", "starboard"]);
    // An error inside the inline vessel names the scenario file, its line, the full path.
    let bad = format!(
        "simulation:\n  rate_hz: 50\nvessel:\n{}",
        inline.replace("mass_kg: 80.0", "mass_kg: -1.0")
    );
    let e = parse(&bad).unwrap_err();
    assert_eq!(e.file, "s.yaml");
    assert_eq!(e.key_path, "vessel.rigid_body.mass_kg");
    assert_eq!(e.line, Some(line_of(&bad, "mass_kg: -1.0")));
    let bad = format!(
        "vessel:\n{}",
        inline.replace("  mass_kg: 80.0", "  mass_kg: 80.0\n    colour: red")
    );
    let e = parse(&bad).unwrap_err();
    assert_eq!(e.key_path, "vessel.rigid_body.colour", "{e}");
    assert_eq!(e.line, Some(line_of(&bad, "colour: red")), "{e}");
}

#[test]
fn errors_name_line_and_key_path() {
    let cases: [(&str, &str, &str, &str); 7] = [
        (
            "vessel: otter\nsimulation:\n  rate_hz: 0\n",
            "simulation.rate_hz",
            "rate_hz: 0",
            "> 0",
        ),
        (
            "vessel: otter\nsimulation:\n  mode: warp\n",
            "simulation.mode",
            "mode: warp",
            "unknown value 'warp'",
        ),
        (
            "vessel: otter\nsimulaton:\n  rate_hz: 10\n",
            "simulaton",
            "simulaton:",
            "unknown key 'simulaton'; did you mean 'simulation'?",
        ),
        (
            "vessel: dinghy\n",
            "vessel",
            "vessel: dinghy",
            "neither a catalogue vessel",
        ),
        (
            "vessel: otter\ncommands:\n  thruster_speed: {bow: 3}\n",
            "commands.thruster_speed.bow",
            "thruster_speed",
            "no thruster named 'bow'",
        ),
        (
            "vessel: otter\ntimeline:\n  - at_s: 5\n    fail_thrusters: [aft]\n",
            "timeline[0].fail_thrusters[0]",
            "fail_thrusters",
            "no thruster named 'aft'",
        ),
        (
            "vessel: otter\ntimeline:\n  - at_s: -1\n",
            "timeline[0].at_s",
            "at_s: -1",
            "expected a time >= 0",
        ),
    ];
    for (text, path, needle, msg) in cases {
        let e = parse(text).expect_err(text);
        assert_eq!(e.key_path, path, "{e}");
        assert_eq!(e.line, Some(line_of(text, needle)), "{e}");
        assert!(e.message.contains(msg), "{e}");
        assert_eq!(e.file, "s.yaml");
    }
}

#[test]
fn embedded_default_scenario_and_catalogue() {
    let s = Scenario::embedded_default().unwrap();
    assert_eq!(s.origin, "<embedded default scenario>");
    assert_eq!(s.vessel_name(), "otter_consistent");
    // The default is a sea for a controller to work in: wind, waves and current, no timeline.
    let env = &s.environment;
    assert!(env.wind.is_some() && env.waves.is_some() && env.current.is_some());
    assert!(s.timeline.is_empty());
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "yaml") {
            // Each runs a few seconds without fault, in its own form.
            match AnyScenario::from_file(&p).unwrap_or_else(|e| panic!("{e}")) {
                AnyScenario::Single(s) => {
                    let mut buf = Vec::new();
                    vessel_sim::io::batch::run(&s, 5.0, 10, &mut buf).unwrap();
                }
                AnyScenario::Fleet(f) => {
                    let dir =
                        std::env::temp_dir().join(format!("catalogue-{}", std::process::id()));
                    std::fs::create_dir_all(&dir).unwrap();
                    let out = dir.join("run.csv");
                    let paths = FleetPaths::new(out.to_str().unwrap(), Format::Csv, &f);
                    let steps = fleet_batch::run(&f, 5.0, 10, Format::Csv, &paths).unwrap();
                    assert!(steps > 0, "{}", p.display());
                    std::fs::remove_dir_all(&dir).ok();
                }
            }
            n += 1;
        }
    }
    assert!(n >= 4);
}

#[test]
fn realtime_priority_is_a_sched_fifo_priority() {
    let ok = Scenario::from_yaml_str(
        "simulation: {realtime_priority: 50}\nvessel: otter\n",
        "s.yaml",
        Path::new("."),
    )
    .unwrap();
    assert_eq!(ok.simulation.realtime_priority, Some(50));
    for bad in ["0", "120"] {
        let text = format!("vessel: otter\nsimulation:\n  realtime_priority: {bad}\n");
        let e = Scenario::from_yaml_str(&text, "s.yaml", Path::new(".")).unwrap_err();
        assert_eq!(e.key_path, "simulation.realtime_priority", "{e}");
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("1-99"), "{e}");
    }
}
