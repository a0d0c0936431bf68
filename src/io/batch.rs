//! OWNER: dynamics core (issue 2): headless batch runs to CSV.
//!
//! ```text
//! vessel-sim batch SCENARIO.yaml [--duration SECONDS] [--out run.csv] [--every N]
//! ```
//! Runs the scenario headless, as fast as the CPU allows, for `--duration` seconds (else
//! the scenario's `simulation.duration_s`), with the commands of its `commands:` section
//! changed by its `timeline:`, and writes CSV to `--out` (default: standard output).
//! SCENARIO may be `default` for the embedded default scenario. `--every N` writes every
//! N-th physics step (default 1; the first and last rows are always written).
//! The physics step is 1 / (simulation.rate_hz * simulation.substeps).
//!
//! CSV columns (one header line, then one row per written step; SI units, radians):
//! - `t`: time, s
//! - `N, E, D`: position in NED, m; `phi, theta, psi`: zyx Euler angles, rad (psi is
//!   not wrapped for Euler-angle vessels, it keeps growing in a steady turn)
//! - `u, v, w`: BODY linear velocity, m/s; `p, q, r`: BODY angular velocity, rad/s
//! - per thruster, in the vessel file's order: `<name>_speed` (shaft speed, rad/s),
//!   `<name>_angle` (azimuth angle, rad; 0 for fixed thrusters), `<name>_thrust` (N)
//! - per load `wind, waves, drift, current, thrust, environment`: `<load>_X, <load>_Y,
//!   <load>_Z` (N) and `<load>_K, <load>_M, <load>_N` (N m), BODY at CO. `current` is
//!   the current's share of the hydrodynamic load, hydro(nu_r) - hydro(nu); `thrust` is
//!   the thrusters plus the direct tau command; `environment` = wind + waves + drift +
//!   current. Loads are those that drove the step ending at `t` (sampled at its start,
//!   t - h); on the first row (t = 0, before any step) they are 0.
//! - `current_vel_N, current_vel_E, current_vel_D`: current velocity in NED (the way the
//!   water moves), m/s; `wind_vel_N, wind_vel_E, wind_vel_D`: wind velocity in NED (the way the air
//!   moves), m/s; `wave_elevation`: wave elevation at the craft, m, positive up.
//! - per sensor, in the vessel file's order (then the scenario's additions), the latest
//!   sample, held between samples (sample and hold: a 5 Hz GNSS repeats its values on the
//!   19 rows between two fixes of a 100 Hz run; `<name>_stamp` says when it was measured;
//!   NaN before the first sample, e.g. a DVL that never had bottom lock). Latency is a delivery delay and does not shift
//!   these columns. `<name>_valid`: 0 when the last sample due was lost (an outage, a DVL
//!   without bottom lock), else 1. Vectors in the sensor's own axes (its mounting applied
//!   to FRD):
//!   - imu: `_fx, _fy, _fz` specific force (m/s^2, level at rest fz = -g), `_wx, _wy, _wz`
//!     angular rate (rad/s), with an AHRS `_roll, _pitch, _yaw` (rad, sensor -> NED, zyx);
//!   - gnss: `_fix` (1 fix, 0 no fix: antenna under water, or the sample lost), `_lat`,
//!     `_lon` (deg), `_height` (m above the WGS-84 ellipsoid), `_vel_N, _vel_E, _vel_D`
//!     (m/s over ground), with two antennas `_heading` (rad from North);
//!   - magnetometer: `_mx, _my, _mz` (T); pressure: `_pressure` (Pa);
//!   - dvl: `_vx, _vy, _vz` (m/s over ground); wind_sensor: `_vx, _vy, _vz` (m/s, the air
//!     relative to the sensor).

use std::io::Write;
use std::path::Path;

use crate::config::scenario::Scenario;
use crate::io::timeline::Timeline;
use crate::model::environment::EnvironmentSample;
use crate::model::sensors::suite::SensorParameters;
use crate::model::sensors::{Reading, SensorSuite};
use crate::model::simulator::{Simulator, State, StepOutput};

const LOADS: [&str; 6] = ["wind", "waves", "drift", "current", "thrust", "environment"];
const DOF: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];

/// Parsed command line of `vessel-sim batch`.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchArgs {
    pub scenario: String,
    pub duration_s: Option<f64>,
    pub out: Option<String>,
    pub every: usize,
}

pub const USAGE: &str =
    "usage: vessel-sim batch SCENARIO.yaml|default [--duration SECONDS] [--out FILE.csv] [--every N]";

