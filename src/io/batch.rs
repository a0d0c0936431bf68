//! Headless batch runs to CSV, `.npy` and MCAP.
//!
//! ```text
//! vessel-sim batch SCENARIO.yaml [--duration SECONDS] [--out FILE] [--format csv|npy|mcap] [--every N] [--columns LIST]
//! ```
//! Runs the scenario headless, as fast as the CPU allows, for `--duration` seconds (else
//! the scenario's `simulation.duration_s`), with the commands of its `commands:` section
//! changed by its `timeline:`, and writes to `--out` (default: standard output) in the
//! format `--format` names, else the one of the file's extension (`.csv`, `.npy`,
//! `.mcap`), else CSV. SCENARIO may be `default` for the embedded default scenario.
//! `--every N` writes every N-th physics step of the table (default 1; the first and last
//! rows are always written). The physics step is 1 / (simulation.rate_hz * simulation.substeps).
//! `--columns LIST` writes only these columns of the table (comma-separated names, globs
//! such as `*_thrust` or `wind_*`, the groups `eta`, `nu`, `actuators`; `t` always, first;
//! the table's order; see `columns::select`); without it, every column. MCAP is topics, not
//! columns: `--columns` with MCAP is refused.
//!
//! The table (CSV, or `.npy`: a NumPy structured array with one float64 field per
//! column, named and ordered as the CSV header, flags as 0.0 / 1.0; see
//! `crate::io::output::npy`). CSV floats are the shortest text that reads back to the
//! same bits. MCAP: a rosbag2 file of what the node publishes, the state at its publish
//! rate, with no controller (see `crate::io::output::recorder`; `--every` does not apply).
//!
//! Columns (one header line, then one row per written step; SI units, radians):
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
use crate::io::output::{self, columns, Format, Rows, TableFormat};
use crate::io::timeline::Timeline;
use crate::model::environment::EnvironmentSample;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Simulator, StepOutput};

/// Parsed command line of `vessel-sim batch`.
#[derive(Clone, Debug, PartialEq)]
pub struct BatchArgs {
    pub scenario: String,
    pub duration_s: Option<f64>,
    pub out: Option<String>,
    pub every: usize,
    /// `--format`; None: by `out`'s extension, else CSV.
    pub format: Option<Format>,
    /// `--columns`: the table's columns to write (None: all).
    pub columns: Option<String>,
}

pub const USAGE: &str =
    "usage: vessel-sim batch SCENARIO.yaml|default [--duration SECONDS] [--out FILE.csv|FILE.npy|FILE.mcap] [--format csv|npy|mcap] [--every N] [--columns NAME,GLOB,...]";

/// What `vessel-sim batch --help` prints.
pub fn help() -> String {
    format!(
        "vessel-sim batch: run a scenario headless, as fast as the CPU allows, and write its table \
(CSV or .npy) or a rosbag2 MCAP bag of what the node would publish.

{USAGE}

Arguments:
  SCENARIO.yaml|default    a scenario file (one vessel or a fleet), or `default`: the embedded default scenario

Options:
  --duration SECONDS       simulated time (default: the scenario's simulation.duration_s)
  --out FILE               where to write (default: standard output); its extension names the format:
                           .csv, .npy or .mcap (another extension is refused unless --format is given)
  --format csv|npy|mcap    the format, whatever --out's extension (default: by the extension, else CSV)
  --every N                write every N-th physics step of the table (default 1; the first and last
                           rows always); not for MCAP, which is at the node's publish rate
  -h, --help               print this help

A fleet scenario writes FILE.<vessel>.csv per vessel and FILE.encounters.csv (--out required; no MCAP).
The columns are listed in the batch docs (docs/batch.md).

Exit codes: 0 written; 2 bad arguments, a bad scenario, or the run failed (the reason on stderr).
"
    )
}

/// The metavariable of option `name`, for a message about its missing value.
fn value_of(name: &str) -> &'static str {
    match name {
        "--duration" => "SECONDS",
        "--out" => "FILE",
        "--format" => "csv|npy|mcap",
        "--every" => "N",
        _ => "",
    }
}

