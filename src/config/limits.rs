//! Physical ranges every configured number is checked against: wide enough for every real
//! sea and craft, narrow enough to refuse the absurd (a 1e200 m/s wind, a 1e308 N thrust)
//! before it reaches the integrator. Each range names where its bounds come from.

/// A closed (or half-open at `lo`) range with its unit and the reason for its bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    /// `lo` itself is outside (a quantity that must be strictly positive).
    pub lo_open: bool,
    pub unit: &'static str,
    pub source: &'static str,
}

impl Range {
    /// `x` if finite and inside, else why not: the range, its unit and its source.
    pub fn check(&self, x: f64) -> Result<f64, String> {
        let above_lo = if self.lo_open {
            x > self.lo
        } else {
            x >= self.lo
        };
        if x.is_finite() && above_lo && x <= self.hi {
            return Ok(x);
        }
        let lower = if self.lo_open { ">" } else { ">=" };
        let unit = if self.unit.is_empty() { "" } else { " " };
        Err(format!(
            "expected a finite number {lower} {} and <= {}{unit}{} ({}), got {}",
            short(self.lo),
            short(self.hi),
            self.unit,
            self.source,
            short(x)
        ))
    }

    /// The range of the magnitude: [-hi, hi].
    pub const fn symmetric(hi: f64, unit: &'static str, source: &'static str) -> Self {
        Self {
            lo: -hi,
            hi,
            lo_open: false,
            unit,
            source,
        }
    }
}

/// A number as a person writes it: 1e200, not two hundred digits; 784.8, not
/// 784.8000000000001.
fn short(x: f64) -> String {
    super::text::number(x)
}

const fn closed(lo: f64, hi: f64, unit: &'static str, source: &'static str) -> Range {
    Range {
        lo,
        hi,
        lo_open: false,
        unit,
        source,
    }
}

const fn positive(hi: f64, unit: &'static str, source: &'static str) -> Range {
    Range {
        lo: 0.0,
        hi,
        lo_open: true,
        unit,
        source,
    }
}

// --- environment --------------------------------------------------------------------

pub const WIND_SPEED_MPS: Range = closed(
    0.0,
    100.0,
    "m/s",
    "the strongest 1-min sustained surface wind measured, Hurricane Patricia 2015, was 96 m/s",
);
pub const WIND_SPEED_POSITIVE_MPS: Range = positive(100.0, "m/s", WIND_SPEED_MPS.source);
pub const AIR_DENSITY_KG_M3: Range = closed(
    1.0,
    1.6,
    "kg/m^3",
    "sea-level air from +50 degC (1.09) to -50 degC (1.58)",
);
pub const WAVE_HS_M: Range = positive(
    30.0,
    "m",
    "the highest significant wave height measured is 19 m (WMO, North Atlantic 2013)",
);
pub const WAVE_PERIOD_S: Range = closed(
    1.0,
    40.0,
    "s",
    "wind seas and swell have periods from about 1 s to 30 s",
);
pub const WAVE_FREQUENCY_RAD_S: Range = closed(
    2.0 * std::f64::consts::PI / 40.0,
    2.0 * std::f64::consts::PI,
    "rad/s",
    "2 pi / T for wave periods of 1 s to 40 s",
);
pub const WAVE_BAND_RAD_S: Range = positive(
    30.0,
    "rad/s",
    "ocean waves above 30 rad/s (7 cm long) carry no energy a craft feels",
);
pub const FETCH_M: Range = positive(
    2.0e7,
    "m",
    "half the Earth's circumference, longer than any fetch",
);
pub const CURRENT_SPEED_MPS: Range = closed(
    0.0,
    12.0,
    "m/s",
    "the strongest tidal current, Saltstraumen (Norway), reaches about 20 kn = 10.3 m/s",
);
pub const DIRECTION_DEG: Range = Range::symmetric(360.0, "deg", "one turn either way");
pub const RAMP_S: Range = closed(0.0, 86_400.0, "s", "at most a day");
pub const GAUSS_MARKOV_MU_PER_S: Range = closed(
    0.0,
    10.0,
    "1/s",
    "correlation times shorter than 0.1 s are noise, not weather",
);
pub const GAUSS_MARKOV_SIGMA_DEG: Range = closed(
    0.0,
    90.0,
    "deg/sqrt(s)",
    "a quarter turn per sqrt(s) already spins the direction around",
);
pub const GAUSS_MARKOV_SIGMA_MPS: Range =
    closed(0.0, 12.0, "m/s/sqrt(s)", "the current speed's own range");
