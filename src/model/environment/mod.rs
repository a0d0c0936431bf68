//! Environmental loads: wind, waves (spectra, RAO tables), ocean current.
//!
//! Contract with the simulator: once per step the
//! simulator calls `Environment::sample(time_s, eta, nu)` and holds the sample over
//! the step (RK4 stages see the same loads and the same NED current).
//!
//! One sea for several craft: `sample` is two stages, `advance(time_s)` (the random
//! processes step once: Gauss-Markov current and wind direction, gusts, the ramp; the
//! result, `SeaNow`, does not depend on any craft) and `evaluate(eta, nu, hull)` (the
//! loads on one hull at its own position and velocity, reading only `SeaNow` and the sea's
//! components). A `HullLoads` holds what belongs to a hull rather than to the sea: its wind
//! coefficients, zero-speed current load and RAOs prepared for this sea. Two craft at the
//! same place and time therefore see the same elevation, wind and current, bit for bit.
//! A single-vessel `Environment` carries its hull's parts itself (`sample` uses them);
//! `split_hull` takes them out for a shared sea.
//!
//! Modules: `spectra` (S(omega)), `waves` (components, elevation, encounter frequency),
//! `wind_coefficients` (Blendermann, Isherwood, tables), `wind` (relative wind, loads),
//! `gusts` (gust spectra as harmonics), `gauss_markov` (exact first-order processes),
//! `current` (2-D/3-D current, zero-speed current load). Every random source owns its
//! seeded generator, drawn from at construction (waves, gusts) or in `sample` (current,
//! wind direction), so one seed and one sequence of sample times give one run, bit for bit.

pub mod current;
pub mod gauss_markov;
pub mod gusts;
pub mod rao;
pub mod spectra;
pub mod wave_loads;
pub mod waves;
pub mod wind;
pub mod wind_coefficients;

use std::sync::Arc;

use self::current::{CurrentModel, ZeroSpeedCurrentLoad};
use self::rao::VesselRaos;
use self::wave_loads::WaveLoadModel;
use self::waves::WaveField;
use self::wind::{wind_load, wind_velocity_ned, WindModel};
use self::wind_coefficients::WindCoefficients;
use super::{Vector3, Vector6};

/// The environment at the craft for one step. Loads in BODY at CO, SI.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnvironmentSample {
    pub tau_wind: Vector6,
    pub tau_waves: Vector6,
    pub tau_drift: Vector6,
    /// Current velocity in NED (the way the water moves), m/s.
    pub current_ned_mps: Vector3,
    /// Wind velocity at 10 m in NED (the way the air moves), m/s.
    pub wind_ned_mps: Vector3,
    /// Wave elevation at the craft, m, positive up.
    pub wave_elevation_m: f64,
    /// Zero-speed current load (39)-(41), BODY at CO; zero unless the vessel chose that
    /// DP-type model (then `Environment::current_via_relative_velocity()` is false and the
    /// dynamics core must not also form nu_r from `current_ned_mps`).
    pub tau_current: Vector6,
}

/// The sea and, when the vessel has RAO tables, its wave-load model.
#[derive(Clone, Debug)]
pub struct Waves {
    pub field: WaveField,
    loads: Option<WaveLoadModel>,
}

/// The environment's state at one instant, the same for every craft: what
/// `Environment::advance` computes once per step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeaNow {
    /// The instant, s.
    pub time_s: f64,
    /// The start-up ramp factor r at `time_s` (1 without a ramp).
    pub ramp: f64,
    /// Wind velocity at 10 m in NED (the way the air moves), ramp applied, m/s (zero
    /// without wind). Uniform in space.
    pub wind_ned_mps: Vector3,
    /// Current velocity in NED (the way the water moves), ramp applied, m/s (zero without
    /// current). Uniform in space.
    pub current_ned_mps: Vector3,
}

/// What one hull brings to the loads of an environment it shares with other craft: its
/// wind coefficients, its zero-speed current load and its RAO tables, these prepared for
/// the environment's sea (`prepare`, again whenever the sea changes).
#[derive(Clone, Debug, Default)]
pub struct HullLoads {
    wind: Option<WindCoefficients>,
    current_load: Option<ZeroSpeedCurrentLoad>,
    raos: Option<Arc<VesselRaos>>,
    waves: Option<WaveLoadModel>,
}

impl HullLoads {
    /// A hull's load models; call `prepare` with the environment before evaluating.
    pub fn new(
        wind: Option<WindCoefficients>,
        current_load: Option<ZeroSpeedCurrentLoad>,
        raos: Option<Arc<VesselRaos>>,
    ) -> Self {
        Self {
            wind,
            current_load,
            raos,
            waves: None,
        }
    }

    /// Prepare the RAOs for `environment`'s sea (allocates: call when the sea changes,
    /// not per step).
    pub fn prepare(&mut self, environment: &Environment) {
        self.waves = match (&self.raos, environment.waves()) {
            (Some(raos), Some(w)) => Some(WaveLoadModel::new(raos.clone(), w.field.components())),
            _ => None,
        };
    }

