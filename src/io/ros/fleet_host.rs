//! `WorldHost` over a fleet scenario (`config::fleet`): the library's `World` (one sea,
//! one clock, N craft), the fleet's timeline, each craft's scenario commands underneath
//! its ROS commands and its sensors, and the shared environment as ROS parameters (as
//! `sim_host::ScenarioHost` does for one craft).

use ros2_client::ParameterValue;

use super::commands::CommandLimits;
use super::host::{FinInfo, HeldCommands, ThrusterInfo, WaveSurface, WorldHost};
use super::sim_host::{
    blend, command_limits, environment_changes, fin_infos, thruster_infos, to_ros,
};
use crate::config::environment::{EnvironmentConfig, ParameterValue as EnvParam};
use crate::config::fleet::FleetScenario;
use crate::config::ConfigError;
use crate::io::fleet_timeline::FleetTimeline;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Commands, SimError, State, StepOutput};
use crate::model::world::{Encounter, World};
use crate::model::Vector6;

pub struct FleetHost {
    fleet: FleetScenario,
    world: World,
    timeline: FleetTimeline,
    /// Each craft's held commands as the timeline changes them.
    scenario_commands: Vec<Commands>,
    /// The environment in force: the fleet's, changed by ROS parameters and timeline events.
    environment: EnvironmentConfig,
    /// Every parameter ROS has set, last value of each (`None`: removed); a reset keeps them.
    overrides: Vec<(String, Option<EnvParam>)>,
    /// Bumped whenever `environment` changes other than by `set_parameters`.
    generation: u64,
    /// World time of the last reset: the timeline runs from there.
    timeline_origin_s: f64,
    substeps: u32,
    sensors: Vec<SensorSuite>,
    /// Per craft: time and NED north, east of its last environment sample (a step's start).
    sample_at: Vec<[f64; 3]>,
}

impl FleetHost {
    pub fn new(fleet: FleetScenario) -> Result<Self, ConfigError> {
        let world = fleet.build_world()?;
        let timeline = FleetTimeline::new(&fleet);
        let scenario_commands = fleet
            .members
            .iter()
            .map(|m| m.scenario.initial_commands())
            .collect();
        let mut sensors: Vec<SensorSuite> = fleet
            .members
            .iter()
            .map(|m| m.scenario.build_sensor_suite())
            .collect();
        for (i, s) in sensors.iter_mut().enumerate() {
            s.sample_state(world.vessel(i).state(), &Default::default());
        }
        let sample_at = world
            .vessels()
            .iter()
            .map(|v| {
                let s = v.state();
                [s.time_s, s.eta[0], s.eta[1]]
            })
            .collect();
        Ok(Self {
            environment: fleet.environment.clone(),
            substeps: fleet.substeps().max(1),
            timeline,
            scenario_commands,
            overrides: Vec::new(),
            generation: 0,
            timeline_origin_s: world.time_s(),
            sensors,
            sample_at,
            world,
            fleet,
        })
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn fleet(&self) -> &FleetScenario {
        &self.fleet
    }

    fn sample_sensors(&mut self) {
        for (i, s) in self.sensors.iter_mut().enumerate() {
            let v = self.world.vessel(i);
            s.sample_state(v.state(), &v.output().environment);
        }
    }
}

impl WorldHost for FleetHost {
    fn step_s(&self) -> f64 {
        self.world.step_s() * self.substeps as f64
    }

    fn craft_count(&self) -> usize {
        self.world.len()
    }

    fn step(&mut self, held: &[HeldCommands], faults: &mut [Option<SimError>]) {
        faults.iter_mut().for_each(|f| *f = None);
        for _ in 0..self.substeps {
            let t = self.world.time_s() - self.timeline_origin_s;
            match self.timeline.apply(
                t,
                &mut self.scenario_commands,
                &mut self.world,
                &mut self.environment,
                &self.fleet,
            ) {
                Ok(a) if a.environment_changed => self.generation += 1,
                Ok(_) => {}
                Err(e) => log::error!("timeline: {e}"),
            }
            // Each craft: the scenario's commands underneath, ROS's on top.
            for (i, (h, sc)) in held.iter().zip(&self.scenario_commands).enumerate() {
                let c = self.world.commands_mut(i);
                c.tau_body = sc.tau_body + h.commands.tau_body;
                blend(
                    &mut c.thruster_speed,
                    &h.commands.thruster_speed,
                    &sc.thruster_speed,
                    &h.speed_set,
                );
                blend(
                    &mut c.thruster_angle_rad,
                    &h.commands.thruster_angle_rad,
                    &sc.thruster_angle_rad,
                    &h.angle_set,
                );
                blend(
                    &mut c.fin_angle_rad,
                    &h.commands.fin_angle_rad,
                    &sc.fin_angle_rad,
                    &h.fin_set,
                );
            }
            for (at, v) in self.sample_at.iter_mut().zip(self.world.vessels()) {
                let s = v.state();
                *at = [s.time_s, s.eta[0], s.eta[1]];
            }
            // A craft whose step fails is held at rest for it by the World; the others go on.
            if self.world.step().is_err() {
                for (f, v) in faults.iter_mut().zip(self.world.vessels()) {
                    if f.is_none() {
                        *f = v.last_fault().cloned();
                    }
                }
            }
            self.sample_sensors();
        }
    }

