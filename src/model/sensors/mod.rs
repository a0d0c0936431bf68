//! Sensors: what a controller at sea really sees. Measurement functions of the vehicle
//! state, its acceleration nu_dot (the RK4 mean over the step, as published on `accel`),
//! the environment sample and the sensor's mounting, plus seeded noise processes.
//! Equations: docs/sensor-models.md. NED/FRD throughout: a sensor's own axes are
//! its mounting rotation applied to BODY (FRD) axes; the ROS layer turns them into FLU.
//!
//! One concept per file: `noise` (white, Gauss-Markov, random walk, turn-on bias, scale
//! factor, quantisation, saturation), one file per sensor type, and `suite` (the
//! sensors of one vessel: schedule, faults, random streams). Each sensor draws from its
//! own generator, derived from the scenario seed and its name, so adding or removing a
//! sensor changes no other stream. Nothing allocates after construction.

pub mod dvl;
pub mod gnss;
pub mod imu;
pub mod magnetometer;
pub mod noise;
pub mod pressure;
pub mod suite;
pub mod wind_sensor;

use super::environment::EnvironmentSample;
use super::{Matrix3, Vector3, Vector6};

pub use suite::{Fault, FaultKind, Sample, Sensor, SensorSpec, SensorSuite};

/// Where a sensor sits: lever arm from CO and orientation, both in BODY.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mounting {
    /// r: the sensor's origin from CO, BODY (FRD), m.
    pub position_m: Vector3,
    /// R_bs: sensor axes -> BODY axes (from roll, pitch, yaw body -> sensor, zyx).
    pub sensor_to_body: Matrix3,
}

impl Default for Mounting {
    fn default() -> Self {
        Self {
            position_m: Vector3::zeros(),
            sensor_to_body: Matrix3::identity(),
        }
    }
}

impl Mounting {
    /// A BODY vector in the sensor's axes: R_bs^T v.
    #[inline]
    pub fn to_sensor(&self, v: &Vector3) -> Vector3 {
        self.sensor_to_body.transpose() * v
    }

    /// The sensor's position in NED, m.
    #[inline]
    pub fn position_ned(&self, input: &SensorInput) -> Vector3 {
        input.eta.fixed_rows::<3>(0) + input.rotation * self.position_m
    }

    /// Velocity of the sensor point over ground, BODY: v + omega x r.
    #[inline]
    pub fn velocity_body(&self, input: &SensorInput) -> Vector3 {
        let v = input.nu.fixed_rows::<3>(0).into_owned();
        let w = input.nu.fixed_rows::<3>(3).into_owned();
        v + w.cross(&self.position_m)
    }
}

/// The vehicle at the instant a sensor measures.
#[derive(Clone, Copy, Debug)]
pub struct SensorInput<'a> {
    pub eta: &'a Vector6,
    pub nu: &'a Vector6,
    /// nu_dot, BODY, m/s^2 and rad/s^2.
    pub nu_dot: &'a Vector6,
    /// R: BODY -> NED.
    pub rotation: &'a Matrix3,
    pub environment: &'a EnvironmentSample,
}

/// The world around the vessel as the sensors see it.
#[derive(Clone, Copy, Debug)]
pub struct World {
    /// Where the NED origin lies on WGS-84: latitude, longitude (deg), ellipsoidal height (m).
    pub origin_lat_deg: f64,
    pub origin_lon_deg: f64,
    pub origin_height_m: f64,
    pub gravity_mps2: f64,
    pub water_density_kg_m3: f64,
    /// Atmospheric pressure at the surface, Pa.
    pub atmospheric_pressure_pa: f64,
    /// The earth's magnetic field, NED, tesla.
    pub magnetic_field_ned_t: Vector3,
    /// Water depth below the surface, m (None: no bottom within reach of any DVL).
    pub water_depth_m: Option<f64>,
}

impl Default for World {
    fn default() -> Self {
        Self {
            origin_lat_deg: 0.0,
            origin_lon_deg: 0.0,
            origin_height_m: 0.0,
            gravity_mps2: 9.81,
            water_density_kg_m3: 1025.0,
            atmospheric_pressure_pa: 101_325.0,
            magnetic_field_ned_t: magnetic_field_ned(50_000e-9, 0.0, 60f64.to_radians()),
            water_depth_m: None,
        }
    }
}

/// The earth's field in NED from intensity F (T), declination D and inclination I (rad,
/// down positive): F [cos I cos D, cos I sin D, sin I].
pub fn magnetic_field_ned(intensity_t: f64, declination_rad: f64, inclination_rad: f64) -> Vector3 {
    let (si, ci) = inclination_rad.sin_cos();
    let (sd, cd) = declination_rad.sin_cos();
    Vector3::new(
        intensity_t * ci * cd,
        intensity_t * ci * sd,
        intensity_t * si,
    )
}

/// A GNSS receiver's output at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GnssReading {
    /// False while the antenna is under water (no satellite in view).
    pub fix: bool,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    /// Height above the WGS-84 ellipsoid, m.
    pub height_m: f64,
    /// Velocity over ground at the antenna, NED, m/s.
    pub velocity_ned_mps: Vector3,
    /// True heading of the antenna baseline, rad from North, clockwise (dual antenna only).
    pub heading_rad: Option<f64>,
}

/// One sample of any sensor; vectors in the sensor's axes unless said otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reading {
    Imu {
        /// Specific force, m/s^2 (level at rest: [0, 0, -g], i.e. +g up).
        specific_force_mps2: Vector3,
        angular_rate_rad_s: Vector3,
        /// AHRS orientation: sensor axes -> NED (None without an AHRS).
        orientation: Option<Matrix3>,
    },
    Gnss(GnssReading),
    /// Magnetic flux density, tesla.
    Magnetometer {
        field_t: Vector3,
    },
    /// Absolute pressure, Pa.
    Pressure {
        pressure_pa: f64,
    },
    /// Bottom-track velocity, m/s.
    Dvl {
        velocity_mps: Vector3,
    },
    /// The apparent wind: the air's velocity relative to the sensor, m/s.
    Wind {
        velocity_mps: Vector3,
    },
}