impl BatchArgs {
    /// Parse the arguments after `batch` (a leading `batch` is skipped).
    pub fn parse(args: &[String]) -> Result<BatchArgs, String> {
        let mut it = args.iter().peekable();
        if it.peek().map(|s| s.as_str()) == Some("batch") {
            it.next();
        }
        let mut scenario: Option<String> = None;
        let mut duration_s = None;
        let mut out = None;
        let mut every = 1usize;
        let mut format = None;
        let mut columns = None;
        while let Some(a) = it.next() {
            let mut value =
                |name: &str| crate::io::cli::value("batch", name, value_of(name), &mut it);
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
                "--format" => {
                    let v = value("--format")?;
                    format = Some(Format::from_name(&v).ok_or_else(|| {
                        format!("--format: expected one of {}, got `{v}`", Format::NAMES)
                    })?);
                }
                "--columns" => columns = Some(value("--columns")?),
                "-h" | "--help" => return Err(USAGE.to_string()),
                s if s.starts_with('-') && s.len() > 1 => {
                    let help = help();
                    let known = crate::io::cli::options_in(&help);
                    return Err(crate::io::cli::unexpected("batch", s, &known));
                }
                s => {
                    if let Some(first) = &scenario {
                        return Err(crate::io::cli::extra_positional(
                            "batch", s, "SCENARIO", first,
                        ));
                    }
                    scenario = Some(s.to_string());
                }
            }
        }
        // Without --format the extension names the format: another would write one format
        // under the name of another (`--out x.parquet` a CSV).
        if let (None, Some(path)) = (format, &out) {
            crate::io::cli::check_extension("--out", path, Format::EXTENSIONS, "the batch writes")
                .map_err(|e| format!("{e} (or name the format with --format csv|npy|mcap)"))?;
        }
        Ok(BatchArgs {
            scenario: scenario.ok_or_else(|| {
                format!(
                    "which scenario? give SCENARIO.yaml, or `default` for the embedded one\n  {}",
                    crate::io::cli::see_help("batch")
                )
            })?,
            duration_s,
            out,
            every,
            format,
            columns,
        })
    }

    /// `--format`, else by `--out`'s extension, else CSV.
    pub fn resolved_format(&self) -> Format {
        self.format
            .or_else(|| self.out.as_deref().and_then(Format::from_path))
            .unwrap_or(Format::Csv)
    }
}

/// `vessel-sim batch ...`: run and write the table or the bag. Errors are printable messages.
pub fn main(args: &[String]) -> Result<(), String> {
    let a = BatchArgs::parse(args)?;
    if crate::io::fleet_batch::is_fleet(&a.scenario) {
        if a.columns.is_some() {
            return Err(
                "--columns: not for a fleet scenario (its tables are written whole, one per vessel)"
                    .into(),
            );
        }
        return crate::io::fleet_batch::main(&a);
    }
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
    let format = a.resolved_format();
    if a.columns.is_some() && format == Format::Mcap {
        return Err(
            "--columns chooses the table's columns (CSV, .npy); an MCAP bag holds the node's topics, not columns: drop --columns, or write .csv or .npy"
                .into(),
        );
    }
    let column_list = a.columns.as_deref();
    // The bag's metadata names its file.
    let file_name = a
        .out
        .as_deref()
        .and_then(|p| Path::new(p).file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "stdout.mcap".into());
    let write = |w: &mut dyn Write| -> Result<(), String> {
        match format {
            Format::Csv => run_table_columns(
                &scenario,
                duration,
                a.every,
                TableFormat::Csv,
                column_list,
                w,
            )
            .map(|_| ()),
            Format::Npy => run_table_columns(
                &scenario,
                duration,
                a.every,
                TableFormat::Npy,
                column_list,
                w,
            )
            .map(|_| ()),
            Format::Mcap => write_bag(&scenario, duration, &file_name, w),
        }
    };
    match &a.out {
        Some(path) => {
            let f =
                std::fs::File::create(path).map_err(|e| format!("cannot create {path}: {e}"))?;
            let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
            write(&mut w).map_err(|e| format!("{path}: {e}"))?;
            w.flush().map_err(|e| format!("writing {path}: {e}"))
        }
        None => {
            let mut w = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            write(&mut w)?;
            w.flush().map_err(|e| format!("writing stdout: {e}"))
        }
    }
}

