//! Wind, wave and current configuration.
//!
//! Contract (keep the names; add fields and functions freely):
//! - `EnvironmentConfig`: the scenario's `environment:` section (wind, waves, current).
//! - `VesselWindConfig`: a vessel file's `wind:` section (coefficient model, areas).
//! - `build_environment(...)`: validated config -> `model::environment::Environment`.
//!
//! # The scenario's `environment:` section
//! Every sub-section is optional (absent = none of it). Degrees only here, in keys ending
//! `_deg`; wind and waves say where they come FROM, the current where it flows TO.
//! ```yaml
//! environment:
//!   wind:
//!     speed_mps: 12.0            # mean wind speed at 10 m
//!     direction_from_deg: 45.0   # where the wind comes FROM, clockwise from North
//!     air_density_kg_m3: 1.224   # default 1.224
//!     gusts:                     # optional gust spectrum, as a sum of harmonics
//!       spectrum: norsok         # norsok | harris
//!       n_frequencies: 50        # default 50, log-spaced bins
//!       frequency_min_hz: 0.001  # default 0.001
//!       frequency_max_hz: 0.5    # default 0.5
//!       # harris only: length_scale_m (default 1800), surface_drag_coefficient (0.0026)
//!     direction_wander:          # optional Gauss-Markov wander of the direction
//!       mu_per_s: 0.01           # 1 / correlation time
//!       sigma_deg_per_sqrt_s: 0.5  # noise intensity (stationary std = sigma / sqrt(2 mu))
//!   waves:
//!     spectrum: jonswap          # pierson_moskowitz | ittc | jonswap | torsethaugen | jonswap_fetch
//!     hs_m: 3.0                  # significant wave height
//!     tp_s: 9.0                  # peak period; or w0_rad_s (jonswap, torsethaugen);
//!                                # ittc: one of tp_s (= T0), t1_s, tz_s;
//!                                # pierson_moskowitz: wind_speed_20m_mps or hs_m alone;
//!                                # jonswap_fetch: wind_speed_10m_mps and fetch_m only
//!     gamma: 3.3                 # jonswap peak enhancement in [1, 7], default 3.3
//!     direction_from_deg: 200.0  # mean direction the waves come FROM
//!     n_frequencies: 200         # default 200; one random frequency inside each bin
//!     omega_min_rad_s: 0.3       # optional; default: the band holding 99.7% of m0
//!     omega_max_rad_s: 2.5
//!     spreading:                 # optional; absent = long-crested
//!       s: 1.0                   # cos-2s: D(mu) ~ cos^(2s)(mu), |mu| < 90 deg
//!       n_directions: 10         # default 10 (components = n_frequencies x n_directions)
//!   current:
//!     speed_mps: 0.5             # V_c
//!     direction_to_deg: 90.0     # beta_c: where the water flows TO
//!     angle_of_attack_deg: 0.0   # optional; present = the 3-D model (46)-(49)
//!     gauss_markov:              # optional (42)-(45); absent = constant
//!       speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.005, min_mps: 0.0, max_mps: 1.0}
//!       direction: {mu_per_s: 0.001, sigma_deg_per_sqrt_s: 0.1}
//!       angle_of_attack: {mu_per_s: 0.01, sigma_deg_per_sqrt_s: 0.05}
//! ```
//! The Gauss-Markov processes run about the configured values (mu > 0 pulls back to them,
//! mu = 0 is a random walk), so with `speed_mps: 0` the speed is Fossen's (42) exactly.
//!
//! # A vessel file's `wind:` section
//! ```yaml
//! wind:
//!   frontal_area_m2: 160.7          # A_Fw
//!   lateral_area_m2: 434.8          # A_Lw
//!   length_overall_m: 55.0          # L_oa
//!   lateral_centroid_height_m: 5.1  # s_H = H_Lw, centroid of A_Lw above the waterline
//!   lateral_centroid_x_m: 1.48      # s_L, centroid of A_Lw forward of midships (Blendermann)
//!   frontal_centroid_height_m: 4.0  # H_Fw (tables only)
//!   coefficients:
//!     model: blendermann            # blendermann | isherwood | table
//!     vessel_class: research_vessel # name or number 1..17 (see BLENDERMANN_CLASSES)
//!   # model: isherwood, with beam_m, superstructure_lateral_area_m2, lateral_perimeter_m,
//!   #   lateral_centroid_from_bow_m, mast_groups
//!   # model: table, with symmetric: true (rows on 0..180 deg, mirrored) or false (a full
//!   #   turn, e.g. -180..180), rows: [{angle_deg: 0, cx: -0.6, cy: 0, cz: 0, ck: 0, cm: 0, cn: 0}, ...]
//! ```
//! The relative wind angle is Fossen's gamma_rw: 0 on the bow, +90 deg wind from port.
//!
//! # A vessel file's zero-speed current load (optional, DP-type models)
//! `VesselCurrentLoadConfig`, e.g. under a vessel key `current_load:`:
//! ```yaml
//! current_load:
//!   frontal_area_m2: 120.0    # A_Fc (underwater)
//!   lateral_area_m2: 400.0    # A_Lc
//!   length_overall_m: 50.0
//!   water_density_kg_m3: 1025.0
//!   symmetric: true
//!   rows: [{angle_deg: 0, cx: -0.07, cy: 0, cn: 0}, {angle_deg: 90, cx: 0, cy: 0.6, cn: 0.02},
//!          {angle_deg: 180, cx: 0.08, cy: 0, cn: 0}]
//! ```

use std::f64::consts::PI;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use serde_yaml::Value;