    /// Prepare for `environment`'s sea, taking the tables of `like` if it is a hull with the
    /// same RAO tables already prepared for that sea (one copy for craft of one type).
    pub fn prepare_like(&mut self, environment: &Environment, like: Option<&HullLoads>) {
        match (like, &self.raos) {
            (Some(other), Some(mine))
                if other.waves.is_some()
                    && other.raos.as_ref().is_some_and(|r| Arc::ptr_eq(r, mine)) =>
            {
                self.waves = other.waves.clone();
            }
            _ => self.prepare(environment),
        }
    }

    /// As `Environment::current_via_relative_velocity` for this hull: false when it takes
    /// the current as the zero-speed coefficient load instead.
    pub fn current_via_relative_velocity(&self) -> bool {
        self.current_load.is_none()
    }

    pub fn wind_coefficients(&self) -> Option<&WindCoefficients> {
        self.wind.as_ref()
    }
    pub fn raos(&self) -> Option<&Arc<VesselRaos>> {
        self.raos.as_ref()
    }
}

/// All environment models of one scenario. `Environment::calm()` is no wind, waves or current.
#[derive(Clone, Debug, Default)]
pub struct Environment {
    wind: Option<WindModel>,
    waves: Option<Waves>,
    current: Option<CurrentModel>,
    current_load: Option<ZeroSpeedCurrentLoad>,
    /// Start-up ramp, s (0: full strength at once).
    ramp_s: f64,
    /// Time of the first sample: the ramp runs from there.
    ramp_origin_s: Option<f64>,
    /// The last `advance`.
    now: SeaNow,
}

impl Environment {
    pub fn calm() -> Self {
        Self::default()
    }

    pub fn with_wind(mut self, wind: WindModel) -> Self {
        self.wind = Some(wind);
        self
    }

    /// The sea; with `raos`, `WaveLoadModel::new` prepares the vessel's loads for it.
    pub fn with_waves(mut self, field: WaveField, raos: Option<Arc<VesselRaos>>) -> Self {
        let loads = raos.map(|r| WaveLoadModel::new(r, field.components()));
        self.waves = Some(Waves { field, loads });
        self
    }

    pub fn with_current(mut self, current: CurrentModel) -> Self {
        self.current = Some(current);
        self
    }

    /// Build up over `ramp_s` seconds from the first sample: wind and current speeds and the
    /// wave amplitudes are scaled by r(t) = (1 - cos(pi t / ramp_s)) / 2, so the wind and
    /// first-order wave loads grow as r^2 and r, the drift as r^2. The transient of a
    /// sea switched on at full strength is avoided, as hydrodynamic time-domain codes do.
    pub fn with_ramp(mut self, ramp_s: f64) -> Self {
        self.ramp_s = ramp_s.max(0.0);
        self
    }

    /// The ramp factor r at `time_s` (1 once the ramp is over or without one).
    pub fn ramp_factor(&self, time_s: f64) -> f64 {
        match self.ramp_origin_s {
            Some(t0) if self.ramp_s > 0.0 => {
                let x = ((time_s - t0) / self.ramp_s).clamp(0.0, 1.0);
                0.5 * (1.0 - (std::f64::consts::PI * x).cos())
            }
            None if self.ramp_s > 0.0 => 0.0,
            _ => 1.0,
        }
    }

    /// Use the zero-speed current coefficients (39)-(41) instead of relative velocity.
    pub fn with_zero_speed_current_load(mut self, load: ZeroSpeedCurrentLoad) -> Self {
        self.current_load = Some(load);
        self
    }

    pub fn wind(&self) -> Option<&WindModel> {
        self.wind.as_ref()
    }
    pub fn wind_mut(&mut self) -> Option<&mut WindModel> {
        self.wind.as_mut()
    }
    pub fn waves(&self) -> Option<&Waves> {
        self.waves.as_ref()
    }
    pub fn current(&self) -> Option<&CurrentModel> {
        self.current.as_ref()
    }
    pub fn current_mut(&mut self) -> Option<&mut CurrentModel> {
        self.current.as_mut()
    }

    /// True (the default, Fossen's (32)/(38)) when the current acts through nu_r = nu - nu_c;
    /// false when the vessel chose the zero-speed coefficient load `tau_current` instead.
    pub fn current_via_relative_velocity(&self) -> bool {
        self.current_load.is_none()
    }

    /// Keep `old`'s unchanged sources when this environment replaces it (a parameter or a
    /// timeline event changed another part of the configuration): the unchanged wind and
    /// current models are taken over whole, with their random processes' state, generator
    /// and clock, so a change of the wave height does not restart the Gauss-Markov current.
    /// Waves and gusts are functions of (seed, configuration, time): rebuilt, they continue.
    pub fn keep_unchanged_sources(
        &mut self,
        old: &Environment,
        wind_unchanged: bool,
        current_unchanged: bool,
    ) {
        if wind_unchanged {
            self.wind = old.wind.clone();
        }
        if current_unchanged {
            self.current = old.current.clone();
        }
        // A change does not restart the ramp.
        self.ramp_origin_s = old.ramp_origin_s;
    }

