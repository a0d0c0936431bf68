//! Sensors: the `sensors:` list of a vessel file, extended or overridden per sensor (by
//! name) by a scenario's own `sensors:` list, and the scenario's world for them.
//!
//! ```yaml
//! sensors:                         # vessel file or scenario
//!   - name: imu                    # frame <prefix>imu, topics sensors/imu/...
//!     type: imu                    # imu | gnss | magnetometer | pressure | dvl | wind_sensor
//!     position_m: [0.2, 0.0, -0.3] # lever arm from CO, BODY (FRD), m
//!     rpy_deg: [0, 0, 0]           # orientation body -> sensor (zyx), degrees
//!     rate_hz: 100                 # must divide simulation.rate_hz
//!     latency_s: 0.0               # delivery delay, whole loop ticks (1 / rate_hz)
//!     topic: null                  # optional: the base topic instead of sensors/<name>
//!     data_sheet: "..."            # where the figures come from (free text)
//!     accelerometer: {noise_density: 6.0e-4, bias_sigma: 3.0e-4, bias_correlation_s: 100}
//!     gyro: {noise_density: 5.0e-5, bias_sigma: 1.0e-5, bias_correlation_s: 100}
//!     orientation: {white_sigma: 0.002}   # optional AHRS output, rad
//!     earth_rate: false            # add the earth's rotation to the gyro
//!   - {name: gnss, type: gnss, rate_hz: 5, horizontal: {...}, vertical: {...}, velocity: {...},
//!      dual_antenna: {baseline_m: [..], heading: {...}}}
//!   - {name: compass, type: magnetometer, noise: {...}, hard_iron_t: [0, 0, 0]}
//!   - {name: depth, type: pressure, noise: {...}}                     # Pa
//!   - {name: dvl, type: dvl, noise: {...}, min_range_m: 0.5, max_range_m: 30}
//!   - {name: anemometer, type: wind_sensor, noise: {...}}             # m/s
//! ```
//! A noise block (every key optional, >= 0, in the unit of the measured quantity: m/s^2,
//! rad/s, m, m/s, T, Pa, rad): `white_sigma` (per sample) or `noise_density`
//! (unit/sqrt(Hz); sigma = density sqrt(rate)), `bias_sigma` and `bias_correlation_s`
//! (first-order Gauss-Markov bias instability), `random_walk` (unit sqrt(Hz)),
//! `turn_on_bias_sigma`, `scale_factor_sigma` (relative), `range` (saturation),
//! `resolution` (quantisation). Data sheets: gyro ARW in deg/sqrt(h) -> x pi/180/60
//! rad/s/sqrt(Hz); accelerometer VRW in m/s/sqrt(h) -> /60 m/s^2/sqrt(Hz), or
//! ug/sqrt(Hz) -> x 9.80665e-6.
//!
//! In a scenario, a `sensors:` item whose name the vessel has replaces the keys it gives
//! (`enabled: false` removes the sensor); other items are added. The world:
//! ```yaml
//! origin: {lat_deg: 63.44, lon_deg: 10.40, height_m: 0}   # WGS-84 point of NED (0, 0, 0)
//! magnetic_field: {intensity_nt: 50600, declination_deg: 3.5, inclination_deg: 75.3}
//! water_depth_m: 40               # for DVL bottom lock (absent: no bottom in reach)
//! ```
//! Timeline events may carry `sensor_faults: [{sensor, fault: outage | frozen | bias_step |
//! noise_scale, duration_s, bias: [3], gyro_bias: [3], scale}]`.

use serde::Deserialize;

use super::error::{join_path, ConfigError};
use super::text::{did_you_mean, hint_and_list};
use super::vessel::LoadedVessel;
use crate::model::kinematics::rotation_zyx;
use crate::model::sensors::dvl::DvlParameters;
use crate::model::sensors::gnss::GnssParameters;
use crate::model::sensors::imu::ImuParameters;
use crate::model::sensors::magnetometer::MagnetometerParameters;
use crate::model::sensors::noise::NoiseParameters;
use crate::model::sensors::pressure::PressureParameters;
use crate::model::sensors::suite::SensorParameters;
use crate::model::sensors::wind_sensor::WindSensorParameters;
use crate::model::sensors::{magnetic_field_ned, Fault, FaultKind, Mounting, SensorSpec, World};
use crate::model::Vector3;