use super::limits::{self as lim, Range};
use super::ConfigError;
use crate::model::environment::current::{CurrentModel, ZeroSpeedCurrentLoad};
use crate::model::environment::gauss_markov::GaussMarkov;
use crate::model::environment::gusts::{GustField, GustSpectrum};
use crate::model::environment::rao::VesselRaos;
use crate::model::environment::spectra::{WaveSpectrum, GRAVITY_M_S2};
use crate::model::environment::waves::{SeaState, Spreading, WaveField};
use crate::model::environment::wind::{WindModel, AIR_DENSITY_KG_M3};
use crate::model::environment::wind_coefficients::{
    blendermann_class, Blendermann, CoefficientTable, Isherwood, WindAreas, WindCoefficients,
    BLENDERMANN_CLASSES,
};
use crate::model::environment::Environment;
use crate::model::rng::Rng;

fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

/// The scenario's `environment:` section. Empty means calm.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Start-up ramp, s: wind and current speeds and wave amplitudes build up from 0 over
    /// this time with (1 - cos(pi t / ramp_s)) / 2 (0: full strength at once).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub ramp_s: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waves: Option<WavesConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<CurrentConfig>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn default_air_density() -> f64 {
    AIR_DENSITY_KG_M3
}

/// `environment.wind`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Mean wind speed at 10 m, m/s.
    pub speed_mps: f64,
    /// Where the wind comes FROM, deg clockwise from North.
    #[serde(default)]
    pub direction_from_deg: f64,
    #[serde(default = "default_air_density")]
    pub air_density_kg_m3: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gusts: Option<GustConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction_wander: Option<AngleGaussMarkovConfig>,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GustSpectrumKind {
    Harris,
    Norsok,
}

fn default_gust_n() -> usize {
    50
}
fn default_gust_fmin() -> f64 {
    0.001
}
fn default_gust_fmax() -> f64 {
    0.5
}

/// `environment.wind.gusts`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GustConfig {
    pub spectrum: GustSpectrumKind,
    #[serde(default = "default_gust_n")]
    pub n_frequencies: usize,
    #[serde(default = "default_gust_fmin")]
    pub frequency_min_hz: f64,
    #[serde(default = "default_gust_fmax")]
    pub frequency_max_hz: f64,
    /// Harris only (default 1800 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_scale_m: Option<f64>,
    /// Harris only (default 0.0026).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_drag_coefficient: Option<f64>,
}

/// A Gauss-Markov process on an angle: mu (1/s) and the noise intensity in deg/sqrt(s).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AngleGaussMarkovConfig {
    pub mu_per_s: f64,
    pub sigma_deg_per_sqrt_s: f64,
}

/// A Gauss-Markov process on the current speed, held in [min_mps, max_mps].
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpeedGaussMarkovConfig {
    pub mu_per_s: f64,
    pub sigma_mps_per_sqrt_s: f64,
    #[serde(default)]
    pub min_mps: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_mps: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumKind {
    PiersonMoskowitz,
    Ittc,
    Jonswap,
    Torsethaugen,
    JonswapFetch,
}

impl SpectrumKind {
    fn name(self) -> &'static str {
        match self {
            Self::PiersonMoskowitz => "pierson_moskowitz",
            Self::Ittc => "ittc",
            Self::Jonswap => "jonswap",
            Self::Torsethaugen => "torsethaugen",
            Self::JonswapFetch => "jonswap_fetch",
        }
    }
}

fn default_n_frequencies() -> usize {
    200
}

/// `environment.waves`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WavesConfig {
    pub spectrum: SpectrumKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hs_m: Option<f64>,
    /// Peak (modal) period T0 = 2 pi / w0, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tp_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w0_rad_s: Option<f64>,
    /// ITTC only: mean period T1, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t1_s: Option<f64>,
    /// ITTC only: zero-crossing period Tz, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tz_s: Option<f64>,
    /// Pierson-Moskowitz only: wind speed at 20 m, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_speed_20m_mps: Option<f64>,
    /// jonswap_fetch only: wind speed at 10 m (m/s) and fetch (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_speed_10m_mps: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fetch_m: Option<f64>,
    /// JONSWAP only, default 3.3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// Mean direction the waves come FROM, deg clockwise from North.
    #[serde(default)]
    pub direction_from_deg: f64,
    #[serde(default = "default_n_frequencies")]
    pub n_frequencies: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_min_rad_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_max_rad_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spreading: Option<SpreadingConfig>,
}

fn default_s() -> f64 {
    1.0
}
fn default_n_directions() -> usize {
    10
}

/// `environment.waves.spreading`: cos-2s.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpreadingConfig {
    #[serde(default = "default_s")]
    pub s: f64,
    #[serde(default = "default_n_directions")]
    pub n_directions: usize,
}

/// `environment.current`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CurrentConfig {
    #[serde(default)]
    pub speed_mps: f64,
    /// beta_c: where the water flows TO, deg clockwise from North.
    #[serde(default)]
    pub direction_to_deg: f64,
    /// alpha_c; present selects the 3-D model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_of_attack_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub gauss_markov: CurrentGaussMarkovConfig,
}

/// `environment.current.gauss_markov`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CurrentGaussMarkovConfig {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<SpeedGaussMarkovConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<AngleGaussMarkovConfig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_of_attack: Option<AngleGaussMarkovConfig>,
}

/// A Blendermann vessel class, by name or number 1..=17.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum VesselClassRef {
    Number(u32),
    Name(String),
}

/// One row of a user coefficient table (omitted coefficients are 0).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CoefficientRow {
    pub angle_deg: f64,
    #[serde(default)]
    pub cx: f64,
    #[serde(default)]
    pub cy: f64,
    #[serde(default)]
    pub cz: f64,
    #[serde(default)]
    pub ck: f64,
    #[serde(default)]
    pub cm: f64,
    #[serde(default)]
    pub cn: f64,
}

/// `wind.coefficients` of a vessel file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum WindCoefficientsConfig {
    Blendermann {
        vessel_class: VesselClassRef,
    },
    Isherwood {
        beam_m: f64,
        superstructure_lateral_area_m2: f64,
        lateral_perimeter_m: f64,
        lateral_centroid_from_bow_m: f64,
        mast_groups: f64,
    },
    Table {
        symmetric: bool,
        rows: Vec<CoefficientRow>,
    },
}

