//! Inertial measurement unit (REP 145): specific force and angular rate at the sensor,
//! in its axes, with an optional AHRS orientation.
//!
//! a_s = v_dot + omega x v + omega_dot x r + omega x (omega x r)   (inertial, BODY)
//! f   = a_s - R^T g_n, g_n = [0, 0, g]                            (what it measures)
//! f_s = R_bs^T f, omega_s = R_bs^T (omega + R^T omega_ie)
//! Earth rotation omega_ie (7.292115e-5 rad/s) is below MEMS noise; it is added only when
//! `earth_rate` is set (navigation-grade gyros sense it). Transport rate is neglected.

use super::noise::{NoiseParameters, TriadNoise};
use super::{Mounting, Reading, SensorInput, World};
use crate::model::kinematics::rotation_zyx;
use crate::model::rng::Rng;
use crate::model::{Matrix3, Vector3};

/// WGS-84 earth rotation rate, rad/s.
pub const EARTH_RATE_RAD_S: f64 = 7.292_115e-5;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImuParameters {
    /// m/s^2.
    pub accelerometer: NoiseParameters,
    /// rad/s.
    pub gyro: NoiseParameters,
    /// AHRS orientation error per axis (roll, pitch, yaw about the sensor axes), rad;
    /// None: no orientation output.
    pub orientation: Option<NoiseParameters>,
    pub earth_rate: bool,
}

/// The noiseless specific force (m/s^2) and angular rate (rad/s) at `mounting`, sensor axes.
pub fn ideal_imu(
    input: &SensorInput,
    mounting: &Mounting,
    gravity_mps2: f64,
    earth_rate_ned: Option<&Vector3>,
) -> (Vector3, Vector3) {
    let v = input.nu.fixed_rows::<3>(0).into_owned();
    let w = input.nu.fixed_rows::<3>(3).into_owned();
    let v_dot = input.nu_dot.fixed_rows::<3>(0).into_owned();
    let w_dot = input.nu_dot.fixed_rows::<3>(3).into_owned();
    let r = &mounting.position_m;
    let a = v_dot + w.cross(&v) + w_dot.cross(r) + w.cross(&w.cross(r));
    let g_body = input.rotation.transpose() * Vector3::new(0.0, 0.0, gravity_mps2);
    let f = a - g_body;
    let omega = match earth_rate_ned {
        Some(e) => w + input.rotation.transpose() * e,
        None => w,
    };
    (mounting.to_sensor(&f), mounting.to_sensor(&omega))
}

#[derive(Clone, Copy, Debug)]
pub struct Imu {
    pub parameters: ImuParameters,
    accelerometer: TriadNoise,
    gyro: TriadNoise,
    orientation: Option<TriadNoise>,
    earth_rate_ned: Vector3,
}

impl Imu {
    pub fn new(p: ImuParameters, world: &World, h_s: f64, rng: &mut Rng) -> Self {
        let lat = world.origin_lat_deg.to_radians();
        Self {
            parameters: p,
            accelerometer: TriadNoise::new(p.accelerometer, Vector3::zeros(), h_s, rng),
            gyro: TriadNoise::new(p.gyro, Vector3::zeros(), h_s, rng),
            orientation: p
                .orientation
                .map(|o| TriadNoise::new(o, Vector3::zeros(), h_s, rng)),
            earth_rate_ned: Vector3::new(
                EARTH_RATE_RAD_S * lat.cos(),
                0.0,
                -EARTH_RATE_RAD_S * lat.sin(),
            ),
        }
    }

    /// Variances per axis of one sample: accelerometer, gyro, orientation (None without AHRS).
    pub fn variances(&self) -> (f64, f64, Option<f64>) {
        (
            self.accelerometer.variance(),
            self.gyro.variance(),
            self.orientation.as_ref().map(TriadNoise::variance),
        )
    }

    /// One sample. `accel_bias` / `gyro_bias` are fault offsets (sensor axes).
    #[allow(clippy::too_many_arguments)]
    pub fn measure(
        &mut self,
        input: &SensorInput,
        mounting: &Mounting,
        world: &World,
        accel_bias: &Vector3,
        gyro_bias: &Vector3,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> Reading {
        let earth = self.parameters.earth_rate.then_some(&self.earth_rate_ned);
        let (f, w) = ideal_imu(input, mounting, world.gravity_mps2, earth);
        let specific_force_mps2 = self.accelerometer.measure(&f, accel_bias, noise_scale, rng);
        let angular_rate_rad_s = self.gyro.measure(&w, gyro_bias, noise_scale, rng);
        let orientation = self.orientation.as_mut().map(|o| {
            let e = o.measure(&Vector3::zeros(), &Vector3::zeros(), noise_scale, rng);
            let truth: Matrix3 = input.rotation * mounting.sensor_to_body;
            truth * rotation_zyx(e.x, e.y, e.z)
        });
        Reading::Imu {
            specific_force_mps2,
            angular_rate_rad_s,
            orientation,
        }
    }
}
