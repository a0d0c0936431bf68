//! A fleet scenario: several vessels in one sea, one clock (model::world).
//!
//! ```yaml
//! simulation: {rate_hz: 100, seed: 1, mode: lockstep}
//! ros: {...}                     # shared: node name, domain, frames, rates
//! environment: {...}             # ONE environment for all vessels
//! vessels:
//!   - name: alpha                # unique; [A-Za-z_][A-Za-z0-9_]*
//!     namespace: /alpha          # default /<name>; unique
//!     vessel: otter_consistent   # as the single form's `vessel:`
//!     initial: {eta: {...}, nu: {...}, thruster_speed: {...}}
//!     commands: {...}
//!     sensors: [...]
//!     lockstep: true             # this vessel's controller answers in lockstep (default false)
//!     bounding_radius_m: 1.3     # optional: else the vessel file's, else derived
//!   - name: bravo
//!     vessel: otter_consistent
//! timeline:
//!   - {at_s: 10, vessel: alpha, thruster_speed: {port: 80}}   # acts on one vessel
//!   - {at_s: 30, wind: {speed_mps: 12, direction_from_deg: 270}}   # acts on the environment
//! ```
//! Each vessel's sections are validated as the single form's, with key paths under
//! `vessels[i]`; `initial`, `commands` and `sensors` at the top level belong under each
//! vessel and are refused there. A timeline event naming a `vessel:` acts on it (commands,
//! wrenches, thruster and sensor faults); its wind, waves or current sections, named or
//! not, act on the shared environment. Each vessel's sensor noise comes from a seed derived
//! from the simulation's seed and the vessel's name, so two craft carry independent noise.
//!
//! The bounding radius (a sphere about CO holding the hull, for the closest point of
//! approach) is the vessel's `bounding_radius_m` in the scenario, else the vessel file's,
//! else `bounding_radius_m` below derives it from the vessel file's main dimensions.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::environment::{build_environment, EnvironmentConfig};
use super::error::{parse_value, parse_yaml};
use super::ros::{valid_base_name, valid_namespace, RosConfig};
use super::scenario::{
    check_simulation, environment_change, CommandsConfig, EnvironmentChange, InitialConfig, Mode,
    Scenario, ScenarioFile, SimulationConfig, VesselParts,
};
use super::text::{flow_list, hint_and_list};
use super::vessel::VesselConfig;
use super::ConfigError;
use crate::model::environment::Environment;
use crate::model::rng::Rng;
use crate::model::world::World;

/// One vessel of the fleet as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MemberFile {
    name: String,
    #[serde(default)]
    namespace: Option<String>,
    vessel: serde_yaml::Value,
    #[serde(default)]
    initial: InitialConfig,
    #[serde(default)]
    commands: CommandsConfig,
    #[serde(default)]
    sensors: Vec<serde_yaml::Value>,
    #[serde(default)]
    lockstep: bool,
    #[serde(default)]
    bounding_radius_m: Option<f64>,
}

/// One vessel of a fleet.
#[derive(Clone, Debug)]
pub struct FleetMember {
    pub name: String,
    /// ROS namespace of its topics, `/<name>` unless given.
    pub namespace: String,
    /// Its controller answers in lockstep (`simulation.mode: lockstep`).
    pub lockstep: bool,
    /// Radius of the sphere about CO holding its hull, m.
    pub bounding_radius_m: f64,
    /// This vessel's scenario: its vessel, initial state, commands, sensors and the
    /// timeline events that name it (none of them changes the environment), with the
    /// fleet's simulation, ros and environment sections.
    pub scenario: Scenario,
}

/// A timeline event on the shared environment.
#[derive(Clone, Debug)]
pub struct EnvironmentEvent {
    pub at_s: f64,
    pub change: EnvironmentChange,
    /// `timeline[i]`, for errors.
    pub key_path: String,
}

/// A fleet scenario, read and validated.
#[derive(Clone, Debug)]
pub struct FleetScenario {
    pub simulation: SimulationConfig,
    pub ros: RosConfig,
    pub environment: EnvironmentConfig,
    pub members: Vec<FleetMember>,
    /// The events that change the environment, sorted by time (stable).
    pub environment_timeline: Vec<EnvironmentEvent>,
    pub origin: String,
    pub text: String,
    pub base_dir: PathBuf,
}

/// A scenario file of either form.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum AnyScenario {
    Single(Scenario),
    Fleet(FleetScenario),
}

impl AnyScenario {
    /// Read a scenario file: a fleet if it lists `vessels:`, else the single form.
    pub fn from_file(path: &Path) -> Result<AnyScenario, ConfigError> {
        let origin = path.display().to_string();
        let text = super::scenario::read_scenario_text(path)?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::from_yaml_str(&text, &origin, &base)
    }