/// The sensor types, as written.
pub const SENSOR_TYPES: [&str; 6] = [
    "imu",
    "gnss",
    "magnetometer",
    "pressure",
    "dvl",
    "wind_sensor",
];

/// A noise block as written (see the module docs).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NoiseConfig {
    #[serde(default)]
    pub white_sigma: Option<f64>,
    #[serde(default)]
    pub noise_density: Option<f64>,
    #[serde(default)]
    pub bias_sigma: f64,
    #[serde(default)]
    pub bias_correlation_s: f64,
    #[serde(default)]
    pub random_walk: f64,
    #[serde(default)]
    pub turn_on_bias_sigma: f64,
    #[serde(default)]
    pub scale_factor_sigma: f64,
    #[serde(default)]
    pub range: f64,
    #[serde(default)]
    pub resolution: f64,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DualAntennaConfig {
    /// From this antenna to the second, BODY, m.
    pub baseline_m: [f64; 3],
    #[serde(default)]
    pub heading: NoiseConfig,
}

fn yes() -> bool {
    true
}

/// One `sensors:` item as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: String,
    #[serde(default)]
    pub position_m: [f64; 3],
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    pub rate_hz: f64,
    #[serde(default)]
    pub latency_s: f64,
    #[serde(default)]
    pub topic: Option<String>,
    #[serde(default)]
    pub data_sheet: Option<String>,
    #[serde(default = "yes")]
    pub enabled: bool,
    // imu
    #[serde(default)]
    pub accelerometer: Option<NoiseConfig>,
    #[serde(default)]
    pub gyro: Option<NoiseConfig>,
    #[serde(default)]
    pub orientation: Option<NoiseConfig>,
    #[serde(default)]
    pub earth_rate: Option<bool>,
    // gnss
    #[serde(default)]
    pub horizontal: Option<NoiseConfig>,
    #[serde(default)]
    pub vertical: Option<NoiseConfig>,
    #[serde(default)]
    pub velocity: Option<NoiseConfig>,
    #[serde(default)]
    pub dual_antenna: Option<DualAntennaConfig>,
    // magnetometer, pressure, dvl, wind_sensor
    #[serde(default)]
    pub noise: Option<NoiseConfig>,
    #[serde(default)]
    pub hard_iron_t: Option<[f64; 3]>,
    #[serde(default)]
    pub min_range_m: Option<f64>,
    #[serde(default)]
    pub max_range_m: Option<f64>,
}

/// `origin:` of a scenario.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OriginConfig {
    pub lat_deg: f64,
    pub lon_deg: f64,
    #[serde(default)]
    pub height_m: f64,
}

/// `magnetic_field:` of a scenario (e.g. from the IGRF/WMM at the origin).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MagneticFieldConfig {
    pub intensity_nt: f64,
    #[serde(default)]
    pub declination_deg: f64,
    pub inclination_deg: f64,
}

/// One `sensor_faults:` item of a timeline event.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensorFaultConfig {
    pub sensor: String,
    pub fault: String,
    pub duration_s: f64,
    #[serde(default)]
    pub bias: Option<[f64; 3]>,
    #[serde(default)]
    pub gyro_bias: Option<[f64; 3]>,
    #[serde(default)]
    pub scale: Option<f64>,
}

/// A sensor fault placed in the timeline: (event time, key path of the item, item).
pub type PlacedFault = (f64, String, SensorFaultConfig);

/// Where a piece of configuration came from, for errors.
#[derive(Clone, Copy, Debug)]
pub struct Source<'a> {
    pub origin: &'a str,
    pub text: &'a str,
    /// Key path of the `sensors` list in `text` (`sensors`, `vessel.sensors`).
    pub list_path: &'a str,
}

/// The validated sensors of a scenario.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorSetup {
    pub specs: Vec<SensorSpec>,
    /// Per sensor: the base topic (`sensors/<name>` unless configured).
    pub topics: Vec<String>,
    pub world: WorldParameters,
}

/// The scenario's world for the sensors, as given.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WorldParameters {
    pub origin: Option<OriginConfig>,
    pub magnetic_field: Option<MagneticFieldConfig>,
    pub water_depth_m: Option<f64>,
}

