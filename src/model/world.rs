//! A fleet in one sea: the shared `Environment`, one clock, and N craft stepped together.
//!
//! Each step the environment is advanced once (`Environment::advance`: Gauss-Markov
//! current and wind direction, gusts, ramp), then evaluated once per craft at that
//! craft's own position and velocity on its own hull (`Environment::evaluate` with the
//! craft's `HullLoads`: wind coefficients, zero-speed current load, RAOs), and the craft's
//! `Simulator` takes its step with that sample (`Simulator::step_in_sea`). The cost is
//! linear in the number of craft; two craft at the same place see the same elevation,
//! wind and current to the last bit; a World of one craft steps exactly as that craft's
//! `Simulator::step` would. After each step the World measures every pair of hulls (each
//! a sphere of `bounding_radius_m` about its CO): distance, closest point of approach
//! (CPA) if both kept their velocity over ground, and overlap (counted at its onset). No
//! contact forces and no hull-hull hydrodynamic interaction are modelled.
//!
//! How a loop drives it (the node, the batch):
//! ```text
//! let mut world = World::new(environment, step_s);          // the shared sea
//! let i = world.add_vessel("alpha", simulator, hull, 1.3)?;  // per craft, at start-up
//! loop {
//!     world.commands_mut(i).thruster_speed[0] = 80.0;       // or set_commands(i, &c)
//!     // thruster failures: world.simulator_mut(i).set_thruster_failed(k, true)
//!     let faults = world.step();                            // advance + every craft
//!     // per craft: world.vessel(i).state(), .output() (loads, the environment sample),
//!     // .last_fault(); sensors sample state() and output().environment afterwards
//!     // pairs: world.encounters(), world.vessel(i).nearest(), world.overlap_count()
//! }
//! world.reset(environment);        // every craft to its initial state, the sea rebuilt
//! world.reset_vessel(i);           // one craft to its initial state
//! world.place_vessel(i, eta, nu);  // one craft to a given pose (clock kept)
//! world.replace_environment(env);  // a changed sea (parameters, timeline): hulls re-prepared
//! ```
//! From a scenario: `config::fleet::FleetScenario::build_world()` (any scenario file: a
//! single-vessel one is a fleet of one, `FleetScenario::from_single`), the vessels' sensor
//! suites from `member.scenario.build_sensor_suite()` (sampled by the caller after each
//! step), the timeline by `io::fleet_timeline::FleetTimeline::apply` before each step into
//! per-vessel held commands, then `set_commands`; a changed environment configuration is
//! rebuilt by `FleetScenario::rebuild_sea` and handed to `replace_environment`
//! (`io::fleet_batch` is a complete loop).
//!
//! `step` never allocates (a fault's message aside). A craft whose step fails
//! (`SimError`) is held at rest at its last finite pose for that step (as the single-craft
//! node does) and the others go on; `step` then returns how many failed. The simulators
//! inside keep a calm environment of their own that the World never reads: the sea is
//! `World::environment()`.

use super::environment::{Environment, HullLoads};
use super::kinematics::rotation_from_quaternion;
use super::simulator::{Commands, SimError, Simulator, State, StepOutput};
use super::{Vector3, Vector6};

/// One craft of a World.
pub struct WorldVessel {
    name: String,
    sim: Simulator,
    hull: HullLoads,
    commands: Commands,
    bounding_radius_m: f64,
    last_fault: Option<SimError>,
    faults: u64,
    overlaps: u64,
    /// Index into `World::encounters` of the pair with the smallest CPA clearance.
    nearest: Option<usize>,
    nearest_clearance_m: f64,
}

impl WorldVessel {
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
    pub fn state(&self) -> &State {
        self.sim.state()
    }
    /// The loads and the environment sample of the last step.
    pub fn output(&self) -> &StepOutput {
        self.sim.last_output()
    }
    /// The commands held over the next step.
    pub fn commands(&self) -> &Commands {
        &self.commands
    }
    pub fn hull(&self) -> &HullLoads {
        &self.hull
    }
    /// Radius of the sphere about CO that holds the hull, m.
    pub fn bounding_radius_m(&self) -> f64 {
        self.bounding_radius_m
    }
    /// The fault of the last step, if this craft's step failed.
    pub fn last_fault(&self) -> Option<&SimError> {
        self.last_fault.as_ref()
    }
    /// Steps that failed since the start.
    pub fn fault_count(&self) -> u64 {
        self.faults
    }
    /// Overlaps with other hulls begun since the start (each onset counted once).
    pub fn overlap_count(&self) -> u64 {
        self.overlaps
    }
    /// Index into `World::encounters()` of this craft's most critical pair (smallest
    /// clearance at the CPA); None alone in the World.
    pub fn nearest(&self) -> Option<usize> {
        self.nearest
    }
}

