//! Headless batch runs of a fleet scenario (config::fleet): one table per vessel, in the
//! single-vessel table's columns, and one table of the encounters between them.
//!
//! ```text
//! vessel-sim batch FLEET.yaml --out run.csv [--duration SECONDS] [--every N] [--format csv|npy]
//! ```
//! writes `run.<name>.csv` for each vessel (its columns exactly those of a single-vessel
//! run of it, so every tool that reads one reads each; `.npy` alike) and
//! `run.encounters.csv`: per written step one row per pair of vessels, `t, a, b` (the two
//! names), `distance` (m, between the COs), `clearance` (distance minus both bounding
//! radii, m; negative: the hulls' spheres overlap), `t_cpa` (s from t to the closest point
//! of approach at the present velocities over ground, 0 when not closing), `d_cpa` (m),
//! `cpa_clearance` (m), `overlapping` (0/1), `overlaps` (onsets so far). A path without
//! an extension gets the format's. `--out` is required (several files). MCAP is not
//! written for a fleet.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::config::fleet::FleetScenario;
use crate::io::batch::BatchArgs;
use crate::io::fleet_timeline::FleetTimeline;
use crate::io::output::{columns, csv, npy, Format};
use crate::model::environment::EnvironmentSample;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Commands, StepOutput};
use crate::model::world::World;

/// The scenario file lists `vessels:` (read as YAML; an unreadable file is left to the
/// single-vessel path's error).
pub fn is_fleet(path: &str) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_yaml::from_str::<serde_yaml::Value>(&t).ok())
        .is_some_and(|v| v.get("vessels").is_some())
}

/// `vessel-sim batch FLEET.yaml ...`.
pub fn main(a: &BatchArgs) -> Result<(), String> {
    let fleet = FleetScenario::from_file(Path::new(&a.scenario)).map_err(|e| e.to_string())?;
    let duration = a
        .duration_s
        .or(fleet.simulation.duration_s)
        .ok_or_else(|| {
            format!(
                "no duration: give --duration or simulation.duration_s in {}",
                fleet.origin
            )
        })?;
    let format = a.resolved_format();
    if format == Format::Mcap {
        return Err("a fleet's batch run writes CSV or .npy tables (no MCAP yet)".into());
    }
    let out = a.out.as_deref().ok_or_else(|| {
        "a fleet writes one table per vessel: give --out FILE.csv (written as FILE.<vessel>.csv and FILE.encounters.csv)".to_string()
    })?;
    let paths = FleetPaths::new(out, format, &fleet);
    run(&fleet, duration, a.every, format, &paths).map(|_| ())
}

/// Where a fleet's tables go.
#[derive(Clone, Debug, PartialEq)]
pub struct FleetPaths {
    /// One per vessel, in the scenario's order.
    pub vessels: Vec<PathBuf>,
    pub encounters: PathBuf,
}

impl FleetPaths {
    /// `run.csv` -> `run.<name>.csv` per vessel and `run.encounters.csv`.
    pub fn new(out: &str, format: Format, fleet: &FleetScenario) -> Self {
        let p = Path::new(out);
        let ext = match format {
            Format::Npy => "npy",
            _ => "csv",
        };
        let stem = match p.extension() {
            Some(_) => p.with_extension(""),
            None => p.to_path_buf(),
        };
        let with = |name: &str, ext: &str| {
            let mut s = stem.clone().into_os_string();
            s.push(format!(".{name}.{ext}"));
            PathBuf::from(s)
        };
        FleetPaths {
            vessels: fleet.members.iter().map(|m| with(&m.name, ext)).collect(),
            encounters: with("encounters", "csv"),
        }
    }
}

/// The physics steps of a run of `duration_s` at step `h` (as the single-vessel batch).
fn steps_for(duration_s: f64, h: f64) -> u64 {
    (duration_s / h - 1e-9).ceil().max(0.0) as u64
}

/// Values per block before it is encoded and written.
const BLOCK_VALUES: usize = 32 * 1024;

/// One vessel's table on its way out.
struct Table {
    out: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
    ncols: usize,
    block: Vec<f64>,
    bytes: Vec<u8>,
    npy: bool,
}

impl Table {
    fn flush_block(&mut self) -> Result<(), String> {
        let r = if self.npy {
            npy::write_rows(&mut self.out, &self.block)
        } else {
            self.bytes.clear();
            csv::push_rows(&mut self.bytes, &self.block, self.ncols);
            self.out.write_all(&self.bytes)
        };
        self.block.clear();
        r.map_err(|e| format!("writing {}: {e}", self.path.display()))
    }
}