impl SensorSetup {
    /// The model's world: these parameters with the vessel's water density and gravity.
    pub fn model_world(&self, vessel: &LoadedVessel) -> World {
        let mut w = World {
            gravity_mps2: vessel.config.gravity_mps2,
            water_density_kg_m3: vessel.config.water_density_kg_m3,
            water_depth_m: self.world.water_depth_m,
            ..World::default()
        };
        if let Some(o) = self.world.origin {
            w.origin_lat_deg = o.lat_deg;
            w.origin_lon_deg = o.lon_deg;
            w.origin_height_m = o.height_m;
        }
        if let Some(m) = self.world.magnetic_field {
            w.magnetic_field_ned_t = magnetic_field_ned(
                m.intensity_nt * 1e-9,
                m.declination_deg.to_radians(),
                m.inclination_deg.to_radians(),
            );
        }
        w
    }
}

fn key_of(v: &serde_yaml::Value, key: &str) -> Option<serde_yaml::Value> {
    v.as_mapping()
        .and_then(|m| m.get(serde_yaml::Value::String(key.into())))
        .cloned()
}

/// One item after merging, with where each of its keys came from.
struct Merged {
    value: serde_yaml::Value,
    /// (source, index in that source's list) of the vessel's item, if any.
    vessel: Option<usize>,
    /// Index in the scenario's list, if any.
    scenario: Option<usize>,
}