impl BatchArgs {
    /// Parse the arguments after `batch` (a leading `batch` is skipped).
    pub fn parse(args: &[String]) -> Result<BatchArgs, String> {
        let mut it = args.iter().peekable();
        if it.peek().map(|s| s.as_str()) == Some("batch") {
            it.next();
        }
        let mut scenario = None;
        let mut duration_s = None;
        let mut out = None;
        let mut every = 1usize;
        while let Some(a) = it.next() {
            let mut value = |name: &str| {
                it.next()
                    .cloned()
                    .ok_or_else(|| format!("{name} needs a value\n{USAGE}"))
            };
            match a.as_str() {
                "--duration" => {
                    let v = value("--duration")?;
                    let d: f64 = v
                        .parse()
                        .map_err(|_| format!("--duration: expected seconds, got `{v}`"))?;
                    if !(d.is_finite() && d > 0.0) {
                        return Err(format!("--duration: expected a time > 0, got {d}"));
                    }
                    duration_s = Some(d);
                }
                "--out" => out = Some(value("--out")?),
                "--every" => {
                    let v = value("--every")?;
                    every =
                        v.parse().ok().filter(|&n: &usize| n >= 1).ok_or_else(|| {
                            format!("--every: expected an integer >= 1, got `{v}`")
                        })?;
                }
                "-h" | "--help" => return Err(USAGE.to_string()),
                s if s.starts_with("--") => return Err(format!("unknown option `{s}`\n{USAGE}")),
                s => {
                    if scenario.is_some() {
                        return Err(format!("unexpected argument `{s}`\n{USAGE}"));
                    }
                    scenario = Some(s.to_string());
                }
            }
        }
        Ok(BatchArgs {
            scenario: scenario.ok_or_else(|| format!("missing SCENARIO\n{USAGE}"))?,
            duration_s,
            out,
            every,
        })
    }
}

/// `vessel-sim batch ...`: run and write the CSV. Errors are printable messages.
pub fn main(args: &[String]) -> Result<(), String> {
    let a = BatchArgs::parse(args)?;
    let scenario = if a.scenario == "default" && !Path::new("default").exists() {
        Scenario::embedded_default()
    } else {
        Scenario::from_file(Path::new(&a.scenario))
    }
    .map_err(|e| e.to_string())?;
    let duration = a
        .duration_s
        .or(scenario.simulation.duration_s)
        .ok_or_else(|| {
            format!(
                "no duration: give --duration or simulation.duration_s in {}",
                scenario.origin
            )
        })?;
    match &a.out {
        Some(path) => {
            let f =
                std::fs::File::create(path).map_err(|e| format!("cannot create {path}: {e}"))?;
            let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
            run(&scenario, duration, a.every, &mut w)?;
            w.flush().map_err(|e| format!("writing {path}: {e}"))
        }
        None => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
            run(&scenario, duration, a.every, &mut w)?;
            w.flush().map_err(|e| format!("writing stdout: {e}"))
        }
    }
}

/// Run `scenario` for `duration_s` and write CSV rows to `out`; returns the steps taken.
pub fn run<W: Write>(
    scenario: &Scenario,
    duration_s: f64,
    every: usize,
    out: &mut W,
) -> Result<u64, String> {
    let mut sim = scenario.build_simulator().map_err(|e| e.to_string())?;
    let mut sensors = scenario.build_sensor_suite();
    let mut timeline = Timeline::new(scenario);
    let mut commands = scenario.initial_commands();
    let mut environment = scenario.environment.clone();
    let io_err = |e: std::io::Error| format!("writing CSV: {e}");
    out.write_all(header_with_sensors(&sim, &sensors).as_bytes())
        .map_err(io_err)?;
    sensors.sample_state(sim.state(), &EnvironmentSample::default());
    write_row(out, sim.state(), &StepOutput::default(), &sensors).map_err(io_err)?;
    let h = sim.step_s();
    let steps = (duration_s / h - 1e-9).ceil().max(0.0) as u64;
    let every = every.max(1) as u64;
    for k in 1..=steps {
        timeline
            .apply(
                sim.time_s(),
                &mut commands,
                &mut sim,
                &mut environment,
                scenario,
            )
            .map_err(|e| e.to_string())?;
        sim.step(&commands).map_err(|e| e.to_string())?;
        sensors.sample_state(sim.state(), &sim.last_output().environment);
        if k % every == 0 || k == steps {
            write_row(out, sim.state(), sim.last_output(), &sensors).map_err(io_err)?;
        }
    }
    Ok(steps)
}

/// The CSV header line (with newline) for this simulator's thrusters, without sensors.
pub fn header(sim: &Simulator) -> String {
    header_with_sensors(
        sim,
        &SensorSuite::new(Vec::new(), Default::default(), 0, 1.0),
    )
}

