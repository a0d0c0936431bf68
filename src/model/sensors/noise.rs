//! Noise processes of one measured axis, in the measured quantity's own unit, and their sum
//! over a triad (three axes with one data sheet).
//!
//! Per axis and sample (h = 1 / rate, w ~ N(0, 1) drawn from the sensor's own stream):
//! - white noise: sigma_d = N / sqrt(h) for a density N (unit/sqrt(Hz)), or sigma_d given;
//! - first-order Gauss-Markov bias (bias instability), exact discretisation:
//!   b_{k+1} = phi b_k + sigma_b sqrt(1 - phi^2) w_k, phi = exp(-h / T_c), started in its
//!   stationary distribution;
//! - bias random walk of density K (unit sqrt(Hz)): c_{k+1} = c_k + K sqrt(h) w_k;
//! - turn-on bias and scale-factor error, drawn once per run;
//! - output = (1 + s) x + b_on + b_fixed + b_gm + c + n_white, then rounded to the
//!   resolution (quantisation) and clipped at +-range (saturation).

use crate::model::rng::Rng;
use crate::model::Vector3;

/// The data sheet of one axis, SI in the measured quantity's unit (all >= 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoiseParameters {
    /// White noise per sample, unit (already includes the sample rate).
    pub white_sigma: f64,
    /// Gauss-Markov bias steady-state sigma, unit (0: none).
    pub bias_sigma: f64,
    /// Gauss-Markov correlation time, s.
    pub bias_correlation_s: f64,
    /// Bias random-walk density, unit * sqrt(Hz) (unit/s/sqrt(Hz) of the bias rate).
    pub random_walk: f64,
    /// Turn-on bias sigma, unit, drawn once per run.
    pub turn_on_bias_sigma: f64,
    /// Scale-factor error sigma, relative (1e-3 = 0.1 %), drawn once per run.
    pub scale_factor_sigma: f64,
    /// Saturation, +-unit (0: none).
    pub range: f64,
    /// Quantisation step, unit (0: none).
    pub resolution: f64,
}

impl NoiseParameters {
    /// The variance the white noise, the bias processes and the quantisation add to one
    /// sample (what the ROS covariances report; the turn-on bias and scale factor are
    /// unknown constants of the run and included as their variance too).
    pub fn variance(&self) -> f64 {
        self.white_sigma * self.white_sigma
            + self.bias_sigma * self.bias_sigma
            + self.turn_on_bias_sigma * self.turn_on_bias_sigma
            + self.resolution * self.resolution / 12.0
    }
}

/// One axis's noise state.
#[derive(Clone, Copy, Debug, Default)]
pub struct AxisNoise {
    p: NoiseParameters,
    /// exp(-h / T_c) and the drive sigma_b sqrt(1 - phi^2).
    phi: f64,
    drive: f64,
    /// K sqrt(h).
    walk_step: f64,
    turn_on_bias: f64,
    scale_factor: f64,
    gauss_markov: f64,
    random_walk: f64,
}

impl AxisNoise {
    /// The axis at sample interval `h_s`; the turn-on bias, the scale factor and the
    /// Gauss-Markov start are drawn from `rng` here.
    pub fn new(p: NoiseParameters, h_s: f64, rng: &mut Rng) -> Self {
        let (phi, drive) = if p.bias_sigma > 0.0 && p.bias_correlation_s > 0.0 {
            let phi = (-h_s / p.bias_correlation_s).exp();
            (phi, p.bias_sigma * (1.0 - phi * phi).sqrt())
        } else {
            (0.0, 0.0)
        };
        let turn_on_bias = p.turn_on_bias_sigma * rng.normal();
        let scale_factor = p.scale_factor_sigma * rng.normal();
        let gauss_markov = if drive > 0.0 {
            p.bias_sigma * rng.normal()
        } else {
            0.0
        };
        Self {
            p,
            phi,
            drive,
            walk_step: p.random_walk * h_s.sqrt(),
            turn_on_bias,
            scale_factor,
            gauss_markov,
            random_walk: 0.0,
        }
    }

    pub fn parameters(&self) -> &NoiseParameters {
        &self.p
    }

    /// The bias in force (turn-on + Gauss-Markov + random walk), unit.
    pub fn bias(&self) -> f64 {
        self.turn_on_bias + self.gauss_markov + self.random_walk
    }