/// Validate the vessel's sensors with the scenario's additions and overrides, world and
/// faults, for a loop at `rate_hz` with `substeps` physics steps per tick.
#[allow(clippy::too_many_arguments)]
pub fn build_sensors(
    vessel_items: &[serde_yaml::Value],
    vessel_source: Source,
    scenario_items: &[serde_yaml::Value],
    scenario_source: Source,
    world: WorldParameters,
    faults: &[PlacedFault],
    rate_hz: f64,
    substeps: u32,
) -> Result<SensorSetup, ConfigError> {
    let serr = |path: &str, msg: String| {
        ConfigError::at(scenario_source.origin, scenario_source.text, path, msg)
    };
    // The world.
    if let Some(o) = &world.origin {
        if !(o.lat_deg.is_finite() && o.lat_deg.abs() <= 90.0) {
            return Err(serr(
                "origin.lat_deg",
                format!(
                    "expected a latitude in [-90, 90] degrees, got {}",
                    o.lat_deg
                ),
            ));
        }
        if !(o.lon_deg.is_finite() && o.lon_deg.abs() <= 180.0) {
            return Err(serr(
                "origin.lon_deg",
                format!(
                    "expected a longitude in [-180, 180] degrees, got {}",
                    o.lon_deg
                ),
            ));
        }
        if !o.height_m.is_finite() {
            return Err(serr(
                "origin.height_m",
                "expected a finite height, m".into(),
            ));
        }
    }
    if let Some(m) = &world.magnetic_field {
        if !(m.intensity_nt.is_finite() && m.intensity_nt > 0.0) {
            return Err(serr(
                "magnetic_field.intensity_nt",
                format!("expected a field > 0 nT, got {}", m.intensity_nt),
            ));
        }
        if !(m.inclination_deg.is_finite() && m.inclination_deg.abs() <= 90.0) {
            return Err(serr(
                "magnetic_field.inclination_deg",
                format!(
                    "expected an inclination in [-90, 90] degrees, got {}",
                    m.inclination_deg
                ),
            ));
        }
        if !m.declination_deg.is_finite() {
            return Err(serr(
                "magnetic_field.declination_deg",
                "expected a finite angle, degrees".into(),
            ));
        }
    }
    if let Some(d) = world.water_depth_m {
        if !(d.is_finite() && d > 0.0) {
            return Err(serr(
                "water_depth_m",
                format!("expected a depth > 0 m, got {d}"),
            ));
        }
    }

    // Merge by name.
    let name_of =
        |v: &serde_yaml::Value| key_of(v, "name").and_then(|n| n.as_str().map(String::from));
    let mut merged: Vec<Merged> = vessel_items
        .iter()
        .enumerate()
        .map(|(i, v)| Merged {
            value: v.clone(),
            vessel: Some(i),
            scenario: None,
        })
        .collect();
    for (j, s) in scenario_items.iter().enumerate() {
        let name = name_of(s);
        let hit = name.as_ref().and_then(|n| {
            merged
                .iter()
                .position(|m| m.vessel.is_some() && name_of(&m.value).as_ref() == Some(n))
        });
        match (hit, s.as_mapping()) {
            (Some(i), Some(over)) => {
                if let Some(base) = merged[i].value.as_mapping_mut() {
                    for (k, v) in over {
                        base.insert(k.clone(), v.clone());
                    }
                }
                merged[i].scenario = Some(j);
            }
            _ => merged.push(Merged {
                value: s.clone(),
                vessel: None,
                scenario: Some(j),
            }),
        }
    }

    let mut setup = SensorSetup {
        world,
        ..SensorSetup::default()
    };
    for m in &merged {
        // An error at `key` goes to the scenario if it gave that key, else to the vessel.
        let err = |key: &str, msg: String| -> ConfigError {
            let top = key.split(['.', '[']).next().unwrap_or("");
            let from_scenario = match (m.scenario, m.vessel) {
                (Some(j), Some(_)) => key_of(&scenario_items[j], top).is_some().then_some(j),
                (Some(j), None) => Some(j),
                _ => None,
            };
            let (src, idx) = match from_scenario {
                Some(j) => (scenario_source, j),
                None => (vessel_source, m.vessel.unwrap_or(0)),
            };
            let path = join_path(&format!("{}[{idx}]", src.list_path), key);
            ConfigError::at(src.origin, src.text, &path, msg)
        };
        let cfg: SensorConfig = serde_path_to_error::deserialize(m.value.clone()).map_err(|e| {
            let path = e.path().to_string();
            let path = if path == "." { String::new() } else { path };
            let msg = e.into_inner().to_string();
            let msg = match msg.rfind(" at line ") {
                Some(i) => msg[..i].to_string(),
                None => msg,
            };
            err(&path, super::error::plain(&msg))
        })?;
        if !cfg.enabled {
            continue;
        }
        let spec = build_one(&cfg, rate_hz, substeps, &err)?;
        if setup.specs.iter().any(|s| s.name == spec.name) {
            return Err(err(
                "name",
                format!("duplicate sensor name `{}`", spec.name),
            ));
        }
        let topic = match &cfg.topic {
            Some(t) if t.trim().is_empty() => {
                return Err(err("topic", "expected a non-empty topic name".into()))
            }
            Some(t) => t.clone(),
            None => format!("sensors/{}", cfg.name),
        };
        setup.topics.push(topic);
        setup.specs.push(spec);
    }

    // Faults from the timeline.
    for (at_s, path, f) in faults {
        let ferr = |key: &str, msg: String| serr(&join_path(path, key), msg);
        let Some(spec) = setup.specs.iter_mut().find(|s| s.name == f.sensor) else {
            let names: Vec<&str> = merged_names(&merged);
            return Err(ferr(
                "sensor",
                format!(
                    "no sensor named '{}'{}",
                    f.sensor,
                    hint_and_list(&f.sensor, &names, "the scenario's sensors")
                ),
            ));
        };
        if !(f.duration_s.is_finite() && f.duration_s > 0.0) {
            return Err(ferr(
                "duration_s",
                format!("expected a duration > 0 s, got {}", f.duration_s),
            ));
        }
        let vec3 = |key: &str, v: Option<[f64; 3]>| -> Result<Vector3, ConfigError> {
            let v = v.unwrap_or([0.0; 3]);
            if v.iter().all(|x| x.is_finite()) {
                Ok(Vector3::from(v))
            } else {
                Err(ferr(key, "expected three finite numbers".into()))
            }
        };
        let kind = match f.fault.as_str() {
            "outage" => FaultKind::Outage,
            "frozen" => FaultKind::Frozen,
            "bias_step" => FaultKind::BiasStep {
                bias: vec3("bias", f.bias)?,
                gyro_bias: vec3("gyro_bias", f.gyro_bias)?,
            },
            "noise_scale" => {
                let s = f.scale.unwrap_or(f64::NAN);
                if !(s.is_finite() && s >= 0.0) {
                    return Err(ferr(
                        "scale",
                        format!("expected a factor >= 0 for noise_scale, got {s}"),
                    ));
                }
                FaultKind::NoiseScale(s)
            }
            other => {
                return Err(ferr(
                    "fault",
                    format!(
                    "unknown fault `{other}`; expected outage, frozen, bias_step or noise_scale"
                ),
                ))
            }
        };
        spec.faults.push(Fault {
            start_s: *at_s,
            duration_s: f.duration_s,
            kind,
        });
    }
    Ok(setup)
}