/// The column suffixes of one sensor (after `<name>_`).
fn sensor_suffixes(p: &SensorParameters) -> &'static [&'static str] {
    match p {
        SensorParameters::Imu(i) if i.orientation.is_some() => {
            &["fx", "fy", "fz", "wx", "wy", "wz", "roll", "pitch", "yaw"]
        }
        SensorParameters::Imu(_) => &["fx", "fy", "fz", "wx", "wy", "wz"],
        SensorParameters::Gnss(g) if g.dual_antenna.is_some() => &[
            "fix", "lat", "lon", "height", "vel_N", "vel_E", "vel_D", "heading",
        ],
        SensorParameters::Gnss(_) => &["fix", "lat", "lon", "height", "vel_N", "vel_E", "vel_D"],
        SensorParameters::Magnetometer(_) => &["mx", "my", "mz"],
        SensorParameters::Pressure(_) => &["pressure"],
        SensorParameters::Dvl(_) | SensorParameters::WindSensor(_) => &["vx", "vy", "vz"],
    }
}

/// The CSV header line (with newline) for this simulator's thrusters and these sensors.
pub fn header_with_sensors(sim: &Simulator, sensors: &SensorSuite) -> String {
    let mut cols: Vec<String> = [
        "t", "N", "E", "D", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for t in sim.thrusters() {
        for suffix in ["speed", "angle", "thrust"] {
            cols.push(format!("{}_{suffix}", t.name));
        }
    }
    for f in sim.fins() {
        cols.push(format!("{}_deflection", f.name));
    }
    for l in LOADS {
        for d in DOF {
            cols.push(format!("{l}_{d}"));
        }
    }
    for c in [
        "current_vel_N",
        "current_vel_E",
        "current_vel_D",
        "wind_vel_N",
        "wind_vel_E",
        "wind_vel_D",
        "wave_elevation",
    ] {
        cols.push(c.to_string());
    }
    for s in sensors.sensors() {
        cols.push(format!("{}_stamp", s.name()));
        cols.push(format!("{}_valid", s.name()));
        for suffix in sensor_suffixes(&s.spec.parameters) {
            cols.push(format!("{}_{suffix}", s.name()));
        }
    }
    let mut s = cols.join(",");
    s.push('\n');
    s
}

fn write_row<W: Write>(
    out: &mut W,
    s: &State,
    o: &StepOutput,
    sensors: &SensorSuite,
) -> std::io::Result<()> {
    write!(out, "{}", s.time_s)?;
    for v in s.eta.iter().chain(s.nu.iter()) {
        write!(out, ",{v}")?;
    }
    for t in &s.thrusters {
        write!(out, ",{},{},{}", t.speed, t.angle_rad, t.thrust_n)?;
    }
    for a in &s.fin_angles_rad {
        write!(out, ",{a}")?;
    }
    let l = &o.loads;
    for load in [
        &l.wind,
        &l.waves,
        &l.drift,
        &l.current,
        &l.thrust,
        &l.environment,
    ] {
        for v in load.iter() {
            write!(out, ",{v}")?;
        }
    }
    let e = &o.environment;
    for v in e.current_ned_mps.iter().chain(e.wind_ned_mps.iter()) {
        write!(out, ",{v}")?;
    }
    write!(out, ",{}", e.wave_elevation_m)?;
    for sensor in sensors.sensors() {
        write_sensor(out, sensor)?;
    }
    writeln!(out)
}

/// `_stamp, _valid` and the held values of one sensor (NaN before its first sample).
fn write_sensor<W: Write>(
    out: &mut W,
    sensor: &crate::model::sensors::Sensor,
) -> std::io::Result<()> {
    let Some(sample) = sensor.latest() else {
        write!(out, ",NaN,0")?;
        for _ in sensor_suffixes(&sensor.spec.parameters) {
            write!(out, ",NaN")?;
        }
        return Ok(());
    };
    write!(out, ",{},{}", sample.stamp_s, u8::from(sensor.valid()))?;
    let v3 = |out: &mut W, v: &crate::model::Vector3| write!(out, ",{},{},{}", v.x, v.y, v.z);
    match &sample.reading {
        Reading::Imu {
            specific_force_mps2,
            angular_rate_rad_s,
            orientation,
        } => {
            v3(out, specific_force_mps2)?;
            v3(out, angular_rate_rad_s)?;
            if let Some(r) = orientation {
                // zyx angles of R (sensor -> NED).
                let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
                let roll = r[(2, 1)].atan2(r[(2, 2)]);
                let yaw = r[(1, 0)].atan2(r[(0, 0)]);
                write!(out, ",{roll},{pitch},{yaw}")?;
            }
        }
        Reading::Gnss(g) => {
            let fix = g.fix && sensor.valid();
            write!(
                out,
                ",{},{},{},{}",
                u8::from(fix),
                g.latitude_deg,
                g.longitude_deg,
                g.height_m
            )?;
            v3(out, &g.velocity_ned_mps)?;
            if let Some(h) = g.heading_rad {
                write!(out, ",{h}")?;
            }
        }
        Reading::Magnetometer { field_t } => v3(out, field_t)?,
        Reading::Pressure { pressure_pa } => write!(out, ",{pressure_pa}")?,
        Reading::Dvl { velocity_mps } | Reading::Wind { velocity_mps } => v3(out, velocity_mps)?,
    }
    Ok(())
}
