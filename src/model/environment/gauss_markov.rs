//! First-order Gauss-Markov process x' + mu x = w (42)-(45), discretised exactly.
//!
//! Over any interval h the exact transition is
//! x(t+h) = e^{-mu h} x(t) + sigma sqrt((1 - e^{-2 mu h}) / (2 mu)) xi, xi ~ N(0, 1)
//! (sigma sqrt(h) for mu = 0, a random walk), so the statistics do not depend on the step:
//! stationary variance sigma^2 / (2 mu), correlation time 1/mu.

use crate::model::rng::Rng;

/// A Gauss-Markov deviation `x` about `mean`, the sum held in [min, max].
#[derive(Clone, Debug, PartialEq)]
pub struct GaussMarkov {
    /// mu >= 0, 1/s.
    pub mu_per_s: f64,
    /// White-noise intensity sigma, units / sqrt(s).
    pub sigma: f64,
    pub mean: f64,
    pub min: f64,
    pub max: f64,
    x: f64,
}

impl GaussMarkov {
    /// Starts at the mean (x = 0).
    pub fn new(mean: f64, mu_per_s: f64, sigma: f64, min: f64, max: f64) -> Self {
        Self {
            mu_per_s,
            sigma,
            mean,
            min,
            max,
            x: 0.0,
        }
    }

    /// The current value, mean + x, in [min, max].
    #[inline]
    pub fn value(&self) -> f64 {
        self.mean + self.x
    }

    /// Stationary standard deviation sigma / sqrt(2 mu) (infinite for a random walk).
    pub fn stationary_std(&self) -> f64 {
        self.sigma / (2.0 * self.mu_per_s).sqrt()
    }

    /// Advance by `h_s` >= 0 seconds. Saturation clamps the state, as Fossen's (42) with limits.
    #[inline]
    pub fn advance(&mut self, h_s: f64, rng: &mut Rng) {
        if h_s <= 0.0 || self.sigma == 0.0 && self.mu_per_s == 0.0 {
            return;
        }
        let mu = self.mu_per_s;
        let (phi, std) = if mu * h_s > 1e-12 {
            let phi = (-mu * h_s).exp();
            (phi, self.sigma * ((1.0 - phi * phi) / (2.0 * mu)).sqrt())
        } else {
            // mu h -> 0: the random walk limit.
            (1.0 - mu * h_s, self.sigma * h_s.sqrt())
        };
        let x = phi * self.x + std * rng.normal();
        self.x = (self.mean + x).clamp(self.min, self.max) - self.mean;
    }

    /// Set the state (e.g. carry it over to a rebuilt environment).
    pub fn set_value(&mut self, value: f64) {
        self.x = value.clamp(self.min, self.max) - self.mean;
    }
}
