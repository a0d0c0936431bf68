//! From a scenario file (or the embedded default) and the ROS arguments to a node ready
//! to run: the simulator host, the node settings, and a summary for `check`.

use std::path::Path;
use std::time::Duration;

use super::args::{resolve_params, RosArgs};
use super::fleet_host::FleetHost;
use super::host::SimHost;
use super::plan::{FrameIds, Mode, NodeSettings, Plan};
use super::sim_host::ScenarioHost;
use super::topics::Names;
use super::vessel::VesselPlan;
use crate::config::fleet::FleetScenario;
use crate::config::ros::RosConfig;
use crate::config::scenario::{Mode as ScenarioMode, Scenario, SimulationConfig};
use crate::config::ConfigError;

/// A scenario read and validated, ready to run.
pub struct Loaded {
    pub host: ScenarioHost,
    pub settings: NodeSettings,
    pub summary: String,
}

/// The node's settings from a scenario's `simulation` and `ros` sections.
fn node_settings(sim: &SimulationConfig, ros: &RosConfig, args: RosArgs) -> NodeSettings {
    let mode = match sim.mode {
        ScenarioMode::Realtime => Mode::Paced { factor: 1.0 },
        ScenarioMode::FasterThanRealtime => Mode::Paced {
            factor: sim.real_time_factor,
        },
        ScenarioMode::AsFastAsPossible => Mode::AsFastAsPossible,
        ScenarioMode::Paused => Mode::Paused,
        ScenarioMode::Lockstep => Mode::Lockstep {
            timeout: Duration::from_secs_f64(sim.lockstep_timeout_s),
            start_timeout: Duration::from_secs_f64(sim.lockstep_start_timeout_s),
            start_action: sim.lockstep_start_timeout_action,
        },
    };
    NodeSettings {
        ros: ros.clone(),
        args,
        mode,
        rate_hz: sim.rate_hz,
        duration_s: sim.duration_s,
        realtime_priority: sim.realtime_priority,
    }
}

/// Read `path` (or the embedded default), apply the ROS arguments, build everything.
pub fn load(path: Option<&Path>, args: RosArgs) -> Result<Loaded, ConfigError> {
    let scenario = match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::embedded_default()?,
    };
    scenario.ros.validate(&scenario.origin, &scenario.text)?;
    let sim = &scenario.simulation;
    let rate = scenario
        .ros
        .publish_rate(sim.rate_hz, &scenario.origin, &scenario.text)?;
    let settings = node_settings(sim, &scenario.ros, args);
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
    let summary = format!("{summary}\n  {}", rate.describe(sim.rate_hz));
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

/// A fleet scenario read and validated, ready to run.
pub struct LoadedFleet {
    pub host: FleetHost,
    pub settings: NodeSettings,
    /// Each vessel's namespace, frames and lockstep, in the scenario's order.
    pub crafts: Vec<VesselPlan>,
    pub summary: String,
}

/// Whether `path` is a fleet scenario (it lists `vessels:`); false if it cannot be read
/// (the single form's loading then says why).
pub fn is_fleet(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_yaml::from_str::<serde_yaml::Value>(&t).ok())
        .is_some_and(|v| v.get("vessels").is_some())
}

/// Read the fleet scenario `path`, apply the ROS arguments, build the world.
pub fn load_fleet(path: &Path, args: RosArgs) -> Result<LoadedFleet, ConfigError> {
    let fleet = FleetScenario::from_file(path)?;
    fleet.ros.validate(&fleet.origin, &fleet.text)?;
    let rate = fleet
        .ros
        .publish_rate(fleet.simulation.rate_hz, &fleet.origin, &fleet.text)?;
    let settings = node_settings(&fleet.simulation, &fleet.ros, args);
    let plan =
        Plan::new(&settings).map_err(|m| ConfigError::at(&fleet.origin, &fleet.text, "ros", m))?;
    let lockstep = matches!(settings.mode, Mode::Lockstep { .. });
    let crafts: Vec<VesselPlan> = fleet
        .members
        .iter()
        .map(|m| VesselPlan {
            name: m.name.clone(),
            names: Names::new(&m.namespace, &plan.names.node_name, &settings.args.remaps),
            frames: FrameIds::new(&fleet.ros, FrameIds::namespace_prefix(&m.namespace)),
            lockstep: lockstep && m.lockstep,
        })
        .collect();
    let sim = &fleet.simulation;
    let vessels: Vec<String> = fleet
        .members
        .iter()
        .zip(&crafts)
        .map(|(m, c)| {
            format!(
                "{} ({}, {} thruster(s), topics in {}, frames {}{}{})",
                m.name,
                m.scenario.vessel_name(),
                m.scenario.thruster_names().len(),
                c.names.namespace,
                c.frames.body,
                if c.lockstep { ", lockstep" } else { "" },
                if m.scenario.sensors.specs.is_empty() {
                    String::new()
                } else {
                    format!(", {} sensor(s)", m.scenario.sensors.specs.len())
                }
            )
        })
        .collect();
    let summary = format!(
        "fleet scenario {}\n  vessels: {}\n  simulation: {:?} at {} Hz ({} substep(s)), seed {}, {}, {} environment event(s)\n  {}",
        fleet.origin,
        vessels.join("; "),
        sim.mode,
        sim.rate_hz,
        sim.substeps,
        sim.seed,
        match sim.duration_s {
            Some(d) => format!("for {d} s"),
            None => "until stopped".into(),
        },
        fleet.environment_timeline.len(),
        plan.describe()
    );
    let summary = format!("{summary}\n  {}", rate.describe(sim.rate_hz));
    let origin = fleet.origin.clone();
    let mut host = FleetHost::new(fleet)?;
    let refused = |m: String| ConfigError::new("--ros-args", None, "", m);
    for (name, value) in resolve_params(
        &settings.args.params,
        &plan.names.fully_qualified(),
        &plan.names.node_name,
    )
    .map_err(refused)?
    {
        if name != "use_sim_time" {
            use super::host::WorldHost;
            host.set_parameter(&name, &value)
                .map_err(|e| refused(format!("-p {name} (scenario {origin}): {e}")))?;
        }
    }
    Ok(LoadedFleet {
        host,
        settings,
        crafts,
        summary,
    })
}

/// `vessel-sim run|check FLEET.yaml`: the exit code.
pub fn run_fleet(path: &Path, args: RosArgs, check: bool, csv: bool) -> i32 {
    if csv {
        eprintln!("vessel-sim: --csv records one craft; for a fleet run `vessel-sim batch` (one table per vessel)");
        return 2;
    }
    let loaded = match load_fleet(path, args) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            return 2;
        }
    };
    if check {
        println!("{}", loaded.summary);
        println!("ok");
        return 0;
    }
    eprintln!("{}", loaded.summary);
    match super::node::run_world(Box::new(loaded.host), loaded.settings, loaded.crafts) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            1
        }
    }
}