/// A vessel file's `wind:` section: how wind loads are computed for this hull.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselWindConfig {
    pub coefficients: WindCoefficientsConfig,
    /// A_Fw, m^2.
    pub frontal_area_m2: f64,
    /// A_Lw, m^2.
    pub lateral_area_m2: f64,
    /// L_oa, m.
    pub length_overall_m: f64,
    /// s_H = H_Lw: centroid of A_Lw above the waterline, m.
    #[serde(default)]
    pub lateral_centroid_height_m: f64,
    /// s_L: centroid of A_Lw forward of midships, m (Blendermann's yaw lever).
    #[serde(default)]
    pub lateral_centroid_x_m: f64,
    /// H_Fw: centroid of A_Fw above the waterline, m (tables' pitch lever).
    #[serde(default)]
    pub frontal_centroid_height_m: f64,
}

impl Default for VesselWindConfig {
    /// A placeholder (Blendermann research vessel, zero areas): validation refuses it
    /// until the areas are set.
    fn default() -> Self {
        Self {
            coefficients: WindCoefficientsConfig::Blendermann {
                vessel_class: VesselClassRef::Name("research_vessel".into()),
            },
            frontal_area_m2: 0.0,
            lateral_area_m2: 0.0,
            length_overall_m: 0.0,
            lateral_centroid_height_m: 0.0,
            lateral_centroid_x_m: 0.0,
            frontal_centroid_height_m: 0.0,
        }
    }
}

/// One row of a zero-speed current coefficient table.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CurrentCoefficientRow {
    pub angle_deg: f64,
    #[serde(default)]
    pub cx: f64,
    #[serde(default)]
    pub cy: f64,
    #[serde(default)]
    pub cn: f64,
}

fn default_water_density() -> f64 {
    crate::model::environment::current::WATER_DENSITY_KG_M3
}

/// A vessel's zero-speed current coefficients (39)-(41), for DP-type models.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VesselCurrentLoadConfig {
    /// A_Fc, A_Lc: frontal and lateral projected underwater areas, m^2.
    pub frontal_area_m2: f64,
    pub lateral_area_m2: f64,
    pub length_overall_m: f64,
    #[serde(default = "default_water_density")]
    pub water_density_kg_m3: f64,
    pub symmetric: bool,
    pub rows: Vec<CurrentCoefficientRow>,
}

// ---------------------------------------------------------------------------------------
// Validation and building.

/// Where errors point: the file, its text, and the key-path prefix of the section.
struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
    prefix: &'a str,
}

impl Ctx<'_> {
    fn err(&self, key: &str, msg: impl Into<String>) -> ConfigError {
        let path = if key.is_empty() {
            self.prefix.to_string()
        } else {
            format!("{}.{}", self.prefix, key)
        };
        ConfigError::at(self.file, self.text, &path, msg)
    }

    fn positive(&self, key: &str, x: f64) -> Result<f64, ConfigError> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(key, format!("expected a finite number > 0, got {x}")))
        }
    }

    fn non_negative(&self, key: &str, x: f64) -> Result<f64, ConfigError> {
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(key, format!("expected a finite number >= 0, got {x}")))
        }
    }

    fn finite(&self, key: &str, x: f64) -> Result<f64, ConfigError> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(key, format!("expected a finite number, got {x}")))
        }
    }

    /// `x` inside its physical `range`, else the key, the value and the range.
    fn within(&self, key: &str, x: f64, range: &Range) -> Result<f64, ConfigError> {
        range.check(x).map_err(|m| self.err(key, m))
    }

    fn count(&self, key: &str, n: usize, max: usize) -> Result<usize, ConfigError> {
        if (1..=max).contains(&n) {
            Ok(n)
        } else {
            Err(self.err(key, format!("expected an integer in 1..={max}, got {n}")))
        }
    }

    fn unused(&self, key: &str, present: bool, why: &str) -> Result<(), ConfigError> {
        if present {
            Err(self.err(key, format!("not used {why}; remove it")))
        } else {
            Ok(())
        }
    }
}

fn angle_process(
    ctx: &Ctx,
    key: &str,
    mean_rad: f64,
    cfg: Option<&AngleGaussMarkovConfig>,
) -> Result<GaussMarkov, ConfigError> {
    let (mu, sigma) = match cfg {
        None => (0.0, 0.0),
        Some(c) => (
            ctx.within(
                &format!("{key}.mu_per_s"),
                c.mu_per_s,
                &lim::GAUSS_MARKOV_MU_PER_S,
            )?,
            ctx.within(
                &format!("{key}.sigma_deg_per_sqrt_s"),
                c.sigma_deg_per_sqrt_s,
                &lim::GAUSS_MARKOV_SIGMA_DEG,
            )?
            .to_radians(),
        ),
    };
    Ok(GaussMarkov::new(
        mean_rad,
        mu,
        sigma,
        f64::NEG_INFINITY,
        f64::INFINITY,
    ))
}