#[cfg(feature = "ros")]
fn write_bag(
    scenario: &Scenario,
    duration_s: f64,
    file_name: &str,
    out: &mut dyn Write,
) -> Result<(), String> {
    crate::io::output::recorder::run(scenario, duration_s, file_name, out).map(|_| ())
}

#[cfg(not(feature = "ros"))]
fn write_bag(_: &Scenario, _: f64, _: &str, _: &mut dyn Write) -> Result<(), String> {
    Err("MCAP output needs the `ros` feature (its message types)".into())
}

/// Run `scenario` for `duration_s` and write CSV rows to `out`; returns the steps taken.
pub fn run<W: Write>(
    scenario: &Scenario,
    duration_s: f64,
    every: usize,
    out: &mut W,
) -> Result<u64, String> {
    run_table(scenario, duration_s, every, TableFormat::Csv, out)
}

/// The physics steps of a run of `duration_s` at step `h`.
fn steps_for(duration_s: f64, h: f64) -> u64 {
    (duration_s / h - 1e-9).ceil().max(0.0) as u64
}

/// Rows written for `steps` steps at `--every`: t = 0, every `every`-th step, the last.
fn rows_for(steps: u64, every: u64) -> u64 {
    1 + steps / every + u64::from(!steps.is_multiple_of(every))
}

/// Run `scenario` for `duration_s` and write the table to `out` in `format` (every
/// `every`-th step, the first and the last); returns the steps taken.
pub fn run_table<W: Write + ?Sized>(
    scenario: &Scenario,
    duration_s: f64,
    every: usize,
    format: TableFormat,
    out: &mut W,
) -> Result<u64, String> {
    run_table_columns(scenario, duration_s, every, format, None, out)
}

/// `run_table` writing only the columns the list `columns` names (`columns::select`; an
/// unknown name is an error before the run), or all of them.
pub fn run_table_columns<W: Write + ?Sized>(
    scenario: &Scenario,
    duration_s: f64,
    every: usize,
    format: TableFormat,
    column_list: Option<&str>,
    out: &mut W,
) -> Result<u64, String> {
    let mut sim = scenario.build_simulator().map_err(|e| e.to_string())?;
    let mut sensors = scenario.build_sensor_suite();
    let mut timeline = Timeline::new(scenario);
    let mut commands = scenario.initial_commands();
    let mut environment = scenario.environment.clone();
    let names = columns::names(&sim, &sensors);
    let select = column_list
        .map(|list| columns::select(&names, list).map_err(|e| format!("--columns: {e}")))
        .transpose()?;
    let steps = steps_for(duration_s, sim.step_s());
    let every = every.max(1) as u64;
    output::write_table_of(
        &mut &mut *out,
        format,
        &names,
        select.as_deref(),
        rows_for(steps, every),
        |rows: &mut Rows| {
            sensors.sample_state(sim.state(), &EnvironmentSample::default());
            rows.push(|r| columns::push_row(r, sim.state(), &StepOutput::default(), &sensors))?;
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
                if k.is_multiple_of(every) || k == steps {
                    rows.push(|r| columns::push_row(r, sim.state(), sim.last_output(), &sensors))?;
                }
            }
            Ok(steps)
        },
    )
}

/// The CSV header line (with newline) for this simulator's thrusters, without sensors.
pub fn header(sim: &Simulator) -> String {
    header_with_sensors(
        sim,
        &SensorSuite::new(Vec::new(), Default::default(), 0, 1.0),
    )
}

/// The CSV header line (with newline) for this simulator's thrusters and these sensors.
pub fn header_with_sensors(sim: &Simulator, sensors: &SensorSuite) -> String {
    let mut s = columns::names(sim, sensors).join(",");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_counted_ahead_match_the_loop() {
        for steps in 0..40u64 {
            for every in 1..12u64 {
                let looped = 1
                    + (1..=steps)
                        .filter(|k| k % every == 0 || *k == steps)
                        .count();
                assert_eq!(rows_for(steps, every), looped as u64, "{steps} {every}");
            }
        }
    }
}
