//! The sweep file: a scenario, the axes of the product, random draws per run, metrics and
//! (for closed loops) the controller; validated with `file:line: key.path: reason` errors.
//!
//! ```yaml
//! scenario: otter_turn.yaml       # from this file's folder, or `default`
//! seed: 1                         # the sweep's seed: the random draws of every run
//! duration_s: 60                  # else the scenario's simulation.duration_s
//! every: 10                       # write every N-th row of a run (metrics see every row)
//! format: csv                     # a run's table: csv | npy | none (open loop)
//! columns: [eta, nu, "*_thrust"]  # a run's table's columns (names, globs, groups; t first)
//! bag: false                      # also a rosbag2 MCAP file per run (run-ID.mcap)
//! seeds: 20                       # simulation.seed 1..=20; or a list [3, 7], or "1..=20"
//! set:                            # the same change in every run
//!   simulation.rate_hz: 50
//! axes:                           # the Cartesian product, in this order (seeds last)
//!   environment.waves.hs_m: [0.5, 1.25, 2.5]
//!   environment.waves.direction_from_deg: 0..360 step 90      # or 0..=360 step 90
//! random:                         # drawn per run from the sweep seed and the run id
//!   timeline[0].at_s: {uniform: [10, 20]}
//! metrics:                        # summary columns: AGGREGATE[_abs]: EXPRESSION
//!   max_distance_m: {max: "sqrt(N^2 + E^2)"}
//!   rms_r: {rms: r, from_s: 10}
//!   settle_u: {settle: u, target: 1.9, band: 0.05}
//! closed_loop: {...}              # see ClosedLoop
//! ```

use std::path::{Path, PathBuf};

use serde_yaml::{Mapping, Value};

use super::metrics::{Aggregate, MetricSpec, TableOut, AGGREGATES};
use crate::config::error::parse_yaml;
use crate::config::scenario::{Scenario, DEFAULT_SCENARIO};
use crate::config::ConfigError;

/// One step of a scenario key path: `environment`, `timeline[2]`.
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    Key(String),
    Index(usize),
}

/// `a.b[2].c` into its segments.
pub fn parse_key_path(path: &str) -> Result<Vec<Segment>, String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return Err(format!(
                "`{path}`: expected a key path like environment.waves.hs_m or timeline[0].at_s"
            ));
        }
        out.push(Segment::Key(key.to_string()));
        while !rest.is_empty() {
            let close = rest.find(']').filter(|_| rest.starts_with('['));
            let Some(close) = close else {
                return Err(format!("`{path}`: expected `[index]` after `{key}`"));
            };
            let index = rest[1..close]
                .parse()
                .map_err(|_| format!("`{path}`: `{}` is not an index", &rest[1..close]))?;
            out.push(Segment::Index(index));
            rest = &rest[close + 1..];
        }
    }
    Ok(out)
}

/// Put `value` at `path` in `root`, making the mappings that are missing; an index may be
/// one past the end of a sequence (appended).
pub fn set_at(root: &mut Value, path: &[Segment], value: Value) -> Result<(), String> {
    let mut at = root;
    let mut walked = String::new();
    for seg in path {
        if at.is_null() {
            *at = match seg {
                Segment::Key(_) => Value::Mapping(Mapping::new()),
                Segment::Index(_) => Value::Sequence(Vec::new()),
            };
        }
        at = match seg {
            Segment::Key(k) => {
                let Value::Mapping(m) = at else {
                    return Err(format!(
                        "`{walked}` is {}, not a mapping with a key `{k}`",
                        describe(at)
                    ));
                };
                walked = if walked.is_empty() {
                    k.clone()
                } else {
                    format!("{walked}.{k}")
                };
                m.entry(Value::String(k.clone())).or_insert(Value::Null)
            }
            Segment::Index(i) => {
                let Value::Sequence(s) = at else {
                    return Err(format!("`{walked}` is {}, not a list", describe(at)));
                };
                if *i > s.len() {
                    return Err(format!(
                        "`{walked}` has {} entries: [{i}] is neither one of them nor the next",
                        s.len()
                    ));
                }
                if *i == s.len() {
                    s.push(Value::Null);
                }
                walked = format!("{walked}[{i}]");
                &mut s[*i]
            }
        };
    }
    *at = value;
    Ok(())
}

