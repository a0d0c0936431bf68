//! From a scenario file to a running node: the simulator host and the node settings.
//!
//! BRIDGE: `config::scenario::Scenario` (dynamics core) was not on the `core` branch when
//! this was written, so the sections the node needs are read here with the same names
//! (simulation, ros, vessel, initial, environment); switch to `Scenario::from_file` /
//! `build_simulator()` when it lands. Vessels come from `config::vessel`.

use std::path::Path;
use std::time::Duration;

use serde::Deserialize;
use serde_yaml::Value;

use super::args::RosArgs;
use super::node::{Mode, NodeSettings};
use super::sim_host::ScenarioHost;
use crate::config::environment::{build_environment, EnvironmentConfig};
use crate::config::error::{parse_value, parse_yaml};
use crate::config::ros::RosConfig;
use crate::config::vessel::VesselConfig;
use crate::config::ConfigError;
use crate::model::simulator::{Simulator, State};
use crate::model::Vector6;

/// The default scenario (the Otter), embedded so that the node runs from anywhere.
pub const EMBEDDED_DEFAULT: &str = include_str!("default_scenario.yaml");
pub const EMBEDDED_ORIGIN: &str = "<embedded default scenario>";

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioDoc {
    #[serde(default)]
    simulation: SimulationSection,
    #[serde(default)]
    ros: RosConfig,
    vessel: Value,
    #[serde(default)]
    initial: InitialSection,
    #[serde(default)]
    environment: Value,
    /// Applied by `io::timeline` (dynamics core) once merged; refused here until then.
    #[serde(default)]
    timeline: Value,
    #[serde(default)]
    commands: Value,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    #[default]
    Realtime,
    FasterThanRealtime,
    AsFastAsPossible,
    Paused,
    Lockstep,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct SimulationSection {
    rate_hz: f64,
    mode: ModeKind,
    real_time_factor: f64,
    seed: u64,
    duration_s: Option<f64>,
    lockstep_timeout_s: f64,
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            mode: ModeKind::Realtime,
            real_time_factor: 1.0,
            seed: 1,
            duration_s: None,
            lockstep_timeout_s: 1.0,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
struct InitialSection {
    /// [N, E, D (m), roll, pitch, yaw (deg)] NED.
    eta: Option<[f64; 6]>,
    /// [u, v, w (m/s), p, q, r (deg/s)] FRD.
    nu: Option<[f64; 6]>,
}

/// A scenario read and validated, ready to run.
pub struct Loaded {
    pub host: ScenarioHost,
    pub settings: NodeSettings,
    pub summary: String,
}

/// Read `path` (or the embedded default), apply the ROS arguments, build everything.
pub fn load(path: Option<&Path>, args: RosArgs) -> Result<Loaded, ConfigError> {
    let (origin, text, base) = match path {
        Some(p) => {
            let origin = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| ConfigError::new(&origin, None, "", format!("cannot read: {e}")))?;
            (
                origin,
                text,
                p.parent().map(Path::to_path_buf).unwrap_or_default(),
            )
        }
        None => (
            EMBEDDED_ORIGIN.to_string(),
            EMBEDDED_DEFAULT.to_string(),
            Default::default(),
        ),
    };
    let doc: ScenarioDoc = parse_yaml(&text, &origin)?;
    let sim = &doc.simulation;
    let at = |k: &str, m: String| ConfigError::at(&origin, &text, k, m);
    if !(sim.rate_hz.is_finite() && sim.rate_hz > 0.0 && sim.rate_hz <= 10_000.0) {
        return Err(at(
            "simulation.rate_hz",
            format!("expected 0 < rate <= 10000 Hz, got {}", sim.rate_hz),
        ));
    }
    if !(sim.real_time_factor.is_finite() && sim.real_time_factor > 0.0) {
        return Err(at(
            "simulation.real_time_factor",
            format!("expected > 0, got {}", sim.real_time_factor),
        ));
    }
    if sim.duration_s.is_some_and(|d| !(d.is_finite() && d > 0.0)) {
        return Err(at(
            "simulation.duration_s",
            "expected a duration > 0 s (or leave it out to run until stopped)".into(),
        ));
    }
    if !(sim.lockstep_timeout_s.is_finite() && sim.lockstep_timeout_s > 0.0) {
        return Err(at(
            "simulation.lockstep_timeout_s",
            format!("expected > 0 s, got {}", sim.lockstep_timeout_s),
        ));
    }
    doc.ros.validate(&origin, &text)?;
    for (k, v) in [("timeline", &doc.timeline), ("commands", &doc.commands)] {
        if !v.is_null() {
            return Err(at(k, "not supported by this build yet (the scenario timeline lands with the dynamics core)".into()));
        }
    }

    let vessel = match &doc.vessel {
        Value::String(name) => match VesselConfig::from_catalogue(name) {
            Some(v) => v?,
            None => VesselConfig::from_file(&base.join(name))
                .map_err(|e| if e.message.starts_with("cannot read") { at("vessel", format!("'{name}' is neither a catalogue vessel (otter, supply, remus100) nor a readable file: {}", e.message)) } else { e })?,
        },
        Value::Mapping(_) => VesselConfig::from_value(doc.vessel.clone(), &origin, &text, "vessel", &base)?,
        _ => return Err(at("vessel", "expected a catalogue name, a vessel file path, or an inline vessel mapping".into())),
    };
    let deg = std::f64::consts::PI / 180.0;
    let eta = doc.initial.eta.unwrap_or([0.0; 6]);
    let nu = doc.initial.nu.unwrap_or([0.0; 6]);
    if eta.iter().chain(nu.iter()).any(|v| !v.is_finite()) {
        return Err(at("initial", "eta and nu must be finite".into()));
    }
    let eta = Vector6::new(
        eta[0],
        eta[1],
        eta[2],
        eta[3] * deg,
        eta[4] * deg,
        eta[5] * deg,
    );
    let nu = Vector6::new(nu[0], nu[1], nu[2], nu[3] * deg, nu[4] * deg, nu[5] * deg);

    let seed = sim.seed;
    let (o2, t2) = (origin.clone(), text.clone());
    let rebuild = move |tree: &Value| -> Result<crate::model::environment::Environment, String> {
        let cfg: EnvironmentConfig =
            parse_value(tree.clone(), &o2, &t2, "environment").map_err(|e| e.to_string())?;
        build_environment(&cfg, None, None, seed, &o2, &t2).map_err(|e| e.to_string())
    };
    let env_tree = if doc.environment.is_null() {
        Value::Mapping(Default::default())
    } else {
        doc.environment.clone()
    };
    let environment =
        rebuild(&env_tree).map_err(|m| ConfigError::new(&origin, None, "environment", m))?;
    let thrusters = vessel.thrusters.clone();
    let simulator = Simulator::new(
        vessel.vessel.clone(),
        thrusters,
        environment,
        State::new(eta, nu),
        1.0 / sim.rate_hz,
    );
    let host = ScenarioHost::new(simulator, env_tree, Box::new(rebuild));

    let mode = match sim.mode {
        ModeKind::Realtime => Mode::Paced { factor: 1.0 },
        ModeKind::FasterThanRealtime => Mode::Paced {
            factor: sim.real_time_factor,
        },
        ModeKind::AsFastAsPossible => Mode::AsFastAsPossible,
        ModeKind::Paused => Mode::Paused,
        ModeKind::Lockstep => Mode::Lockstep {
            timeout: Duration::from_secs_f64(sim.lockstep_timeout_s),
        },
    };
    let settings = NodeSettings {
        ros: doc.ros.clone(),
        args,
        mode,
        rate_hz: sim.rate_hz,
        duration_s: sim.duration_s,
    };
    let plan =
        super::node::Plan::new(&settings).map_err(|m| ConfigError::new(&origin, None, "ros", m))?;
    let names: Vec<String> = vessel.thruster_names();
    let summary = format!(
        "scenario {origin}\n  vessel: {} thruster(s) [{}]\n  simulation: {:?} at {} Hz, seed {}, {}\n  {}",
        names.len(),
        names.join(", "),
        sim.mode,
        sim.rate_hz,
        sim.seed,
        match sim.duration_s {
            Some(d) => format!("for {d} s"),
            None => "until stopped".into(),
        },
        plan.describe()
    );
    Ok(Loaded {
        host,
        settings,
        summary,
    })
}
