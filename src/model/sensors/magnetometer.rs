//! Magnetometer / compass: m_s = R_bs^T R^T m_n + hard-iron bias + noise, tesla.

use super::noise::{NoiseParameters, TriadNoise};
use super::{Mounting, Reading, SensorInput, World};
use crate::model::rng::Rng;
use crate::model::Vector3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MagnetometerParameters {
    /// Tesla.
    pub noise: NoiseParameters,
    /// Hard-iron offset, sensor axes, tesla.
    pub hard_iron_t: Vector3,
}

#[derive(Clone, Copy, Debug)]
pub struct Magnetometer {
    pub parameters: MagnetometerParameters,
    noise: TriadNoise,
}

/// The noiseless field at the sensor, its axes, tesla.
pub fn ideal_field(input: &SensorInput, mounting: &Mounting, world: &World) -> Vector3 {
    mounting.to_sensor(&(input.rotation.transpose() * world.magnetic_field_ned_t))
}

impl Magnetometer {
    pub fn new(p: MagnetometerParameters, h_s: f64, rng: &mut Rng) -> Self {
        Self {
            parameters: p,
            noise: TriadNoise::new(p.noise, p.hard_iron_t, h_s, rng),
        }
    }

    pub fn variance(&self) -> f64 {
        self.noise.variance()
    }

    pub fn measure(
        &mut self,
        input: &SensorInput,
        mounting: &Mounting,
        world: &World,
        bias: &Vector3,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> Reading {
        let m = ideal_field(input, mounting, world);
        Reading::Magnetometer {
            field_t: self.noise.measure(&m, bias, noise_scale, rng),
        }
    }
}
