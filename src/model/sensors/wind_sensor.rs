//! Wind sensor (anemometer): the apparent wind, i.e. the air's velocity relative to the
//! sensor, R_bs^T (R^T v_w - (v + omega x r)), in its axes, m/s. With v_w the wind
//! velocity of the environment sample (the way the air moves, at 10 m) this is minus the
//! relative velocity of physics.md (13)-(16), less the sensor's own motion omega x r.

use super::noise::{NoiseParameters, TriadNoise};
use super::{Mounting, Reading, SensorInput};
use crate::model::rng::Rng;
use crate::model::Vector3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindSensorParameters {
    /// m/s.
    pub noise: NoiseParameters,
}

#[derive(Clone, Copy, Debug)]
pub struct WindSensor {
    noise: TriadNoise,
}

/// The noiseless apparent wind at the sensor, its axes, m/s.
pub fn ideal_apparent_wind(input: &SensorInput, mounting: &Mounting) -> Vector3 {
    let air = input.rotation.transpose() * input.environment.wind_ned_mps;
    mounting.to_sensor(&(air - mounting.velocity_body(input)))
}

impl WindSensor {
    pub fn new(p: WindSensorParameters, h_s: f64, rng: &mut Rng) -> Self {
        Self {
            noise: TriadNoise::new(p.noise, Vector3::zeros(), h_s, rng),
        }
    }

    pub fn variance(&self) -> f64 {
        self.noise.variance()
    }

    pub fn measure(
        &mut self,
        input: &SensorInput,
        mounting: &Mounting,
        bias: &Vector3,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> Reading {
        let w = ideal_apparent_wind(input, mounting);
        Reading::Wind {
            velocity_mps: self.noise.measure(&w, bias, noise_scale, rng),
        }
    }
}
