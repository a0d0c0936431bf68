//! Doppler velocity log, bottom track: v_s = R_bs^T (v + omega x r), the velocity over
//! ground at the DVL in its axes, m/s. Lock only while the seabed lies within range:
//! altitude = water depth - the DVL's depth, in [min_range_m, max_range_m].

use super::noise::{NoiseParameters, TriadNoise};
use super::{Mounting, Reading, SensorInput, World};
use crate::model::rng::Rng;
use crate::model::Vector3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DvlParameters {
    /// m/s.
    pub noise: NoiseParameters,
    pub min_range_m: f64,
    pub max_range_m: f64,
}

#[derive(Clone, Copy, Debug)]
pub struct Dvl {
    pub parameters: DvlParameters,
    noise: TriadNoise,
}

impl Dvl {
    pub fn new(p: DvlParameters, h_s: f64, rng: &mut Rng) -> Self {
        Self {
            parameters: p,
            noise: TriadNoise::new(p.noise, Vector3::zeros(), h_s, rng),
        }
    }

    pub fn variance(&self) -> f64 {
        self.noise.variance()
    }

    /// Altitude above the seabed, m (None without a water depth).
    pub fn altitude_m(input: &SensorInput, mounting: &Mounting, world: &World) -> Option<f64> {
        world
            .water_depth_m
            .map(|d| d - mounting.position_ned(input).z)
    }

    /// One sample: the reading and whether the DVL has bottom lock (the noise processes
    /// advance either way, so a lost lock shifts no later sample).
    pub fn measure(
        &mut self,
        input: &SensorInput,
        mounting: &Mounting,
        world: &World,
        bias: &Vector3,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> (Reading, bool) {
        let v = mounting.to_sensor(&mounting.velocity_body(input));
        let lock = Self::altitude_m(input, mounting, world)
            .is_some_and(|a| a >= self.parameters.min_range_m && a <= self.parameters.max_range_m);
        let velocity_mps = self.noise.measure(&v, bias, noise_scale, rng);
        (Reading::Dvl { velocity_mps }, lock)
    }
}
