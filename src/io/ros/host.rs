//! The seam between the ROS loop and the simulation it drives: the loop needs to step,
//! read the state and loads, reset, and change environment fields by dotted name.
//! `sim_host::ScenarioHost` implements it over the library's `Scenario` and `Simulator`.

use ros2_client::ParameterValue;

use crate::model::simulator::{Commands, SimError, State, StepOutput};
use crate::model::Vector3;

/// What the node needs to know about one thruster (vessel file order).
#[derive(Clone, Debug, PartialEq)]
pub struct ThrusterInfo {
    /// Name from the vessel file; topics `thrusters/<name>/cmd` (and `/angle`).
    pub name: String,
    /// Azimuth thrusters take an angle command too.
    pub azimuth: bool,
    /// Position in BODY (FRD), m.
    pub position_frd_m: Vector3,
    /// Thrust direction in BODY (FRD) at zero azimuth, unit.
    pub direction_frd: Vector3,
    /// The larger bollard |thrust| at its speed limits, N (the markers' scale).
    pub max_thrust_n: f64,
}

/// What the node needs to know about one fin (vessel file order).
#[derive(Clone, Debug, PartialEq)]
pub struct FinInfo {
    /// Name from the vessel file; topic `fins/<name>/cmd`.
    pub name: String,
    /// Deflection limit, rad.
    pub max_angle_rad: f64,
    /// Centre of pressure in BODY (FRD), m.
    pub position_frd_m: Vector3,
    /// The axis (FRD, unit) a positive deflection turns the fin about: x × lift_direction,
    /// so that the leading edge swings toward the lift.
    pub turn_axis_frd: Vector3,
}

pub trait SimHost: Send {
    /// Fixed step, s.
    fn step_s(&self) -> f64;
    /// Advance one loop tick with the ROS `commands` held over it. The scenario's own
    /// commands and timeline apply underneath: ROS tau adds to the scenario's tau (timeline
    /// wrenches are disturbances), and a thruster's ROS speed/angle (a fin's deflection)
    /// replaces the scenario's once `speed_set[i]` / `angle_set[i]` (`fin_set[i]`): ROS has
    /// commanded it.
    fn step(
        &mut self,
        commands: &Commands,
        speed_set: &[bool],
        angle_set: &[bool],
        fin_set: &[bool],
    ) -> Result<(), SimError>;
    fn state(&self) -> &State;
    fn output(&self) -> &StepOutput;
    /// Back to the initial state, commands and timeline (the clock keeps running; the
    /// parameters set stay).
    fn reset(&mut self) -> Result<(), String>;
    fn thrusters(&self) -> Vec<ThrusterInfo>;
    /// What ROS commands are saturated to: the vessel's `tau_max`, thruster speed ranges
    /// and fin deflection limits.
    fn command_limits(&self) -> super::commands::CommandLimits;
    fn fins(&self) -> Vec<FinInfo>;
    /// The settable parameters (dotted names) with their current values.
    fn parameters(&self) -> Vec<(String, ParameterValue)>;
    /// Set several parameters at once, all or nothing, validated together like the scenario
    /// file; `Err` says why not (and nothing changed). `NotSet` removes an optional key. A
    /// reset keeps what was set.
    fn set_parameters(&mut self, list: &[(String, ParameterValue)]) -> Result<(), String>;
    /// `set_parameters` of one.
    fn set_parameter(&mut self, name: &str, value: &ParameterValue) -> Result<(), String> {
        self.set_parameters(&[(name.to_string(), value.clone())])
    }
    /// Changes whenever the parameters may have changed other than by `set_parameter` (a
    /// timeline event, a reset), so that the node re-reads and announces them.
    fn parameters_generation(&self) -> u64;
    /// The vessel's sensors (sampled by `step`), their base topics and the physics steps
    /// per tick; None without sensors.
    fn sensors(&self) -> Option<(&crate::model::sensors::SensorSuite, &[String], u32)> {
        None
    }
    /// The vessel file as read (for robot_description); None if the host has none.
    fn vessel_config(&self) -> Option<&crate::config::vessel::VesselConfig> {
        None
    }
    /// The sea as the last environment sample saw it (for the wave markers); None in calm
    /// water or if the host cannot tell.
    fn wave_surface(&self) -> Option<WaveSurface<'_>> {
        None
    }
    /// Where (north, east, m) the last environment sample was read: the craft's position
    /// at the start of the last step.
    fn sample_position_ned_m(&self) -> [f64; 2] {
        let eta = &self.state().eta;
        [eta[0], eta[1]]
    }
}

/// The wave field and where and when the last environment sample read it: the elevation
/// there is `ramp * field.elevation(time_s, north_m, east_m)`, the published one.
#[derive(Clone, Copy, Debug)]
pub struct WaveSurface<'a> {
    pub field: &'a crate::model::environment::waves::WaveField,
    /// The start-up ramp's factor at `time_s`.
    pub ramp: f64,
    pub time_s: f64,
    pub north_m: f64,
    pub east_m: f64,
}

