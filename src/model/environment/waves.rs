//! OWNER: environment (issue 3). Spectra -> wave components; elevation at a point.

/// One harmonic component of the sea, in NED.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaveComponent {
    /// Wave frequency (not encounter), rad/s.
    pub omega_rad_s: f64,
    /// Amplitude A_k, m (spreading weight included).
    pub amplitude_m: f64,
    /// Direction the component travels TOWARD, rad clockwise from North.
    pub direction_to_rad: f64,
    /// Wave number, rad/m (deep water: omega^2/g).
    pub wavenumber_rad_m: f64,
    /// Random phase epsilon_k, rad.
    pub phase_rad: f64,
}
