//! State plus one fixed step: environment sample -> loads -> right-hand side -> integrator.
//!
//! The public API below is the contract the ROS node
//! and the batch runner code against.
//!
//! One step of `step_s` seconds:
//! 1. the environment is sampled once, at the step's start (time, eta, nu), and its loads
//!    (tau_wind, tau_waves, tau_drift) and NED current are held over the step. Why: a
//!    200-component sea costs a few microseconds per sample, four RK4 stages would cost
//!    four times that against a target of 50,000 steps/s with environment, and the loads
//!    vary on wave periods (seconds), far slower than a 10 ms step; the held value is
//!    an O(h) approximation of a smooth forcing, like a zero-order hold in a controller.
//! 2. the NED current is rotated into BODY with each RK4 stage's own attitude, so a
//!    current constant in NED gives exactly the v_c^b dynamics of Theorem 2 (eq. 29-31);
//! 3. shaft speeds follow their first-order lag and azimuth angles their rate limit in
//!    closed form over the step (the commands are held), evaluated at each stage's time;
//! 4. RK4 (default) integrates [position NED, attitude (Euler angles or quaternion), nu];
//! 5. a non-finite result is refused (`SimError::NonFinite`) and the state kept.

use nalgebra::SVector;

use super::environment::{Environment, EnvironmentSample};
use super::fins::Fin;
use super::integrator::{self, Method, Stage};
use super::kinematics::{
    euler_from_quaternion, quaternion_dot, quaternion_from_euler, rotation_from_quaternion,
    rotation_zyx, EulerTrig,
};
use super::thrusters::{first_order_decay, Thruster};
use super::vessel::{current_in_body, AttitudeRepresentation, Restoring, Vessel};
use super::{Matrix3, Vector3, Vector6};

/// The full simulated state at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Simulation time, s.
    pub time_s: f64,
    /// eta = [N, E, D (m), phi, theta, psi (rad)], NED, zyx Euler angles. For Euler-angle
    /// vessels psi is integrated, not wrapped (it keeps growing in a steady turn); for
    /// quaternion vessels the angles are read from the quaternion (psi in (-pi, pi]).
    pub eta: Vector6,
    /// nu = [u, v, w (m/s), p, q, r (rad/s)], BODY (FRD) about CO.
    pub nu: Vector6,
    /// d(nu)/dt over the last step (the RK4 mean slope, (nu_k+1 - nu_k)/h), BODY,
    /// m/s^2 and rad/s^2.
    pub nu_dot: Vector6,
    /// Attitude as a unit quaternion body->NED [w, x, y, z]; kept in step with eta's angles.
    pub attitude_wxyz: [f64; 4],
    /// Per-thruster actuator state, in the vessel file's order.
    pub thrusters: Vec<ThrusterState>,
    /// Per-fin deflection, rad, in the vessel file's order.
    pub fin_angles_rad: Vec<f64>,
}

impl State {
    /// A state at `time_s` = 0 with pose `eta` and velocity `nu`, actuators at rest
    /// (the simulator sizes the thruster list to its vessel).
    pub fn new(eta: Vector6, nu: Vector6) -> Self {
        Self {
            time_s: 0.0,
            eta,
            nu,
            nu_dot: Vector6::zeros(),
            attitude_wxyz: quaternion_from_euler(eta[3], eta[4], eta[5]),
            thrusters: Vec::new(),
            fin_angles_rad: Vec::new(),
        }
    }