/// The ROS commands one craft holds over a tick, as the loop read them from its inbox
/// (see `SimHost::step` for what the flags mean).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeldCommands {
    pub commands: Commands,
    pub speed_set: Vec<bool>,
    pub angle_set: Vec<bool>,
    pub fin_set: Vec<bool>,
}

/// What the loop drives: one or several craft in one sea, stepped together. Per-craft
/// questions take the craft's index (0..craft_count, the scenario's order).
pub trait WorldHost: Send {
    /// Fixed step, s.
    fn step_s(&self) -> f64;
    fn craft_count(&self) -> usize;
    /// Advance every craft one tick with its ROS commands `held[i]`; `faults[i]` is set to
    /// the craft's fault (it was held at its last finite pose at rest), or None.
    fn step(&mut self, held: &[HeldCommands], faults: &mut [Option<SimError>]);
    /// The whole world back to its initial state (see `SimHost::reset`).
    fn reset(&mut self) -> Result<(), String>;
    /// One craft back to its initial state, or to pose `eta` (NED, m and rad) at rest.
    fn reset_craft(&mut self, i: usize, eta: Option<crate::model::Vector6>) -> Result<(), String>;
    fn parameters(&self) -> Vec<(String, ParameterValue)>;
    fn set_parameters(&mut self, list: &[(String, ParameterValue)]) -> Result<(), String>;
    fn set_parameter(&mut self, name: &str, value: &ParameterValue) -> Result<(), String> {
        self.set_parameters(&[(name.to_string(), value.clone())])
    }
    fn parameters_generation(&self) -> u64;

    fn state(&self, i: usize) -> &State;
    fn output(&self, i: usize) -> &StepOutput;
    fn thrusters(&self, i: usize) -> Vec<ThrusterInfo>;
    fn fins(&self, i: usize) -> Vec<FinInfo>;
    fn command_limits(&self, i: usize) -> super::commands::CommandLimits;
    fn sensors(&self, i: usize) -> Option<(&crate::model::sensors::SensorSuite, &[String], u32)>;
    fn vessel_config(&self, i: usize) -> Option<&crate::config::vessel::VesselConfig>;
    fn wave_surface(&self, i: usize) -> Option<WaveSurface<'_>>;
    fn sample_position_ned_m(&self, i: usize) -> [f64; 2];
    /// Every pair of hulls at the end of the last step (empty with one craft).
    fn encounters(&self) -> &[crate::model::world::Encounter] {
        &[]
    }
    /// Overlaps of craft `i` with other hulls begun since the start.
    fn overlap_count(&self, _i: usize) -> u64 {
        0
    }
    /// Index into `encounters()` of craft `i`'s most critical pair (smallest clearance at
    /// the closest point of approach).
    fn nearest(&self, _i: usize) -> Option<usize> {
        None
    }
}

/// A world of the one craft a `SimHost` simulates.
pub struct SingleHost(pub Box<dyn SimHost>);

impl WorldHost for SingleHost {
    fn step_s(&self) -> f64 {
        self.0.step_s()
    }
    fn craft_count(&self) -> usize {
        1
    }
    fn step(&mut self, held: &[HeldCommands], faults: &mut [Option<SimError>]) {
        let h = &held[0];
        faults[0] = self
            .0
            .step(&h.commands, &h.speed_set, &h.angle_set, &h.fin_set)
            .err();
    }
    fn reset(&mut self) -> Result<(), String> {
        self.0.reset()
    }
    fn reset_craft(&mut self, _i: usize, eta: Option<crate::model::Vector6>) -> Result<(), String> {
        match eta {
            None => self.0.reset(),
            Some(_) => {
                Err("placing the craft at a pose needs a fleet scenario (`vessels:`)".into())
            }
        }
    }
    fn parameters(&self) -> Vec<(String, ParameterValue)> {
        self.0.parameters()
    }
    fn set_parameters(&mut self, list: &[(String, ParameterValue)]) -> Result<(), String> {
        self.0.set_parameters(list)
    }
    fn set_parameter(&mut self, name: &str, value: &ParameterValue) -> Result<(), String> {
        self.0.set_parameter(name, value)
    }
    fn parameters_generation(&self) -> u64 {
        self.0.parameters_generation()
    }
    fn state(&self, _i: usize) -> &State {
        self.0.state()
    }
    fn output(&self, _i: usize) -> &StepOutput {
        self.0.output()
    }
    fn thrusters(&self, _i: usize) -> Vec<ThrusterInfo> {
        self.0.thrusters()
    }
    fn fins(&self, _i: usize) -> Vec<FinInfo> {
        self.0.fins()
    }
    fn command_limits(&self, _i: usize) -> super::commands::CommandLimits {
        self.0.command_limits()
    }
    fn sensors(&self, _i: usize) -> Option<(&crate::model::sensors::SensorSuite, &[String], u32)> {
        self.0.sensors()
    }
    fn vessel_config(&self, _i: usize) -> Option<&crate::config::vessel::VesselConfig> {
        self.0.vessel_config()
    }
    fn wave_surface(&self, _i: usize) -> Option<WaveSurface<'_>> {
        self.0.wave_surface()
    }
    fn sample_position_ned_m(&self, _i: usize) -> [f64; 2] {
        self.0.sample_position_ned_m()
    }
}