fn build_spectrum(ctx: &Ctx, w: &WavesConfig) -> Result<WaveSpectrum, ConfigError> {
    let kind = w.spectrum.name();
    let not_for = format!("by the {kind} spectrum");
    let hs = |ctx: &Ctx| -> Result<f64, ConfigError> {
        match w.hs_m {
            None => Err(ctx.err("hs_m", format!("the {kind} spectrum needs hs_m (m)"))),
            Some(h) => ctx.within("hs_m", h, &lim::WAVE_HS_M),
        }
    };
    // The one period-like key that gives the spectrum's frequency scale.
    let peak = |ctx: &Ctx| -> Result<(f64, &'static str), ConfigError> {
        match (w.tp_s, w.w0_rad_s) {
            (Some(_), Some(_)) => Err(ctx.err("w0_rad_s", "give tp_s or w0_rad_s, not both")),
            (Some(t), None) => Ok((
                2.0 * PI / ctx.within("tp_s", t, &lim::WAVE_PERIOD_S)?,
                "tp_s",
            )),
            (None, Some(w0)) => Ok((
                ctx.within("w0_rad_s", w0, &lim::WAVE_FREQUENCY_RAD_S)?,
                "w0_rad_s",
            )),
            (None, None) => Err(ctx.err(
                "tp_s",
                format!("the {kind} spectrum needs tp_s (s) or w0_rad_s (rad/s)"),
            )),
        }
    };
    let refuse = |key: &str, msg: String| ctx.err(key, msg);
    if w.spectrum != SpectrumKind::JonswapFetch {
        ctx.unused(
            "wind_speed_10m_mps",
            w.wind_speed_10m_mps.is_some(),
            &not_for,
        )?;
        ctx.unused("fetch_m", w.fetch_m.is_some(), &not_for)?;
    }
    match w.spectrum {
        SpectrumKind::JonswapFetch => {
            for (key, present) in [
                ("hs_m", w.hs_m.is_some()),
                ("tp_s", w.tp_s.is_some()),
                ("w0_rad_s", w.w0_rad_s.is_some()),
                ("t1_s", w.t1_s.is_some()),
                ("tz_s", w.tz_s.is_some()),
                ("wind_speed_20m_mps", w.wind_speed_20m_mps.is_some()),
                ("gamma", w.gamma.is_some()),
            ] {
                ctx.unused(key, present, &not_for)?;
            }
            let v = w.wind_speed_10m_mps.ok_or_else(|| {
                ctx.err(
                    "wind_speed_10m_mps",
                    "jonswap_fetch needs wind_speed_10m_mps (m/s)",
                )
            })?;
            let f = w
                .fetch_m
                .ok_or_else(|| ctx.err("fetch_m", "jonswap_fetch needs fetch_m (m)"))?;
            let v = ctx.within("wind_speed_10m_mps", v, &lim::WIND_SPEED_POSITIVE_MPS)?;
            let f = ctx.within("fetch_m", f, &lim::FETCH_M)?;
            WaveSpectrum::jonswap_fetch(v, f).map_err(|e| refuse("fetch_m", e))
        }
        SpectrumKind::PiersonMoskowitz => {
            ctx.unused("tp_s", w.tp_s.is_some(), &not_for)?;
            ctx.unused("w0_rad_s", w.w0_rad_s.is_some(), &not_for)?;
            ctx.unused("t1_s", w.t1_s.is_some(), &not_for)?;
            ctx.unused("tz_s", w.tz_s.is_some(), &not_for)?;
            ctx.unused("gamma", w.gamma.is_some(), &not_for)?;
            let v20 = match (w.wind_speed_20m_mps, w.hs_m) {
                (Some(v), None) => {
                    ctx.within("wind_speed_20m_mps", v, &lim::WIND_SPEED_POSITIVE_MPS)?
                }
                (None, Some(h)) => {
                    // Hs = 2 sqrt(A / B) for S = A w^-5 exp(-B w^-4).
                    let h = ctx.within("hs_m", h, &lim::WAVE_HS_M)?;
                    let b = 4.0 * 8.1e-3 * GRAVITY_M_S2.powi(2) / (h * h);
                    GRAVITY_M_S2 / (b / 0.74).powf(0.25)
                }
                (Some(_), Some(_)) => {
                    return Err(ctx.err(
                        "hs_m",
                        "pierson_moskowitz takes wind_speed_20m_mps or hs_m, not both",
                    ))
                }
                (None, None) => {
                    return Err(ctx.err(
                        "wind_speed_20m_mps",
                        "pierson_moskowitz needs wind_speed_20m_mps (m/s) or hs_m (m)",
                    ))
                }
            };
            WaveSpectrum::pierson_moskowitz(v20).map_err(|e| refuse("wind_speed_20m_mps", e))
        }
        SpectrumKind::Ittc => {
            ctx.unused("w0_rad_s", w.w0_rad_s.is_some(), &not_for)?;
            ctx.unused("gamma", w.gamma.is_some(), &not_for)?;
            ctx.unused(
                "wind_speed_20m_mps",
                w.wind_speed_20m_mps.is_some(),
                &not_for,
            )?;
            let h = hs(ctx)?;
            for (key, t) in [("tp_s", w.tp_s), ("t1_s", w.t1_s), ("tz_s", w.tz_s)] {
                if let Some(t) = t {
                    ctx.within(key, t, &lim::WAVE_PERIOD_S)?;
                }
            }
            match (w.tp_s, w.t1_s, w.tz_s) {
                (Some(t), None, None) => WaveSpectrum::ittc_t0(h, t).map_err(|e| refuse("tp_s", e)),
                (None, Some(t), None) => WaveSpectrum::ittc_t1(h, t).map_err(|e| refuse("t1_s", e)),
                (None, None, Some(t)) => WaveSpectrum::ittc_tz(h, t).map_err(|e| refuse("tz_s", e)),
                (None, None, None) => Err(ctx.err(
                    "tp_s",
                    "the ittc spectrum needs one period: tp_s (modal T0), t1_s or tz_s",
                )),
                _ => Err(ctx.err(
                    "tp_s",
                    "the ittc spectrum takes exactly one of tp_s, t1_s, tz_s",
                )),
            }
        }
        SpectrumKind::Jonswap | SpectrumKind::Torsethaugen => {
            ctx.unused("t1_s", w.t1_s.is_some(), &not_for)?;
            ctx.unused("tz_s", w.tz_s.is_some(), &not_for)?;
            ctx.unused(
                "wind_speed_20m_mps",
                w.wind_speed_20m_mps.is_some(),
                &not_for,
            )?;
            let h = hs(ctx)?;
            let (w0, key) = peak(ctx)?;
            if w.spectrum == SpectrumKind::Jonswap {
                let gamma = w.gamma.unwrap_or(3.3);
                if !(1.0..=7.0).contains(&gamma) {
                    return Err(ctx.err(
                        "gamma",
                        format!("expected the JONSWAP peak enhancement in [1, 7], got {gamma}"),
                    ));
                }
                WaveSpectrum::jonswap(h, w0, gamma).map_err(|e| refuse(key, e))
            } else {
                ctx.unused("gamma", w.gamma.is_some(), &not_for)?;
                WaveSpectrum::torsethaugen(h, w0).map_err(|e| refuse(key, e))
            }
        }
    }
}