    /// At rest at the origin, level, heading north.
    pub fn at_rest() -> Self {
        Self::new(Vector6::zeros(), Vector6::zeros())
    }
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
/// Missing entries (vectors shorter than the thruster list) mean speed 0 and the azimuth
/// angle held; extra entries are ignored. Speed commands are saturated to the thruster's
/// [speed_min, speed_max]; a non-finite speed command counts as 0 and a non-finite angle
/// command holds the angle. A non-finite `tau_body` makes the step fail (`SimError`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Commands {
    /// Direct generalized force tau in BODY at CO: [X, Y, Z (N), K, M, N (N m)].
    pub tau_body: Vector6,
    /// Shaft-speed command per thruster (vessel file order), rad/s.
    pub thruster_speed: Vec<f64>,
    /// Azimuth-angle command per thruster (vessel file order), rad; ignored for fixed ones.
    pub thruster_angle_rad: Vec<f64>,
    /// Deflection command per fin (vessel file order), rad: saturated to the fin's limit;
    /// a missing entry means 0, a non-finite one holds the deflection.
    pub fin_angle_rad: Vec<f64>,
}

/// The loads that produced a step, all in BODY at CO, [N, N, N, N m, N m, N m], evaluated
/// once at the step's start state (the environment's are held over the step; thrust
/// and current vary inside it with the stages, these are their start values).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loads {
    pub wind: Vector6,
    /// First-order wave excitation.
    pub waves: Vector6,
    /// Second-order (mean + slowly varying) wave drift.
    pub drift: Vector6,
    /// The current's share of the hydrodynamic load: hydro(nu_r) - hydro(nu).
    pub current: Vector6,
    /// What the actuators and the direct tau command delivered: thrusters
    /// (sum_i [d_i; r_i x d_i] f_i), fins (their lift and drag) and tau.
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

/// The integrated vector: [N, E, D, attitude (phi, theta, psi, 0 | w, x, y, z), nu (6)].
type X = SVector<f64, 13>;

/// A first-order lag over one step with its command held: exact at each RK4 stage.
#[derive(Clone, Copy, Debug, Default)]
struct LagStep {
    /// The value at the step's start.
    start: f64,
    /// The (saturated) command it moves toward.
    target: f64,
    /// exp(-t/T) at 0, h/2 and h (all 0 for T = 0: the value jumps to its command).
    decay: [f64; 3],
}

impl LagStep {
    fn new(time_constant_s: f64, h: f64) -> Self {
        let d = |t| first_order_decay(time_constant_s, t);
        Self {
            decay: [d(0.0), d(0.5 * h), d(h)],
            ..Self::default()
        }
    }

    #[inline]
    fn at(&self, stage: Stage) -> f64 {
        let k = match stage {
            Stage::Start => 0,
            Stage::Mid => 1,
            Stage::End => 2,
        };
        self.target + (self.start - self.target) * self.decay[k]
    }
}

/// Per-thruster values held over one step (allocated once, reused).
#[derive(Clone, Copy, Debug, Default)]
struct ThrusterStep {
    /// The shaft speed's lag.
    speed: LagStep,
    angle0: f64,
    angle_command: f64,
}

/// A vessel, its thrusters, fins and environment, the state, and one fixed step.
pub struct Simulator {
    vessel: Vessel,
    thrusters: Vec<Thruster>,
    thruster_steps: Vec<ThrusterStep>,
    fins: Vec<Fin>,
    /// Per-fin deflection lags (allocated once, reused).
    fin_steps: Vec<LagStep>,
    environment: Environment,
    state: State,
    initial: State,
    step_s: f64,
    /// time_s = epoch_s + steps * step_s: exact multiples of the step, no accumulated sum.
    epoch_s: f64,
    steps: u64,
    method: Method,
    output: StepOutput,
    /// The sines and cosines of the last step's end attitude (Euler-angle vessels): the
    /// next step starts there, and reuses them if its angles are the same to the bit.
    end_trig: Option<EulerTrig>,
}

