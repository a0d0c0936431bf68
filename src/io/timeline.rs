//! The scenario timeline (timed events), shared by batch
//! and node.
//!
//! At each tick, before stepping, `Timeline::apply(time_s, ...)` applies every event with
//! `at_s <= time_s` not yet applied, in time order:
//! - thruster speed / azimuth commands, fin deflections and the held tau replace the values
//!   in `Commands`;
//! - a wrench is added to `Commands::tau_body` when it starts and subtracted when its
//!   duration is over (so it composes with whatever tau the caller holds);
//! - thruster failures and restorations go to the simulator;
//! - wind / waves / current sections replace those of the environment in force (the
//!   caller's config, which ROS parameters may have changed too) and the environment is
//!   rebuilt from it (`Scenario::rebuild_environment`, no file is re-read).

use crate::config::environment::EnvironmentConfig;
use crate::config::scenario::{Scenario, TimelineEvent};
use crate::config::ConfigError;
use crate::model::simulator::{Commands, Simulator};
use crate::model::Vector6;

/// Events are due when `at_s <= time_s + EPS_S` (steps accumulate rounding).
const EPS_S: f64 = 1e-9;

/// What one `Timeline::apply` did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Applied {
    pub events: usize,
    /// An event replaced environment sections (the config in force changed).
    pub environment_changed: bool,
}

/// The scenario's events and the wrenches in force.
#[derive(Clone, Debug)]
pub struct Timeline {
    events: Vec<TimelineEvent>,
    next: usize,
    /// Active wrenches: (end time, tau). Capacity = number of wrench events: no allocation.
    active: Vec<(f64, Vector6)>,
}

impl Timeline {
    pub fn new(scenario: &Scenario) -> Self {
        let events = scenario.timeline.clone();
        let n = events.iter().filter(|e| e.wrench.is_some()).count();
        Self {
            events,
            next: 0,
            active: Vec::with_capacity(n),
        }
    }

    /// The time of the next event not yet applied.
    pub fn next_event_s(&self) -> Option<f64> {
        self.events.get(self.next).map(|e| e.at_s)
    }

    /// Events not yet applied.
    pub fn pending(&self) -> usize {
        self.events.len() - self.next
    }

    /// Start over (e.g. after a reset): all events pending, no wrench in force.
    pub fn restart(&mut self) {
        self.next = 0;
        self.active.clear();
    }

    /// Apply what is due at `time_s`. `environment` is the config in force; an event's
    /// sections replace its own, and the simulator's environment is rebuilt from it.
    pub fn apply(
        &mut self,
        time_s: f64,
        commands: &mut Commands,
        sim: &mut Simulator,
        environment: &mut EnvironmentConfig,
        scenario: &Scenario,
    ) -> Result<Applied, ConfigError> {
        // Wrenches that are over.
        let mut i = 0;
        while i < self.active.len() {
            if self.active[i].0 <= time_s + EPS_S {
                commands.tau_body -= self.active[i].1;
                self.active.swap_remove(i);
            } else {
                i += 1;
            }
        }
        let n_thrusters = sim.thrusters().len();
        if commands.thruster_speed.len() < n_thrusters {
            commands.thruster_speed.resize(n_thrusters, 0.0);
        }
        if commands.thruster_angle_rad.len() < n_thrusters {
            commands.thruster_angle_rad.resize(n_thrusters, 0.0);
        }
        if commands.fin_angle_rad.len() < sim.fins().len() {
            commands.fin_angle_rad.resize(sim.fins().len(), 0.0);
        }
        let mut applied = Applied::default();
        while let Some(ev) = self.events.get(self.next) {
            if ev.at_s > time_s + EPS_S {
                break;
            }
            for &(j, v) in &ev.thruster_speed {
                commands.thruster_speed[j] = v;
            }
            for &(j, v) in &ev.thruster_angle_rad {
                commands.thruster_angle_rad[j] = v;
            }
            for &(j, v) in &ev.fin_angle_rad {
                commands.fin_angle_rad[j] = v;
            }
            if let Some(tau) = ev.tau_body {
                // The held tau is replaced; wrenches in force stay on top of it.
                let wrenches: Vector6 = self.active.iter().map(|a| a.1).sum();
                commands.tau_body = tau + wrenches;
            }
            if let Some((tau, duration)) = ev.wrench {
                commands.tau_body += tau;
                self.active.push((ev.at_s + duration, tau));
            }
            for &j in &ev.fail_thrusters {
                sim.set_thruster_failed(j, true);
            }
            for &j in &ev.restore_thrusters {
                sim.set_thruster_failed(j, false);
            }
            if let Some(change) = &ev.environment {
                let cfg = change.applied_to(environment);
                let env = match scenario.rebuild_environment(environment, &cfg, sim.environment()) {
                    Ok(env) => env,
                    Err(e) => {
                        // Refused once (the event is over), not again at every step.
                        self.next += 1;
                        return Err(ConfigError::new(
                            &e.file,
                            e.line,
                            &ev.key_path,
                            format!("at t = {} s: {}", ev.at_s, e.message),
                        ));
                    }
                };
                sim.replace_environment(env);
                *environment = cfg;
                applied.environment_changed = true;
            }
            self.next += 1;
            applied.events += 1;
        }
        Ok(applied)
    }
}
