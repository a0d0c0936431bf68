//! From a scenario file (or the embedded default) and the ROS arguments to a node ready
//! to run: the simulator host, the node settings, the summary `check` prints and the
//! banner `run` adds.

use std::path::Path;
use std::time::Duration;

use super::args::RosArgs;
use super::fleet_host::FleetHost;
use super::host::SimHost;
use super::plan::{FrameIds, Mode, NodeSettings, Plan};
use super::sim_host::ScenarioHost;
use super::summary;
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
    /// What `check` prints.
    pub summary: String,
    /// What `run` adds to it: the node, its topics, and what to type next.
    pub banner: String,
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

/// Read `path` (or the embedded default), apply the ROS arguments, build everything;
/// `duration_s` (`run --duration`) over the file's `simulation.duration_s`.
pub fn load(
    path: Option<&Path>,
    args: RosArgs,
    duration_s: Option<f64>,
) -> Result<Loaded, ConfigError> {
    let mut scenario = match path {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::embedded_default()?,
    };
    if duration_s.is_some() {
        scenario.simulation.duration_s = duration_s;
    }
    scenario.ros.validate(&scenario.origin, &scenario.text)?;
    let sim = &scenario.simulation;
    let rate = scenario
        .ros
        .publish_rate(sim.rate_hz, &scenario.origin, &scenario.text)?;
    let settings = node_settings(sim, &scenario.ros, args);
    let plan = Plan::new(&settings)
        .map_err(|m| ConfigError::at(&scenario.origin, &scenario.text, "ros", m))?;
    let refused = |m: String| ConfigError::new("--ros-args", None, "", m);
    let overrides = summary::overrides(
        &settings.args.params,
        &plan.names.fully_qualified(),
        &plan.names.node_name,
    )
    .map_err(refused)?;
    let summary = format!(
        "{}\n  {}",
        summary::single(&scenario, &plan, &settings, &overrides),
        rate.describe(sim.rate_hz)
    );
    let banner = summary::banner(
        &plan,
        &[(&plan.names, &scenario)],
        path.map_or("default".into(), |p| p.display().to_string())
            .as_str(),
    );
    let origin = scenario.origin.clone();
    let mut host = ScenarioHost::new(scenario)?;
    // `-p` and `--params-file` values are applied (and so validated) here, before any DDS
    // participant exists: a bad one refuses to start with nothing on the network.
    for o in &overrides {
        if o.name != "use_sim_time" {
            host.set_parameter(&o.name, &o.value)
                .map_err(|e| refused(format!("-p {} (scenario {origin}): {e}", o.name)))?;
        }
    }
    Ok(Loaded {
        host,
        settings,
        summary,
        banner,
    })
}

/// A fleet scenario read and validated, ready to run.
pub struct LoadedFleet {
    pub host: FleetHost,
    pub settings: NodeSettings,
    /// Each vessel's namespace, frames and lockstep, in the scenario's order.
    pub crafts: Vec<VesselPlan>,
    /// What `check` prints.
    pub summary: String,
    /// What `run` adds to it: the node, each craft's topics, and what to type next.
    pub banner: String,
}

/// Whether `path` is a fleet scenario (it lists `vessels:`); false if it cannot be read
/// (the single form's loading then says why).
pub fn is_fleet(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_yaml::from_str::<serde_yaml::Value>(&t).ok())
        .is_some_and(|v| v.get("vessels").is_some())
}

/// Read the fleet scenario `path`, apply the ROS arguments, build the world; `duration_s`
/// as `load`'s.
pub fn load_fleet(
    path: &Path,
    args: RosArgs,
    duration_s: Option<f64>,
) -> Result<LoadedFleet, ConfigError> {
    let mut fleet = FleetScenario::from_file(path)?;
    if duration_s.is_some() {
        fleet.simulation.duration_s = duration_s;
    }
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
    let refused = |m: String| ConfigError::new("--ros-args", None, "", m);
    let overrides = summary::overrides(
        &settings.args.params,
        &plan.names.fully_qualified(),
        &plan.names.node_name,
    )
    .map_err(refused)?;
    let summary = format!(
        "{}\n  {}",
        summary::fleet(&fleet, &crafts, &plan, &settings, &overrides),
        rate.describe(fleet.simulation.rate_hz)
    );
    let banner = summary::banner(
        &plan,
        &fleet
            .members
            .iter()
            .zip(&crafts)
            .map(|(m, c)| (&c.names, &m.scenario))
            .collect::<Vec<_>>(),
        &path.display().to_string(),
    );
    let origin = fleet.origin.clone();
    let mut host = FleetHost::new(fleet)?;
    for o in &overrides {
        if o.name != "use_sim_time" {
            use super::host::WorldHost;
            host.set_parameter(&o.name, &o.value)
                .map_err(|e| refused(format!("-p {} (scenario {origin}): {e}", o.name)))?;
        }
    }
    Ok(LoadedFleet {
        host,
        settings,
        crafts,
        summary,
        banner,
    })
}

/// `vessel-sim run|check FLEET.yaml`: the exit code.
pub fn run_fleet(
    path: &Path,
    args: RosArgs,
    duration_s: Option<f64>,
    check: bool,
    csv: bool,
) -> i32 {
    if csv {
        eprintln!("vessel-sim: --csv records one craft; for a fleet run `vessel-sim batch` (one table per vessel)");
        return 2;
    }
    let loaded = match load_fleet(path, args, duration_s) {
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
    eprintln!("{}\n{}", loaded.summary, loaded.banner);
    match super::node::run_world(Box::new(loaded.host), loaded.settings, loaded.crafts) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("vessel-sim: {e}");
            1
        }
    }
}