pub const GUST_FREQUENCY_HZ: Range = positive(10.0, "Hz", "gust spectra end well below 10 Hz");
pub const GUST_LENGTH_SCALE_M: Range =
    positive(1.0e5, "m", "Harris's scale is 1800 m; 100 km is beyond any");
pub const SURFACE_DRAG_COEFFICIENT: Range = positive(
    0.1,
    "",
    "sea-surface drag coefficients are of order 0.001-0.003",
);
pub const SPREADING_S: Range = positive(
    100.0,
    "",
    "cos-2s exponents run from 1 (wind sea) to about 75 (long swell)",
);

// --- simulation and initial state -------------------------------------------------

pub const RATE_HZ: Range = positive(
    10_000.0,
    "Hz",
    "a marine craft needs no step shorter than 0.1 ms",
);
pub const REAL_TIME_FACTOR: Range = positive(10_000.0, "", "faster is as_fast_as_possible");
pub const LOCKSTEP_TIMEOUT_S: Range = positive(3600.0, "s", "at most an hour");
pub const DURATION_S: Range = positive(3.2e7, "s", "a year of simulated time");
pub const POSITION_M: Range =
    Range::symmetric(2.0e7, "m", "half the Earth's circumference from the origin");
pub const DEPTH_M: Range = closed(
    -100.0,
    11_000.0,
    "m",
    "from a jump above the sea to the Challenger Deep, 10,935 m",
);
pub const ROLL_DEG: Range = Range::symmetric(180.0, "deg", "zyx Euler roll");
pub const YAW_DEG: Range = Range::symmetric(360.0, "deg", "one turn either way");
pub const SPEED_MPS: Range = Range::symmetric(
    150.0,
    "m/s",
    "the water speed record, Spirit of Australia 1978, is 142 m/s",
);
pub const RATE_DEG_S: Range = Range::symmetric(720.0, "deg/s", "two turns a second");
pub const ANGLE_COMMAND_DEG: Range = Range::symmetric(360.0, "deg", "one turn either way");

// --- vessel -----------------------------------------------------------------------

pub const MASS_KG: Range = positive(
    1.0e9,
    "kg",
    "the largest ship built, Seawise Giant, displaced 657,019 t",
);
pub const WATER_DENSITY_KG_M3: Range = closed(
    990.0,
    1250.0,
    "kg/m^3",
    "from fresh water at 45 degC (990) to Dead Sea brine (1240)",
);
pub const GRAVITY_MPS2: Range = closed(
    9.76,
    9.84,
    "m/s^2",
    "the Earth's surface gravity, 9.764 (equator, altitude) to 9.834 (poles)",
);
pub const LENGTH_M: Range = positive(
    500.0,
    "m",
    "the longest ship built, Seawise Giant, was 458 m",
);
pub const OFFSET_M: Range = Range::symmetric(500.0, "m", LENGTH_M.source);
pub const BEAM_M: Range = positive(150.0, "m", "the widest ship, Pioneering Spirit, is 124 m");
pub const DRAFT_M: Range = positive(
    30.0,
    "m",
    "the deepest draft of any ship, Seawise Giant's, was 24.6 m",
);
pub const RADIUS_OF_GYRATION_M: Range = positive(500.0, "m", LENGTH_M.source);
pub const AREA_M2: Range = positive(
    1.0e5,
    "m^2",
    "Seawise Giant's waterplane was about 30,000 m^2",
);
pub const VOLUME_M3: Range = positive(1.0e6, "m^3", "Seawise Giant displaced about 641,000 m^3");
pub const METACENTRIC_HEIGHT_M: Range = Range::symmetric(
    2000.0,
    "m",
    "GM_L is of the order of the ship's length (<= 458 m), GM_T of metres",
);
pub const FORCE_N: Range = positive(1.0e10, "N", "Seawise Giant's weight, 6.4e9 N");
pub const TIME_CONSTANT_S: Range = closed(
    0.0,
    600.0,
    "s",
    "the slowest ship shafts and actuators answer within minutes",
);
pub const SHAFT_SPEED_RAD_S: Range = Range::symmetric(
    1.0e4,
    "rad/s",
    "about 95,000 rpm, above any propeller or pump-jet motor",
);
pub const THRUST_N: Range = closed(
    0.0,
    1.0e8,
    "N",
    "the strongest ship propellers deliver about 6 MN",
);
pub const AZIMUTH_RATE_DEG_S: Range =
    positive(360.0, "deg/s", "azimuth thrusters turn at 2-30 deg/s");