    /// Sample the environment at `time_s` for a craft at `eta` moving with `nu`, with
    /// this environment's own hull parts: `advance(time_s)`, then the loads on that hull.
    /// Advances the Gauss-Markov processes by the time since the previous sample.
    pub fn sample(&mut self, time_s: f64, eta: &Vector6, nu: &Vector6) -> EnvironmentSample {
        self.advance(time_s);
        let (field, wave_model) = match self.waves.as_mut() {
            Some(w) => (Some(&w.field), w.loads.as_mut()),
            None => (None, None),
        };
        let wind_coefficients = self.wind.as_ref().and_then(|w| w.coefficients());
        evaluate_parts(
            &self.now,
            self.wind.as_ref(),
            self.current.is_some(),
            field,
            wind_coefficients,
            self.current_load.as_ref(),
            wave_model,
            eta,
            nu,
        )
    }

    /// Advance the random processes to `time_s` (by the time since the previous advance;
    /// once per step, whatever the number of craft) and compute what is the same for
    /// every craft. The ramp starts at the first call.
    pub fn advance(&mut self, time_s: f64) -> SeaNow {
        if self.ramp_origin_s.is_none() {
            self.ramp_origin_s = Some(time_s);
        }
        let r = self.ramp_factor(time_s);
        let mut now = SeaNow {
            time_s,
            ramp: r,
            ..SeaNow::default()
        };
        if let Some(wind) = self.wind.as_mut() {
            let (speed, direction) = wind.advance(time_s);
            now.wind_ned_mps = wind_velocity_ned(speed * r, direction);
        }
        if let Some(current) = self.current.as_mut() {
            now.current_ned_mps = current.advance(time_s) * r;
        }
        self.now = now;
        now
    }

    /// The state of the last `advance`.
    pub fn now(&self) -> &SeaNow {
        &self.now
    }

    /// The environment at the last `advance`'s instant for a craft at `eta` moving with
    /// `nu`, on `hull` (prepared for this environment's sea). Changes nothing shared:
    /// any number of craft may be evaluated between two advances, in any order.
    pub fn evaluate(&self, eta: &Vector6, nu: &Vector6, hull: &mut HullLoads) -> EnvironmentSample {
        evaluate_parts(
            &self.now,
            self.wind.as_ref(),
            self.current.is_some(),
            self.waves.as_ref().map(|w| &w.field),
            hull.wind.as_ref(),
            hull.current_load.as_ref(),
            hull.waves.as_mut(),
            eta,
            nu,
        )
    }

    /// Take this environment's hull parts out (wind coefficients, zero-speed current
    /// load, prepared RAOs), leaving the sea alone: one vessel's environment becomes the
    /// shared sea of several, its hull one of theirs.
    pub fn split_hull(&mut self) -> HullLoads {
        let waves = self.waves.as_mut().and_then(|w| w.loads.take());
        HullLoads {
            wind: self.wind.as_mut().and_then(|w| w.take_coefficients()),
            current_load: self.current_load.take(),
            raos: waves.as_ref().map(|m| m.raos().clone()),
            waves,
        }
    }
}

/// The loads of one hull at `eta`, `nu` in the sea state `now`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn evaluate_parts(
    now: &SeaNow,
    wind: Option<&WindModel>,
    has_current: bool,
    field: Option<&WaveField>,
    wind_coefficients: Option<&WindCoefficients>,
    current_load: Option<&ZeroSpeedCurrentLoad>,
    wave_model: Option<&mut WaveLoadModel>,
    eta: &Vector6,
    nu: &Vector6,
) -> EnvironmentSample {
    let mut out = EnvironmentSample::default();
    let (time_s, r) = (now.time_s, now.ramp);
    if let Some(wind) = wind {
        out.wind_ned_mps = now.wind_ned_mps;
        if let Some(c) = wind_coefficients {
            out.tau_wind = wind_load(c, wind.air_density_kg_m3, &now.wind_ned_mps, eta, nu);
        }
    }
    if has_current {
        out.current_ned_mps = now.current_ned_mps;
        if let Some(load) = current_load {
            out.tau_current = load.load(&out.current_ned_mps, eta[5]);
        }
    }
    if let Some(field) = field {
        // With RAOs one pass over the components gives the loads and the elevation (the
        // same value as `elevation`, bit for bit, so hulls with and without RAOs agree).
        match wave_model {
            Some(model) => {
                let (l, zeta) = model.evaluate_in(field, time_s, eta);
                out.wave_elevation_m = r * zeta;
                out.tau_waves = l.first_order * r;
                out.tau_drift = l.drift * (r * r);
            }
            None => out.wave_elevation_m = r * field.elevation(time_s, eta[0], eta[1]),
        }
    }
    out
}
