//! A fleet scenario's timeline (config::fleet), shared by the fleet batch and the node.
//!
//! At each tick, before the World steps, `FleetTimeline::apply(time_s, ...)` applies what is
//! due: the environment's events first (in time order; each replaces its sections of the
//! environment in force and the World's sea is rebuilt, `FleetScenario::rebuild_sea`,
//! the hulls prepared for it again), then each vessel's own events exactly as the single
//! vessel's `Timeline` does (commands into that vessel's held `Commands`, wrenches, thruster
//! failures on its simulator).

use crate::config::environment::EnvironmentConfig;
use crate::config::fleet::{EnvironmentEvent, FleetScenario};
use crate::config::ConfigError;
use crate::io::timeline::{Applied, Timeline};
use crate::model::simulator::Commands;
use crate::model::world::World;

/// Events are due when `at_s <= time_s + EPS_S` (as `Timeline`).
const EPS_S: f64 = 1e-9;

/// The fleet's events: the environment's, and one `Timeline` per vessel.
#[derive(Clone, Debug)]
pub struct FleetTimeline {
    environment: Vec<EnvironmentEvent>,
    next: usize,
    vessels: Vec<Timeline>,
    /// What `Timeline::apply` takes for the environment in force: unused (a vessel's events
    /// carry no environment sections), kept here so that no tick allocates.
    unused: Vec<EnvironmentConfig>,
}

impl FleetTimeline {
    pub fn new(fleet: &FleetScenario) -> Self {
        Self {
            environment: fleet.environment_timeline.clone(),
            next: 0,
            vessels: fleet
                .members
                .iter()
                .map(|m| Timeline::new(&m.scenario))
                .collect(),
            unused: fleet
                .members
                .iter()
                .map(|m| m.scenario.environment.clone())
                .collect(),
        }
    }

    /// Start over (after a reset): every event pending, no wrench in force.
    pub fn restart(&mut self) {
        self.next = 0;
        for t in &mut self.vessels {
            t.restart();
        }
    }

    /// Events not yet applied.
    pub fn pending(&self) -> usize {
        self.environment.len() - self.next
            + self.vessels.iter().map(Timeline::pending).sum::<usize>()
    }

    /// Apply what is due at `time_s`: `commands[i]` are vessel i's held commands (the
    /// World's order), `environment` the configuration in force.
    pub fn apply(
        &mut self,
        time_s: f64,
        commands: &mut [Commands],
        world: &mut World,
        environment: &mut EnvironmentConfig,
        fleet: &FleetScenario,
    ) -> Result<Applied, ConfigError> {
        let mut applied = Applied::default();
        while let Some(ev) = self.environment.get(self.next) {
            if ev.at_s > time_s + EPS_S {
                break;
            }
            self.next += 1;
            let cfg = ev.change.applied_to(environment);
            let sea = fleet
                .rebuild_sea(environment, &cfg, world.environment())
                .map_err(|e| {
                    ConfigError::new(
                        &e.file,
                        e.line,
                        &ev.key_path,
                        format!("at t = {} s: {}", ev.at_s, e.message),
                    )
                })?;
            world.replace_environment(sea);
            *environment = cfg;
            applied.environment_changed = true;
            applied.events += 1;
        }
        for (i, ((timeline, unused), (held, member))) in self
            .vessels
            .iter_mut()
            .zip(&mut self.unused)
            .zip(commands.iter_mut().zip(&fleet.members))
            .enumerate()
        {
            let a = timeline.apply(
                time_s,
                held,
                world.simulator_mut(i),
                unused,
                &member.scenario,
            )?;
            applied.events += a.events;
        }
        Ok(applied)
    }
}
