//! `SimHost` over the library's `Scenario` and `Simulator`: stepping with the scenario's
//! commands and timeline underneath the ROS commands, reset, thruster list, and the
//! environment as ROS parameters.
//!
//! Parameters are the environment's fields by dotted name (`environment.wind.speed_mps`,
//! `config::environment::EnvironmentConfig::{parameters, set_parameter}`). A change is
//! validated like the file, rebuilt (`Scenario::build_environment`) and swapped into the
//! simulator; a rejected value leaves everything as it was.

use ros2_client::ParameterValue;

use super::commands::CommandLimits;
use super::host::{FinInfo, SimHost, ThrusterInfo, WaveSurface};
use crate::config::environment::{EnvironmentConfig, ParameterValue as EnvParam};
use crate::config::scenario::Scenario;
use crate::io::timeline::Timeline;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Commands, SimError, Simulator, State, StepOutput};
use crate::model::thrusters::Orientation;
use crate::model::Vector3;

pub struct ScenarioHost {
    scenario: Scenario,
    sim: Simulator,
    timeline: Timeline,
    /// The scenario's held commands as its timeline changes them.
    scenario_commands: Commands,
    /// What is handed to the simulator (scenario underneath, ROS on top); no allocation per tick.
    effective: Commands,
    /// The environment now in force: the scenario's, changed by ROS parameters and by the
    /// timeline's events, in the order they came.
    environment: EnvironmentConfig,
    /// Every parameter ROS has set (start-up `-p` and `ros2 param set`), last value of each
    /// (`None`: removed): a reset keeps them (it restarts the run, not the configuration).
    overrides: Vec<(String, Option<EnvParam>)>,
    /// Bumped whenever `environment` changes other than by `set_parameter`.
    generation: u64,
    /// Simulation time of the last reset: the timeline runs from there.
    timeline_origin_s: f64,
    substeps: u32,
    /// The vessel's sensors, sampled after every physics step.
    sensors: SensorSuite,
    /// Time and NED north, east of the last environment sample (a step's start).
    sample_at: [f64; 3],
}

impl ScenarioHost {
    pub fn new(scenario: Scenario) -> Result<Self, crate::config::ConfigError> {
        let sim = scenario.build_simulator()?;
        let timeline = Timeline::new(&scenario);
        let scenario_commands = scenario.initial_commands();
        let environment = scenario.environment.clone();
        let mut sensors = scenario.build_sensor_suite();
        sensors.sample_state(sim.state(), &Default::default());
        let s = sim.state();
        // Before the first step: where the craft starts.
        let sample_at = [s.time_s, s.eta[0], s.eta[1]];
        Ok(Self {
            sensors,
            effective: scenario_commands.clone(),
            substeps: scenario.substeps().max(1),
            scenario,
            sim,
            timeline,
            scenario_commands,
            environment,
            overrides: Vec::new(),
            generation: 0,
            timeline_origin_s: 0.0,
            sample_at,
        })
    }

    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
}

impl SimHost for ScenarioHost {
    fn step_s(&self) -> f64 {
        self.sim.step_s() * self.substeps as f64
    }

    fn step(
        &mut self,
        commands: &Commands,
        speed_set: &[bool],
        angle_set: &[bool],
        fin_set: &[bool],
    ) -> Result<(), SimError> {
        for k in 0..self.substeps {
            let t = self.sim.time_s() - self.timeline_origin_s;
            match self.timeline.apply(
                t,
                &mut self.scenario_commands,
                &mut self.sim,
                &mut self.environment,
                &self.scenario,
            ) {
                Ok(a) if a.environment_changed => self.generation += 1,
                Ok(_) => {}
                Err(e) => log::error!("timeline: {e}"),
            }
            let (sc, eff) = (&self.scenario_commands, &mut self.effective);
            eff.tau_body = sc.tau_body + commands.tau_body;
            blend(
                &mut eff.thruster_speed,
                &commands.thruster_speed,
                &sc.thruster_speed,
                speed_set,
            );
            blend(
                &mut eff.thruster_angle_rad,
                &commands.thruster_angle_rad,
                &sc.thruster_angle_rad,
                angle_set,
            );
            blend(
                &mut eff.fin_angle_rad,
                &commands.fin_angle_rad,
                &sc.fin_angle_rad,
                fin_set,
            );
            let s = self.sim.state();
            self.sample_at = [s.time_s, s.eta[0], s.eta[1]];
            if let Err(e) = self.sim.step(&self.effective) {
                // The rest of the tick passes with the craft held at its last finite pose.
                self.sim.hold_at_rest();
                for _ in (k + 1)..self.substeps {
                    self.sim.hold_at_rest();
                }
                // The sensors keep their schedule (and see the held craft).
                for _ in k..self.substeps {
                    self.sensors
                        .sample_state(self.sim.state(), &self.sim.last_output().environment);
                }
                return Err(e);
            }
            self.sensors
                .sample_state(self.sim.state(), &self.sim.last_output().environment);
        }
        Ok(())
    }