    pub fn from_yaml_str(
        text: &str,
        origin: &str,
        base_dir: &Path,
    ) -> Result<AnyScenario, ConfigError> {
        let is_fleet = serde_yaml::from_str::<serde_yaml::Value>(text)
            .ok()
            .and_then(|v| v.get("vessels").map(|_| ()))
            .is_some();
        Ok(if is_fleet {
            AnyScenario::Fleet(FleetScenario::from_yaml_str(text, origin, base_dir)?)
        } else {
            AnyScenario::Single(Scenario::from_yaml_str(text, origin, base_dir)?)
        })
    }
}

impl FleetScenario {
    pub fn from_file(path: &Path) -> Result<FleetScenario, ConfigError> {
        match AnyScenario::from_file(path)? {
            AnyScenario::Fleet(f) => Ok(f),
            AnyScenario::Single(s) => Ok(Self::from_single(s)),
        }
    }

    /// A fleet of one from a single-vessel scenario: the vessel named after its vessel
    /// file's `name`, in the scenario's `ros.namespace`; its environment events become the
    /// fleet's.
    pub fn from_single(scenario: Scenario) -> FleetScenario {
        let mut scenario = scenario;
        let mut environment_timeline = Vec::new();
        for ev in &mut scenario.timeline {
            if let Some(change) = ev.environment.take() {
                environment_timeline.push(EnvironmentEvent {
                    at_s: ev.at_s,
                    change,
                    key_path: ev.key_path.clone(),
                });
            }
        }
        let bounding_radius_m = scenario
            .vessel
            .config
            .bounding_radius_m
            .unwrap_or_else(|| bounding_radius_m(&scenario.vessel.config));
        FleetScenario {
            simulation: scenario.simulation.clone(),
            ros: scenario.ros.clone(),
            environment: scenario.environment.clone(),
            environment_timeline,
            origin: scenario.origin.clone(),
            text: scenario.text.clone(),
            base_dir: scenario.base_dir.clone(),
            members: vec![FleetMember {
                name: scenario.vessel_name().to_string(),
                namespace: scenario.ros.namespace.clone(),
                lockstep: scenario.simulation.mode == Mode::Lockstep,
                bounding_radius_m,
                scenario,
            }],
        }
    }

    pub fn from_yaml_str(
        text: &str,
        origin: &str,
        base_dir: &Path,
    ) -> Result<FleetScenario, ConfigError> {
        let file: ScenarioFile = parse_yaml(text, origin)?;
        check_simulation(&file.simulation, origin, text)?;
        let err = |path: &str, msg: String| ConfigError::at(origin, text, path, msg);
        let Some(items) = &file.vessels else {
            return Err(err(
                "vessels",
                "missing: a fleet scenario lists its `vessels:`".into(),
            ));
        };
        if file.vessel.is_some() {
            return Err(err(
                "vessels",
                "`vessel:` and `vessels:` both given: one craft or a fleet, not both".into(),
            ));
        }
        if items.is_empty() {
            return Err(err(
                "vessels",
                "expected at least one vessel, got an empty list".into(),
            ));
        }
        for (key, given) in [
            ("initial", file.initial.is_some()),
            ("commands", file.commands.is_some()),
            ("sensors", file.sensors.is_some()),
        ] {
            if given {
                // The top-level key's line (the same key sits inside the vessels too).
                let line = text
                    .lines()
                    .position(|l| l.starts_with(&format!("{key}:")))
                    .map(|i| i + 1);
                return Err(ConfigError::new(
                    origin,
                    line,
                    key,
                    format!(
                        "in a fleet scenario `{key}:` belongs under each vessel (vessels[i].{key})"
                    ),
                ));
            }
        }

        // Names first, so that the timeline can be checked against them.
        let mut members_file = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let p = format!("vessels[{i}]");
            let m: MemberFile = parse_value(item.clone(), origin, text, &p)?;
            if !valid_base_name(&m.name) {
                return Err(err(
                    &format!("{p}.name"),
                    format!(
                        "`{}` is not a vessel name: letters, digits and `_`, not starting with a digit (it names the vessel's ROS namespace and frames)",
                        m.name
                    ),
                ));
            }
            if let Some(j) = members_file
                .iter()
                .position(|o: &MemberFile| o.name == m.name)
            {
                return Err(err(
                    &format!("{p}.name"),
                    format!("duplicate vessel name `{}` (also vessels[{j}])", m.name),
                ));
            }
            members_file.push(m);
        }
        let names: Vec<&str> = members_file.iter().map(|m| m.name.as_str()).collect();
        let mut per_vessel: Vec<Vec<(usize, &super::scenario::EventConfig)>> =
            vec![Vec::new(); names.len()];
        for (i, ev) in file.timeline.iter().enumerate() {
            match &ev.vessel {
                Some(n) => match names.iter().position(|m| m == n) {
                    Some(j) => per_vessel[j].push((i, ev)),
                    None => {
                        return Err(err(
                            &format!("timeline[{i}].vessel"),
                            format!(
                                "no vessel named '{n}'{}",
                                hint_and_list(n, &names, "the fleet")
                            ),
                        ))
                    }
                },
                None if ev.acts_on_vessel() => {
                    return Err(err(
                        &format!("timeline[{i}]"),
                        format!(
                            "commands, wrenches and faults act on one vessel: name it with `vessel:` (one of {})",
                            flow_list(&names)
                        ),
                    ))
                }
                None => {}
            }
        }

