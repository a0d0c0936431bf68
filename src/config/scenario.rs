//! The scenario file (simulation, vessel, initial state,
//! environment, ros, timeline).
//!
//! ```yaml
//! simulation:
//!   rate_hz: 100                 # loop rate (default 100)
//!   substeps: 1                  # physics steps per loop tick: step = 1 / (rate_hz substeps)
//!   integrator: rk4              # rk4 (default) | euler
//!   mode: realtime               # realtime | faster_than_realtime | as_fast_as_possible | paused | lockstep
//!   real_time_factor: 1.0
//!   seed: 1                      # one seed for every random source
//!   duration_s: 120              # optional
//!   lockstep_timeout_s: 1.0
//!   lockstep_start_timeout_s: 30 # wall seconds tick 0 waits for every controller's answer
//!   lockstep_start_timeout_action: exit   # then: exit (non-zero) | continue (run on)
//!   realtime_priority: 50        # optional: SCHED_FIFO for the tick thread (root/CAP_SYS_NICE)
//! ros: {...}                     # config::ros::RosConfig
//! vessel: otter                  # a catalogue name, a path (from this file's folder), or a mapping
//! initial:
//!   at_equilibrium: true         # heave (surface craft), roll, pitch from the restoring model
//!   eta: {north_m: 0, east_m: 0, down_m: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0}
//!   nu: {u_mps: 0, v_mps: 0, w_mps: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
//!   thruster_speed: {port: 0}    # initial shaft speeds, rad/s
//! environment: {...}             # config::environment::EnvironmentConfig
//! commands:                      # held until changed
//!   thruster_speed: {port: 100, starboard: 100}     # rad/s
//!   thruster_angle_deg: {}       # azimuth thrusters
//!   fin_angle_deg: {rudder: 5}   # control surfaces (deflection, degrees)
//!   tau: {x_n: 0, y_n: 0, z_n: 0, k_nm: 0, m_nm: 0, n_nm: 0}   # direct BODY force at CO
//! timeline:                      # events, applied at the first tick with t >= at_s
//!   - at_s: 30
//!     thruster_speed: {port: 50}
//!     tau: {n_nm: 10}            # replaces the held tau (unlisted components 0)
//!     wrench: {tau: {y_n: 20}, duration_s: 5}   # added for duration_s, then removed
//!     fail_thrusters: [starboard]
//!     restore_thrusters: []
//!     wind: {...}                # a new value of environment.wind (also waves, current)
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use super::command_limits as cl;
use super::environment::{
    build_environment_with_current_load, CurrentConfig, EnvironmentConfig, WavesConfig, WindConfig,
};
use super::error::{join_path, parse_value, parse_yaml};
use super::limits::{self as lim, Range};
use super::rao_files::load_vessel_raos;
use super::ros::RosConfig;
use super::sensors::{
    build_sensors, MagneticFieldConfig, OriginConfig, PlacedFault, SensorFaultConfig, SensorSetup,
    Source as SensorSource, WorldParameters,
};
use super::text::{closest, hint_and_list, nearby_file};
use super::vessel::{LoadedVessel, VesselConfig, CATALOGUE};
use super::ConfigError;
use crate::model::environment::rao::VesselRaos;
use crate::model::environment::{Environment, HullLoads};
use crate::model::integrator::Method;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Commands, Simulator, State, ThrusterState};
use crate::model::thrusters::Orientation;
use crate::model::Vector6;

/// The embedded default scenario: the Otter (see config/scenarios/default.yaml).
pub const DEFAULT_SCENARIO: &str = include_str!("../../config/scenarios/default.yaml");

/// How the loop paces itself against the wall clock.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    #[default]
    Realtime,
    FasterThanRealtime,
    AsFastAsPossible,
    Paused,
    Lockstep,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    #[default]
    Rk4,
    Euler,
}

/// What a lockstep run does when no controller answered tick 0 in time.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum StartTimeoutAction {
    /// Say so and exit non-zero (a controller that never came is an error).
    #[default]
    Exit,
    /// Say so and run on: every tick then waits up to `lockstep_timeout_s` (counted as a
    /// lockstep timeout when unanswered); a controller that comes later joins in.
    Continue,
}

fn default_start_timeout() -> f64 {
    30.0
}
fn default_rate() -> f64 {
    100.0
}
fn one_f() -> f64 {
    1.0
}
fn one_u64() -> u64 {
    1
}
fn one_u32() -> u32 {
    1
}