    fn state(&self) -> &State {
        self.sim.state()
    }

    fn output(&self) -> &StepOutput {
        self.sim.last_output()
    }

    fn reset(&mut self) -> Result<(), String> {
        // The scenario starts over from its initial state, its commands and its timeline;
        // the clock keeps running (reset_state keeps the time).
        self.sim.reset_state();
        for i in 0..self.sim.thrusters().len() {
            self.sim.set_thruster_failed(i, false);
        }
        // The scenario's environment with the ROS parameters set so far, its random
        // processes started afresh from the seed, as at start-up.
        // All at once, as a list set atomically is valid only whole; one by one (each
        // kept if valid) only if the whole is refused.
        let mut cfg = self.scenario.environment.clone();
        let all: Vec<(&str, Option<EnvParam>)> = self
            .overrides
            .iter()
            .map(|(n, v)| (n.as_str(), v.clone()))
            .collect();
        if cfg.set_parameters(&all).is_err() {
            for change in all {
                let mut next = cfg.clone();
                match next.set_parameters(std::slice::from_ref(&change)) {
                    Ok(()) => cfg = next,
                    Err(e) => log::warn!("reset: parameter {} not kept: {e}", change.0),
                }
            }
        }
        let env = match self.scenario.build_environment(&cfg) {
            Ok(env) => env,
            Err(e) => {
                log::warn!("reset: the parameters set give no valid environment ({e}); the scenario's instead");
                cfg = self.scenario.environment.clone();
                self.scenario
                    .build_environment(&cfg)
                    .map_err(|e| e.to_string())?
            }
        };
        self.sim.replace_environment(env);
        self.environment = cfg;
        self.generation += 1;
        self.timeline.restart();
        self.sensors.restart();
        self.sensors
            .sample_state(self.sim.state(), &Default::default());
        self.scenario_commands = self.scenario.initial_commands();
        self.timeline_origin_s = self.sim.time_s();
        Ok(())
    }

    fn thrusters(&self) -> Vec<ThrusterInfo> {
        thruster_infos(&self.sim)
    }

    fn command_limits(&self) -> CommandLimits {
        command_limits(&self.sim, self.scenario.vessel.tau_max)
    }

    fn fins(&self) -> Vec<FinInfo> {
        fin_infos(&self.sim)
    }

    fn parameters(&self) -> Vec<(String, ParameterValue)> {
        self.environment
            .parameters()
            .into_iter()
            .map(|(k, v)| (k, to_ros(v)))
            .collect()
    }

    fn set_parameters(&mut self, list: &[(String, ParameterValue)]) -> Result<(), String> {
        let changes = environment_changes(list)?;
        // Validated as a whole, exactly as the file's `environment:` section is.
        let mut cfg = self.environment.clone();
        cfg.set_parameters(&changes)?;
        let env = self
            .scenario
            .rebuild_environment(&self.environment, &cfg, self.sim.environment())
            .map_err(|e| format!("{}: {}", e.key_path, e.message))?;
        self.environment = cfg;
        self.sim.replace_environment(env);
        for (name, v) in changes {
            self.overrides.retain(|(n, _)| n != name);
            self.overrides.push((name.to_string(), v));
        }
        Ok(())
    }

    fn parameters_generation(&self) -> u64 {
        self.generation
    }

    fn vessel_config(&self) -> Option<&crate::config::vessel::VesselConfig> {
        Some(&self.scenario.vessel.config)
    }

    fn sample_position_ned_m(&self) -> [f64; 2] {
        [self.sample_at[1], self.sample_at[2]]
    }