        let mut members = Vec::with_capacity(members_file.len());
        for ((i, m), events) in members_file.into_iter().enumerate().zip(per_vessel) {
            let p = format!("vessels[{i}]");
            let namespace = m
                .namespace
                .clone()
                .unwrap_or_else(|| format!("/{}", m.name));
            if !valid_namespace(&namespace) || namespace.is_empty() || namespace == "/" {
                return Err(err(
                    &format!("{p}.namespace"),
                    format!("'{namespace}' is not a ROS 2 namespace of its own (e.g. /alpha or /fleet/alpha)"),
                ));
            }
            if let Some(o) = members
                .iter()
                .find(|o: &&FleetMember| o.namespace == namespace)
            {
                return Err(err(
                    &format!("{p}.namespace"),
                    format!("namespace {namespace} is also vessel `{}`'s", o.name),
                ));
            }
            let parts = VesselParts {
                prefix: p.clone(),
                vessel: &m.vessel,
                initial: m.initial,
                commands: m.commands,
                sensors: &m.sensors,
                events,
                own_environment_events: false,
                sensor_seed: Rng::for_source(file.simulation.seed, &format!("vessel/{}", m.name))
                    .next_u64(),
            };
            let mut scenario = Scenario::build_vessel(&file, parts, origin, text, base_dir)?;
            if let Some(o) = members.iter().find(|o: &&FleetMember| {
                o.scenario.vessel.origin == scenario.vessel.origin
                    && o.scenario.vessel.prefix == scenario.vessel.prefix
            }) {
                scenario.share_raos_with(&o.scenario);
            }
            let radius = match (
                m.bounding_radius_m,
                scenario.vessel.config.bounding_radius_m,
            ) {
                (Some(r), _) => (r, format!("{p}.bounding_radius_m"), origin, text),
                (None, Some(r)) => (
                    r,
                    super::error::join_path(&scenario.vessel.prefix, "bounding_radius_m"),
                    scenario.vessel.origin.as_str(),
                    scenario.vessel.text.as_str(),
                ),
                (None, None) => (
                    bounding_radius_m(&scenario.vessel.config),
                    String::new(),
                    origin,
                    text,
                ),
            };
            if !(radius.0.is_finite() && radius.0 > 0.0 && radius.0 <= 1000.0) {
                return Err(ConfigError::at(
                    radius.2,
                    radius.3,
                    &radius.1,
                    format!("expected a radius in (0, 1000] m, got {}", radius.0),
                ));
            }
            members.push(FleetMember {
                name: m.name,
                namespace,
                lockstep: m.lockstep,
                bounding_radius_m: radius.0,
                scenario,
            });
        }
        if file.simulation.mode == Mode::Lockstep && !members.iter().any(|m| m.lockstep) {
            return Err(err(
                "simulation.mode",
                "lockstep needs at least one vessel with `lockstep: true` (whose controller paces the run)".into(),
            ));
        }