/// The `simulation:` section.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    #[serde(default = "default_rate")]
    pub rate_hz: f64,
    #[serde(default = "one_u32")]
    pub substeps: u32,
    #[serde(default)]
    pub integrator: IntegratorKind,
    #[serde(default)]
    pub mode: Mode,
    #[serde(default = "one_f")]
    pub real_time_factor: f64,
    #[serde(default = "one_u64")]
    pub seed: u64,
    #[serde(default)]
    pub duration_s: Option<f64>,
    #[serde(default = "one_f")]
    pub lockstep_timeout_s: f64,
    /// Lockstep: how long (wall time) tick 0 waits for every controller's first answer.
    #[serde(default = "default_start_timeout")]
    pub lockstep_start_timeout_s: f64,
    /// What then: exit non-zero, or run on, each tick waiting `lockstep_timeout_s`.
    #[serde(default)]
    pub lockstep_start_timeout_action: StartTimeoutAction,
    /// SCHED_FIFO priority (1-99) of the node's tick thread; needs root or CAP_SYS_NICE (a
    /// refusal is logged and shown in /diagnostics, and the node runs on at normal priority).
    #[serde(default)]
    pub realtime_priority: Option<u8>,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            rate_hz: default_rate(),
            substeps: 1,
            integrator: IntegratorKind::Rk4,
            mode: Mode::Realtime,
            real_time_factor: 1.0,
            seed: 1,
            duration_s: None,
            lockstep_timeout_s: 1.0,
            lockstep_start_timeout_s: default_start_timeout(),
            lockstep_start_timeout_action: StartTimeoutAction::Exit,
            realtime_priority: None,
        }
    }
}

/// eta at the config boundary: metres and degrees.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct EtaConfig {
    pub north_m: f64,
    pub east_m: f64,
    pub down_m: f64,
    pub roll_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
}

/// nu at the config boundary: m/s and deg/s.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct NuConfig {
    pub u_mps: f64,
    pub v_mps: f64,
    pub w_mps: f64,
    pub p_deg_s: f64,
    pub q_deg_s: f64,
    pub r_deg_s: f64,
}

/// The `initial:` section.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// Start where the vessel's restoring model balances (`Vessel::equilibrium`): heave
    /// (surface craft), roll and pitch found from the given values, which they replace;
    /// north, east, yaw and nu as given. Default false: eta exactly as given.
    pub at_equilibrium: bool,
    pub eta: EtaConfig,
    pub nu: NuConfig,
    /// Initial shaft speeds by thruster name, rad/s.
    pub thruster_speed: BTreeMap<String, f64>,
    /// eta (SI, rad) at the equilibrium, found when the scenario is read.
    #[serde(skip)]
    pub equilibrium_eta: Option<Vector6>,
}

impl InitialConfig {
    /// `eta` in SI units and radians.
    pub fn eta_si(&self) -> Vector6 {
        let e = &self.eta;
        Vector6::new(
            e.north_m,
            e.east_m,
            e.down_m,
            e.roll_deg.to_radians(),
            e.pitch_deg.to_radians(),
            e.yaw_deg.to_radians(),
        )
    }
}

/// A generalized force at the config boundary, BODY at CO.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TauConfig {
    pub x_n: f64,
    pub y_n: f64,
    pub z_n: f64,
    pub k_nm: f64,
    pub m_nm: f64,
    pub n_nm: f64,
}

impl TauConfig {
    pub fn to_vector(&self) -> Vector6 {
        Vector6::new(
            self.x_n, self.y_n, self.z_n, self.k_nm, self.m_nm, self.n_nm,
        )
    }
}

/// The `commands:` section: held until a timeline event changes them.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct CommandsConfig {
    /// Shaft-speed commands by thruster name, rad/s (unlisted: 0).
    pub thruster_speed: BTreeMap<String, f64>,
    /// Azimuth-angle commands by thruster name, degrees (unlisted: 0).
    pub thruster_angle_deg: BTreeMap<String, f64>,
    /// Fin deflection commands by fin name, degrees (unlisted: 0).
    pub fin_angle_deg: BTreeMap<String, f64>,
    pub tau: Option<TauConfig>,
}

/// A wrench applied for a while.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WrenchConfig {
    pub tau: TauConfig,
    pub duration_s: f64,
}

/// One timeline event as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EventConfig {
    pub at_s: f64,
    #[serde(default)]
    pub thruster_speed: BTreeMap<String, f64>,
    #[serde(default)]
    pub thruster_angle_deg: BTreeMap<String, f64>,
    #[serde(default)]
    pub fin_angle_deg: BTreeMap<String, f64>,
    #[serde(default)]
    pub tau: Option<TauConfig>,
    #[serde(default)]
    pub wrench: Option<WrenchConfig>,
    #[serde(default)]
    pub fail_thrusters: Vec<String>,
    #[serde(default)]
    pub restore_thrusters: Vec<String>,
    #[serde(default)]
    pub wind: Option<serde_yaml::Value>,
    #[serde(default)]
    pub waves: Option<serde_yaml::Value>,
    #[serde(default)]
    pub current: Option<serde_yaml::Value>,
    /// Sensor faults from this time on (config::sensors).
    #[serde(default)]
    pub sensor_faults: Vec<SensorFaultConfig>,
    /// In a fleet scenario: the vessel its commands, wrenches, thruster and sensor faults
    /// act on (absent: the event changes the environment only).
    #[serde(default)]
    pub vessel: Option<String>,
}

impl EventConfig {
    /// The event changes environment sections.
    pub fn changes_environment(&self) -> bool {
        self.wind.is_some() || self.waves.is_some() || self.current.is_some()
    }
    /// The event acts on a vessel (commands, wrench, thruster or sensor faults).
    pub fn acts_on_vessel(&self) -> bool {
        !(self.thruster_speed.is_empty()
            && self.thruster_angle_deg.is_empty()
            && self.fin_angle_deg.is_empty()
            && self.tau.is_none()
            && self.wrench.is_none()
            && self.fail_thrusters.is_empty()
            && self.restore_thrusters.is_empty()
            && self.sensor_faults.is_empty())
    }
}