fn merged_names(merged: &[Merged]) -> Vec<&str> {
    merged
        .iter()
        .filter_map(|m| m.value.as_mapping())
        .filter_map(|m| m.get(serde_yaml::Value::String("name".into())))
        .filter_map(|v| v.as_str())
        .collect()
}

fn build_one(
    c: &SensorConfig,
    rate_hz: f64,
    substeps: u32,
    err: &dyn Fn(&str, String) -> ConfigError,
) -> Result<SensorSpec, ConfigError> {
    if c.name.trim().is_empty() || c.name.contains(['/', ' ']) {
        return Err(err("name", format!("expected a non-empty name without `/` or spaces (it names a frame and topics), got `{}`", c.name)));
    }
    if !SENSOR_TYPES.contains(&c.kind.as_str()) {
        return Err(err(
            "type",
            format!(
                "unknown sensor type `{}`{}; expected one of {}",
                c.kind,
                did_you_mean(&c.kind, SENSOR_TYPES),
                SENSOR_TYPES.join(", ")
            ),
        ));
    }
    let finite3 = |key: &str, v: [f64; 3]| -> Result<Vector3, ConfigError> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(Vector3::from(v))
        } else {
            Err(err(key, "expected three finite numbers".into()))
        }
    };
    let position = finite3("position_m", c.position_m)?;
    let rpy = finite3("rpy_deg", c.rpy_deg)?;
    if !(c.rate_hz.is_finite() && c.rate_hz > 0.0) {
        return Err(err(
            "rate_hz",
            format!("expected a rate > 0 Hz, got {}", c.rate_hz),
        ));
    }
    let ratio = rate_hz / c.rate_hz;
    let ticks_per_sample = ratio.round();
    if ticks_per_sample < 1.0 || (ratio - ticks_per_sample).abs() > 1e-9 * ratio {
        return Err(err(
            "rate_hz",
            format!(
                "expected a rate that divides simulation.rate_hz = {rate_hz} Hz, got {} Hz",
                c.rate_hz
            ),
        ));
    }
    let latency_ticks = c.latency_s * rate_hz;
    if !(c.latency_s.is_finite() && c.latency_s >= 0.0)
        || (latency_ticks - latency_ticks.round()).abs() > 1e-6
    {
        return Err(err("latency_s", format!("expected a latency >= 0 that is a whole number of loop ticks (1 / {rate_hz} s), got {} s", c.latency_s)));
    }
    let h = 1.0 / c.rate_hz;
    let noise = |key: &str, n: Option<NoiseConfig>| -> Result<NoiseParameters, ConfigError> {
        noise_parameters(&n.unwrap_or_default(), h).map_err(|(k, m)| err(&join_path(key, k), m))
    };
    // Keys that do not belong to this type are refused, not ignored.
    let given: [(&str, bool); 13] = [
        ("accelerometer", c.accelerometer.is_some()),
        ("gyro", c.gyro.is_some()),
        ("orientation", c.orientation.is_some()),
        ("earth_rate", c.earth_rate.is_some()),
        ("horizontal", c.horizontal.is_some()),
        ("vertical", c.vertical.is_some()),
        ("velocity", c.velocity.is_some()),
        ("dual_antenna", c.dual_antenna.is_some()),
        ("noise", c.noise.is_some()),
        ("hard_iron_t", c.hard_iron_t.is_some()),
        ("min_range_m", c.min_range_m.is_some()),
        ("max_range_m", c.max_range_m.is_some()),
        ("", false),
    ];
    let allowed: &[&str] = match c.kind.as_str() {
        "imu" => &["accelerometer", "gyro", "orientation", "earth_rate"],
        "gnss" => &["horizontal", "vertical", "velocity", "dual_antenna"],
        "magnetometer" => &["noise", "hard_iron_t"],
        "dvl" => &["noise", "min_range_m", "max_range_m"],
        _ => &["noise"],
    };
    for (key, present) in given {
        if present && !allowed.contains(&key) {
            return Err(err(
                key,
                format!(
                    "`{key}` does not apply to a {} sensor (its keys: {})",
                    c.kind,
                    allowed.join(", ")
                ),
            ));
        }
    }
    let parameters = match c.kind.as_str() {
        "imu" => SensorParameters::Imu(ImuParameters {
            accelerometer: noise("accelerometer", c.accelerometer)?,
            gyro: noise("gyro", c.gyro)?,
            orientation: match c.orientation {
                Some(o) => Some(noise("orientation", Some(o))?),
                None => None,
            },
            earth_rate: c.earth_rate.unwrap_or(false),
        }),
        "gnss" => SensorParameters::Gnss(GnssParameters {
            horizontal: noise("horizontal", c.horizontal)?,
            vertical: noise("vertical", c.vertical)?,
            velocity: noise("velocity", c.velocity)?,
            dual_antenna: match &c.dual_antenna {
                Some(d) => {
                    let b = finite3("dual_antenna.baseline_m", d.baseline_m)?;
                    if b.norm() < 1e-3 {
                        return Err(err(
                            "dual_antenna.baseline_m",
                            "expected a baseline of at least 1 mm".into(),
                        ));
                    }
                    Some((b, noise("dual_antenna.heading", Some(d.heading))?))
                }
                None => None,
            },
        }),
        "magnetometer" => SensorParameters::Magnetometer(MagnetometerParameters {
            noise: noise("noise", c.noise)?,
            hard_iron_t: finite3("hard_iron_t", c.hard_iron_t.unwrap_or([0.0; 3]))?,
        }),
        "pressure" => SensorParameters::Pressure(PressureParameters {
            noise: noise("noise", c.noise)?,
        }),
        "dvl" => {
            let min = c.min_range_m.unwrap_or(0.0);
            let max = c.max_range_m.unwrap_or(f64::NAN);
            if !(min.is_finite() && min >= 0.0) {
                return Err(err(
                    "min_range_m",
                    format!("expected a range >= 0 m, got {min}"),
                ));
            }
            if !(max.is_finite() && max > min) {
                return Err(err(
                    "max_range_m",
                    format!(
                        "expected a maximum bottom-lock range > min_range_m = {min} m, got {max}"
                    ),
                ));
            }
            SensorParameters::Dvl(DvlParameters {
                noise: noise("noise", c.noise)?,
                min_range_m: min,
                max_range_m: max,
            })
        }
        _ => SensorParameters::WindSensor(WindSensorParameters {
            noise: noise("noise", c.noise)?,
        }),
    };
    let substeps = substeps.max(1) as u64;
    Ok(SensorSpec {
        name: c.name.clone(),
        parameters,
        mounting: Mounting {
            position_m: position,
            sensor_to_body: rotation_zyx(
                rpy.x.to_radians(),
                rpy.y.to_radians(),
                rpy.z.to_radians(),
            ),
        },
        steps_per_sample: ticks_per_sample as u64 * substeps,
        latency_steps: latency_ticks.round() as u64 * substeps,
        faults: Vec::new(),
    })
}