pub const AZIMUTH_RANGE_DEG: Range = Range::symmetric(720.0, "deg", "two turns either way");
pub const LIFT_SLOPE_PER_RAD: Range = positive(
    2.0 * std::f64::consts::PI,
    "1/rad",
    "thin-airfoil theory's 2 pi per rad bounds every finite wing",
);
pub const DRAG_COEFFICIENT: Range = closed(0.0, 10.0, "", "bluff sections have C_D of 1-2");
pub const SPEED_FADE_RATE_S_PER_M: Range = closed(
    0.0,
    100.0,
    "s/m",
    "Fossen's REMUS 100 fades by exp(-3 U_r); 100 s/m fades by 1/e at 1 cm/s",
);
pub const OSWALD_EFFICIENCY: Range = positive(
    1.0,
    "",
    "1 for an elliptic lift distribution, 0.7-0.85 for real wings (Beard and McLain 2012)",
);
pub const PROPELLER_DIAMETER_M: Range = positive(
    15.0,
    "m",
    "the largest ship propellers are about 10 m across",
);
pub const THRUST_COEFFICIENT: Range = closed(
    0.0,
    2.0,
    "",
    "Wageningen B-series K_T stays below 1 for J >= 0 (bollard K_T of 4-bladed screws about 0.5)",
);
pub const TORQUE_COEFFICIENT: Range = closed(
    0.0,
    0.5,
    "",
    "Wageningen B-series 10 K_Q stays below 2 for J >= 0",
);
pub const ADVANCE_RATIO: Range = positive(3.0, "", "B-series open-water charts end below J = 1.6");
pub const WAKE_FRACTION: Range = closed(
    -0.5,
    0.9,
    "",
    "ship wake fractions are 0-0.5 (Harvald); slightly negative behind fast or open propellers",
);
pub const THRUST_DEDUCTION: Range = closed(
    -0.5,
    0.9,
    "",
    "thrust deduction fractions are 0-0.3 for ships (Harvald)",
);
pub const TORQUE_MOMENT_SCALE: Range =
    Range::symmetric(1.0, "", "at most the whole shaft torque reaches the hull");
pub const TAU_MAX_FORCE_N: Range = positive(1.0e10, "N", FORCE_N.source);
pub const TAU_MAX_MOMENT_NM: Range =
    positive(5.0e12, "N m", "Seawise Giant's weight at its length");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_and_messages() {
        assert_eq!(WIND_SPEED_MPS.check(0.0), Ok(0.0));
        assert_eq!(WIND_SPEED_MPS.check(100.0), Ok(100.0));
        assert!(WIND_SPEED_MPS.check(100.000001).is_err());
        assert!(WAVE_HS_M.check(0.0).is_err());
        assert!(WAVE_HS_M.check(f64::NAN).is_err());
        let e = WIND_SPEED_MPS.check(1e200).unwrap_err();
        assert!(
            e.contains(">= 0 and <= 100 m/s") && e.contains("got 1e200"),
            "{e}"
        );
        let e = WAVE_HS_M.check(-1.0).unwrap_err();
        assert!(
            e.starts_with("expected a finite number > 0 and <= 30 m ("),
            "{e}"
        );
    }
}