/// The environment sections a timeline event replaces, each a whole section as written
/// (validated when the scenario is read). Applied to the environment in force at the
/// event's time, so a change made since (a ROS parameter) survives in the other sections.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnvironmentChange {
    pub wind: Option<WindConfig>,
    pub waves: Option<WavesConfig>,
    pub current: Option<CurrentConfig>,
}

impl EnvironmentChange {
    /// `in_force` with this event's sections replaced.
    pub fn applied_to(&self, in_force: &EnvironmentConfig) -> EnvironmentConfig {
        let mut cfg = in_force.clone();
        if self.wind.is_some() {
            cfg.wind.clone_from(&self.wind);
        }
        if self.waves.is_some() {
            cfg.waves.clone_from(&self.waves);
        }
        if self.current.is_some() {
            cfg.current.clone_from(&self.current);
        }
        cfg
    }
}

/// A validated timeline event: thruster names resolved to indices, angles in radians,
/// environment sections parsed.
#[derive(Clone, Debug)]
pub struct TimelineEvent {
    pub at_s: f64,
    pub thruster_speed: Vec<(usize, f64)>,
    pub thruster_angle_rad: Vec<(usize, f64)>,
    /// (fin index, deflection command, rad).
    pub fin_angle_rad: Vec<(usize, f64)>,
    pub tau_body: Option<Vector6>,
    /// (tau, duration_s).
    pub wrench: Option<(Vector6, f64)>,
    pub fail_thrusters: Vec<usize>,
    pub restore_thrusters: Vec<usize>,
    pub environment: Option<EnvironmentChange>,
    /// Key path of the event in the scenario file (`timeline[3]`), for errors.
    pub key_path: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScenarioFile {
    #[serde(default)]
    pub(crate) simulation: SimulationConfig,
    #[serde(default)]
    pub(crate) ros: RosConfig,
    #[serde(default)]
    pub(crate) vessel: Option<serde_yaml::Value>,
    /// A fleet (config::fleet): each item a vessel with its name, initial state, commands
    /// and sensors.
    #[serde(default)]
    pub(crate) vessels: Option<Vec<serde_yaml::Value>>,
    #[serde(default)]
    pub(crate) initial: Option<InitialConfig>,
    #[serde(default)]
    pub(crate) environment: Option<serde_yaml::Value>,
    #[serde(default)]
    pub(crate) commands: Option<CommandsConfig>,
    #[serde(default)]
    pub(crate) timeline: Vec<EventConfig>,
    /// Sensors added to the vessel's or overriding them by name (config::sensors).
    #[serde(default)]
    pub(crate) sensors: Option<Vec<serde_yaml::Value>>,
    #[serde(default)]
    pub(crate) origin: Option<OriginConfig>,
    #[serde(default)]
    pub(crate) magnetic_field: Option<MagneticFieldConfig>,
    #[serde(default)]
    pub(crate) water_depth_m: Option<f64>,
}

/// What one vessel of a scenario file brings: where it sits in the file (`prefix`: empty
/// for the single `vessel:` form, `vessels[i]` in a fleet), its sections, and the timeline
/// events that act on it (with their index in the file's `timeline`).
pub(crate) struct VesselParts<'a> {
    pub(crate) prefix: String,
    pub(crate) vessel: &'a serde_yaml::Value,
    pub(crate) initial: InitialConfig,
    pub(crate) commands: CommandsConfig,
    pub(crate) sensors: &'a [serde_yaml::Value],
    pub(crate) events: Vec<(usize, &'a EventConfig)>,
    /// The events' environment sections are this scenario's (false in a fleet: the
    /// fleet's shared environment takes them).
    pub(crate) own_environment_events: bool,
    /// Seed of this vessel's sensor noise (the scenario's seed for a single vessel).
    pub(crate) sensor_seed: u64,
}

/// A scenario, read and validated.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub simulation: SimulationConfig,
    pub ros: RosConfig,
    pub vessel: LoadedVessel,
    pub initial: InitialConfig,
    pub environment: EnvironmentConfig,
    pub commands: CommandsConfig,
    /// Sorted by time (stable: events at the same time keep the file's order).
    pub timeline: Vec<TimelineEvent>,
    /// The scenario file (or `<embedded default scenario>`), its text and folder.
    pub origin: String,
    pub text: String,
    pub base_dir: PathBuf,
    raos: Option<Arc<VesselRaos>>,
    /// The vessel's sensors with the scenario's changes, world and faults.
    pub sensors: SensorSetup,
    /// Seed of the sensors' noise streams: the simulation's seed for a single vessel, one
    /// derived from it and the vessel's name in a fleet (two craft's IMUs differ).
    pub sensor_seed: u64,
}

impl Scenario {
    pub fn from_file(path: &Path) -> Result<Scenario, ConfigError> {
        let origin = path.display().to_string();
        let text = read_scenario_text(path)?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::from_yaml_str(&text, &origin, &base)
    }