fn build_sea_state(ctx: &Ctx, w: &WavesConfig) -> Result<SeaState, ConfigError> {
    let spectrum = build_spectrum(ctx, w)?;
    ctx.within(
        "direction_from_deg",
        w.direction_from_deg,
        &lim::DIRECTION_DEG,
    )?;
    let n = ctx.count("n_frequencies", w.n_frequencies, 10_000)?;
    let (lo_default, hi_default) = spectrum.energy_band();
    let lo = match w.omega_min_rad_s {
        Some(x) => ctx.within("omega_min_rad_s", x, &lim::WAVE_BAND_RAD_S)?,
        None => lo_default,
    };
    let hi = match w.omega_max_rad_s {
        Some(x) => ctx.within("omega_max_rad_s", x, &lim::WAVE_BAND_RAD_S)?,
        None => hi_default.max(lo * 1.01),
    };
    if hi <= lo {
        return Err(ctx.err(
            "omega_max_rad_s",
            format!("expected omega_max_rad_s > omega_min_rad_s ({lo} rad/s), got {hi}"),
        ));
    }
    let spreading = match &w.spreading {
        None => None,
        Some(s) => Some(Spreading {
            s: ctx.within("spreading.s", s.s, &lim::SPREADING_S)?,
            n_directions: ctx.count("spreading.n_directions", s.n_directions, 180)?,
        }),
    };
    if n * spreading.map_or(1, |s| s.n_directions) > 20_000 {
        return Err(ctx.err(
            "n_frequencies",
            "n_frequencies x spreading.n_directions must not exceed 20000 components",
        ));
    }
    Ok(SeaState {
        spectrum,
        direction_from_rad: w.direction_from_deg.to_radians(),
        n_frequencies: n,
        omega_min_rad_s: lo,
        omega_max_rad_s: hi,
        spreading,
    })
}

fn build_wind(ctx: &Ctx, w: &WindConfig, seed: u64) -> Result<WindModel, ConfigError> {
    let speed = ctx.within("speed_mps", w.speed_mps, &lim::WIND_SPEED_MPS)?;
    let dir = ctx
        .within(
            "direction_from_deg",
            w.direction_from_deg,
            &lim::DIRECTION_DEG,
        )?
        .to_radians();
    let rho = ctx.within(
        "air_density_kg_m3",
        w.air_density_kg_m3,
        &lim::AIR_DENSITY_KG_M3,
    )?;
    let mut rng = Rng::for_source(seed, "gusts");
    let mut model = WindModel::new(speed, dir, rng.clone());
    model.air_density_kg_m3 = rho;
    if let Some(g) = &w.gusts {
        let spectrum = match g.spectrum {
            GustSpectrumKind::Harris => GustSpectrum::Harris {
                length_scale_m: ctx.within(
                    "gusts.length_scale_m",
                    g.length_scale_m.unwrap_or(1800.0),
                    &lim::GUST_LENGTH_SCALE_M,
                )?,
                surface_drag_coefficient: ctx.within(
                    "gusts.surface_drag_coefficient",
                    g.surface_drag_coefficient.unwrap_or(0.0026),
                    &lim::SURFACE_DRAG_COEFFICIENT,
                )?,
            },
            GustSpectrumKind::Norsok => {
                let why = "by the norsok gust spectrum (harris only)";
                ctx.unused("gusts.length_scale_m", g.length_scale_m.is_some(), why)?;
                ctx.unused(
                    "gusts.surface_drag_coefficient",
                    g.surface_drag_coefficient.is_some(),
                    why,
                )?;
                GustSpectrum::Norsok
            }
        };
        let n = ctx.count("gusts.n_frequencies", g.n_frequencies, 2000)?;
        let lo = ctx.within(
            "gusts.frequency_min_hz",
            g.frequency_min_hz,
            &lim::GUST_FREQUENCY_HZ,
        )?;
        let hi = ctx.within(
            "gusts.frequency_max_hz",
            g.frequency_max_hz,
            &lim::GUST_FREQUENCY_HZ,
        )?;
        if hi <= lo {
            return Err(ctx.err(
                "gusts.frequency_max_hz",
                format!("expected frequency_max_hz > frequency_min_hz ({lo} Hz), got {hi}"),
            ));
        }
        // The gust harmonics take the first draws of the "gusts" source; the wander the rest.
        let field = GustField::generate(&spectrum, speed, n, lo, hi, &mut rng);
        model = WindModel::new(speed, dir, rng.clone()).with_gusts(field);
        model.air_density_kg_m3 = rho;
    }
    if let Some(c) = &w.direction_wander {
        model = model.with_wander(angle_process(ctx, "direction_wander", 0.0, Some(c))?);
    }
    Ok(model)
}