        // The environment and its events, validated once for the shared sea.
        let raw_env = file
            .environment
            .clone()
            .unwrap_or(serde_yaml::Value::Mapping(Default::default()));
        let environment: EnvironmentConfig =
            parse_value(raw_env.clone(), origin, text, "environment")?;
        let mut running_env = raw_env;
        let mut environment_timeline = Vec::new();
        for (i, ev) in file.timeline.iter().enumerate() {
            let p = format!("timeline[{i}]");
            if let Some(change) = environment_change(ev, &mut running_env, &p, origin, text)? {
                environment_timeline.push(EnvironmentEvent {
                    at_s: ev.at_s,
                    change,
                    key_path: p,
                });
            }
        }
        environment_timeline.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        let fleet = FleetScenario {
            simulation: file.simulation.clone(),
            ros: file.ros.clone(),
            environment,
            members,
            environment_timeline,
            origin: origin.to_string(),
            text: text.to_string(),
            base_dir: base_dir.to_path_buf(),
        };
        fleet.build_sea(&fleet.environment)?;
        let mut in_force = fleet.environment.clone();
        for ev in &fleet.environment_timeline {
            in_force = ev.change.applied_to(&in_force);
            fleet.build_sea(&in_force).map_err(|e| {
                let key = e
                    .key_path
                    .strip_prefix("environment.")
                    .unwrap_or(&e.key_path);
                ConfigError::at(origin, text, &format!("{}.{key}", ev.key_path), e.message)
            })?;
        }
        Ok(fleet)
    }

    /// The physics step, s: 1 / (rate_hz substeps).
    pub fn step_s(&self) -> f64 {
        1.0 / (self.simulation.rate_hz * self.simulation.substeps as f64)
    }

    /// Physics steps per loop tick.
    pub fn substeps(&self) -> u32 {
        self.simulation.substeps
    }

    /// The index of the vessel called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.members.iter().position(|m| m.name == name)
    }

    /// The shared sea from `cfg` (the fleet's section, a parameter change, a timeline
    /// event's): wind, waves and current with no hull's parts (each vessel brings its own,
    /// `Scenario::build_hull_loads`).
    pub fn build_sea(&self, cfg: &EnvironmentConfig) -> Result<Environment, ConfigError> {
        build_environment(
            cfg,
            None,
            None,
            self.simulation.seed,
            &self.origin,
            &self.text,
        )
    }

    /// The sea after a change from `old_cfg` to `new_cfg` at run time, the wind and
    /// current whose sections did not change kept from `old` with their processes' state
    /// (as `Scenario::rebuild_environment`).
    pub fn rebuild_sea(
        &self,
        old_cfg: &EnvironmentConfig,
        new_cfg: &EnvironmentConfig,
        old: &Environment,
    ) -> Result<Environment, ConfigError> {
        let mut env = self.build_sea(new_cfg)?;
        env.keep_unchanged_sources(
            old,
            old_cfg.wind == new_cfg.wind,
            old_cfg.current == new_cfg.current,
        );
        Ok(env)
    }

    /// The World: the shared sea, and each vessel at its initial state with its initial
    /// commands, in the order of `vessels:`.
    pub fn build_world(&self) -> Result<World, ConfigError> {
        let mut world = World::new(self.build_sea(&self.environment)?, self.step_s());
        for m in &self.members {
            let sim = m.scenario.simulator_in(Environment::calm());
            let hull = m.scenario.build_hull_loads()?;
            let i = world
                .add_vessel(&m.name, sim, hull, m.bounding_radius_m)
                .map_err(|e| ConfigError::new(&self.origin, None, "vessels", e))?;
            world.set_commands(i, &m.scenario.initial_commands());
        }
        Ok(world)
    }
}

/// The radius of a sphere about CO holding the hull, m, from the vessel file's main
/// dimensions, the first found of (the shapes the robot description draws):
/// - `waves.froude_krylov_pontoons`: the farthest corner of the boxes (each its length x
///   beam, its draft below and as much above the waterline) from CO;
/// - `damping.cross_flow`: a box L x B x 2T about CO (B = the draft without a beam), for a
///   craft with underwater restoring a cylinder of diameter B: half its diagonal;
/// - `wind.length_overall_m`: a box L x L/4 x L/8 about CO: half its diagonal;
/// - else the sphere of the displaced volume m / rho.
pub fn bounding_radius_m(v: &VesselConfig) -> f64 {
    if let Some(pontoons) = v.waves.as_ref().and_then(|w| w.pontoons.as_ref()) {
        if !pontoons.is_empty() {
            return pontoons
                .iter()
                .map(|p| {
                    let x = p.x_m.abs() + 0.5 * p.length_m;
                    let y = p.y_m.abs() + 0.5 * p.beam_m;
                    (x * x + y * y + p.draft_m * p.draft_m).sqrt()
                })
                .fold(0.0, f64::max);
        }
    }
    if let Some(cf) = &v.damping.cross_flow {
        let (l, b) = (0.5 * cf.length_m, 0.5 * cf.beam_m.unwrap_or(cf.draft_m));
        return if v.restoring.underwater.is_some() {
            (l * l + b * b).sqrt()
        } else {
            (l * l + b * b + cf.draft_m * cf.draft_m).sqrt()
        };
    }
    if let Some(w) = &v.wind {
        let l = w.length_overall_m;
        return 0.5 * l * (1.0 + 1.0 / 16.0 + 1.0 / 64.0f64).sqrt();
    }
    let volume = v.rigid_body.mass_kg / v.water_density_kg_m3;
    (3.0 * volume / (4.0 * std::f64::consts::PI)).cbrt()
}