    /// The embedded default scenario (the binary runs from anywhere).
    pub fn embedded_default() -> Result<Scenario, ConfigError> {
        Self::from_yaml_str(
            DEFAULT_SCENARIO,
            "<embedded default scenario>",
            Path::new("."),
        )
    }

    pub fn from_yaml_str(
        text: &str,
        origin: &str,
        base_dir: &Path,
    ) -> Result<Scenario, ConfigError> {
        let file: ScenarioFile = parse_yaml(text, origin)?;
        check_simulation(&file.simulation, origin, text)?;
        let err = |path: &str, msg: &str| ConfigError::at(origin, text, path, msg);
        let vessel = match (&file.vessel, &file.vessels) {
            (Some(_), Some(_)) => {
                return Err(err(
                    "vessels",
                    "`vessel:` and `vessels:` both given: one craft or a fleet, not both",
                ))
            }
            (None, Some(_)) => {
                return Err(err(
                    "vessels",
                    "a fleet scenario: read it with config::fleet::FleetScenario (as `vessel-sim batch` does)",
                ))
            }
            (None, None) => {
                return Err(ConfigError::new(
                    origin,
                    None,
                    "vessel",
                    "missing: give `vessel:` (one craft) or `vessels:` (a fleet)",
                ))
            }
            (Some(v), None) => v,
        };
        for (i, ev) in file.timeline.iter().enumerate() {
            if ev.vessel.is_some() {
                return Err(err(
                    &format!("timeline[{i}].vessel"),
                    "only a scenario with `vessels:` names vessels in its timeline",
                ));
            }
        }
        let parts = VesselParts {
            prefix: String::new(),
            vessel,
            initial: file.initial.clone().unwrap_or_default(),
            commands: file.commands.clone().unwrap_or_default(),
            sensors: file.sensors.as_deref().unwrap_or(&[]),
            events: file.timeline.iter().enumerate().collect(),
            own_environment_events: true,
            sensor_seed: file.simulation.seed,
        };
        Self::build_vessel(&file, parts, origin, text, base_dir)
    }