    fn wave_surface(&self) -> Option<WaveSurface<'_>> {
        let env = self.sim.environment();
        let [time_s, north_m, east_m] = self.sample_at;
        env.waves().map(|w| WaveSurface {
            field: &w.field,
            ramp: env.ramp_factor(time_s),
            time_s,
            north_m,
            east_m,
        })
    }

    fn sensors(&self) -> Option<(&SensorSuite, &[String], u32)> {
        (!self.sensors.is_empty()).then_some((
            &self.sensors,
            &self.scenario.sensors.topics[..],
            self.substeps,
        ))
    }
}

/// What the node needs to know of a simulator's thrusters.
pub fn thruster_infos(sim: &Simulator) -> Vec<ThrusterInfo> {
    sim.thrusters()
        .iter()
        .map(|t| ThrusterInfo {
            name: t.name.clone(),
            azimuth: matches!(t.orientation, Orientation::Azimuth { .. }),
            position_frd_m: t.position_m,
            direction_frd: match &t.orientation {
                Orientation::Fixed { direction } => *direction,
                Orientation::Azimuth { .. } => Vector3::new(1.0, 0.0, 0.0),
            },
            max_thrust_n: t
                .curve
                .thrust_n(t.speed_max)
                .abs()
                .max(t.curve.thrust_n(t.speed_min).abs()),
        })
        .collect()
}

/// What ROS commands to `sim` are saturated to.
pub fn command_limits(sim: &Simulator, tau_max: crate::model::Vector6) -> CommandLimits {
    CommandLimits {
        tau_max,
        speed_range: sim
            .thrusters()
            .iter()
            .map(|t| (t.speed_min, t.speed_max))
            .collect(),
        fin_max_rad: sim.fins().iter().map(|f| f.max_angle_rad).collect(),
        thruster_names: sim.thrusters().iter().map(|t| t.name.clone()).collect(),
        fin_names: sim.fins().iter().map(|f| f.name.clone()).collect(),
    }
}

/// What the node needs to know of a simulator's fins.
pub fn fin_infos(sim: &Simulator) -> Vec<FinInfo> {
    sim.fins()
        .iter()
        .map(|f| FinInfo {
            name: f.name.clone(),
            max_angle_rad: f.max_angle_rad,
            position_frd_m: f.position_m,
            turn_axis_frd: Vector3::x().cross(&f.lift_direction).normalize(),
        })
        .collect()
}

/// Each actuator's ROS command where ROS has commanded it (`ros_set`), else the scenario's.
pub(super) fn blend(out: &mut [f64], ros: &[f64], scenario: &[f64], ros_set: &[bool]) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = if ros_set[i] { ros[i] } else { scenario[i] };
    }
}

pub(super) fn to_ros(v: EnvParam) -> ParameterValue {
    match v {
        EnvParam::Float(x) => ParameterValue::Double(x),
        EnvParam::Integer(i) => ParameterValue::Integer(i),
        EnvParam::Bool(b) => ParameterValue::Boolean(b),
        EnvParam::String(s) => ParameterValue::String(s),
    }
}

pub(super) fn from_ros(v: &ParameterValue) -> Option<EnvParam> {
    Some(match v {
        ParameterValue::Double(x) => EnvParam::Float(*x),
        ParameterValue::Integer(i) => EnvParam::Integer(*i),
        ParameterValue::Boolean(b) => EnvParam::Bool(*b),
        ParameterValue::String(s) => EnvParam::String(s.clone()),
        _ => return None,
    })
}

/// The `environment.*` changes of a parameter request, as the config's values; NOT_SET
/// removes an optional key (e.g. gamma, switching jonswap to ittc).
pub(crate) fn environment_changes(
    list: &[(String, ParameterValue)],
) -> Result<Vec<(&str, Option<EnvParam>)>, String> {
    let mut changes = Vec::with_capacity(list.len());
    for (name, value) in list {
        if !name.starts_with("environment.") {
            return Err(format!(
                "unknown parameter '{name}': this node's parameters are use_sim_time and environment.* (see `ros2 param list`)"
            ));
        }
        let v = match value {
            ParameterValue::NotSet => None,
            v => Some(
                from_ros(v)
                    .ok_or_else(|| format!("{name}: expected a bool, integer, double or string"))?,
            ),
        };
        changes.push((name.as_str(), v));
    }
    Ok(changes)
}
