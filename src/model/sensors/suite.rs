//! The sensors of one vessel: when each samples, its faults, its random stream.
//!
//! The suite is called after every physics step (and once at the start) with the state
//! the step ended in; a sensor samples when its own step count is a multiple of its
//! divisor (physics steps per sample). Each sensor owns a generator derived from the
//! scenario seed and `sensor/<name>`, and draws the same number of deviates at every
//! sample whatever its faults, so streams never shift. Faults are time windows from the
//! scenario start (the suite's own step count, so a node whose clock starts at the wall
//! time sees them at the same samples as a batch run).

use super::dvl::{Dvl, DvlParameters};
use super::gnss::{Gnss, GnssParameters};
use super::imu::{Imu, ImuParameters};
use super::magnetometer::{Magnetometer, MagnetometerParameters};
use super::pressure::{PressureParameters, PressureSensor};
use super::wind_sensor::{WindSensor, WindSensorParameters};
use super::{Mounting, Reading, SensorInput, World};
use crate::model::rng::Rng;
use crate::model::Vector3;

/// A sensor type with its data sheet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SensorParameters {
    Imu(ImuParameters),
    Gnss(GnssParameters),
    Magnetometer(MagnetometerParameters),
    Pressure(PressureParameters),
    Dvl(DvlParameters),
    WindSensor(WindSensorParameters),
}

impl SensorParameters {
    /// The type's name as written in configuration files.
    pub fn type_name(&self) -> &'static str {
        match self {
            SensorParameters::Imu(_) => "imu",
            SensorParameters::Gnss(_) => "gnss",
            SensorParameters::Magnetometer(_) => "magnetometer",
            SensorParameters::Pressure(_) => "pressure",
            SensorParameters::Dvl(_) => "dvl",
            SensorParameters::WindSensor(_) => "wind_sensor",
        }
    }
}

/// What goes wrong with a sensor for a while.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultKind {
    /// No samples at all.
    Outage,
    /// Samples keep coming with the last good values.
    Frozen,
    /// An offset on the main quantity (IMU: accelerometer) and, for an IMU, the gyro.
    BiasStep { bias: Vector3, gyro_bias: Vector3 },
    /// White noise multiplied by this factor.
    NoiseScale(f64),
}

/// A fault over [start_s, start_s + duration_s) from the scenario start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    pub start_s: f64,
    pub duration_s: f64,
    pub kind: FaultKind,
}

/// One sensor as configured (validated).
#[derive(Clone, Debug, PartialEq)]
pub struct SensorSpec {
    pub name: String,
    pub parameters: SensorParameters,
    pub mounting: Mounting,
    /// Physics steps per sample (>= 1).
    pub steps_per_sample: u64,
    /// Delivery delay after the measurement, in physics steps.
    pub latency_steps: u64,
    pub faults: Vec<Fault>,
}

/// Sizes differ (an IMU holds nine noise states), but a vessel has a handful of sensors,
/// each stepped in place: no indirection needed.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Model {
    Imu(Imu),
    Gnss(Gnss),
    Magnetometer(Magnetometer),
    Pressure(PressureSensor),
    Dvl(Dvl),
    WindSensor(WindSensor),
}

/// The latest sample of a sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// When it was measured, s (the simulation clock).
    pub stamp_s: f64,
    pub reading: Reading,
}

/// One sensor and its state.
#[derive(Clone, Debug)]
pub struct Sensor {
    pub spec: SensorSpec,
    model: Model,
    rng: Rng,
    /// The last sample taken (held between samples and through outages).
    latest: Option<Sample>,
    /// True right after a step in which this sensor produced a sample to deliver.
    fresh: bool,
    /// Samples not delivered because of an outage or a lost lock (DVL).
    pub dropped: u64,
    /// False when the last sample due was not delivered (outage, no bottom lock).
    valid: bool,
}

/// Events are due within this much of their time (steps accumulate rounding).
const EPS_S: f64 = 1e-9;

impl Sensor {
    fn new(spec: SensorSpec, world: &World, seed: u64, step_s: f64) -> Self {
        let mut rng = Rng::for_source(seed, &format!("sensor/{}", spec.name));
        let h = step_s * spec.steps_per_sample as f64;
        let model = match spec.parameters {
            SensorParameters::Imu(p) => Model::Imu(Imu::new(p, world, h, &mut rng)),
            SensorParameters::Gnss(p) => Model::Gnss(Gnss::new(p, world, h, &mut rng)),
            SensorParameters::Magnetometer(p) => {
                Model::Magnetometer(Magnetometer::new(p, h, &mut rng))
            }
            SensorParameters::Pressure(p) => Model::Pressure(PressureSensor::new(p, h, &mut rng)),
            SensorParameters::Dvl(p) => Model::Dvl(Dvl::new(p, h, &mut rng)),
            SensorParameters::WindSensor(p) => Model::WindSensor(WindSensor::new(p, h, &mut rng)),
        };
        Self {
            spec,
            model,
            rng,
            latest: None,
            fresh: false,
            dropped: 0,
            valid: false,
        }
    }

    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The last sample taken, held between samples (None before the first).
    pub fn latest(&self) -> Option<&Sample> {
        self.latest.as_ref()
    }

    /// True unless the last sample due was lost (an outage, no bottom lock); false before
    /// the first sample.
    pub fn valid(&self) -> bool {
        self.valid
    }