fn build_current(ctx: &Ctx, c: &CurrentConfig, seed: u64) -> Result<CurrentModel, ConfigError> {
    let v = ctx.within("speed_mps", c.speed_mps, &lim::CURRENT_SPEED_MPS)?;
    let beta = ctx
        .within("direction_to_deg", c.direction_to_deg, &lim::DIRECTION_DEG)?
        .to_radians();
    let gm = &c.gauss_markov;
    let speed = match &gm.speed {
        None => GaussMarkov::new(v, 0.0, 0.0, f64::NEG_INFINITY, f64::INFINITY),
        Some(s) => {
            let key = "gauss_markov.speed";
            let mu = ctx.within(
                &format!("{key}.mu_per_s"),
                s.mu_per_s,
                &lim::GAUSS_MARKOV_MU_PER_S,
            )?;
            let sigma = ctx.within(
                &format!("{key}.sigma_mps_per_sqrt_s"),
                s.sigma_mps_per_sqrt_s,
                &lim::GAUSS_MARKOV_SIGMA_MPS,
            )?;
            let min = ctx.within(
                &format!("{key}.min_mps"),
                s.min_mps,
                &lim::CURRENT_SPEED_MPS,
            )?;
            // Unbounded by default: the process itself stays near its mean.
            let max = match s.max_mps {
                Some(m) => ctx.within(&format!("{key}.max_mps"), m, &lim::CURRENT_SPEED_MPS)?,
                None => lim::CURRENT_SPEED_MPS.hi,
            };
            if !(min <= v && v <= max) {
                return Err(ctx.err(
                    &format!("{key}.max_mps"),
                    format!("expected min_mps <= speed_mps <= max_mps, got {min} <= {v} <= {max}"),
                ));
            }
            GaussMarkov::new(v, mu, sigma, min, max)
        }
    };
    let direction = angle_process(ctx, "gauss_markov.direction", beta, gm.direction.as_ref())?;
    let alpha = match c.angle_of_attack_deg {
        None => {
            ctx.unused(
                "gauss_markov.angle_of_attack",
                gm.angle_of_attack.is_some(),
                "without angle_of_attack_deg (the 2-D model)",
            )?;
            None
        }
        Some(a) => {
            let a = ctx.finite("angle_of_attack_deg", a)?;
            if a.abs() > 90.0 {
                return Err(ctx.err(
                    "angle_of_attack_deg",
                    format!("expected an angle in [-90, 90] deg, got {a}"),
                ));
            }
            Some(angle_process(
                ctx,
                "gauss_markov.angle_of_attack",
                a.to_radians(),
                gm.angle_of_attack.as_ref(),
            )?)
        }
    };
    Ok(CurrentModel::new(
        speed,
        direction,
        alpha,
        Rng::for_source(seed, "current"),
    ))
}

fn table_from_rows(
    ctx: &Ctx,
    rows: Vec<(f64, [f64; 6])>,
    symmetric: bool,
) -> Result<CoefficientTable, ConfigError> {
    for (i, r) in rows.iter().enumerate() {
        ctx.finite(&format!("rows[{i}].angle_deg"), r.0)?;
        if r.1.iter().any(|c| !c.is_finite()) {
            return Err(ctx.err(&format!("rows[{i}]"), "expected finite coefficients"));
        }
    }
    // Point at the first row out of order for a clear message.
    for i in 1..rows.len() {
        if rows[i].0 <= rows[i - 1].0 {
            return Err(ctx.err(
                &format!("rows[{i}].angle_deg"),
                format!(
                    "angles must increase strictly: {} deg after {} deg",
                    rows[i].0,
                    rows[i - 1].0
                ),
            ));
        }
    }
    let rad = rows.into_iter().map(|(a, c)| (a.to_radians(), c)).collect();
    CoefficientTable::new(rad, symmetric).map_err(|e| ctx.err("rows", e))
}

impl VesselWindConfig {
    /// Check and build the hull's coefficient model; errors name `prefix.key` in `file`.
    pub fn build(
        &self,
        file: &str,
        text: &str,
        prefix: &str,
    ) -> Result<WindCoefficients, ConfigError> {
        let ctx = Ctx { file, text, prefix };
        let a_f = ctx.within("frontal_area_m2", self.frontal_area_m2, &lim::AREA_M2)?;
        let a_l = ctx.within("lateral_area_m2", self.lateral_area_m2, &lim::AREA_M2)?;
        let l = ctx.within("length_overall_m", self.length_overall_m, &lim::LENGTH_M)?;
        let s_h = ctx.non_negative("lateral_centroid_height_m", self.lateral_centroid_height_m)?;
        ctx.within("lateral_centroid_height_m", s_h, &lim::OFFSET_M)?;
        let s_l = ctx.within(
            "lateral_centroid_x_m",
            self.lateral_centroid_x_m,
            &lim::OFFSET_M,
        )?;
        let h_f = ctx.non_negative("frontal_centroid_height_m", self.frontal_centroid_height_m)?;
        ctx.within("frontal_centroid_height_m", h_f, &lim::OFFSET_M)?;
        let cctx = Ctx {
            file,
            text,
            prefix: &format!("{prefix}.coefficients"),
        };
        Ok(match &self.coefficients {
            WindCoefficientsConfig::Blendermann { vessel_class } => {
                let key = match vessel_class {
                    VesselClassRef::Number(n) => n.to_string(),
                    VesselClassRef::Name(s) => s.clone(),
                };
                let class = blendermann_class(&key).ok_or_else(|| {
                    let names: Vec<&str> = BLENDERMANN_CLASSES.iter().map(|c| c.name).collect();
                    cctx.err(
                        "vessel_class",
                        format!(
                            "unknown Blendermann vessel class `{key}`; expected 1..17 or one of {}",
                            names.join(", ")
                        ),
                    )
                })?;
                WindCoefficients::Blendermann(Blendermann {
                    class,
                    frontal_area_m2: a_f,
                    lateral_area_m2: a_l,
                    length_overall_m: l,
                    lateral_centroid_height_m: s_h,
                    lateral_centroid_x_m: s_l,
                })
            }
            WindCoefficientsConfig::Isherwood {
                beam_m,
                superstructure_lateral_area_m2,
                lateral_perimeter_m,
                lateral_centroid_from_bow_m,
                mast_groups,
            } => WindCoefficients::Isherwood(Isherwood {
                length_overall_m: l,
                beam_m: cctx.positive("beam_m", *beam_m)?,
                lateral_area_m2: a_l,
                frontal_area_m2: a_f,
                superstructure_lateral_area_m2: cctx.non_negative(
                    "superstructure_lateral_area_m2",
                    *superstructure_lateral_area_m2,
                )?,
                lateral_perimeter_m: cctx.positive("lateral_perimeter_m", *lateral_perimeter_m)?,
                lateral_centroid_from_bow_m: cctx
                    .non_negative("lateral_centroid_from_bow_m", *lateral_centroid_from_bow_m)?,
                mast_groups: cctx.non_negative("mast_groups", *mast_groups)?,
            }),
            WindCoefficientsConfig::Table { symmetric, rows } => {
                let rows = rows
                    .iter()
                    .map(|r| (r.angle_deg, [r.cx, r.cy, r.cz, r.ck, r.cm, r.cn]))
                    .collect();
                WindCoefficients::Table {
                    table: table_from_rows(&cctx, rows, *symmetric)?,
                    areas: WindAreas {
                        frontal_area_m2: a_f,
                        lateral_area_m2: a_l,
                        frontal_centroid_height_m: h_f,
                        lateral_centroid_height_m: s_h,
                        length_overall_m: l,
                    },
                }
            }
        })
    }
}