impl Simulator {
    /// A simulator starting from `initial` (its eta angles decide the attitude; its
    /// thruster list is resized to the thrusters given), stepping `step_s` seconds.
    pub fn new(
        vessel: Vessel,
        thrusters: Vec<Thruster>,
        environment: Environment,
        initial: State,
        step_s: f64,
    ) -> Simulator {
        assert!(
            step_s > 0.0 && step_s.is_finite(),
            "step_s must be > 0, got {step_s}"
        );
        let mut initial = initial;
        initial
            .thrusters
            .resize(thrusters.len(), ThrusterState::default());
        initial.attitude_wxyz =
            quaternion_from_euler(initial.eta[3], initial.eta[4], initial.eta[5]);
        let thruster_steps = thrusters
            .iter()
            .map(|th| ThrusterStep {
                speed: LagStep::new(th.time_constant_s, step_s),
                ..ThrusterStep::default()
            })
            .collect();
        for (st, th) in initial.thrusters.iter_mut().zip(&thrusters) {
            st.speed = st.speed.clamp(th.speed_min, th.speed_max);
            st.thrust_n = th.thrust_n(st.speed);
        }
        Simulator {
            vessel,
            thrusters,
            thruster_steps,
            fins: Vec::new(),
            fin_steps: Vec::new(),
            environment,
            epoch_s: initial.time_s,
            steps: 0,
            state: initial.clone(),
            initial,
            step_s,
            method: Method::Rk4,
            output: StepOutput::default(),
            end_trig: None,
        }
    }

    /// The vessel's fins (control surfaces), in its file's order; their deflections start
    /// at the initial state's (zero where it has none), held within their limits.
    pub fn with_fins(mut self, fins: Vec<Fin>) -> Self {
        let h = self.step_s;
        self.fin_steps = fins
            .iter()
            .map(|f| LagStep::new(f.time_constant_s, h))
            .collect();
        for st in [&mut self.initial, &mut self.state] {
            st.fin_angles_rad.resize(fins.len(), 0.0);
            for (a, f) in st.fin_angles_rad.iter_mut().zip(&fins) {
                *a = a.clamp(-f.max_angle_rad, f.max_angle_rad);
            }
        }
        self.fins = fins;
        self
    }
    pub fn fins(&self) -> &[Fin] {
        &self.fins
    }
    /// The index of the fin called `name` (vessel file order).
    pub fn fin_index(&self, name: &str) -> Option<usize> {
        self.fins.iter().position(|f| f.name == name)
    }