/// Two hulls at the end of the last step. Positions and velocities over ground in NED.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Encounter {
    /// The two craft, indices into the World (a < b).
    pub a: usize,
    pub b: usize,
    /// Distance between the two COs now, m.
    pub distance_m: f64,
    /// distance_m minus both bounding radii, m (negative: the hulls overlap).
    pub clearance_m: f64,
    /// Time from now to the closest point of approach at the present velocities, s (0 if
    /// they are moving apart or keep their distance).
    pub t_cpa_s: f64,
    /// Distance between the COs at the CPA, m.
    pub d_cpa_m: f64,
    /// d_cpa_m minus both bounding radii, m.
    pub cpa_clearance_m: f64,
    /// The bounding spheres intersect now.
    pub overlapping: bool,
    /// Overlaps of this pair begun since the start.
    pub overlaps: u64,
}

/// How many craft failed a step (each is held at rest for it; see `WorldVessel::last_fault`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepFaults {
    pub vessels: usize,
}

impl std::fmt::Display for StepFaults {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} craft failed the step", self.vessels)
    }
}

/// Closest point of approach of two points moving at constant velocities: (t_cpa, d_cpa),
/// t_cpa >= 0 from now (0 if they are not closing), d_cpa their distance then. With the
/// relative position p = p_b - p_a and velocity v = v_b - v_a, t_cpa = -p.v / |v|^2.
pub fn closest_point_of_approach(
    p_a: &Vector3,
    v_a: &Vector3,
    p_b: &Vector3,
    v_b: &Vector3,
) -> (f64, f64) {
    let p = p_b - p_a;
    let v = v_b - v_a;
    let vv = v.dot(&v);
    let t = if vv > 0.0 {
        (-p.dot(&v) / vv).max(0.0)
    } else {
        0.0
    };
    (t, (p + v * t).norm())
}

/// Two hulls with the same RAO tables (one vessel file): one prepared copy serves both.
fn shares_tables(a: &HullLoads, b: &HullLoads) -> bool {
    match (a.raos(), b.raos()) {
        (Some(x), Some(y)) => std::sync::Arc::ptr_eq(x, y),
        _ => false,
    }
}

/// The shared environment, the clock and the craft.
pub struct World {
    environment: Environment,
    vessels: Vec<WorldVessel>,
    step_s: f64,
    /// time_s = epoch_s + steps * step_s, as each Simulator counts it.
    epoch_s: f64,
    steps: u64,
    /// Every pair (a, b), a < b, in the order (0,1), (0,2), .., (1,2), ..
    encounters: Vec<Encounter>,
    /// Position and velocity over ground per craft (scratch, sized with the fleet).
    kinematics: Vec<(Vector3, Vector3)>,
    /// Per pair: overlapping at the end of the last step (onsets are counted from step
    /// to step, whatever placements happen in between).
    overlapping_after_step: Vec<bool>,
    overlaps: u64,
}

impl World {
    /// An empty World in `environment`, stepping `step_s` seconds, its clock at 0.
    pub fn new(environment: Environment, step_s: f64) -> World {
        assert!(
            step_s > 0.0 && step_s.is_finite(),
            "step_s must be > 0, got {step_s}"
        );
        World {
            environment,
            vessels: Vec::new(),
            step_s,
            epoch_s: 0.0,
            steps: 0,
            encounters: Vec::new(),
            kinematics: Vec::new(),
            overlapping_after_step: Vec::new(),
            overlaps: 0,
        }
    }