    /// One vessel's scenario from the file's shared sections and that vessel's `parts`.
    pub(crate) fn build_vessel(
        file: &ScenarioFile,
        parts: VesselParts<'_>,
        origin: &str,
        text: &str,
        base_dir: &Path,
    ) -> Result<Scenario, ConfigError> {
        let err = |path: &str, msg: String| ConfigError::at(origin, text, path, msg);
        let key = |k: &str| join_path(&parts.prefix, k);
        let sim = &file.simulation;
        let within = |path: &str, v: f64, range: &Range| -> Result<f64, ConfigError> {
            range.check(v).map_err(|m| err(path, m))
        };

        // The vessel: catalogue name, path, or inline mapping.
        let vessel_key = key("vessel");
        let vessel = match parts.vessel {
            serde_yaml::Value::String(s) => resolve_vessel(s, origin, text, base_dir, &vessel_key)?,
            v @ serde_yaml::Value::Mapping(_) => {
                VesselConfig::from_value(v.clone(), origin, text, &vessel_key, base_dir)?
            }
            _ => {
                return Err(err(
                    &vessel_key,
                    "expected a catalogue name, a path to a vessel file, or a mapping".into(),
                ))
            }
        };
        let names = vessel.thruster_names();
        let index = |path: &str, name: &str| -> Result<usize, ConfigError> {
            names.iter().position(|n| n == name).ok_or_else(|| {
                err(
                    path,
                    format!(
                        "no thruster named '{name}'{}",
                        hint_and_list(name, &names, "the vessel's thrusters")
                    ),
                )
            })
        };

        let (eta, nu) = (&parts.initial.eta, &parts.initial.nu);
        for (k, v, range) in [
            ("eta.north_m", eta.north_m, &lim::POSITION_M),
            ("eta.east_m", eta.east_m, &lim::POSITION_M),
            ("eta.down_m", eta.down_m, &lim::DEPTH_M),
            ("eta.roll_deg", eta.roll_deg, &lim::ROLL_DEG),
            ("eta.pitch_deg", eta.pitch_deg, &lim::ROLL_DEG),
            ("eta.yaw_deg", eta.yaw_deg, &lim::YAW_DEG),
            ("nu.u_mps", nu.u_mps, &lim::SPEED_MPS),
            ("nu.v_mps", nu.v_mps, &lim::SPEED_MPS),
            ("nu.w_mps", nu.w_mps, &lim::SPEED_MPS),
            ("nu.p_deg_s", nu.p_deg_s, &lim::RATE_DEG_S),
            ("nu.q_deg_s", nu.q_deg_s, &lim::RATE_DEG_S),
            ("nu.r_deg_s", nu.r_deg_s, &lim::RATE_DEG_S),
        ] {
            within(&key(&format!("initial.{k}")), v, range)?;
        }
        if parts.initial.eta.pitch_deg.abs() >= 90.0 {
            return Err(err(
                &key("initial.eta.pitch_deg"),
                "expected |pitch| < 90 deg (zyx Euler angles)".into(),
            ));
        }
        let mut initial = parts.initial.clone();
        if initial.at_equilibrium {
            let found = vessel
                .vessel
                .equilibrium(&initial.eta_si())
                .map_err(|m| err(&key("initial.at_equilibrium"), m))?;
            if found[4].abs() >= 0.5 * std::f64::consts::PI {
                return Err(err(
                    &key("initial.at_equilibrium"),
                    format!(
                        "the restoring model balances at pitch {:.1} deg, beyond zyx Euler angles",
                        found[4].to_degrees()
                    ),
                ));
            }
            initial.equilibrium_eta = Some(found);
        }
        // A command a file gives is within the vessel's limits, or refused with the limit
        // and the likely unit mistake (config::command_limits); ROS commands are saturated.
        let speed = |path: &str, name: &str, v: f64| -> Result<(usize, f64), ConfigError> {
            let i = index(path, name)?;
            within(path, v, &lim::SHAFT_SPEED_RAD_S)?;
            let t = &vessel.thrusters[i];
            let v = cl::shaft_speed(v, t.speed_min, t.speed_max).map_err(|m| err(path, m))?;
            Ok((i, v))
        };
        // An azimuth angle within the thruster's range_deg, if it has one.
        let azimuth = |path: &str, name: &str, v: f64| -> Result<(usize, f64), ConfigError> {
            let i = index(path, name)?;
            within(path, v, &lim::ANGLE_COMMAND_DEG)?;
            if let Orientation::Azimuth {
                range_rad: Some((lo, hi)),
                ..
            } = vessel.thrusters[i].orientation
            {
                cl::angle_deg(
                    v,
                    lo,
                    hi,
                    "the thruster's azimuth.range_deg in the vessel file",
                )
                .map_err(|m| err(path, m))?;
            }
            Ok((i, v))
        };
        for (name, &v) in &parts.initial.thruster_speed {
            speed(&key(&format!("initial.thruster_speed.{name}")), name, v)?;
        }
        for (name, &v) in &parts.commands.thruster_speed {
            speed(&key(&format!("commands.thruster_speed.{name}")), name, v)?;
        }
        for (name, &v) in &parts.commands.thruster_angle_deg {
            azimuth(
                &key(&format!("commands.thruster_angle_deg.{name}")),
                name,
                v,
            )?;
        }
        // A direct tau within the vessel's tau_max.
        let tau_max = vessel.tau_max;
        let tau_ok = |path: &str, tau: &TauConfig| -> Result<(), ConfigError> {
            for (i, (k, v)) in [
                ("x_n", tau.x_n),
                ("y_n", tau.y_n),
                ("z_n", tau.z_n),
                ("k_nm", tau.k_nm),
                ("m_nm", tau.m_nm),
                ("n_nm", tau.n_nm),
            ]
            .into_iter()
            .enumerate()
            {
                let range = Range::symmetric(
                    tau_max[i],
                    if i < 3 { "N" } else { "N m" },
                    "the vessel's tau_max",
                );
                within(&format!("{path}.{k}"), v, &range)?;
            }
            Ok(())
        };
        if let Some(t) = &parts.commands.tau {
            tau_ok(&key("commands.tau"), t)?;
        }
        let fin_names = vessel.fin_names();
        let fin_index = |path: &str, name: &str| -> Result<usize, ConfigError> {
            fin_names.iter().position(|n| n == name).ok_or_else(|| {
                err(
                    path,
                    format!(
                        "no fin named '{name}'{}",
                        hint_and_list(name, &fin_names, "the vessel's fins")
                    ),
                )
            })
        };
        // A deflection within its fin's max_angle_deg.
        let fin_angle = |path: &str, name: &str, v: f64| -> Result<(usize, f64), ConfigError> {
            let i = fin_index(path, name)?;
            within(path, v, &lim::ANGLE_COMMAND_DEG)?;
            let max = vessel.fins[i].max_angle_rad;
            cl::angle_deg(v, -max, max, "the fin's max_angle_deg in the vessel file")
                .map_err(|m| err(path, m))?;
            Ok((i, v))
        };
        for (name, &v) in &parts.commands.fin_angle_deg {
            fin_angle(&key(&format!("commands.fin_angle_deg.{name}")), name, v)?;
        }

        // Environment: keep the raw section so timeline events can replace sub-sections.
        let raw_env = file
            .environment
            .clone()
            .unwrap_or(serde_yaml::Value::Mapping(Default::default()));
        let environment: EnvironmentConfig =
            parse_value(raw_env.clone(), origin, text, "environment")?;

        // Timeline.
        let mut running_env = raw_env;
        let mut timeline = Vec::with_capacity(parts.events.len());
        for &(i, ev) in &parts.events {
            let p = format!("timeline[{i}]");
            if !(ev.at_s.is_finite() && ev.at_s >= 0.0) {
                return Err(err(
                    &format!("{p}.at_s"),
                    format!("expected a time >= 0, got {}", ev.at_s),
                ));
            }
            within(&format!("{p}.at_s"), ev.at_s, &lim::DURATION_S)?;
            if let Some(t) = &ev.tau {
                tau_ok(&format!("{p}.tau"), t)?;
            }
            let mut e = TimelineEvent {
                at_s: ev.at_s,
                thruster_speed: Vec::new(),
                thruster_angle_rad: Vec::new(),
                fin_angle_rad: Vec::new(),
                tau_body: ev.tau.as_ref().map(TauConfig::to_vector),
                wrench: None,
                fail_thrusters: Vec::new(),
                restore_thrusters: Vec::new(),
                environment: None,
                key_path: p.clone(),
            };
            for (name, &v) in &ev.thruster_speed {
                e.thruster_speed
                    .push(speed(&format!("{p}.thruster_speed.{name}"), name, v)?);
            }
            // Angles by name, degrees -> (index, rad).
            let angles = |key: &str,
                          by_name: &BTreeMap<String, f64>,
                          find: NamedValue|
             -> Result<Vec<(usize, f64)>, ConfigError> {
                let mut out = Vec::with_capacity(by_name.len());
                for (name, &v) in by_name {
                    let path = format!("{p}.{key}.{name}");
                    let (j, v) = find(&path, name, v)?;
                    out.push((j, v.to_radians()));
                }
                Ok(out)
            };
            e.thruster_angle_rad = angles("thruster_angle_deg", &ev.thruster_angle_deg, &azimuth)?;
            e.fin_angle_rad = angles("fin_angle_deg", &ev.fin_angle_deg, &fin_angle)?;
            if let Some(w) = &ev.wrench {
                within(
                    &format!("{p}.wrench.duration_s"),
                    w.duration_s,
                    &lim::DURATION_S,
                )?;
                tau_ok(&format!("{p}.wrench.tau"), &w.tau)?;
                e.wrench = Some((w.tau.to_vector(), w.duration_s));
            }
            for (k, name) in ev.fail_thrusters.iter().enumerate() {
                e.fail_thrusters
                    .push(index(&format!("{p}.fail_thrusters[{k}]"), name)?);
            }
            for (k, name) in ev.restore_thrusters.iter().enumerate() {
                e.restore_thrusters
                    .push(index(&format!("{p}.restore_thrusters[{k}]"), name)?);
            }
            if parts.own_environment_events {
                e.environment = environment_change(ev, &mut running_env, &p, origin, text)?;
            }
            timeline.push(e);
        }
        timeline.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));

        let faults: Vec<PlacedFault> = parts
            .events
            .iter()
            .flat_map(|&(i, ev)| {
                ev.sensor_faults.iter().enumerate().map(move |(k, f)| {
                    (
                        ev.at_s,
                        format!("timeline[{i}].sensor_faults[{k}]"),
                        f.clone(),
                    )
                })
            })
            .collect();
        let vessel_list = join_path(&vessel.prefix, "sensors");
        let sensors = build_sensors(
            &vessel.config.sensors,
            SensorSource {
                origin: &vessel.origin,
                text: &vessel.text,
                list_path: &vessel_list,
            },
            parts.sensors,
            SensorSource {
                origin,
                text,
                list_path: &key("sensors"),
            },
            WorldParameters {
                origin: file.origin,
                magnetic_field: file.magnetic_field,
                water_depth_m: file.water_depth_m,
            },
            &faults,
            sim.rate_hz,
            sim.substeps,
        )?;

        // The vessel's RAOs, read once.
        let raos = match &vessel.config.waves {
            Some(w) => Some(Arc::new(load_vessel_raos(
                w,
                &vessel.base_dir,
                &vessel.origin,
            )?)),
            None => None,
        };

        let scenario = Scenario {
            simulation: file.simulation.clone(),
            ros: file.ros.clone(),
            vessel,
            initial,
            environment,
            commands: parts.commands,
            timeline,
            origin: origin.to_string(),
            text: text.to_string(),
            base_dir: base_dir.to_path_buf(),
            raos,
            sensors,
            sensor_seed: parts.sensor_seed,
        };
        // Fail early on an environment the environment builder refuses, the scenario's
        // and each one a timeline event leaves in force (errors named at the event).
        scenario.build_environment(&scenario.environment)?;
        let mut in_force = scenario.environment.clone();
        for ev in &scenario.timeline {
            if let Some(change) = &ev.environment {
                in_force = change.applied_to(&in_force);
                scenario.build_environment(&in_force).map_err(|e| {
                    let key = e
                        .key_path
                        .strip_prefix("environment.")
                        .unwrap_or(&e.key_path);
                    ConfigError::at(origin, text, &format!("{}.{key}", ev.key_path), e.message)
                })?;
            }
        }
        Ok(scenario)
    }

    /// The physics step, s: 1 / (rate_hz substeps).
    pub fn step_s(&self) -> f64 {
        1.0 / (self.simulation.rate_hz * self.simulation.substeps as f64)
    }

    /// Physics steps per loop tick.
    pub fn substeps(&self) -> u32 {
        self.simulation.substeps
    }

    pub fn thruster_names(&self) -> Vec<String> {
        self.vessel.thruster_names()
    }

    pub fn vessel_name(&self) -> &str {
        &self.vessel.config.name
    }

    /// The vessel's RAO tables, loaded once (None without a `waves:` section).
    pub fn raos(&self) -> Option<Arc<VesselRaos>> {
        self.raos.clone()
    }

    /// An environment for this vessel from `cfg` (the scenario's own section, a ROS
    /// parameter change, or a timeline event's), without re-reading any file.
    pub fn build_environment(&self, cfg: &EnvironmentConfig) -> Result<Environment, ConfigError> {
        build_environment_with_current_load(
            cfg,
            self.vessel.config.wind.as_ref(),
            self.vessel.config.current_load.as_ref(),
            self.raos.clone(),
            self.simulation.seed,
            &self.origin,
            &self.text,
        )
    }

    /// The environment after a change from `old_cfg` to `new_cfg` at run time (a ROS
    /// parameter, a timeline event): built anew, but the wind and current models whose
    /// section did not change are kept from `old` with their random processes' state.
    pub fn rebuild_environment(
        &self,
        old_cfg: &EnvironmentConfig,
        new_cfg: &EnvironmentConfig,
        old: &Environment,
    ) -> Result<Environment, ConfigError> {
        let mut env = self.build_environment(new_cfg)?;
        env.keep_unchanged_sources(
            old,
            old_cfg.wind == new_cfg.wind,
            old_cfg.current == new_cfg.current,
        );
        Ok(env)
    }

    /// The initial state: eta and nu from `initial`, shaft speeds as given.
    pub fn initial_state(&self) -> State {
        let n = &self.initial.nu;
        let eta = self
            .initial
            .equilibrium_eta
            .unwrap_or_else(|| self.initial.eta_si());
        let nu = Vector6::new(
            n.u_mps,
            n.v_mps,
            n.w_mps,
            n.p_deg_s.to_radians(),
            n.q_deg_s.to_radians(),
            n.r_deg_s.to_radians(),
        );
        let mut s = State::new(eta, nu);
        s.thrusters = self
            .vessel
            .thrusters
            .iter()
            .map(|t| ThrusterState {
                speed: self
                    .initial
                    .thruster_speed
                    .get(&t.name)
                    .copied()
                    .unwrap_or(0.0),
                ..Default::default()
            })
            .collect();
        s
    }

    /// The commands of the `commands:` section (before any timeline event).
    pub fn initial_commands(&self) -> Commands {
        let th = &self.vessel.thrusters;
        Commands {
            tau_body: self
                .commands
                .tau
                .as_ref()
                .map(TauConfig::to_vector)
                .unwrap_or_else(Vector6::zeros),
            thruster_speed: th
                .iter()
                .map(|t| {
                    self.commands
                        .thruster_speed
                        .get(&t.name)
                        .copied()
                        .unwrap_or(0.0)
                })
                .collect(),
            thruster_angle_rad: th
                .iter()
                .map(|t| {
                    self.commands
                        .thruster_angle_deg
                        .get(&t.name)
                        .copied()
                        .unwrap_or(0.0)
                        .to_radians()
                })
                .collect(),
            fin_angle_rad: self
                .vessel
                .fins
                .iter()
                .map(|f| {
                    self.commands
                        .fin_angle_deg
                        .get(&f.name)
                        .copied()
                        .unwrap_or(0.0)
                        .to_radians()
                })
                .collect(),
        }
    }

    /// The vessel's sensors for this scenario, streams from its seed.
    pub fn build_sensor_suite(&self) -> SensorSuite {
        SensorSuite::new(
            self.sensors.specs.clone(),
            self.sensors.model_world(&self.vessel),
            self.sensor_seed,
            self.step_s(),
        )
    }

    /// A simulator for this scenario, at the initial state, with its environment.
    pub fn build_simulator(&self) -> Result<Simulator, ConfigError> {
        let env = self.build_environment(&self.environment)?;
        Ok(self.simulator_in(env))
    }

    /// Take `other`'s RAO tables when both vessels come from the same file (a fleet of one
    /// type then holds one copy, and its craft share one prepared table per sea).
    pub(crate) fn share_raos_with(&mut self, other: &Scenario) {
        let (a, b) = (&self.vessel, &other.vessel);
        if a.origin == b.origin && a.prefix == b.prefix && a.text == b.text {
            self.raos.clone_from(&other.raos);
        }
    }

    /// What this vessel's hull brings to a shared environment (model::world): its wind
    /// coefficients, zero-speed current load and RAO tables.
    pub fn build_hull_loads(&self) -> Result<HullLoads, ConfigError> {
        let v = &self.vessel;
        let wind = v
            .config
            .wind
            .as_ref()
            .map(|w| w.build(&v.origin, &v.text, &join_path(&v.prefix, "wind")))
            .transpose()?;
        let current_load = v
            .config
            .current_load
            .as_ref()
            .map(|l| l.build(&v.origin, &v.text, &join_path(&v.prefix, "current_load")))
            .transpose()?;
        Ok(HullLoads::new(wind, current_load, self.raos.clone()))
    }

    /// A simulator for this scenario at the initial state in `environment` (a calm one
    /// for a craft of a World, whose sea is the World's).
    pub fn simulator_in(&self, environment: Environment) -> Simulator {
        let env = environment;
        let mut sim = Simulator::new(
            self.vessel.vessel.clone(),
            self.vessel.thrusters.clone(),
            env,
            self.initial_state(),
            self.step_s(),
        )
        .with_fins(self.vessel.fins.clone());
        sim.set_method(match self.simulation.integrator {
            IntegratorKind::Rk4 => Method::Rk4,
            IntegratorKind::Euler => Method::Euler,
        });
        sim
    }
}