    /// Use another integration scheme (RK4 is the default).
    pub fn set_method(&mut self, method: Method) {
        self.method = method;
    }
    pub fn method(&self) -> Method {
        self.method
    }
    /// Step size, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn initial_state(&self) -> &State {
        &self.initial
    }
    pub fn time_s(&self) -> f64 {
        self.state.time_s
    }
    /// Set the clock (e.g. to follow a ROS clock); the state is unchanged.
    pub fn set_time_s(&mut self, time_s: f64) {
        self.state.time_s = time_s;
        self.epoch_s = time_s;
        self.steps = 0;
    }
    /// After a failed step (`SimError`, the state left as it was): let the step's time pass
    /// with the craft held at its last finite pose at rest (nu, nu_dot, shaft speeds and
    /// thrust zero), so that the clock goes on and the next step starts from a state that
    /// is finite and still, whatever velocity led to the fault.
    pub fn hold_at_rest(&mut self) {
        self.steps += 1;
        self.state.time_s = self.epoch_s + self.steps as f64 * self.step_s;
        self.state.nu.fill(0.0);
        self.state.nu_dot.fill(0.0);
        for t in &mut self.state.thrusters {
            t.speed = 0.0;
            t.thrust_n = 0.0;
        }
    }

    /// Back to the initial eta, nu and actuator states; time is kept (clocks stay monotonic).
    pub fn reset_state(&mut self) {
        let t = self.state.time_s;
        self.state = self.initial.clone();
        self.state.time_s = t;
    }
    /// Put the craft at `eta` moving with `nu`, actuators at rest and fins level, keeping
    /// the clock (e.g. to re-place one craft of several sharing a clock).
    pub fn place(&mut self, eta: Vector6, nu: Vector6) {
        let mut state = State::new(eta, nu);
        state.time_s = self.state.time_s;
        state
            .thrusters
            .resize(self.thrusters.len(), ThrusterState::default());
        state.fin_angles_rad.resize(self.fins.len(), 0.0);
        self.state = state;
    }

    /// Replace the whole state (time included); thrusters are resized to the vessel's.
    pub fn set_state(&mut self, state: State) {
        self.epoch_s = state.time_s;
        self.steps = 0;
        self.state = state;
        self.state
            .thrusters
            .resize(self.thrusters.len(), ThrusterState::default());
        self.state.fin_angles_rad.resize(self.fins.len(), 0.0);
        if self.vessel.attitude == AttitudeRepresentation::Euler {
            let e = &self.state.eta;
            self.state.attitude_wxyz = quaternion_from_euler(e[3], e[4], e[5]);
        }
    }
    pub fn vessel(&self) -> &Vessel {
        &self.vessel
    }
    pub fn thrusters(&self) -> &[Thruster] {
        &self.thrusters
    }
    /// The index of the thruster called `name` (vessel file order).
    pub fn thruster_index(&self, name: &str) -> Option<usize> {
        self.thrusters.iter().position(|t| t.name == name)
    }
    /// Mark thruster `index` failed (no thrust, shaft spins down) or restore it.
    /// Returns false if there is no such thruster.
    pub fn set_thruster_failed(&mut self, index: usize, failed: bool) -> bool {
        match self.thrusters.get_mut(index) {
            Some(t) => {
                t.failed = failed;
                true
            }
            None => false,
        }
    }
    pub fn environment(&self) -> &Environment {
        &self.environment
    }
    pub fn environment_mut(&mut self) -> &mut Environment {
        &mut self.environment
    }
    pub fn replace_environment(&mut self, environment: Environment) {
        self.environment = environment;
    }
    pub fn last_output(&self) -> &StepOutput {
        &self.output
    }

    /// Advance one fixed step of `step_s()` with `commands` held over it.
    pub fn step(&mut self, commands: &Commands) -> Result<&StepOutput, SimError> {
        let sample = self
            .environment
            .sample(self.state.time_s, &self.state.eta, &self.state.nu);
        self.step_with_sample(commands, sample)
    }

    /// Advance one step with an environment sample given by the caller instead of
    /// `Environment::sample` (its loads and NED current are held over the step).
    pub fn step_with_sample(
        &mut self,
        commands: &Commands,
        sample: EnvironmentSample,
    ) -> Result<&StepOutput, SimError> {
        let relative_current = self.environment.current_via_relative_velocity();
        self.step_in_sea(commands, sample, relative_current)
    }

    /// Advance one step with an environment sample from a sea shared with other craft
    /// (`Environment::evaluate` on this craft's `HullLoads`); `relative_current` is the
    /// hull's `current_via_relative_velocity()`. This simulator's own environment is not
    /// read.
    pub fn step_in_sea(
        &mut self,
        commands: &Commands,
        sample: EnvironmentSample,
        relative_current: bool,
    ) -> Result<&StepOutput, SimError> {
        let h = self.step_s;
        let quaternion = self.vessel.attitude == AttitudeRepresentation::Quaternion;

        // Actuator commands held over the step.
        for (i, (ts, th)) in self
            .thruster_steps
            .iter_mut()
            .zip(&self.thrusters)
            .enumerate()
        {
            let st = &self.state.thrusters[i];
            ts.speed.start = st.speed;
            ts.angle0 = st.angle_rad;
            ts.speed.target =
                th.speed_command(commands.thruster_speed.get(i).copied().unwrap_or(0.0));
            ts.angle_command = commands
                .thruster_angle_rad
                .get(i)
                .copied()
                .unwrap_or(st.angle_rad);
        }

        for (i, (fs, fin)) in self.fin_steps.iter_mut().zip(&self.fins).enumerate() {
            fs.start = self.state.fin_angles_rad[i];
            let c = commands.fin_angle_rad.get(i).copied().unwrap_or(0.0);
            fs.target = fin.angle_command(c, fs.start);
        }

        // A vessel with zero-speed current coefficients (39)-(41) takes the current as the
        // load `tau_current` instead of through nu_r (counting it twice otherwise).
        let tau_env = sample.tau_wind + sample.tau_waves + sample.tau_drift + sample.tau_current;
        let tau_held = tau_env + commands.tau_body;
        let current_ned = if relative_current {
            sample.current_ned_mps
        } else {
            Vector3::zeros()
        };

        let s = &self.state;
        let mut x = X::zeros();
        x.fixed_rows_mut::<3>(0)
            .copy_from(&s.eta.fixed_rows::<3>(0));
        if quaternion {
            x.fixed_rows_mut::<4>(3).copy_from_slice(&s.attitude_wxyz);
        } else {
            x[3] = s.eta[3];
            x[4] = s.eta[4];
            x[5] = s.eta[5];
        }
        x.fixed_rows_mut::<6>(7).copy_from(&s.nu);

        // Loads reported for this step, at its start state. The attitude's sines and
        // cosines are the last step's end values when the angles are the same.
        let trig0 = match self.end_trig {
            _ if quaternion => None,
            Some(t) if t.is_for(x[3], x[4], x[5]) => Some(t),
            _ => Some(EulerTrig::new(x[3], x[4], x[5])),
        };
        let rot0 = match &trig0 {
            Some(t) => t.rotation(),
            None => attitude_rotation(&x, true),
        };
        let omega0 = s.nu.fixed_rows::<3>(3).into_owned();
        let (nu_c0, nu_c_dot0) = current_in_body(&rot0, &current_ned, &omega0);
        let nu_r0 = s.nu - nu_c0;
        let vessel = &self.vessel;
        let thrusters = &self.thrusters;
        let steps = &self.thruster_steps;
        let (fins, fin_steps) = (&self.fins, &self.fin_steps);
        let thrust0 = thruster_load(thrusters, steps, Stage::Start, h, &s.nu, &nu_r0);
        let fins0 = fin_load(fins, fin_steps, Stage::Start, &nu_r0);
        let tau_thrusters0 = thrust0 + fins0;
        let loads = Loads {
            wind: sample.tau_wind,
            waves: sample.tau_waves,
            drift: sample.tau_drift,
            current: if !relative_current {
                sample.tau_current
            } else if same_bits(&nu_r0, &s.nu) {
                // hydro(nu) - hydro(nu): exactly zero (a non-finite hydro(nu) makes the
                // step's first derivative, and so its end state, non-finite: refused below).
                Vector6::zeros()
            } else {
                vessel.hydrodynamic_load(&nu_r0) - vessel.hydrodynamic_load(&s.nu)
            },
            thrust: tau_thrusters0 + commands.tau_body,
            environment: Vector6::zeros(),
        };

        // Only a surface G matrix reads eta's angles; in quaternion mode they cost an
        // asin and two atan2 per stage, so they are computed only when needed.
        let needs_angles = matches!(vessel.restoring, Restoring::Surface { .. });
        // Thrusters whose load does not read the flow give the same load at RK4's two
        // mid-step stages (the same shaft speed and azimuth): evaluated once.
        let thrust_mid = (!thrusters.iter().any(Thruster::reads_flow))
            .then(|| thruster_load(thrusters, steps, Stage::Mid, h, &s.nu, &nu_r0));
        let x_start: *const X = &x;
        let rhs = |stage: Stage, x: &X| -> X {
            // The first stage (RK4's and Euler's) is the start state itself: its rotation,
            // current and actuator loads are the ones computed above.
            let at_start = stage == Stage::Start && std::ptr::eq(x, x_start);
            let (rot, t_euler) = if at_start {
                (rot0, trig0.map_or(Matrix3::zeros(), |t| t.t()))
            } else if quaternion {
                (attitude_rotation(x, true), Matrix3::zeros())
            } else {
                let trig = EulerTrig::new(x[3], x[4], x[5]);
                (trig.rotation(), trig.t())
            };
            let nu = x.fixed_rows::<6>(7).into_owned();
            let omega = nu.fixed_rows::<3>(3).into_owned();
            let eta = eta_of(x, quaternion, needs_angles, &rot);
            let (nu_c, nu_c_dot) = if at_start {
                (nu_c0, nu_c_dot0)
            } else {
                current_in_body(&rot, &current_ned, &omega)
            };
            let nu_r = nu - nu_c;
            let tau = if at_start {
                tau_held + thrust0 + fins0
            } else {
                let thrust = match thrust_mid {
                    Some(t) if stage == Stage::Mid => t,
                    _ => thruster_load(thrusters, steps, stage, h, &nu, &nu_r),
                };
                tau_held + thrust + fin_load(fins, fin_steps, stage, &nu_r)
            };
            let nu_dot = vessel.acceleration(&eta, &rot, &nu, &nu_c, &nu_c_dot, &tau);
            let p_dot = rot * nu.fixed_rows::<3>(0);
            let mut dx = X::zeros();
            dx.fixed_rows_mut::<3>(0).copy_from(&p_dot);
            if quaternion {
                let q = [x[3], x[4], x[5], x[6]];
                dx.fixed_rows_mut::<4>(3)
                    .copy_from_slice(&quaternion_dot(&q, &omega));
            } else {
                let a = t_euler * omega;
                dx.fixed_rows_mut::<3>(3).copy_from(&a);
            }
            dx.fixed_rows_mut::<6>(7).copy_from(&nu_dot);
            dx
        };
        let (mut x1, slope) = integrator::step(self.method, &x, h, rhs);

        if quaternion {
            let n = (x1[3] * x1[3] + x1[4] * x1[4] + x1[5] * x1[5] + x1[6] * x1[6]).sqrt();
            for i in 3..7 {
                x1[i] /= n;
            }
        }
        if let Some(i) = x1.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                time_s: self.state.time_s,
                what: format!("state component {} ({}) after a step", i, X_NAMES[i]),
            });
        }
        // Euler angles are singular at pitch +-90 deg (T has 1/cos(theta)): stop before
        // the rates blow up and say what to do.
        if !quaternion && x1[4].abs() > EULER_PITCH_LIMIT_RAD {
            return Err(SimError::NonFinite {
                time_s: self.state.time_s,
                what: format!(
                    "pitch reached {:.2} deg, where zyx Euler angles are singular; give the vessel `attitude: quaternion`",
                    x1[4].to_degrees()
                ),
            });
        }
        if !loads_finite(&loads) {
            return Err(SimError::NonFinite {
                time_s: self.state.time_s,
                what: "loads".to_string(),
            });
        }

        // Commit.
        self.steps += 1;
        let st = &mut self.state;
        st.time_s = self.epoch_s + self.steps as f64 * h;
        st.eta[0] = x1[0];
        st.eta[1] = x1[1];
        st.eta[2] = x1[2];
        if quaternion {
            let q = [x1[3], x1[4], x1[5], x1[6]];
            let e = euler_from_quaternion(&q);
            st.eta[3] = e[0];
            st.eta[4] = e[1];
            st.eta[5] = e[2];
            st.attitude_wxyz = q;
        } else {
            st.eta[3] = x1[3];
            st.eta[4] = x1[4];
            st.eta[5] = x1[5];
            st.attitude_wxyz = quaternion_from_euler(x1[3], x1[4], x1[5]);
        }
        st.nu = x1.fixed_rows::<6>(7).into_owned();
        st.nu_dot = slope.fixed_rows::<6>(7).into_owned();
        // The thrust reported is the end state's, in the end state's flow.
        let rot1 = if quaternion {
            attitude_rotation(&x1, true)
        } else {
            let trig = EulerTrig::new(x1[3], x1[4], x1[5]);
            self.end_trig = Some(trig);
            trig.rotation()
        };
        let (nu_c1, _) =
            current_in_body(&rot1, &current_ned, &st.nu.fixed_rows::<3>(3).into_owned());
        let nu_r1 = st.nu - nu_c1;
        for ((ts, th), s) in self
            .thruster_steps
            .iter()
            .zip(&self.thrusters)
            .zip(st.thrusters.iter_mut())
        {
            s.speed = ts.speed.at(Stage::End);
            s.angle_rad = th.angle_after(ts.angle0, ts.angle_command, h);
            s.thrust_n = th.thrust_in_flow_n(s.speed, s.angle_rad, &st.nu, &nu_r1);
        }
        for (fs, a) in self.fin_steps.iter().zip(st.fin_angles_rad.iter_mut()) {
            *a = fs.at(Stage::End);
        }
        let mut loads = loads;
        loads.environment = loads.wind + loads.waves + loads.drift + loads.current;
        self.output.loads = loads;
        self.output.environment = sample;
        Ok(&self.output)
    }
}