impl VesselCurrentLoadConfig {
    /// Check and build the zero-speed current load; errors name `prefix.key` in `file`.
    pub fn build(
        &self,
        file: &str,
        text: &str,
        prefix: &str,
    ) -> Result<ZeroSpeedCurrentLoad, ConfigError> {
        let ctx = Ctx { file, text, prefix };
        let rows = self
            .rows
            .iter()
            .map(|r| (r.angle_deg, [r.cx, r.cy, 0.0, 0.0, 0.0, r.cn]))
            .collect();
        Ok(ZeroSpeedCurrentLoad {
            water_density_kg_m3: ctx.within(
                "water_density_kg_m3",
                self.water_density_kg_m3,
                &lim::WATER_DENSITY_KG_M3,
            )?,
            frontal_area_m2: ctx.within("frontal_area_m2", self.frontal_area_m2, &lim::AREA_M2)?,
            lateral_area_m2: ctx.within("lateral_area_m2", self.lateral_area_m2, &lim::AREA_M2)?,
            length_overall_m: ctx.within(
                "length_overall_m",
                self.length_overall_m,
                &lim::LENGTH_M,
            )?,
            table: table_from_rows(&ctx, rows, self.symmetric)?,
        })
    }
}

/// Build the environment for one vessel. `origin` names the file for errors;
/// `text` is its YAML source, to find lines (`ConfigError::at`). Key paths start at
/// `environment.`. The vessel's wind section is checked with the key prefix `wind`
/// (the vessel loader should call `VesselWindConfig::build(vessel_file, vessel_text, "wind")`
/// itself to get that file's lines).
pub fn build_environment(
    cfg: &EnvironmentConfig,
    vessel_wind: Option<&VesselWindConfig>,
    vessel_raos: Option<Arc<VesselRaos>>,
    seed: u64,
    origin: &str,
    text: &str,
) -> Result<Environment, ConfigError> {
    build_environment_with_current_load(cfg, vessel_wind, None, vessel_raos, seed, origin, text)
}

/// `build_environment`, plus the vessel's optional zero-speed current load (39)-(41): with
/// it, `EnvironmentSample::tau_current` carries the current's load and
/// `Environment::current_via_relative_velocity()` is false.
pub fn build_environment_with_current_load(
    cfg: &EnvironmentConfig,
    vessel_wind: Option<&VesselWindConfig>,
    vessel_current_load: Option<&VesselCurrentLoadConfig>,
    vessel_raos: Option<Arc<VesselRaos>>,
    seed: u64,
    origin: &str,
    text: &str,
) -> Result<Environment, ConfigError> {
    if let Err(m) = lim::RAMP_S.check(cfg.ramp_s) {
        return Err(ConfigError::at(origin, text, "environment.ramp_s", m));
    }
    let mut env = Environment::calm().with_ramp(cfg.ramp_s);
    // The vessel's sections are checked even when the scenario has no wind or current.
    let wind_coefficients = vessel_wind
        .map(|vw| vw.build("<vessel file>", "", "wind"))
        .transpose()?;
    let current_load = vessel_current_load
        .map(|l| l.build("<vessel file>", "", "current_load"))
        .transpose()?;
    if let Some(w) = &cfg.wind {
        let ctx = Ctx {
            file: origin,
            text,
            prefix: "environment.wind",
        };
        let mut model = build_wind(&ctx, w, seed)?;
        if let Some(c) = wind_coefficients {
            model = model.with_coefficients(c);
        }
        env = env.with_wind(model);
    }
    if let Some(w) = &cfg.waves {
        let ctx = Ctx {
            file: origin,
            text,
            prefix: "environment.waves",
        };
        let sea = build_sea_state(&ctx, w)?;
        let field = WaveField::generate(&sea, &mut Rng::for_source(seed, "waves"));
        env = env.with_waves(field, vessel_raos);
    }
    if let Some(c) = &cfg.current {
        let ctx = Ctx {
            file: origin,
            text,
            prefix: "environment.current",
        };
        env = env.with_current(build_current(&ctx, c, seed)?);
        if let Some(l) = current_load {
            env = env.with_zero_speed_current_load(l);
        }
    }
    Ok(env)
}

// ---------------------------------------------------------------------------------------
// Parsing and run-time parameters.

fn from_yaml_section<T: serde::de::DeserializeOwned + Default>(
    origin: &str,
    text: &str,
    key: &str,
) -> Result<T, ConfigError> {
    let doc: Value =
        serde_yaml::from_str(text).map_err(|e| super::error::syntax_error(origin, text, &e))?;
    let Some(section) = doc.get(key) else {
        return Ok(T::default());
    };
    serde_path_to_error::deserialize(section.clone()).map_err(|e| {
        let inner = e.path().to_string();
        let path = if inner == "." || inner.is_empty() {
            key.to_string()
        } else {
            format!("{key}.{inner}")
        };
        let msg = super::error::plain(&e.inner().to_string());
        ConfigError::at(origin, text, &path, msg)
    })
}