/// A scenario file's text; a file that is not there is named with the file or the
/// embedded `default` it may have been meant to be.
pub fn read_scenario_text(path: &Path) -> Result<String, ConfigError> {
    std::fs::read_to_string(path).map_err(|e| {
        let mut msg = format!("cannot read: {e}");
        if e.kind() == std::io::ErrorKind::NotFound {
            let as_name = path.to_str().filter(|s| !s.contains(['/', '.']));
            if let Some(near) = nearby_file(path) {
                msg.push_str(&format!("; did you mean '{}'?", near.display()));
            } else if as_name.is_some_and(|s| closest(s, &["default"]).is_some()) {
                msg.push_str("; did you mean 'default' (the embedded default scenario)?");
            }
        }
        ConfigError::new(&path.display().to_string(), None, "", msg)
    })
}

/// Resolves a command by actuator name and checks its value: (index, value).
type NamedValue<'a> = &'a dyn Fn(&str, &str, f64) -> Result<(usize, f64), ConfigError>;

/// `vessel: NAME` is a catalogue vessel; anything else a path from the scenario's folder.
fn resolve_vessel(
    s: &str,
    origin: &str,
    text: &str,
    base_dir: &Path,
    key_path: &str,
) -> Result<LoadedVessel, ConfigError> {
    let looks_like_path = s.contains('/') || s.ends_with(".yaml") || s.ends_with(".yml");
    if !looks_like_path {
        if let Some(v) = VesselConfig::from_catalogue(s) {
            return v;
        }
    }
    let path = base_dir.join(s);
    if path.is_file() {
        return VesselConfig::from_file(&path);
    }
    let names: Vec<&str> = CATALOGUE.iter().map(|(n, _)| *n).collect();
    Err(ConfigError::at(
        origin,
        text,
        key_path,
        format!(
            "'{s}' is neither a catalogue vessel nor a file ({} not found){}",
            path.display(),
            match nearby_file(&path) {
                Some(near) if looks_like_path => format!(
                    "; did you mean '{}'?",
                    near.strip_prefix(base_dir).unwrap_or(&near).display()
                ),
                _ => hint_and_list(s, &names, "the catalogue"),
            }
        ),
    ))
}