    fn reset(&mut self) -> Result<(), String> {
        // The fleet's environment with the ROS parameters set so far, its random processes
        // started afresh from the seed; all at once, one by one only if the whole is refused.
        let mut cfg = self.fleet.environment.clone();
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
        let sea = match self.fleet.build_sea(&cfg) {
            Ok(sea) => sea,
            Err(e) => {
                log::warn!("reset: the parameters set give no valid environment ({e}); the scenario's instead");
                cfg = self.fleet.environment.clone();
                self.fleet.build_sea(&cfg).map_err(|e| e.to_string())?
            }
        };
        self.world.reset(sea);
        self.environment = cfg;
        self.generation += 1;
        self.timeline.restart();
        for (i, s) in self.sensors.iter_mut().enumerate() {
            s.restart();
            s.sample_state(self.world.vessel(i).state(), &Default::default());
        }
        for (c, m) in self.scenario_commands.iter_mut().zip(&self.fleet.members) {
            *c = m.scenario.initial_commands();
        }
        self.timeline_origin_s = self.world.time_s();
        Ok(())
    }

    fn reset_craft(&mut self, i: usize, eta: Option<Vector6>) -> Result<(), String> {
        if i >= self.world.len() {
            return Err(format!("no vessel {i}"));
        }
        match eta {
            None => self.world.reset_vessel(i),
            Some(eta) => {
                if !eta.iter().all(|x| x.is_finite()) {
                    return Err("the pose must be finite".into());
                }
                self.world.place_vessel(i, eta, Vector6::zeros());
            }
        }
        self.scenario_commands[i] = self.fleet.members[i].scenario.initial_commands();
        self.sensors[i].restart();
        self.sensors[i].sample_state(self.world.vessel(i).state(), &Default::default());
        Ok(())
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
        let mut cfg = self.environment.clone();
        cfg.set_parameters(&changes)?;
        let sea = self
            .fleet
            .rebuild_sea(&self.environment, &cfg, self.world.environment())
            .map_err(|e| format!("{}: {}", e.key_path, e.message))?;
        self.environment = cfg;
        self.world.replace_environment(sea);
        for (name, v) in changes {
            self.overrides.retain(|(n, _)| n != name);
            self.overrides.push((name.to_string(), v));
        }
        Ok(())
    }

    fn parameters_generation(&self) -> u64 {
        self.generation
    }

    fn state(&self, i: usize) -> &State {
        self.world.vessel(i).state()
    }

    fn output(&self, i: usize) -> &StepOutput {
        self.world.vessel(i).output()
    }

    fn thrusters(&self, i: usize) -> Vec<ThrusterInfo> {
        thruster_infos(self.world.vessel(i).simulator())
    }

    fn fins(&self, i: usize) -> Vec<FinInfo> {
        fin_infos(self.world.vessel(i).simulator())
    }

    fn command_limits(&self, i: usize) -> CommandLimits {
        command_limits(
            self.world.vessel(i).simulator(),
            self.fleet.members[i].scenario.vessel.tau_max,
        )
    }

    fn sensors(&self, i: usize) -> Option<(&SensorSuite, &[String], u32)> {
        let s = &self.sensors[i];
        (!s.is_empty()).then_some((
            s,
            &self.fleet.members[i].scenario.sensors.topics[..],
            self.substeps,
        ))
    }

    fn vessel_config(&self, i: usize) -> Option<&crate::config::vessel::VesselConfig> {
        Some(&self.fleet.members[i].scenario.vessel.config)
    }

    fn wave_surface(&self, i: usize) -> Option<WaveSurface<'_>> {
        let env = self.world.environment();
        let [time_s, north_m, east_m] = self.sample_at[i];
        env.waves().map(|w| WaveSurface {
            field: &w.field,
            ramp: env.ramp_factor(time_s),
            time_s,
            north_m,
            east_m,
        })
    }

    fn sample_position_ned_m(&self, i: usize) -> [f64; 2] {
        [self.sample_at[i][1], self.sample_at[i][2]]
    }

    fn encounters(&self) -> &[Encounter] {
        self.world.encounters()
    }

    fn overlap_count(&self, i: usize) -> u64 {
        self.world.vessel(i).overlap_count()
    }

    fn nearest(&self, i: usize) -> Option<usize> {
        self.world.vessel(i).nearest()
    }
}