impl EnvironmentConfig {
    /// The `environment:` section of a scenario file's text (other keys ignored; absent = calm).
    pub fn from_scenario_yaml(origin: &str, text: &str) -> Result<Self, ConfigError> {
        from_yaml_section(origin, text, "environment")
    }

    /// Check everything `build_environment` checks (without a vessel).
    pub fn validate(&self, origin: &str, text: &str) -> Result<(), ConfigError> {
        build_environment(self, None, None, 0, origin, text).map(|_| ())
    }

    /// Set one field by its dotted name (`environment.wind.speed_mps` or `wind.speed_mps`),
    /// creating its section if absent. The result is validated as a whole and kept only
    /// if valid; the error says which key and why.
    pub fn set_parameter(
        &mut self,
        name: &str,
        value: impl Into<ParameterValue>,
    ) -> Result<(), String> {
        self.set_parameters(&[(name, Some(value.into()))])
    }

    /// Apply several changes at once (ROS `set_parameters_atomically`): `None` removes a
    /// key (e.g. `gamma` when switching from jonswap to ittc). All or nothing.
    pub fn set_parameters(
        &mut self,
        changes: &[(&str, Option<ParameterValue>)],
    ) -> Result<(), String> {
        let mut root = serde_yaml::to_value(&*self).map_err(|e| e.to_string())?;
        if root.is_null() {
            root = Value::Mapping(Default::default());
        }
        for (name, value) in changes {
            let path = name.strip_prefix("environment.").unwrap_or(name);
            let keys: Vec<&str> = path.split('.').collect();
            if keys.iter().any(|k| k.is_empty()) {
                return Err(format!("`{name}`: not a dotted parameter name"));
            }
            let (last, parents) = keys.split_last().expect("split yields one key at least");
            let mut node = &mut root;
            for k in parents {
                let map = node
                    .as_mapping_mut()
                    .ok_or_else(|| format!("`{name}`: `{k}` is not inside a section"))?;
                node = map
                    .entry(Value::String(k.to_string()))
                    .or_insert_with(|| Value::Mapping(Default::default()));
                if node.is_null() {
                    *node = Value::Mapping(Default::default());
                }
            }
            let map = node
                .as_mapping_mut()
                .ok_or_else(|| format!("`{name}`: its parent is not a section"))?;
            let key = Value::String(last.to_string());
            match value {
                None => {
                    map.remove(&key);
                }
                // Counts (n_frequencies, n_directions) arrive as ROS doubles too.
                Some(ParameterValue::Float(x))
                    if last.starts_with("n_") && x.fract() == 0.0 && x.abs() < 1e15 =>
                {
                    map.insert(key, Value::Number((*x as i64).into()));
                }
                Some(v) => {
                    map.insert(key, v.to_yaml());
                }
            }
        }
        let cfg: EnvironmentConfig = serde_path_to_error::deserialize(root).map_err(|e| {
            let msg = e.inner().to_string();
            format!("`environment.{}`: {}", e.path(), super::error::plain(&msg))
        })?;
        cfg.validate("<ros parameter>", "")
            .map_err(|e| format!("`{}`: {}", e.key_path, e.message))?;
        *self = cfg;
        Ok(())
    }

    /// Every scalar field now set, as (`environment.a.b`, value), in a stable order.
    pub fn parameters(&self) -> Vec<(String, ParameterValue)> {
        let mut out = Vec::new();
        if let Ok(v) = serde_yaml::to_value(self) {
            flatten("environment", &v, &mut out);
        }
        out
    }
}

impl VesselWindConfig {
    /// The `wind:` section of a vessel file's text.
    pub fn from_vessel_yaml(origin: &str, text: &str) -> Result<Option<Self>, ConfigError> {
        from_yaml_section::<Option<Self>>(origin, text, "wind")
    }
}

fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, ParameterValue)>) {
    match v {
        Value::Mapping(m) => {
            for (k, v) in m {
                if let Some(k) = k.as_str() {
                    flatten(&format!("{prefix}.{k}"), v, out);
                }
            }
        }
        Value::Bool(b) => out.push((prefix.to_string(), ParameterValue::Bool(*b))),
        Value::Number(n) => {
            let p = if let Some(i) = n.as_i64() {
                ParameterValue::Integer(i)
            } else {
                ParameterValue::Float(n.as_f64().unwrap_or(f64::NAN))
            };
            out.push((prefix.to_string(), p));
        }
        Value::String(s) => out.push((prefix.to_string(), ParameterValue::String(s.clone()))),
        _ => {}
    }
}

/// A run-time parameter's value (as ROS 2 parameters carry them).
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    Float(f64),
    Integer(i64),
    Bool(bool),
    String(String),
}

impl ParameterValue {
    fn to_yaml(&self) -> Value {
        match self {
            Self::Float(x) => Value::Number((*x).into()),
            Self::Integer(i) => Value::Number((*i).into()),
            Self::Bool(b) => Value::Bool(*b),
            Self::String(s) => Value::String(s.clone()),
        }
    }
}

impl From<f64> for ParameterValue {
    fn from(x: f64) -> Self {
        Self::Float(x)
    }
}
impl From<i64> for ParameterValue {
    fn from(x: i64) -> Self {
        Self::Integer(x)
    }
}
impl From<bool> for ParameterValue {
    fn from(x: bool) -> Self {
        Self::Bool(x)
    }
}
impl From<&str> for ParameterValue {
    fn from(x: &str) -> Self {
        Self::String(x.to_string())
    }
}
impl From<String> for ParameterValue {
    fn from(x: String) -> Self {
        Self::String(x)
    }
}