/// The `simulation:` section's limits.
pub(crate) fn check_simulation(
    sim: &SimulationConfig,
    origin: &str,
    text: &str,
) -> Result<(), ConfigError> {
    let err = |path: &str, msg: String| ConfigError::at(origin, text, path, msg);
    let within = |path: &str, v: f64, range: &Range| -> Result<f64, ConfigError> {
        range.check(v).map_err(|m| err(path, m))
    };
    within("simulation.rate_hz", sim.rate_hz, &lim::RATE_HZ)?;
    within(
        "simulation.real_time_factor",
        sim.real_time_factor,
        &lim::REAL_TIME_FACTOR,
    )?;
    within(
        "simulation.lockstep_timeout_s",
        sim.lockstep_timeout_s,
        &lim::LOCKSTEP_TIMEOUT_S,
    )?;
    within(
        "simulation.lockstep_start_timeout_s",
        sim.lockstep_start_timeout_s,
        &lim::LOCKSTEP_TIMEOUT_S,
    )?;
    if let Some(p) = sim.realtime_priority {
        if !(1..=99).contains(&p) {
            return Err(err(
                "simulation.realtime_priority",
                format!("expected a SCHED_FIFO priority 1-99, got {p}"),
            ));
        }
    }
    if !(1..=1000).contains(&sim.substeps) {
        return Err(err(
            "simulation.substeps",
            format!("expected an integer in 1..=1000, got {}", sim.substeps),
        ));
    }
    if let Some(d) = sim.duration_s {
        within("simulation.duration_s", d, &lim::DURATION_S)?;
    }

    Ok(())
}