    /// Add a craft: its simulator (its step must be the World's; its clock is set to the
    /// World's), its hull's load models (prepared here for the World's sea) and the radius
    /// of the sphere about CO that holds its hull. Names must be unique. Returns its index.
    pub fn add_vessel(
        &mut self,
        name: &str,
        mut simulator: Simulator,
        mut hull: HullLoads,
        bounding_radius_m: f64,
    ) -> Result<usize, String> {
        if self.index_of(name).is_some() {
            return Err(format!("a vessel named `{name}` is already in the world"));
        }
        if simulator.step_s() != self.step_s {
            return Err(format!(
                "vessel `{name}` steps {} s, the world {} s",
                simulator.step_s(),
                self.step_s
            ));
        }
        if !(bounding_radius_m.is_finite() && bounding_radius_m >= 0.0) {
            return Err(format!(
                "vessel `{name}`: expected a bounding radius >= 0 m, got {bounding_radius_m}"
            ));
        }
        if self.vessels.is_empty() {
            // The first craft's clock is the World's.
            self.epoch_s = simulator.time_s();
            self.steps = 0;
        } else {
            let mut s = simulator.state().clone();
            s.time_s = self.time_s();
            simulator.set_state(s);
        }
        let like = self
            .vessels
            .iter()
            .map(|v| &v.hull)
            .find(|h| shares_tables(h, &hull));
        hull.prepare_like(&self.environment, like);
        let n = simulator.thrusters().len();
        let commands = Commands {
            tau_body: Vector6::zeros(),
            thruster_speed: vec![0.0; n],
            thruster_angle_rad: vec![0.0; n],
            fin_angle_rad: vec![0.0; simulator.fins().len()],
        };
        self.vessels.push(WorldVessel {
            name: name.to_string(),
            sim: simulator,
            hull,
            commands,
            bounding_radius_m,
            last_fault: None,
            faults: 0,
            overlaps: 0,
            nearest: None,
            nearest_clearance_m: f64::INFINITY,
        });
        let n = self.vessels.len();
        self.kinematics
            .resize(n, (Vector3::zeros(), Vector3::zeros()));
        // Re-lay the pairs in (a, b) order, keeping each pair's count.
        let old = std::mem::take(&mut self.encounters);
        let old_after_step = std::mem::take(&mut self.overlapping_after_step);
        for a in 0..n {
            for b in (a + 1)..n {
                let kept = old.iter().position(|e| e.a == a && e.b == b);
                self.encounters.push(kept.map_or(
                    Encounter {
                        a,
                        b,
                        ..Encounter::default()
                    },
                    |k| old[k],
                ));
                self.overlapping_after_step
                    .push(kept.is_some_and(|k| old_after_step[k]));
            }
        }
        self.update_encounters(false);
        Ok(n - 1)
    }

