//! State plus one fixed step: environment sample -> loads -> right-hand side -> integrator.
//!
//! OWNER: dynamics core (issue 2). The public API below is the contract the ROS node
//! and the batch runner code against; keep the names, fill in the bodies.

use super::environment::{Environment, EnvironmentSample};
use super::{Vector3, Vector6};

/// The full simulated state at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Simulation time, s.
    pub time_s: f64,
    /// eta = [N, E, D (m), phi, theta, psi (rad)], NED, zyx Euler angles.
    pub eta: Vector6,
    /// nu = [u, v, w (m/s), p, q, r (rad/s)], BODY (FRD) about CO.
    pub nu: Vector6,
    /// d(nu)/dt from the last step, BODY, m/s^2 and rad/s^2.
    pub nu_dot: Vector6,
    /// Attitude as a unit quaternion body->NED [w, x, y, z]; kept in step with eta's angles.
    pub attitude_wxyz: [f64; 4],
    /// Per-thruster actuator state, in the vessel file's order.
    pub thrusters: Vec<ThrusterState>,
}

/// One thruster's actuator state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ThrusterState {
    /// Shaft speed, rad/s (or the thruster's own command unit, as its file says).
    pub speed: f64,
    /// Azimuth angle, rad (0 for fixed thrusters).
    pub angle_rad: f64,
    /// Delivered thrust, N.
    pub thrust_n: f64,
}

/// Commands that apply over one step; the newest received before the tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Commands {
    /// Direct generalized force tau in BODY at CO: [X, Y, Z (N), K, M, N (N m)].
    pub tau_body: Vector6,
    /// Shaft-speed command per thruster (vessel file order), rad/s.
    pub thruster_speed: Vec<f64>,
    /// Azimuth-angle command per thruster (vessel file order), rad; ignored for fixed ones.
    pub thruster_angle_rad: Vec<f64>,
}

/// The loads that produced a step, all in BODY at CO, [N, N, N, N m, N m, N m].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loads {
    pub wind: Vector6,
    /// First-order wave excitation.
    pub waves: Vector6,
    /// Second-order (mean + slowly varying) wave drift.
    pub drift: Vector6,
    /// The current's share of the hydrodynamic load: hydro(nu_r) - hydro(nu).
    pub current: Vector6,
    /// What the thrusters and the direct tau command delivered.
    pub thrust: Vector6,
    /// wind + waves + drift + current.
    pub environment: Vector6,
}

/// What one step returns besides the new state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepOutput {
    pub loads: Loads,
    /// The environment as sampled for this step (current and wind velocity NED, elevation).
    pub environment: EnvironmentSample,
}

/// A fault: the simulator refuses to carry a non-finite state forward.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    NonFinite { time_s: f64, what: String },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::NonFinite { time_s, what } => {
                write!(f, "non-finite state at t = {time_s} s: {what}")
            }
        }
    }
}

impl std::error::Error for SimError {}

/// Placeholder so dependent code compiles; the dynamics core replaces this.
pub struct Simulator {
    state: State,
    environment: Environment,
    step_s: f64,
    output: StepOutput,
}

impl Simulator {
    /// Step size, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn time_s(&self) -> f64 {
        self.state.time_s
    }
    pub fn environment_mut(&mut self) -> &mut Environment {
        &mut self.environment
    }
    pub fn last_output(&self) -> &StepOutput {
        &self.output
    }
    /// Advance one fixed step of `step_s()` with `commands` held over it.
    pub fn step(&mut self, _commands: &Commands) -> Result<&StepOutput, SimError> {
        let _ = Vector3::zeros();
        todo!("dynamics core")
    }
}