    /// Measure `truth` (one sample): advances the bias processes, adds `extra_bias`, white
    /// noise scaled by `noise_scale`, quantises and saturates. The draws per call are fixed
    /// (one for each process the data sheet has), so a fault never shifts the stream.
    #[inline]
    pub fn measure(&mut self, truth: f64, extra_bias: f64, noise_scale: f64, rng: &mut Rng) -> f64 {
        let mut y = (1.0 + self.scale_factor) * truth + self.bias() + extra_bias;
        if self.p.white_sigma > 0.0 {
            y += noise_scale * self.p.white_sigma * rng.normal();
        }
        if self.drive > 0.0 {
            self.gauss_markov = self.phi * self.gauss_markov + self.drive * rng.normal();
        }
        if self.walk_step > 0.0 {
            self.random_walk += self.walk_step * rng.normal();
        }
        if self.p.resolution > 0.0 {
            y = (y / self.p.resolution).round() * self.p.resolution;
        }
        if self.p.range > 0.0 {
            y = y.clamp(-self.p.range, self.p.range);
        }
        y
    }
}

/// Three axes with one data sheet (an accelerometer, a gyro, a magnetometer triad).
#[derive(Clone, Copy, Debug, Default)]
pub struct TriadNoise {
    pub axes: [AxisNoise; 3],
    /// A constant offset per axis (e.g. a magnetometer's hard iron), unit.
    pub fixed_bias: Vector3,
}

impl TriadNoise {
    pub fn new(p: NoiseParameters, fixed_bias: Vector3, h_s: f64, rng: &mut Rng) -> Self {
        Self {
            axes: [
                AxisNoise::new(p, h_s, rng),
                AxisNoise::new(p, h_s, rng),
                AxisNoise::new(p, h_s, rng),
            ],
            fixed_bias,
        }
    }

    #[inline]
    pub fn measure(
        &mut self,
        truth: &Vector3,
        extra_bias: &Vector3,
        noise_scale: f64,
        rng: &mut Rng,
    ) -> Vector3 {
        let mut out = Vector3::zeros();
        for i in 0..3 {
            out[i] = self.axes[i].measure(
                truth[i],
                self.fixed_bias[i] + extra_bias[i],
                noise_scale,
                rng,
            );
        }
        out
    }

    /// Per-axis variance of a sample (the same on each axis).
    pub fn variance(&self) -> f64 {
        self.axes[0].parameters().variance()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_markov_variance_and_lag_one_correlation() {
        let p = NoiseParameters {
            bias_sigma: 0.5,
            bias_correlation_s: 2.0,
            ..Default::default()
        };
        let h = 0.1;
        let mut rng = Rng::new(3);
        let mut a = AxisNoise::new(p, h, &mut rng);
        let n = 400_000;
        let (mut s2, mut s11, mut prev) = (0.0, 0.0, a.measure(0.0, 0.0, 1.0, &mut rng));
        for _ in 0..n {
            let y = a.measure(0.0, 0.0, 1.0, &mut rng);
            s2 += y * y;
            s11 += y * prev;
            prev = y;
        }
        let var = s2 / n as f64;
        let rho = s11 / s2;
        // 400,000 samples at T_c / h = 20: ~10,000 independent ones, 1.4 % on the variance.
        assert!((var / 0.25 - 1.0).abs() < 0.06, "var {var}");
        assert!((rho - (-h / 2.0f64).exp()).abs() < 2e-3, "rho {rho}");
    }

    #[test]
    fn quantisation_and_saturation() {
        let p = NoiseParameters {
            resolution: 0.25,
            range: 1.0,
            ..Default::default()
        };
        let mut rng = Rng::new(1);
        let mut a = AxisNoise::new(p, 0.01, &mut rng);
        assert_eq!(a.measure(0.3, 0.0, 1.0, &mut rng), 0.25);
        assert_eq!(a.measure(0.4, 0.0, 1.0, &mut rng), 0.5);
        assert_eq!(a.measure(7.0, 0.0, 1.0, &mut rng), 1.0);
        assert_eq!(a.measure(-7.0, 0.0, 1.0, &mut rng), -1.0);
    }
}