    pub fn len(&self) -> usize {
        self.vessels.len()
    }
    pub fn is_empty(&self) -> bool {
        self.vessels.is_empty()
    }
    pub fn vessels(&self) -> &[WorldVessel] {
        &self.vessels
    }
    /// Panics if `i` is out of range (as slice indexing).
    pub fn vessel(&self, i: usize) -> &WorldVessel {
        &self.vessels[i]
    }
    /// The index of the craft called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.vessels.iter().position(|v| v.name == name)
    }
    /// The simulator of craft `i`, to fail or restore thrusters, read its thrusters, fins
    /// and vessel, or change its integrator. Its clock and state are the World's business:
    /// use `place_vessel` / `reset_vessel` rather than `set_state` here.
    pub fn simulator_mut(&mut self, i: usize) -> &mut Simulator {
        &mut self.vessels[i].sim
    }
    /// The commands craft `i` holds over the next steps (sized to its thrusters and fins).
    pub fn commands_mut(&mut self, i: usize) -> &mut Commands {
        &mut self.vessels[i].commands
    }
    /// Replace craft `i`'s commands (no allocation once the vectors have their sizes).
    pub fn set_commands(&mut self, i: usize, commands: &Commands) {
        // Field by field: a derived Clone's clone_from would allocate anew.
        let c = &mut self.vessels[i].commands;
        c.tau_body = commands.tau_body;
        c.thruster_speed.clone_from(&commands.thruster_speed);
        c.thruster_angle_rad
            .clone_from(&commands.thruster_angle_rad);
        c.fin_angle_rad.clone_from(&commands.fin_angle_rad);
    }

    pub fn environment(&self) -> &Environment {
        &self.environment
    }
    /// A changed sea (a parameter, a timeline event): every hull is prepared for it again
    /// (this allocates; it is not a per-step call).
    pub fn replace_environment(&mut self, environment: Environment) {
        self.environment = environment;
        for i in 0..self.vessels.len() {
            let (done, rest) = self.vessels.split_at_mut(i);
            let hull = &mut rest[0].hull;
            let like = done
                .iter()
                .map(|v| &v.hull)
                .find(|h| shares_tables(h, hull));
            hull.prepare_like(&self.environment, like);
        }
    }

    /// Step size, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
    /// The World's clock, s.
    pub fn time_s(&self) -> f64 {
        self.epoch_s + self.steps as f64 * self.step_s
    }
    /// Set the clock of the World and every craft (e.g. to follow a ROS clock).
    pub fn set_time_s(&mut self, time_s: f64) {
        self.epoch_s = time_s;
        self.steps = 0;
        for v in &mut self.vessels {
            v.sim.set_time_s(time_s);
        }
    }

    /// One step of every craft with the commands it holds: the sea advanced once, then
    /// evaluated and stepped craft by craft, then the pairs measured.
    pub fn step(&mut self) -> Result<(), StepFaults> {
        let time_s = self.time_s();
        self.environment.advance(time_s);
        let mut failed = 0;
        for v in &mut self.vessels {
            let s = v.sim.state();
            let sample = self.environment.evaluate(&s.eta, &s.nu, &mut v.hull);
            let relative_current = v.hull.current_via_relative_velocity();
            match v.sim.step_in_sea(&v.commands, sample, relative_current) {
                Ok(_) => v.last_fault = None,
                Err(e) => {
                    v.sim.hold_at_rest();
                    v.last_fault = Some(e);
                    v.faults += 1;
                    failed += 1;
                }
            }
        }
        self.steps += 1;
        self.update_encounters(true);
        if failed > 0 {
            Err(StepFaults { vessels: failed })
        } else {
            Ok(())
        }
    }

    /// Every craft back to its initial state with its thrusters restored, in `environment`
    /// (the sea rebuilt: its processes start afresh); the clock keeps running.
    pub fn reset(&mut self, environment: Environment) {
        for i in 0..self.vessels.len() {
            self.restore(i);
        }
        self.replace_environment(environment);
        self.update_encounters(false);
    }

    /// Craft `i` back to its initial state, thrusters restored; the clock keeps running.
    pub fn reset_vessel(&mut self, i: usize) {
        self.restore(i);
        self.update_encounters(false);
    }

    /// Craft `i` at `eta` moving with `nu` (actuators at rest), thrusters restored; the
    /// clock keeps running.
    pub fn place_vessel(&mut self, i: usize, eta: Vector6, nu: Vector6) {
        self.restore(i);
        self.vessels[i].sim.place(eta, nu);
        self.update_encounters(false);
    }

    fn restore(&mut self, i: usize) {
        let v = &mut self.vessels[i];
        v.sim.reset_state();
        for k in 0..v.sim.thrusters().len() {
            v.sim.set_thruster_failed(k, false);
        }
        v.last_fault = None;
    }

    /// Every pair of hulls after the last step (or change), (0,1), (0,2), .., (1,2), ..
    pub fn encounters(&self) -> &[Encounter] {
        &self.encounters
    }
    /// The pair (a, b), in either order.
    pub fn encounter(&self, a: usize, b: usize) -> Option<&Encounter> {
        let (a, b) = (a.min(b), a.max(b));
        let n = self.vessels.len();
        if a == b || b >= n {
            return None;
        }
        // Pairs before row a: a (n - 1) - a (a - 1) / 2.
        let k = a * (n - 1) - a * (a.saturating_sub(1)) / 2 + (b - a - 1);
        self.encounters.get(k)
    }
    /// Overlaps of any two hulls begun since the start.
    pub fn overlap_count(&self) -> u64 {
        self.overlaps
    }

    /// Measure every pair; `count` overlap onsets (after a step: a pair overlapping at its
    /// end that did not at the previous step's end; a reset or a placement only updates
    /// the picture).
    fn update_encounters(&mut self, count: bool) {
        for (k, v) in self.kinematics.iter_mut().zip(&self.vessels) {
            let s = v.sim.state();
            let rot = rotation_from_quaternion(&s.attitude_wxyz);
            k.0 = Vector3::new(s.eta[0], s.eta[1], s.eta[2]);
            k.1 = rot * Vector3::new(s.nu[0], s.nu[1], s.nu[2]);
        }
        for v in &mut self.vessels {
            v.nearest = None;
        }
        for (k, e) in self.encounters.iter_mut().enumerate() {
            let ((pa, va), (pb, vb)) = (&self.kinematics[e.a], &self.kinematics[e.b]);
            let radii = self.vessels[e.a].bounding_radius_m + self.vessels[e.b].bounding_radius_m;
            let (t, d) = closest_point_of_approach(pa, va, pb, vb);
            e.distance_m = (pb - pa).norm();
            e.clearance_m = e.distance_m - radii;
            e.t_cpa_s = t;
            e.d_cpa_m = d;
            e.cpa_clearance_m = d - radii;
            e.overlapping = e.clearance_m < 0.0;
            if count {
                if e.overlapping && !self.overlapping_after_step[k] {
                    e.overlaps += 1;
                    self.overlaps += 1;
                    self.vessels[e.a].overlaps += 1;
                    self.vessels[e.b].overlaps += 1;
                }
                self.overlapping_after_step[k] = e.overlapping;
            }
            for i in [e.a, e.b] {
                let v = &mut self.vessels[i];
                if v.nearest.is_none() || e.cpa_clearance_m < v.nearest_clearance_m {
                    v.nearest = Some(k);
                    v.nearest_clearance_m = e.cpa_clearance_m;
                }
            }
        }
    }
}
