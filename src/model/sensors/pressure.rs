//! Pressure (depth) sensor: p = p_atm + rho g z_s, z_s the sensor's depth below the mean
//! surface (D = 0; out of the water it reads p_atm), Pa, with noise and quantisation.

use super::noise::{AxisNoise, NoiseParameters};
use super::{Mounting, Reading, SensorInput, World};
use crate::model::rng::Rng;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PressureParameters {
    /// Pa.
    pub noise: NoiseParameters,
}

#[derive(Clone, Copy, Debug)]
pub struct PressureSensor {
    noise: AxisNoise,
}

/// The noiseless absolute pressure at the sensor, Pa.
pub fn ideal_pressure(input: &SensorInput, mounting: &Mounting, world: &World) -> f64 {
    let depth = mounting.position_ned(input).z.max(0.0);
    world.atmospheric_pressure_pa + world.water_density_kg_m3 * world.gravity_mps2 * depth
}

impl PressureSensor {
    pub fn new(p: PressureParameters, h_s: f64, rng: &mut Rng) -> Self {
        Self {
            noise: AxisNoise::new(p.noise, h_s, rng),
        }
    }

    pub fn variance(&self) -> f64 {
        self.noise.parameters().variance()
    }

    pub fn measure(
        &mut self,
        input: &SensorInput,
        mounting: &Mounting,
        world: &World,
        bias: f64,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> Reading {
        let p = ideal_pressure(input, mounting, world);
        Reading::Pressure {
            pressure_pa: self.noise.measure(p, bias, noise_scale, rng),
        }
    }
}