fn describe(v: &Value) -> String {
    match v {
        Value::Null => "empty".into(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("`{n}`"),
        Value::String(s) => format!("`{s}`"),
        Value::Sequence(_) => "a list".into(),
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(_) => "a tagged value".into(),
    }
}

/// A value as a summary cell: numbers and strings as written, anything else as JSON.
pub fn cell(v: &Value) -> String {
    match v {
        Value::Number(n) => n.to_string(),
        Value::String(s) => s.clone(),
        Value::Bool(b) => b.to_string(),
        other => serde_json::to_string(other).unwrap_or_default(),
    }
}

/// One axis of the product: a scenario key and its values.
#[derive(Clone, Debug)]
pub struct Axis {
    /// The summary column (the key path; `seed` for the seeds).
    pub column: String,
    pub key: String,
    pub path: Vec<Segment>,
    pub values: Vec<Value>,
}

/// A scenario number drawn per run, uniformly in [low, high).
#[derive(Clone, Debug)]
pub struct Draw {
    pub key: String,
    pub path: Vec<Segment>,
    pub low: f64,
    pub high: f64,
}

/// `closed_loop:` — each run is the node in lockstep and a controller.
///
/// ```yaml
/// closed_loop:
///   controller: python3 examples/otter_autopilot/node.py --ros-args -r __ns:=/otter -p use_sim_time:=true
///   timeout_s: 120          # wall clock per run; then both are killed (status timeout)
///   domain_ids: 1..=100     # ROS_DOMAIN_IDs, one per parallel run (caps --jobs); or a list
///   sim_args: []            # more arguments for `vessel-sim run SCENARIO` (e.g. --ros-args ...)
/// ```
/// With the top-level `bag: true` the node records run-ID.mcap (`--record`).
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoop {
    /// Run by `sh -c` in the sweep's working directory, with ROS_DOMAIN_ID, VESSEL_SIM_RUN,
    /// VESSEL_SIM_SEED and VESSEL_SIM_OUT (the run's output folder) set.
    pub controller: String,
    pub timeout_s: f64,
    pub domain_ids: Vec<u32>,
    pub sim_args: Vec<String>,
}

/// The base scenario of a sweep.
#[derive(Clone, Debug)]
pub struct BaseScenario {
    pub origin: String,
    pub text: String,
    pub base_dir: PathBuf,
    pub value: Value,
}

/// A sweep file, read and validated.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub origin: String,
    pub text: String,
    pub scenario: BaseScenario,
    pub seed: u64,
    pub duration_s: Option<f64>,
    pub every: usize,
    /// A run's table in the output folder (open loop); None: none written.
    pub format: Option<TableOut>,
    /// `columns:`, comma-joined: the columns of a run's table (`columns::select`); None: all.
    pub columns: Option<String>,
    /// A rosbag2 MCAP file per run: open loop by `vessel-sim batch --out x.mcap`'s recorder,
    /// closed loop by the node's `--record`.
    pub bag: bool,
    pub set: Vec<(String, Vec<Segment>, Value)>,
    /// In the file's order, the seeds (if any) last: the last axis varies fastest.
    pub axes: Vec<Axis>,
    pub draws: Vec<Draw>,
    pub metrics: Vec<MetricSpec>,
    pub closed_loop: Option<ClosedLoop>,
}

/// One run of a sweep: its id and every value that differs between runs.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPlan {
    pub id: usize,
    /// (summary column, value), axes then draws.
    pub parameters: Vec<(String, Value)>,
    pub seed: Option<u64>,
}

/// The 1-based line of a nested key (`["axes", "environment.waves.hs_m"]`) in block YAML:
/// the deepest key found.
pub fn locate(text: &str, keys: &[&str]) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let indent = |l: &str| l.len() - l.trim_start().len();
    let (mut start, mut end, mut parent): (usize, usize, isize) = (0, lines.len(), -1);
    let mut found = None;
    for key in keys {
        let hit = (start..end).find(|&i| {
            let l = lines[i];
            let t = l.trim_start().trim_start_matches("- ");
            (indent(l) as isize) > parent
                && [
                    format!("{key}:"),
                    format!("\"{key}\":"),
                    format!("'{key}':"),
                ]
                .iter()
                .any(|k| t.starts_with(k.as_str()))
        });
        let Some(i) = hit else { break };
        found = Some(i + 1);
        parent = indent(lines[i]) as isize;
        start = i + 1;
        end = (start..lines.len())
            .find(|&j| {
                let t = lines[j].trim_start();
                !t.is_empty() && !t.starts_with('#') && indent(lines[j]) as isize <= parent
            })
            .unwrap_or(lines.len());
    }
    found
}