/// |theta| beyond which an Euler-angle vessel is stopped (89 deg).
const EULER_PITCH_LIMIT_RAD: f64 = 89.0 * std::f64::consts::PI / 180.0;

const X_NAMES: [&str; 13] = [
    "N",
    "E",
    "D",
    "attitude 0",
    "attitude 1",
    "attitude 2",
    "attitude 3",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
];

#[inline]
fn attitude_rotation(x: &X, quaternion: bool) -> Matrix3 {
    if quaternion {
        let q = [x[3], x[4], x[5], x[6]];
        let n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        // Stage states drift off the unit sphere by O(h^5); scale back for R.
        let inv = 1.0 / n2.sqrt();
        rotation_from_quaternion(&[q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv])
    } else {
        rotation_zyx(x[3], x[4], x[5])
    }
}

/// eta for the restoring term: in Euler mode x's own angles; in quaternion mode the
/// angles recovered from R if `needs_angles` (a surface G matrix), else zero (underwater
/// restoring reads R alone).
#[inline]
fn eta_of(x: &X, quaternion: bool, needs_angles: bool, rot: &Matrix3) -> Vector6 {
    if !quaternion {
        Vector6::new(x[0], x[1], x[2], x[3], x[4], x[5])
    } else if needs_angles {
        // phi, theta, psi from R (zyx).
        let theta = (-rot[(2, 0)]).clamp(-1.0, 1.0).asin();
        let phi = rot[(2, 1)].atan2(rot[(2, 2)]);
        let psi = rot[(1, 0)].atan2(rot[(0, 0)]);
        Vector6::new(x[0], x[1], x[2], phi, theta, psi)
    } else {
        Vector6::new(x[0], x[1], x[2], 0.0, 0.0, 0.0)
    }
}

