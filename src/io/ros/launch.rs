//! From a scenario file (or the embedded default) and the ROS arguments to a node ready
//! to run: the simulator host, the node settings, and a summary for `check`.

use std::path::Path;
use std::time::Duration;

use super::args::{resolve_params, RosArgs};
use super::host::SimHost;
use super::plan::{Mode, NodeSettings, Plan};
use super::sim_host::ScenarioHost;
use crate::config::scenario::{Mode as ScenarioMode, Scenario};
use crate::config::ConfigError;

/// A scenario read and validated, ready to run.
pub struct Loaded {
    pub host: ScenarioHost,
    pub settings: NodeSettings,
    pub summary: String,
}

/// Read `path` (or the embedded default), apply the ROS arguments, build everything.
pub fn load(path: Option<&Path>, args: RosArgs) -> Result<Loaded, ConfigError> {
    let scenario = match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::embedded_default()?,
    };
    scenario.ros.validate(&scenario.origin, &scenario.text)?;
    let sim = &scenario.simulation;
    let mode = match sim.mode {
        ScenarioMode::Realtime => Mode::Paced { factor: 1.0 },
        ScenarioMode::FasterThanRealtime => Mode::Paced {
            factor: sim.real_time_factor,
        },
        ScenarioMode::AsFastAsPossible => Mode::AsFastAsPossible,
        ScenarioMode::Paused => Mode::Paused,
        ScenarioMode::Lockstep => Mode::Lockstep {
            timeout: Duration::from_secs_f64(sim.lockstep_timeout_s),
        },
    };
    let settings = NodeSettings {
        ros: scenario.ros.clone(),
        args,
        mode,
        rate_hz: sim.rate_hz,
        duration_s: sim.duration_s,
        realtime_priority: sim.realtime_priority,
    };
    let plan = Plan::new(&settings)
        .map_err(|m| ConfigError::at(&scenario.origin, &scenario.text, "ros", m))?;
    let names = scenario.thruster_names();
    let fins = scenario.vessel.fin_names();
    let summary = format!(
        "scenario {}\n  vessel: {} with {} thruster(s) [{}]{}\n  simulation: {:?} at {} Hz ({} substep(s)), seed {}, {}, {} timeline event(s)\n  {}",
        scenario.origin,
        scenario.vessel_name(),
        names.len(),
        names.join(", "),
        if fins.is_empty() {
            String::new()
        } else {
            format!(" and {} fin(s) [{}]", fins.len(), fins.join(", "))
        },
        sim.mode,
        sim.rate_hz,
        sim.substeps,
        sim.seed,
        match sim.duration_s {
            Some(d) => format!("for {d} s"),
            None => "until stopped".into(),
        },
        scenario.timeline.len(),
        plan.describe()
    );
    let sensors: Vec<String> = scenario
        .sensors
        .specs
        .iter()
        .zip(&scenario.sensors.topics)
        .map(|(s, topic)| {
            format!(
                "{} ({}, {} Hz, {topic})",
                s.name,
                s.parameters.type_name(),
                sim.rate_hz * sim.substeps.max(1) as f64 / s.steps_per_sample as f64
            )
        })
        .collect();
    let summary = if sensors.is_empty() {
        summary
    } else {
        format!("{summary}\n  sensors: {}", sensors.join(", "))
    };
    let origin = scenario.origin.clone();
    let mut host = ScenarioHost::new(scenario)?;
    // `-p` and `--params-file` values are applied (and so validated) here, before any DDS
    // participant exists: a bad one refuses to start with nothing on the network.
    let refused = |m: String| ConfigError::new("--ros-args", None, "", m);
    for (name, value) in resolve_params(
        &settings.args.params,
        &plan.names.fully_qualified(),
        &plan.names.node_name,
    )
    .map_err(refused)?
    {
        if name != "use_sim_time" {
            host.set_parameter(&name, &value)
                .map_err(|e| refused(format!("-p {name} (scenario {origin}): {e}")))?;
        }
    }
    Ok(Loaded {
        host,
        settings,
        summary,
    })
}