const TOP_KEYS: [&str; 13] = [
    "scenario",
    "seed",
    "duration_s",
    "every",
    "format",
    "columns",
    "bag",
    "seeds",
    "set",
    "axes",
    "random",
    "metrics",
    "closed_loop",
];

impl Sweep {
    pub fn from_file(path: &Path) -> Result<Sweep, ConfigError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::new(&origin, None, "", format!("cannot read: {e}")))?;
        let dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::from_yaml_str(&text, &origin, &dir)
    }

    /// `dir`: where a relative `scenario:` path starts.
    pub fn from_yaml_str(text: &str, origin: &str, dir: &Path) -> Result<Sweep, ConfigError> {
        let root: Value = parse_yaml(text, origin)?;
        let err = |keys: &[&str], msg: String| {
            let line = locate(text, keys);
            let path = match keys {
                [] => String::new(),
                [a] => a.to_string(),
                [a, rest @ ..] => {
                    let mut p = a.to_string();
                    for k in rest {
                        if k.starts_with('[') {
                            p.push_str(k);
                        } else {
                            p.push('.');
                            p.push_str(k);
                        }
                    }
                    p
                }
            };
            ConfigError::new(origin, line, &path, msg)
        };
        let Value::Mapping(top) = &root else {
            return Err(err(
                &[],
                "expected a mapping with `scenario:` and `axes:`".into(),
            ));
        };
        for k in top.keys() {
            let name = k.as_str().unwrap_or("");
            if !TOP_KEYS.contains(&name) {
                return Err(err(
                    &[name],
                    format!(
                        "unknown key `{}`{}; expected one of {}",
                        cell(k),
                        crate::config::text::did_you_mean(name, &TOP_KEYS),
                        TOP_KEYS.join(", ")
                    ),
                ));
            }
        }
        let get = |k: &str| top.get(Value::String(k.into()));

        // The scenario.
        let scenario = match get("scenario") {
            Some(Value::String(s)) if s == "default" && !dir.join("default").exists() => {
                BaseScenario {
                    origin: "<embedded default scenario>".into(),
                    text: DEFAULT_SCENARIO.into(),
                    base_dir: PathBuf::from("."),
                    value: Value::Null,
                }
            }
            Some(Value::String(s)) => {
                let path = dir.join(s);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    let near = crate::config::text::nearby_file(&path)
                        .map(|n| {
                            format!(
                                "; did you mean '{}'?",
                                n.strip_prefix(dir).unwrap_or(&n).display()
                            )
                        })
                        .unwrap_or_default();
                    err(
                        &["scenario"],
                        format!("cannot read {}: {e}{near}", path.display()),
                    )
                })?;
                BaseScenario {
                    origin: path.display().to_string(),
                    text,
                    base_dir: path
                        .parent()
                        .map(Path::to_path_buf)
                        .unwrap_or_else(|| ".".into()),
                    value: Value::Null,
                }
            }
            _ => {
                return Err(err(
                    &["scenario"],
                    "expected a scenario file (from this file's folder) or `default`".into(),
                ))
            }
        };
        let mut scenario = scenario;
        scenario.value = parse_yaml(&scenario.text, &scenario.origin)?;

        let unsigned = |k: &str, min: u64| -> Result<Option<u64>, ConfigError> {
            match get(k) {
                None => Ok(None),
                Some(v) => v.as_u64().filter(|&n| n >= min).map(Some).ok_or_else(|| {
                    err(
                        &[k],
                        format!("expected an integer >= {min}, got {}", cell(v)),
                    )
                }),
            }
        };
        let seed = unsigned("seed", 0)?.unwrap_or(1);
        let every = unsigned("every", 1)?.unwrap_or(1) as usize;
        let format = match get("format").map(|v| (v, v.as_str())) {
            None | Some((_, Some("csv"))) => Some(TableOut::Csv),
            Some((_, Some("npy"))) => Some(TableOut::Npy),
            Some((_, Some("none"))) => None,
            Some((v, _)) => {
                return Err(err(
                    &["format"],
                    format!("expected csv, npy or none, got {}", cell(v)),
                ))
            }
        };
        let table_columns = match get("columns") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(Value::Sequence(items)) if !items.is_empty() => {
                let names: Option<Vec<&str>> = items.iter().map(Value::as_str).collect();
                Some(names.map(|n| n.join(",")).ok_or_else(|| {
                    err(
                        &["columns"],
                        "expected a list of column names or globs (strings)".into(),
                    )
                })?)
            }
            Some(v) => {
                return Err(err(
                    &["columns"],
                    format!(
                        "expected a list of column names or globs, or one comma-separated string, got {}",
                        cell(v)
                    ),
                ))
            }
        };
        let bag = match get("bag") {
            None => false,
            Some(Value::Bool(b)) => *b,
            Some(v) => {
                return Err(err(
                    &["bag"],
                    format!("expected true or false, got {}", cell(v)),
                ))
            }
        };
        let duration_s = match get("duration_s") {
            None => None,
            Some(v) => Some(
                v.as_f64()
                    .filter(|d| d.is_finite() && *d > 0.0)
                    .ok_or_else(|| {
                        err(
                            &["duration_s"],
                            format!("expected a time > 0 s, got {}", cell(v)),
                        )
                    })?,
            ),
        };

        let mapping = |k: &str| -> Result<Vec<(String, Value)>, ConfigError> {
            match get(k) {
                None | Some(Value::Null) => Ok(Vec::new()),
                Some(Value::Mapping(m)) => m
                    .iter()
                    .map(|(key, v)| match key {
                        Value::String(s) => Ok((s.clone(), v.clone())),
                        other => Err(err(
                            &[k],
                            format!("expected key paths as keys, got {}", cell(other)),
                        )),
                    })
                    .collect(),
                Some(_) => Err(err(&[k], "expected a mapping".into())),
            }
        };
        let key_path =
            |section: &str, key: &str| parse_key_path(key).map_err(|m| err(&[section, key], m));

        let mut set = Vec::new();
        for (key, v) in mapping("set")? {
            set.push((key.clone(), key_path("set", &key)?, v));
        }

        let mut axes = Vec::new();
        for (key, v) in mapping("axes")? {
            let path = key_path("axes", &key)?;
            let values = axis_values(&v).map_err(|m| err(&["axes", &key], m))?;
            axes.push(Axis {
                column: key.clone(),
                key,
                path,
                values,
            });
        }
        if let Some(v) = get("seeds") {
            let values = match v {
                Value::Number(n) => {
                    let count = n.as_u64().filter(|&c| c >= 1).ok_or_else(|| {
                        err(
                            &["seeds"],
                            format!("expected a count >= 1, a list or a range, got {n}"),
                        )
                    })?;
                    (1..=count).map(Value::from).collect()
                }
                other => axis_values(other).map_err(|m| err(&["seeds"], m))?,
            };
            if let Some(bad) = values.iter().find(|v| v.as_u64().is_none()) {
                return Err(err(
                    &["seeds"],
                    format!("expected seeds as integers >= 0, got {}", cell(bad)),
                ));
            }
            if axes.iter().any(|a| a.key == "simulation.seed") {
                return Err(err(&["seeds"], "simulation.seed is an axis already".into()));
            }
            axes.push(Axis {
                column: "seed".into(),
                key: "simulation.seed".into(),
                path: parse_key_path("simulation.seed").expect("a valid key path"),
                values,
            });
        }

        let mut draws = Vec::new();
        for (key, v) in mapping("random")? {
            let path = key_path("random", &key)?;
            let range = match &v {
                Value::Mapping(m) if m.len() == 1 => m.get(Value::String("uniform".into())),
                _ => None,
            };
            let bounds = range
                .and_then(Value::as_sequence)
                .and_then(|s| match s.as_slice() {
                    [a, b] => Some((a.as_f64()?, b.as_f64()?)),
                    _ => None,
                });
            let Some((low, high)) = bounds else {
                return Err(err(
                    &["random", &key],
                    format!("expected {{uniform: [low, high]}}, got {}", cell(&v)),
                ));
            };
            if !(low.is_finite() && high.is_finite() && low < high) {
                return Err(err(
                    &["random", &key],
                    format!("expected low < high, both finite, got [{low}, {high}]"),
                ));
            }
            draws.push(Draw {
                key,
                path,
                low,
                high,
            });
        }

        let mut metrics = Vec::new();
        for (name, v) in mapping("metrics")? {
            metrics.push(metric(&name, &v).map_err(|(field, m)| match field {
                Some(f) => err(&["metrics", &name, f], m),
                None => err(&["metrics", &name], m),
            })?);
        }
        let columns: Vec<String> = axes
            .iter()
            .map(|a| a.column.clone())
            .chain(draws.iter().map(|d| d.key.clone()))
            .collect();
        for m in &metrics {
            if columns.contains(&m.name)
                || ["run", "runs", "status", "detail"].contains(&m.name.as_str())
            {
                return Err(err(
                    &["metrics", &m.name],
                    "this name is a summary column already".into(),
                ));
            }
        }
        let closed_loop = match get("closed_loop") {
            None => None,
            Some(v) => Some(closed_loop(v).map_err(|(f, m)| err(&["closed_loop", f], m))?),
        };

        let sweep = Sweep {
            origin: origin.into(),
            text: text.into(),
            scenario,
            seed,
            duration_s,
            every,
            format,
            columns: table_columns,
            bag,
            set,
            axes,
            draws,
            metrics,
            closed_loop,
        };
        sweep.validate(&err)?;
        Ok(sweep)
    }

    /// Every value of every axis and both ends of every draw, each alone on the scenario
    /// with `set:`, through the scenario's own checks; the metrics against its columns.
    fn validate(&self, err: &dyn Fn(&[&str], String) -> ConfigError) -> Result<(), ConfigError> {
        let base = self.modified(&[]).map_err(|(i, m)| match self.set.get(i) {
            Some((key, _, _)) => err(&["set", key], m),
            None => err(&["scenario"], m),
        })?;
        let scenario = self.parse(&base, "with `set:`").map_err(|e| {
            err(
                if self.set.is_empty() {
                    &["scenario"]
                } else {
                    &["set"]
                },
                e,
            )
        })?;
        if self.duration_s.is_none() && scenario.simulation.duration_s.is_none() {
            return Err(err(
                &["duration_s"],
                format!(
                    "no duration: give duration_s here or simulation.duration_s in {}",
                    self.scenario.origin
                ),
            ));
        }
        for axis in &self.axes {
            let column = if axis.column == "seed" {
                "seeds".to_string()
            } else {
                axis.key.clone()
            };
            let keys: Vec<&str> = if column == "seeds" {
                vec!["seeds"]
            } else {
                vec!["axes", &column]
            };
            // Seeds are all alike to the scenario: the first and last are enough.
            let check: Vec<usize> = if column == "seeds" {
                vec![0, axis.values.len() - 1]
            } else {
                (0..axis.values.len()).collect()
            };
            for i in check {
                let v = &axis.values[i];
                let mut doc = base.clone();
                set_at(&mut doc, &axis.path, v.clone()).map_err(|m| err(&keys, m))?;
                self.parse(&doc, &format!("{} = {}", axis.key, cell(v)))
                    .map_err(|e| err(&keys, format!("the value {} is refused: {e}", cell(v))))?;
            }
        }
        for d in &self.draws {
            for v in [d.low, d.high] {
                let mut doc = base.clone();
                set_at(&mut doc, &d.path, Value::from(v))
                    .map_err(|m| err(&["random", &d.key], m))?;
                self.parse(&doc, &format!("{} = {v}", d.key)).map_err(|e| {
                    err(
                        &["random", &d.key],
                        format!("the value {v} is refused: {e}"),
                    )
                })?;
            }
        }
        let sim = scenario
            .build_simulator()
            .map_err(|e| err(&["scenario"], e.to_string()))?;
        let sensors = scenario.build_sensor_suite();
        let header = crate::io::batch::header_with_sensors(&sim, &sensors);
        let columns: Vec<String> = header.trim_end().split(',').map(str::to_string).collect();
        if let Some(list) = &self.columns {
            if self.closed_loop.is_some() {
                return Err(err(
                    &["columns"],
                    "applies to open-loop runs' tables; a closed loop's table is the node's --csv, whole".into(),
                ));
            }
            crate::io::output::columns::select(&columns, list).map_err(|e| err(&["columns"], e))?;
        }
        super::metrics::compile(&self.metrics, &columns).map_err(|(i, m)| {
            err(
                &["metrics", &self.metrics[i].name],
                format!("`{}`: {m}", self.metrics[i].expression),
            )
        })?;
        Ok(())
    }

    /// The scenario document with `set:` and these (path, value) changes; `Err((index of
    /// the set entry, message))`.
    fn modified(&self, changes: &[(&[Segment], Value)]) -> Result<Value, (usize, String)> {
        let mut doc = self.scenario.value.clone();
        for (i, (_, path, v)) in self.set.iter().enumerate() {
            set_at(&mut doc, path, v.clone()).map_err(|m| (i, m))?;
        }
        for (path, v) in changes {
            set_at(&mut doc, path, v.clone()).map_err(|m| (usize::MAX, m))?;
        }
        if self.closed_loop.is_some() {
            let lockstep = parse_key_path("simulation.mode").expect("a valid key path");
            set_at(&mut doc, &lockstep, Value::String("lockstep".into()))
                .map_err(|m| (usize::MAX, m))?;
        }
        if let Some(d) = self.duration_s {
            let path = parse_key_path("simulation.duration_s").expect("a valid key path");
            set_at(&mut doc, &path, Value::from(d)).map_err(|m| (usize::MAX, m))?;
        }
        Ok(doc)
    }

    fn parse(&self, doc: &Value, what: &str) -> Result<Scenario, String> {
        let text = serde_yaml::to_string(doc).map_err(|e| e.to_string())?;
        let origin = format!("{} ({what})", self.scenario.origin);
        Scenario::from_yaml_str(&text, &origin, &self.scenario.base_dir).map_err(|e| {
            // The line is in the rewritten text, not the user's file: name the key only.
            let e = ConfigError { line: None, ..e };
            e.to_string()
        })
    }

    /// The number of runs: the product of the axes' lengths (1 without axes).
    pub fn run_count(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Run `id`'s parameters: the axes' values by the row-major index `id` (the last axis
    /// fastest), then the draws from the sweep seed, the run id and the draw's position.
    pub fn plan(&self, id: usize) -> RunPlan {
        let mut rest = id;
        let mut values = vec![Value::Null; self.axes.len()];
        for (i, axis) in self.axes.iter().enumerate().rev() {
            values[i] = axis.values[rest % axis.values.len()].clone();
            rest /= axis.values.len();
        }
        let mut parameters: Vec<(String, Value)> = self
            .axes
            .iter()
            .zip(values)
            .map(|(a, v)| (a.column.clone(), v))
            .collect();
        for (k, d) in self.draws.iter().enumerate() {
            let u = unit_draw(self.seed, id as u64, k as u64);
            parameters.push((d.key.clone(), Value::from(d.low + (d.high - d.low) * u)));
        }
        let seed = self
            .axes
            .iter()
            .position(|a| a.key == "simulation.seed")
            .and_then(|i| parameters[i].1.as_u64());
        RunPlan {
            id,
            parameters,
            seed,
        }
    }

    /// The scenario of one run as YAML text and validated.
    pub fn scenario_for(&self, plan: &RunPlan) -> Result<(String, Scenario), String> {
        let paths = self
            .axes
            .iter()
            .map(|a| a.path.as_slice())
            .chain(self.draws.iter().map(|d| d.path.as_slice()));
        let changes: Vec<(&[Segment], Value)> = paths
            .zip(plan.parameters.iter().map(|(_, v)| v.clone()))
            .collect();
        let mut doc = self.modified(&changes).map_err(|(_, m)| m)?;
        absolute_vessel_path(&mut doc, &self.scenario.base_dir);
        let text = serde_yaml::to_string(&doc).map_err(|e| e.to_string())?;
        let origin = format!("{} run {}", self.origin, plan.id);
        let scenario = Scenario::from_yaml_str(&text, &origin, &self.scenario.base_dir)
            .map_err(|e| e.to_string())?;
        Ok((text, scenario))
    }

    /// The summary's parameter columns.
    pub fn parameter_columns(&self) -> Vec<String> {
        self.axes
            .iter()
            .map(|a| a.column.clone())
            .chain(self.draws.iter().map(|d| d.key.clone()))
            .collect()
    }
}

/// A run's scenario may be written elsewhere (closed loops): a vessel given as a relative
/// path is made absolute.
fn absolute_vessel_path(doc: &mut Value, base_dir: &Path) {
    if let Some(Value::String(s)) = doc.get_mut("vessel") {
        let path = base_dir.join(s.as_str());
        let looks_like_path = s.contains('/') || s.ends_with(".yaml") || s.ends_with(".yml");
        if looks_like_path && path.is_file() {
            if let Ok(abs) = path.canonicalize() {
                *s = abs.display().to_string();
            }
        }
    }
}

/// Uniform in [0, 1) from (seed, run, draw): SplitMix64 (Steele, Lea, Flood 2014) over
/// the three, so a run's draws never depend on which runs ran before or where.
pub fn unit_draw(seed: u64, run: u64, draw: u64) -> f64 {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    let x = mix(mix(mix(seed) ^ run) ^ draw);
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// An axis: a non-empty list of values, or a range `a..b step s` (b excluded) / `a..=b
/// step s` (b included; step 1 if not given). Integer ends and step give integers.
pub fn axis_values(v: &Value) -> Result<Vec<Value>, String> {
    match v {
        Value::Sequence(s) if s.is_empty() => {
            Err("the list is empty: an axis needs at least one value".into())
        }
        Value::Sequence(s) => Ok(s.clone()),
        Value::String(s) => range_values(s),
        other => Err(format!(
            "expected a list of values or a range like `0..360 step 45`, got {}",
            cell(other)
        )),
    }
}

fn range_values(text: &str) -> Result<Vec<Value>, String> {
    let bad = || format!("expected a range like `0..360 step 45` or `1..=5`, got `{text}`");
    let (span, step) = match text.split_once(" step ") {
        Some((a, b)) => (a.trim(), Some(b.trim())),
        None => (text.trim(), None),
    };
    let (low, high, inclusive) = if let Some((a, b)) = span.split_once("..=") {
        (a.trim(), b.trim(), true)
    } else if let Some((a, b)) = span.split_once("..") {
        (a.trim(), b.trim(), false)
    } else {
        return Err(bad());
    };
    let step = step.unwrap_or("1");
    if let (Ok(a), Ok(b), Ok(s)) = (low.parse::<i64>(), high.parse::<i64>(), step.parse::<i64>()) {
        if s <= 0 {
            return Err(format!("`{text}`: the step must be > 0"));
        }
        let values: Vec<Value> = (0..)
            .map(|i| a + i * s)
            .take_while(|&x| if inclusive { x <= b } else { x < b })
            .map(Value::from)
            .collect();
        if values.is_empty() {
            return Err(format!("`{text}` is empty"));
        }
        return Ok(values);
    }
    let num = |s: &str| {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)
    };
    let (a, b, s) = (num(low)?, num(high)?, num(step)?);
    if s <= 0.0 {
        return Err(format!("`{text}`: the step must be > 0"));
    }
    // a + i s, not a running sum: no drift over long ranges; a 1e-9 step tolerance at b.
    let tol = 1e-9 * s;
    let values: Vec<Value> = (0..)
        .map(|i| a + i as f64 * s)
        .take_while(|&x| if inclusive { x <= b + tol } else { x < b - tol })
        .map(Value::from)
        .collect();
    if values.is_empty() {
        return Err(format!("`{text}` is empty"));
    }
    if values.len() > 10_000_000 {
        return Err(format!("`{text}` has {} values", values.len()));
    }
    Ok(values)
}

/// `name: {AGGREGATE[_abs]: EXPRESSION, from_s, to_s, target, band}`; Err((field, message)).
fn metric(name: &str, v: &Value) -> Result<MetricSpec, (Option<&'static str>, String)> {
    let Value::Mapping(m) = v else {
        return Err((
            None,
            format!(
                "expected {{max: COLUMN_OR_EXPRESSION}} or another of {}",
                AGGREGATES.join(", ")
            ),
        ));
    };
    let mut aggregate = None;
    let (mut from_s, mut to_s, mut target, mut band) =
        (f64::NEG_INFINITY, f64::INFINITY, 0.0, None);
    for (k, value) in m {
        let key = k.as_str().unwrap_or("");
        let number = |field: &'static str| {
            value.as_f64().filter(|x| x.is_finite()).ok_or((
                Some(field),
                format!("expected a finite number, got {}", cell(value)),
            ))
        };
        match key {
            "from_s" => from_s = number("from_s")?,
            "to_s" => to_s = number("to_s")?,
            "target" => target = number("target")?,
            "band" => band = Some(number("band")?).filter(|b| *b >= 0.0),
            other => {
                let (agg, abs) = match other.strip_suffix("_abs") {
                    Some(a) => (a, true),
                    None => (other, false),
                };
                if !AGGREGATES.contains(&agg) {
                    return Err((
                        None,
                        format!(
                            "unknown key `{other}`; expected one of {} (each also as NAME_abs), from_s, to_s, target, band",
                            AGGREGATES.join(", ")
                        ),
                    ));
                }
                if aggregate.is_some() {
                    return Err((None, "one aggregate per metric".into()));
                }
                let expression = match value {
                    Value::String(s) => s.clone(),
                    Value::Number(_) => cell(value),
                    _ => {
                        return Err((
                            None,
                            format!("`{other}`: expected a column or an expression"),
                        ))
                    }
                };
                aggregate = Some((agg.to_string(), abs, expression));
            }
        }
    }
    let Some((agg, abs, expression)) = aggregate else {
        return Err((
            None,
            format!("no aggregate: give one of {}", AGGREGATES.join(", ")),
        ));
    };
    if from_s > to_s {
        return Err((
            Some("to_s"),
            format!("to_s {to_s} is before from_s {from_s}"),
        ));
    }
    let aggregate = match agg.as_str() {
        "max" => Aggregate::Max,
        "min" => Aggregate::Min,
        "mean" => Aggregate::Mean,
        "rms" => Aggregate::Rms,
        "final" => Aggregate::Final,
        "integral" => Aggregate::Integral,
        _ => Aggregate::Settle {
            target,
            band: band.ok_or((Some("band"), "settle needs band: a number >= 0".into()))?,
        },
    };
    Ok(MetricSpec {
        name: name.to_string(),
        aggregate,
        abs,
        expression,
        from_s,
        to_s,
    })
}