/// Sum of thruster loads at a stage of the step, with speeds and angles in closed form, in
/// the stage's flow (`nu` over ground, `nu_r` through the water: a propeller's advance speed).
#[inline]
fn thruster_load(
    thrusters: &[Thruster],
    steps: &[ThrusterStep],
    stage: Stage,
    h: f64,
    nu: &Vector6,
    nu_r: &Vector6,
) -> Vector6 {
    let mut tau = Vector6::zeros();
    for (th, ts) in thrusters.iter().zip(steps) {
        let speed = ts.speed.at(stage);
        let angle = th.angle_after(ts.angle0, ts.angle_command, stage.offset_s(h));
        tau += th.load(speed, angle, nu, nu_r);
    }
    tau
}

/// Sum of fin loads at a stage of the step in the relative flow `nu_r`, deflections in
/// closed form.
#[inline]
fn fin_load(fins: &[Fin], steps: &[LagStep], stage: Stage, nu_r: &Vector6) -> Vector6 {
    let mut tau = Vector6::zeros();
    for (fin, fs) in fins.iter().zip(steps) {
        tau += fin.generalized_force(fs.at(stage), nu_r);
    }
    tau
}

/// True if `a` and `b` are the same to the bit (+0 and -0 differ).
#[inline]
fn same_bits(a: &Vector6, b: &Vector6) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}

fn loads_finite(l: &Loads) -> bool {
    [l.wind, l.waves, l.drift, l.current, l.thrust]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
}