/// The environment sections event `ev` (at key path `p`) replaces, validated as the whole
/// environment it leaves in force: `running_env`, the scenario's raw section changed by
/// the events before it in the file, which this one then changes.
pub(crate) fn environment_change(
    ev: &EventConfig,
    running_env: &mut serde_yaml::Value,
    p: &str,
    origin: &str,
    text: &str,
) -> Result<Option<EnvironmentChange>, ConfigError> {
    for (key, val) in [
        ("wind", &ev.wind),
        ("waves", &ev.waves),
        ("current", &ev.current),
    ] {
        if let (Some(v), serde_yaml::Value::Mapping(m)) = (val, &mut *running_env) {
            m.insert(serde_yaml::Value::String(key.into()), v.clone());
        }
    }
    if !ev.changes_environment() {
        return Ok(None);
    }
    // Validated as a whole environment; errors are reported at the event.
    let cfg: EnvironmentConfig =
        serde_path_to_error::deserialize(running_env.clone()).map_err(|er| {
            let path = er.path().to_string();
            ConfigError::at(
                origin,
                text,
                p,
                format!(
                    "environment after this event, at `{path}`: {}",
                    super::error::plain(&er.into_inner().to_string())
                ),
            )
        })?;
    Ok(Some(EnvironmentChange {
        wind: cfg.wind.filter(|_| ev.wind.is_some()),
        waves: cfg.waves.filter(|_| ev.waves.is_some()),
        current: cfg.current.filter(|_| ev.current.is_some()),
    }))
}