/// A noise block at sample interval `h_s`; on error (key, message).
pub fn noise_parameters(
    n: &NoiseConfig,
    h_s: f64,
) -> Result<NoiseParameters, (&'static str, String)> {
    let check = |key: &'static str, v: f64| -> Result<f64, (&'static str, String)> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err((key, format!("expected a finite number >= 0, got {v}")))
        }
    };
    let white_sigma = match (n.white_sigma, n.noise_density) {
        (Some(_), Some(_)) => {
            return Err((
                "noise_density",
                "give white_sigma (per sample) or noise_density (per sqrt(Hz)), not both".into(),
            ))
        }
        (Some(s), None) => check("white_sigma", s)?,
        (None, Some(d)) => check("noise_density", d)? / h_s.sqrt(),
        (None, None) => 0.0,
    };
    let bias_sigma = check("bias_sigma", n.bias_sigma)?;
    let bias_correlation_s = check("bias_correlation_s", n.bias_correlation_s)?;
    if bias_sigma > 0.0 && bias_correlation_s <= 0.0 {
        return Err((
            "bias_correlation_s",
            "expected a correlation time > 0 s with bias_sigma".into(),
        ));
    }
    Ok(NoiseParameters {
        white_sigma,
        bias_sigma,
        bias_correlation_s,
        random_walk: check("random_walk", n.random_walk)?,
        turn_on_bias_sigma: check("turn_on_bias_sigma", n.turn_on_bias_sigma)?,
        scale_factor_sigma: check("scale_factor_sigma", n.scale_factor_sigma)?,
        range: check("range", n.range)?,
        resolution: check("resolution", n.resolution)?,
    })
}