    /// The sample taken in the last call to `SensorSuite::sample`, if any (to deliver).
    pub fn fresh(&self) -> Option<&Sample> {
        if self.fresh {
            self.latest.as_ref()
        } else {
            None
        }
    }

    /// Per-axis variance of one sample of the main quantity and, for an IMU, the gyro
    /// and orientation; GNSS: horizontal, vertical, velocity, heading.
    pub fn variances(&self) -> [f64; 4] {
        match &self.model {
            Model::Imu(m) => {
                let (a, g, o) = m.variances();
                [a, g, o.unwrap_or(-1.0), 0.0]
            }
            Model::Gnss(m) => {
                let (h, v, vel, hd) = m.variances();
                [h, v, vel, hd.unwrap_or(-1.0)]
            }
            Model::Magnetometer(m) => [m.variance(), 0.0, 0.0, 0.0],
            Model::Pressure(m) => [m.variance(), 0.0, 0.0, 0.0],
            Model::Dvl(m) => [m.variance(), 0.0, 0.0, 0.0],
            Model::WindSensor(m) => [m.variance(), 0.0, 0.0, 0.0],
        }
    }

    fn measure(&mut self, elapsed_s: f64, time_s: f64, input: &SensorInput, world: &World) {
        let (mut outage, mut frozen, mut scale) = (false, false, 1.0);
        let (mut bias, mut gyro_bias) = (Vector3::zeros(), Vector3::zeros());
        for f in &self.spec.faults {
            if elapsed_s + EPS_S >= f.start_s && elapsed_s + EPS_S < f.start_s + f.duration_s {
                match f.kind {
                    FaultKind::Outage => outage = true,
                    FaultKind::Frozen => frozen = true,
                    FaultKind::BiasStep {
                        bias: b,
                        gyro_bias: g,
                    } => {
                        bias += b;
                        gyro_bias += g;
                    }
                    FaultKind::NoiseScale(s) => scale *= s,
                }
            }
        }
        let m = &self.spec.mounting;
        let rng = &mut self.rng;
        let (reading, lock) = match &mut self.model {
            Model::Imu(s) => (
                s.measure(input, m, world, &bias, &gyro_bias, scale, rng),
                true,
            ),
            Model::Gnss(s) => (s.measure(input, m, &bias, scale, rng), true),
            Model::Magnetometer(s) => (s.measure(input, m, world, &bias, scale, rng), true),
            Model::Pressure(s) => (s.measure(input, m, world, bias.x, scale, rng), true),
            Model::Dvl(s) => s.measure(input, m, world, &bias, scale, rng),
            Model::WindSensor(s) => (s.measure(input, m, &bias, scale, rng), true),
        };
        self.valid = !outage && lock;
        if !self.valid {
            self.dropped += 1;
            return;
        }
        let reading = match (&self.latest, frozen) {
            (Some(last), true) => last.reading,
            _ => reading,
        };
        self.latest = Some(Sample {
            stamp_s: time_s,
            reading,
        });
        self.fresh = true;
    }
}

/// The sensors of one vessel.
#[derive(Clone, Debug)]
pub struct SensorSuite {
    sensors: Vec<Sensor>,
    world: World,
    seed: u64,
    step_s: f64,
    /// Physics steps since the start (the next call samples step `steps`).
    steps: u64,
}

impl SensorSuite {
    /// The suite for `specs`, physics step `step_s`, random streams from `seed`.
    pub fn new(specs: Vec<SensorSpec>, world: World, seed: u64, step_s: f64) -> Self {
        let sensors = specs
            .into_iter()
            .map(|s| Sensor::new(s, &world, seed, step_s))
            .collect();
        Self {
            sensors,
            world,
            seed,
            step_s,
            steps: 0,
        }
    }

    /// Start over (a reset): step count, noise processes and streams as at construction.
    pub fn restart(&mut self) {
        let specs = self.sensors.iter().map(|s| s.spec.clone()).collect();
        *self = Self::new(specs, self.world, self.seed, self.step_s);
    }

    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }
    pub fn world(&self) -> &World {
        &self.world
    }
    pub fn is_empty(&self) -> bool {
        self.sensors.is_empty()
    }

    /// Sample the sensors due at this physics step (the first call is step 0, the initial
    /// state; then one call after each step) at simulation time `time_s`.
    pub fn sample(&mut self, time_s: f64, input: &SensorInput) {
        let k = self.steps;
        self.steps += 1;
        let elapsed_s = k as f64 * self.step_s;
        for s in &mut self.sensors {
            s.fresh = false;
            if k.is_multiple_of(s.spec.steps_per_sample) {
                s.measure(elapsed_s, time_s, input, &self.world);
            }
        }
    }
}

impl SensorSuite {
    /// `sample` for a simulator state and the environment sample held over the step that
    /// ended in it (the default sample before the first step).
    pub fn sample_state(
        &mut self,
        state: &crate::model::simulator::State,
        environment: &crate::model::environment::EnvironmentSample,
    ) {
        if self.sensors.is_empty() {
            return;
        }
        let rotation = crate::model::kinematics::rotation_from_quaternion(&state.attitude_wxyz);
        let input = SensorInput {
            eta: &state.eta,
            nu: &state.nu,
            nu_dot: &state.nu_dot,
            rotation: &rotation,
            environment,
        };
        self.sample(state.time_s, &input);
    }
}