fn create(path: &Path) -> Result<std::io::BufWriter<std::fs::File>, String> {
    std::fs::File::create(path)
        .map(|f| std::io::BufWriter::with_capacity(1 << 16, f))
        .map_err(|e| format!("cannot create {}: {e}", path.display()))
}

/// Run `fleet` for `duration_s`, writing every `every`-th step (and the first and last) to
/// the tables at `paths`; returns the steps taken.
pub fn run(
    fleet: &FleetScenario,
    duration_s: f64,
    every: usize,
    format: Format,
    paths: &FleetPaths,
) -> Result<u64, String> {
    let mut world: World = fleet.build_world().map_err(|e| e.to_string())?;
    let mut sensors: Vec<SensorSuite> = fleet
        .members
        .iter()
        .map(|m| m.scenario.build_sensor_suite())
        .collect();
    let mut held: Vec<Commands> = fleet
        .members
        .iter()
        .map(|m| m.scenario.initial_commands())
        .collect();
    let mut timeline = FleetTimeline::new(fleet);
    let mut environment = fleet.environment.clone();
    let steps = steps_for(duration_s, world.step_s());
    let every = every.max(1) as u64;
    let rows = 1 + steps / every + u64::from(!steps.is_multiple_of(every));
    let npy = format == Format::Npy;

    let mut tables = Vec::with_capacity(world.len());
    for (i, path) in paths.vessels.iter().enumerate() {
        let names = columns::names(world.vessel(i).simulator(), &sensors[i]);
        let mut out = create(path)?;
        let head = if npy {
            npy::header(&names, rows)
        } else {
            let mut h = Vec::new();
            csv::push_header(&mut h, &names);
            h
        };
        out.write_all(&head)
            .map_err(|e| format!("writing {}: {e}", path.display()))?;
        tables.push(Table {
            out,
            path: path.clone(),
            ncols: names.len(),
            block: Vec::with_capacity(BLOCK_VALUES + names.len()),
            bytes: Vec::new(),
            npy,
        });
    }
    let mut encounters = create(&paths.encounters)?;
    let enc_err = |e: std::io::Error| format!("writing {}: {e}", paths.encounters.display());
    writeln!(
        encounters,
        "t,a,b,distance,clearance,t_cpa,d_cpa,cpa_clearance,overlapping,overlaps"
    )
    .map_err(enc_err)?;

    let write_rows = |world: &World,
                      sensors: &[SensorSuite],
                      tables: &mut [Table],
                      encounters: &mut std::io::BufWriter<std::fs::File>,
                      first: bool|
     -> Result<(), String> {
        let empty = StepOutput::default();
        for (i, t) in tables.iter_mut().enumerate() {
            let v = world.vessel(i);
            let output = if first { &empty } else { v.output() };
            columns::push_row(&mut t.block, v.state(), output, &sensors[i]);
            if t.block.len() >= BLOCK_VALUES {
                t.flush_block()?;
            }
        }
        let time = world.time_s();
        for e in world.encounters() {
            writeln!(
                encounters,
                "{time},{},{},{},{},{},{},{},{},{}",
                world.vessel(e.a).name(),
                world.vessel(e.b).name(),
                e.distance_m,
                e.clearance_m,
                e.t_cpa_s,
                e.d_cpa_m,
                e.cpa_clearance_m,
                u8::from(e.overlapping),
                e.overlaps
            )
            .map_err(enc_err)?;
        }
        Ok(())
    };

    for (i, s) in sensors.iter_mut().enumerate() {
        s.sample_state(world.vessel(i).state(), &EnvironmentSample::default());
    }
    write_rows(&world, &sensors, &mut tables, &mut encounters, true)?;
    for k in 1..=steps {
        timeline
            .apply(
                world.time_s(),
                &mut held,
                &mut world,
                &mut environment,
                fleet,
            )
            .map_err(|e| e.to_string())?;
        for (i, c) in held.iter().enumerate() {
            world.set_commands(i, c);
        }
        if world.step().is_err() {
            let v = world
                .vessels()
                .iter()
                .find(|v| v.last_fault().is_some())
                .expect("a craft failed");
            return Err(format!(
                "vessel {}: {}",
                v.name(),
                v.last_fault().expect("its fault")
            ));
        }
        for (i, s) in sensors.iter_mut().enumerate() {
            let v = world.vessel(i);
            s.sample_state(v.state(), &v.output().environment);
        }
        if k.is_multiple_of(every) || k == steps {
            write_rows(&world, &sensors, &mut tables, &mut encounters, false)?;
        }
    }
    for t in &mut tables {
        t.flush_block()?;
        t.out
            .flush()
            .map_err(|e| format!("writing {}: {e}", t.path.display()))?;
    }
    encounters.flush().map_err(enc_err)?;
    Ok(steps)
}
