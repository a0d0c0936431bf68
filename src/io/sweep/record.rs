//! `vessel-sim run SCENARIO --csv FILE`: the node writes the batch table's columns (see
//! `crate::io::batch`) every tick to FILE, as `vessel-sim batch` does every step, so that a
//! closed loop's metrics are computed on the same columns, in NED/FRD and to the last bit,
//! as an open loop's. A `~/reset` goes on in the same file (t starts again).

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use ros2_client::ParameterValue;

use crate::io::output::{columns, csv};
use crate::io::ros::commands::CommandLimits;
use crate::io::ros::host::{FinInfo, SimHost, ThrusterInfo, WaveSurface};
use crate::io::ros::sim_host::ScenarioHost;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Commands, SimError, State, StepOutput};

/// Takes `--csv FILE` out of the node's non-ROS arguments.
pub fn take_csv_option(rest: &mut Vec<String>) -> Result<Option<PathBuf>, String> {
    let Some(i) = rest.iter().position(|a| a == "--csv") else {
        return Ok(None);
    };
    if i + 1 >= rest.len() {
        return Err("--csv needs a file".into());
    }
    let path = PathBuf::from(rest.remove(i + 1));
    rest.remove(i);
    Ok(Some(path))
}

/// The host, writing a row after every tick (and the t = 0 row now).
pub struct CsvRecordingHost {
    inner: ScenarioHost,
    out: BufWriter<std::fs::File>,
    row: Vec<f64>,
    bytes: Vec<u8>,
    ncols: usize,
    path: PathBuf,
    failed: bool,
}

impl CsvRecordingHost {
    pub fn new(inner: ScenarioHost, path: &Path) -> Result<Self, String> {
        let file = std::fs::File::create(path)
            .map_err(|e| format!("--csv: cannot create {}: {e}", path.display()))?;
        let empty = SensorSuite::new(Vec::new(), Default::default(), 0, 1.0);
        let names = {
            let sensors = inner.sensors().map(|(s, _, _)| s).unwrap_or(&empty);
            columns::names(inner.simulator(), sensors)
        };
        let mut host = Self {
            ncols: names.len(),
            inner,
            out: BufWriter::with_capacity(1 << 16, file),
            row: Vec::new(),
            bytes: Vec::new(),
            path: path.to_path_buf(),
            failed: false,
        };
        csv::push_header(&mut host.bytes, &names);
        host.write(&StepOutput::default());
        Ok(host)
    }

    fn write(&mut self, output: &StepOutput) {
        if self.failed {
            return;
        }
        let empty;
        let sensors = match self.inner.sensors() {
            Some((s, _, _)) => s,
            None => {
                empty = SensorSuite::new(Vec::new(), Default::default(), 0, 1.0);
                &empty
            }
        };
        self.row.clear();
        columns::push_row(&mut self.row, self.inner.state(), output, sensors);
        csv::push_rows(&mut self.bytes, &self.row, self.ncols);
        if let Err(e) = self.out.write_all(&self.bytes) {
            log::error!(
                "--csv {}: {e}; no more rows are written",
                self.path.display()
            );
            self.failed = true;
        }
        self.bytes.clear();
    }
}

impl Drop for CsvRecordingHost {
    fn drop(&mut self) {
        if let Err(e) = self.out.flush() {
            log::error!("--csv {}: {e}", self.path.display());
        }
    }
}

impl SimHost for CsvRecordingHost {
    fn step_s(&self) -> f64 {
        self.inner.step_s()
    }
    fn step(
        &mut self,
        commands: &Commands,
        speed_set: &[bool],
        angle_set: &[bool],
        fin_set: &[bool],
    ) -> Result<(), SimError> {
        let r = self.inner.step(commands, speed_set, angle_set, fin_set);
        if r.is_ok() {
            let output = self.inner.output().clone();
            self.write(&output);
        }
        r
    }
    fn state(&self) -> &State {
        self.inner.state()
    }
    fn output(&self) -> &StepOutput {
        self.inner.output()
    }
    fn reset(&mut self) -> Result<(), String> {
        self.inner.reset()?;
        self.write(&StepOutput::default());
        Ok(())
    }
    fn thrusters(&self) -> Vec<ThrusterInfo> {
        self.inner.thrusters()
    }
    fn command_limits(&self) -> CommandLimits {
        self.inner.command_limits()
    }
    fn fins(&self) -> Vec<FinInfo> {
        self.inner.fins()
    }
    fn parameters(&self) -> Vec<(String, ParameterValue)> {
        self.inner.parameters()
    }
    fn set_parameters(&mut self, list: &[(String, ParameterValue)]) -> Result<(), String> {
        self.inner.set_parameters(list)
    }
    fn parameters_generation(&self) -> u64 {
        self.inner.parameters_generation()
    }
    fn sensors(&self) -> Option<(&SensorSuite, &[String], u32)> {
        self.inner.sensors()
    }
    fn vessel_config(&self) -> Option<&crate::config::vessel::VesselConfig> {
        self.inner.vessel_config()
    }
    fn wave_surface(&self) -> Option<WaveSurface<'_>> {
        self.inner.wave_surface()
    }
    fn sample_position_ned_m(&self) -> [f64; 2] {
        self.inner.sample_position_ned_m()
    }
}

/// The node's host: the scenario's, recording to `csv` if given.
pub fn host(inner: ScenarioHost, csv: Option<&Path>) -> Result<Box<dyn SimHost>, String> {
    Ok(match csv {
        Some(path) => Box::new(CsvRecordingHost::new(inner, path)?),
        None => Box::new(inner),
    })
}