fn closed_loop(v: &Value) -> Result<ClosedLoop, (&'static str, String)> {
    let Value::Mapping(m) = v else {
        return Err((
            "controller",
            "expected a mapping with controller: COMMAND".into(),
        ));
    };
    const KEYS: [&str; 4] = ["controller", "timeout_s", "domain_ids", "sim_args"];
    for k in m.keys() {
        if !KEYS.contains(&k.as_str().unwrap_or("")) {
            return Err((
                "controller",
                format!(
                    "unknown key `{}`; expected one of {}",
                    cell(k),
                    KEYS.join(", ")
                ),
            ));
        }
    }
    let get = |k: &str| m.get(Value::String(k.into()));
    let controller = match get("controller") {
        Some(Value::String(s)) if !s.trim().is_empty() => s.clone(),
        _ => {
            return Err((
                "controller",
                "expected the controller's command line (run by sh -c)".into(),
            ))
        }
    };
    let timeout_s = match get("timeout_s") {
        None => 600.0,
        Some(t) => t.as_f64().filter(|t| t.is_finite() && *t > 0.0).ok_or((
            "timeout_s",
            format!("expected a wall-clock time > 0 s, got {}", cell(t)),
        ))?,
    };
    let domain_ids = match get("domain_ids") {
        None => (1..=100).collect(),
        Some(v) => {
            let values = axis_values(v).map_err(|m| ("domain_ids", m))?;
            values
                .iter()
                .map(|d| d.as_u64().filter(|&d| d <= 232).map(|d| d as u32))
                .collect::<Option<Vec<u32>>>()
                .ok_or(("domain_ids", "expected ROS domain ids 0..=232".to_string()))?
        }
    };
    let sim_args = match get("sim_args") {
        None => Vec::new(),
        Some(Value::Sequence(s)) => s.iter().map(cell).collect(),
        Some(_) => return Err(("sim_args", "expected a list of arguments".into())),
    };

    Ok(ClosedLoop {
        controller,
        timeout_s,
        domain_ids,
        sim_args,
    })
}
