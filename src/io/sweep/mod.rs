//! Sweeps: one scenario over the Cartesian product of axes (seeds, any scenario key as a list
//! or a range) and per-run random draws, as independent deterministic runs on all cores, one
//! output per run, and a summary table of metrics (one row per run).
//!
//! ```text
//! vessel-sim sweep SWEEP.yaml [--jobs N] [--shard I/N] [--out DIR] [--resume DIR] [--run ID[,ID...]]
//!                             [--allow-failures] [--list] [--quiet]
//! vessel-sim sweep merge SUMMARY.csv ... [--out FILE] [--partial]
//! ```
//! Open loop, a run is `vessel-sim batch` of the modified scenario (`io::batch::run`, in
//! process). With `closed_loop:` a run is the node in lockstep (`vessel-sim run`) and the
//! controller command, on a ROS_DOMAIN_ID of their own, the node writing the batch CSV
//! columns every tick (`--csv`). Run `id` is the row-major index over the axes (the seeds
//! last, fastest); its values and random draws depend only on the sweep file and the id, so
//! `--shard I/N` (the runs with id % N == I - 1) on N machines and `merge` of their summaries
//! give the table of one machine (each row carries the sweep's run count, `runs`, so a merge
//! knows when a shard is missing), and `--run ID` reproduces a row's output bit for bit.
//!
//! Each run's row is appended to the folder's progress file as the run finishes
//! (`state`), and the summary written from it, sorted by id, once every run is done: a
//! crash or a signal loses no finished run, and `--resume DIR` runs only the others, giving
//! the summary of an uninterrupted sweep to the byte. SIGINT or SIGTERM starts no new run,
//! stops the running ones (they run again on resume) and exits 130 or 143.
//!
//! Exit status: 0 every run ok; 1 a run failed or timed out (0 with `--allow-failures`);
//! 2 the sweep could not run (bad arguments or sweep file, a progress file of another sweep,
//! an unwritable folder); 130 / 143 stopped by SIGINT / SIGTERM.

#[cfg(feature = "ros")]
pub mod closed_loop;
pub mod expr;
pub mod interrupt;
pub mod metrics;
#[cfg(feature = "ros")]
pub mod record;
pub mod report;
pub mod spec;
pub mod state;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::io::output::TableFormat;
use metrics::{TableOut, TableSink};
use spec::{cell, RunPlan, Sweep};

pub const USAGE: &str = "\
usage: vessel-sim sweep SWEEP.yaml [--jobs N] [--shard I/N] [--out DIR] [--resume DIR] [--run ID[,ID...]]
                                   [--allow-failures] [--list] [--quiet]
       vessel-sim sweep merge SUMMARY.csv ... [--out FILE] [--partial]
  --resume DIR      go on with the sweep begun in DIR (its progress file): only the runs not done
  --allow-failures  exit 0 even when runs failed or timed out
exit status: 0 every run ok, 1 some run failed or timed out, 2 the sweep could not run,
             130 / 143 stopped by SIGINT / SIGTERM (--resume DIR goes on)";

/// Parsed command line of `vessel-sim sweep SWEEP.yaml ...`.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepArgs {
    pub file: PathBuf,
    pub jobs: Option<usize>,
    /// (I, N), 1 <= I <= N.
    pub shard: Option<(usize, usize)>,
    pub out: Option<PathBuf>,
    pub runs: Option<Vec<usize>>,
    pub list: bool,
    pub quiet: bool,
    /// `--resume DIR`: the output folder of an earlier start of the same sweep.
    pub resume: Option<PathBuf>,
    /// Exit 0 when runs failed or timed out.
    pub allow_failures: bool,
}

impl SweepArgs {
    pub fn parse(args: &[String]) -> Result<SweepArgs, String> {
        let mut it = args.iter();
        let mut file = None;
        let mut a = SweepArgs {
            file: PathBuf::new(),
            jobs: None,
            shard: None,
            out: None,
            runs: None,
            list: false,
            quiet: false,
            resume: None,
            allow_failures: false,
        };
        while let Some(arg) = it.next() {
            let mut value = |name: &str| crate::io::cli::value("sweep", name, "", &mut it);
            match arg.as_str() {
                "--jobs" | "-j" => {
                    let v = value("--jobs")?;
                    a.jobs =
                        Some(v.parse().ok().filter(|&n: &usize| n >= 1).ok_or_else(|| {
                            format!("--jobs: expected an integer >= 1, got `{v}`")
                        })?);
                }
                "--shard" => {
                    let v = value("--shard")?;
                    let parsed = v
                        .split_once('/')
                        .and_then(|(i, n)| Some((i.parse().ok()?, n.parse().ok()?)))
                        .filter(|&(i, n): &(usize, usize)| i >= 1 && i <= n);
                    a.shard = Some(parsed.ok_or_else(|| {
                        format!("--shard: expected I/N with 1 <= I <= N, got `{v}`")
                    })?);
                }
                "--out" | "-o" => a.out = Some(PathBuf::from(value("--out")?)),
                "--run" => {
                    let v = value("--run")?;
                    let ids = v
                        .split(',')
                        .map(|s| s.trim().parse::<usize>())
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(|_| format!("--run: expected run ids like 7 or 3,8, got `{v}`"))?;
                    a.runs.get_or_insert_with(Vec::new).extend(ids);
                }
                "--resume" => a.resume = Some(PathBuf::from(value("--resume")?)),
                "--allow-failures" => a.allow_failures = true,
                "--list" => a.list = true,
                "--quiet" | "-q" => a.quiet = true,
                "-h" | "--help" => return Err(USAGE.to_string()),
                s if s.starts_with('-') => {
                    let help = crate::io::cli::sweep_help(USAGE);
                    let known = crate::io::cli::options_in(&help);
                    return Err(crate::io::cli::unexpected("sweep", s, &known));
                }
                s => {
                    if let Some(first) = &file {
                        let first = Path::new(first).display().to_string();
                        return Err(crate::io::cli::extra_positional(
                            "sweep",
                            s,
                            "SWEEP.yaml",
                            &first,
                        ));
                    }
                    file = Some(PathBuf::from(s));
                }
            }
        }
        a.file = file.ok_or_else(|| format!("missing SWEEP.yaml\n{USAGE}"))?;
        if let (Some(out), Some(resume)) = (&a.out, &a.resume) {
            if out != resume {
                return Err(format!(
                    "--out {} and --resume {}: a resumed sweep writes in its own folder; give one of them",
                    out.display(),
                    resume.display()
                ));
            }
        }
        Ok(a)
    }
}

/// How one run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// `ok`, `failed` (the run could not be built, the simulator or the controller failed)
    /// or `timeout` (closed loop: the run outlived closed_loop.timeout_s).
    pub status: &'static str,
    /// One line: why it failed, where its logs are, lockstep timeouts.
    pub detail: String,
    /// In the order of the sweep's metrics; NaN when the run failed.
    pub metrics: Vec<f64>,
}

impl Outcome {
    pub fn failed(status: &'static str, detail: String, n: usize) -> Self {
        Self {
            status,
            detail,
            metrics: vec![f64::NAN; n],
        }
    }
}

/// The file names of run `id` in the output folder: `run-000042.csv` etc.
pub fn run_file(dir: &Path, id: usize, suffix: &str) -> PathBuf {
    dir.join(format!("run-{id:06}{suffix}"))
}

/// Open loop: the batch run of the run's scenario (its table as `.npy`, every step, through
/// the metrics; every `every`-th row to `dir` as CSV or `.npy`), the bag if asked, the metrics.
pub fn run_open_loop(sweep: &Sweep, plan: &RunPlan, dir: &Path) -> Outcome {
    let n = sweep.metrics.len();
    let fail = |detail: String| Outcome::failed("failed", detail, n);
    let (text, scenario) = match sweep.scenario_for(plan) {
        Ok(v) => v,
        Err(e) => return fail(e),
    };
    let yaml = run_file(dir, plan.id, ".yaml");
    if let Err(e) = std::fs::write(&yaml, &text) {
        return fail(format!("cannot write {}: {e}", yaml.display()));
    }
    let duration = scenario.simulation.duration_s.unwrap_or(0.0);
    let out = match sweep.format {
        None => None,
        Some(format) => {
            let path = run_file(
                dir,
                plan.id,
                if format == TableOut::Csv {
                    ".csv"
                } else {
                    ".npy"
                },
            );
            match std::fs::File::create(&path) {
                Ok(f) => Some((std::io::BufWriter::with_capacity(1 << 16, f), format)),
                Err(e) => return fail(format!("cannot create {}: {e}", path.display())),
            }
        }
    };
    let mut sink =
        TableSink::new(out, sweep.every, &sweep.metrics).with_columns(sweep.columns.as_deref());
    if let Err(e) = crate::io::batch::run_table(
        &scenario,
        duration,
        1,
        TableFormat::Npy,
        &mut Stoppable(&mut sink),
    ) {
        if interrupt::requested().is_some() {
            return Outcome::failed("interrupted", e, n);
        }
        return fail(e);
    }
    let metrics = match sink.finish() {
        Ok((metrics, _)) => metrics,
        Err(e) => return fail(format!("run {}: {e}", plan.id)),
    };
    if sweep.bag {
        if let Some(signal) = interrupt::requested() {
            return Outcome::failed("interrupted", interrupt::name(signal).into(), n);
        }
        if let Err(e) = write_bag(&scenario, duration, &run_file(dir, plan.id, ".mcap")) {
            return fail(e);
        }
    }
    Outcome {
        status: "ok",
        detail: String::new(),
        metrics,
    }
}

/// A run's table on its way to the sink, refused once the sweep is asked to stop: the run
/// ends at its next step instead of its last.
struct Stoppable<'a, W: Write>(&'a mut W);

impl<W: Write> Write for Stoppable<'_, W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if let Some(signal) = interrupt::requested() {
            return Err(std::io::Error::other(format!(
                "stopped by {}",
                interrupt::name(signal)
            )));
        }
        self.0.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush()
    }
}

/// `vessel-sim batch --out run-ID.mcap` of the run's scenario.
#[cfg(feature = "ros")]
fn write_bag(
    scenario: &crate::config::scenario::Scenario,
    duration_s: f64,
    path: &Path,
) -> Result<(), String> {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 16, file);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    crate::io::output::recorder::run(scenario, duration_s, &name, &mut w)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(not(feature = "ros"))]
fn write_bag(_: &crate::config::scenario::Scenario, _: f64, _: &Path) -> Result<(), String> {
    Err("bags need the `ros` feature (their message types)".into())
}

/// Metrics of a run's CSV file (a closed loop's, written by the node).
pub fn metrics_of_file(sweep: &Sweep, path: &Path) -> Result<Vec<f64>, String> {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    metrics::metrics_of_csv(
        &sweep.metrics,
        std::io::BufReader::with_capacity(1 << 16, file),
    )
    .map_err(|e| format!("{}: {e}", path.display()))
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break (as one line).
pub fn csv_cell(s: &str) -> String {
    let s = s.replace(['\n', '\r'], " ");
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

/// A CSV line's cells, as `csv_cell` writes them (a quoted cell unquoted).
pub fn csv_split(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let (mut quoted, mut was_quoted) = (false, false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if quoted {
            if c != '"' {
                cell.push(c);
            } else if chars.peek() == Some(&'"') {
                cell.push('"');
                chars.next();
            } else {
                quoted = false;
            }
        } else if c == '"' && cell.is_empty() && !was_quoted {
            (quoted, was_quoted) = (true, true);
        } else if c == ',' {
            cells.push(std::mem::take(&mut cell));
            was_quoted = false;
        } else {
            cell.push(c);
        }
    }
    cells.push(cell);
    cells
}

/// The summary's header line: `run`, `runs` (the sweep's run count, in every row: a shard's
/// table says how many rows the whole has), the parameters, `status`, the metrics, `detail`.
pub fn summary_header(sweep: &Sweep) -> String {
    let mut cols = vec!["run".to_string(), "runs".to_string()];
    cols.extend(sweep.parameter_columns());
    cols.push("status".into());
    cols.extend(sweep.metrics.iter().map(|m| m.name.clone()));
    cols.push("detail".into());
    cols.iter()
        .map(|c| csv_cell(c))
        .collect::<Vec<_>>()
        .join(",")
}

/// One summary line of a sweep of `runs` runs.
pub fn summary_row(plan: &RunPlan, runs: usize, o: &Outcome) -> String {
    let mut cells = vec![plan.id.to_string(), runs.to_string()];
    cells.extend(plan.parameters.iter().map(|(_, v)| csv_cell(&cell(v))));
    cells.push(o.status.to_string());
    cells.extend(o.metrics.iter().map(|v| v.to_string()));
    cells.push(csv_cell(&o.detail));
    cells.join(",")
}

/// Runs done, runs/s and time left on stderr, at most once a second.
struct Progress {
    total: usize,
    done: usize,
    failed: usize,
    start: Instant,
    last: Option<Instant>,
    quiet: bool,
}

impl Progress {
    fn record(&mut self, ok: bool) {
        self.done += 1;
        if !ok {
            self.failed += 1;
        }
        let now = Instant::now();
        if self.quiet
            || (self.done < self.total
                && self
                    .last
                    .is_some_and(|l| now - l < std::time::Duration::from_secs(1)))
        {
            return;
        }
        self.last = Some(now);
        let elapsed = (now - self.start).as_secs_f64();
        let rate = self.done as f64 / elapsed.max(1e-9);
        let left = (self.total - self.done) as f64 / rate;
        eprintln!(
            "sweep: {}/{} runs done ({} failed), {:.2} runs/s, {}",
            self.done,
            self.total,
            self.failed,
            rate,
            if self.done == self.total {
                format!("{elapsed:.1} s in all")
            } else {
                format!("about {left:.0} s left")
            }
        );
    }
}

/// What `run_all` did: the runs that ended (by id), and how many were stopped part-way by
/// a signal (not in `done`: they run again on resume).
pub struct Ran {
    pub done: Vec<(RunPlan, Outcome)>,
    pub stopped: usize,
}

/// Run the sweep's selected runs on `jobs` threads, each run's summary row appended to
/// `progress` as it ends; the runs sorted by id. A signal (`interrupt`) starts no new run.
pub fn run_all(
    sweep: &Sweep,
    ids: &[usize],
    jobs: usize,
    dir: &Path,
    quiet: bool,
    progress_file: Option<&Mutex<state::Progress>>,
) -> Result<Ran, String> {
    let jobs = jobs.clamp(1, ids.len().max(1));
    let next = AtomicUsize::new(0);
    let stopped = AtomicUsize::new(0);
    let write_error: Mutex<Option<String>> = Mutex::new(None);
    let results: Mutex<Vec<Option<(RunPlan, Outcome)>>> = Mutex::new(vec![None; ids.len()]);
    let progress = Mutex::new(Progress {
        total: ids.len(),
        done: 0,
        failed: 0,
        start: Instant::now(),
        last: None,
        quiet,
    });
    std::thread::scope(|s| {
        for worker in 0..jobs {
            let (next, results, progress, stopped, write_error) =
                (&next, &results, &progress, &stopped, &write_error);
            s.spawn(move || loop {
                if interrupt::requested().is_some() || write_error.lock().unwrap().is_some() {
                    break;
                }
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&id) = ids.get(i) else { break };
                let plan = sweep.plan(id);
                let outcome = run_one(sweep, &plan, dir, worker);
                // A run a signal ended is not done: its row would be the signal's, not the
                // run's. (One that failed as the signal came runs again too: it fails again.)
                if outcome.status == "interrupted"
                    || (outcome.status != "ok" && interrupt::requested().is_some())
                {
                    stopped.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
                if let Some(p) = progress_file {
                    let row = summary_row(&plan, sweep.run_count(), &outcome);
                    let mut p = p.lock().unwrap();
                    if let Err(e) = p.append(&row) {
                        *write_error.lock().unwrap() =
                            Some(format!("cannot write {}: {e}", p.path.display()));
                    }
                }
                let ok = outcome.status == "ok";
                results.lock().unwrap()[i] = Some((plan, outcome));
                progress.lock().unwrap().record(ok);
            });
        }
    });
    if let Some(e) = write_error.into_inner().unwrap() {
        return Err(e);
    }
    let mut done: Vec<(RunPlan, Outcome)> = results
        .into_inner()
        .unwrap()
        .into_iter()
        .flatten()
        .collect();
    done.sort_by_key(|(p, _)| p.id);
    Ok(Ran {
        done,
        stopped: stopped.into_inner(),
    })
}

fn run_one(sweep: &Sweep, plan: &RunPlan, dir: &Path, worker: usize) -> Outcome {
    match &sweep.closed_loop {
        None => run_open_loop(sweep, plan, dir),
        #[cfg(feature = "ros")]
        Some(cl) => closed_loop::run(
            sweep,
            cl,
            plan,
            dir,
            cl.domain_ids[worker % cl.domain_ids.len()],
        ),
        #[cfg(not(feature = "ros"))]
        Some(_) => {
            let _ = worker;
            Outcome::failed(
                "failed",
                "closed loops need the ros feature".into(),
                sweep.metrics.len(),
            )
        }
    }
}

/// The ids a command line selects: `--run` ids (checked), else all, then the shard's.
pub fn selected_ids(sweep: &Sweep, a: &SweepArgs) -> Result<Vec<usize>, String> {
    let count = sweep.run_count();
    let mut ids: Vec<usize> = match &a.runs {
        Some(runs) => {
            if let Some(bad) = runs.iter().find(|&&r| r >= count) {
                return Err(format!("--run {bad}: the sweep has runs 0..={}", count - 1));
            }
            let mut r = runs.clone();
            r.sort_unstable();
            r.dedup();
            r
        }
        None => (0..count).collect(),
    };
    if let Some((i, n)) = a.shard {
        ids.retain(|id| id % n == i - 1);
    }
    Ok(ids)
}

/// `vessel-sim sweep ...`; Ok(exit code).
pub fn main(args: &[String]) -> Result<i32, String> {
    if args.first().map(String::as_str) == Some("merge") {
        return merge_main(&args[1..]).map(|()| 0);
    }
    let a = SweepArgs::parse(args)?;
    let sweep = Sweep::from_file(&a.file).map_err(|e| e.to_string())?;
    let ids = selected_ids(&sweep, &a)?;
    if a.list {
        return match list(&sweep, &ids) {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(0),
            r => r.map(|()| 0).map_err(|e| e.to_string()),
        };
    }
    run_main(&a, &sweep, &ids)
}

/// `--list`: the runs' ids and parameters, as the summary's first columns.
fn list(sweep: &Sweep, ids: &[usize]) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    let mut header = vec!["run".to_string(), "runs".to_string()];
    header.extend(sweep.parameter_columns());
    let header: Vec<String> = header.iter().map(|c| csv_cell(c)).collect();
    writeln!(out, "{}", header.join(","))?;
    for &id in ids {
        let p = sweep.plan(id);
        let cells: Vec<String> = [id.to_string(), sweep.run_count().to_string()]
            .into_iter()
            .chain(p.parameters.iter().map(|(_, v)| csv_cell(&cell(v))))
            .collect();
        writeln!(out, "{}", cells.join(","))?;
    }
    Ok(())
}

/// The status and detail cells of a summary row.
fn status_and_detail(sweep: &Sweep, row: &str) -> (String, String) {
    let cells = csv_split(row);
    let status = cells
        .get(2 + sweep.parameter_columns().len())
        .cloned()
        .unwrap_or_default();
    (status, cells.last().cloned().unwrap_or_default())
}

/// The command that goes on with this sweep.
fn resume_command(a: &SweepArgs, dir: &Path) -> String {
    let mut cmd = format!(
        "vessel-sim sweep {} --resume {}",
        a.file.display(),
        dir.display()
    );
    if let Some((i, n)) = a.shard {
        cmd.push_str(&format!(" --shard {i}/{n}"));
    }
    if let Some(runs) = &a.runs {
        let ids: Vec<String> = runs.iter().map(usize::to_string).collect();
        cmd.push_str(&format!(" --run {}", ids.join(",")));
    }
    cmd
}

/// Run the selected runs (those not done yet, with `--resume`), write the summary; the
/// exit status.
fn run_main(a: &SweepArgs, sweep: &Sweep, ids: &[usize]) -> Result<i32, String> {
    let started = Instant::now();
    let dir = a
        .resume
        .clone()
        .or_else(|| a.out.clone())
        .unwrap_or_else(|| {
            let stem = a
                .file
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| "sweep".into());
            PathBuf::from(format!("{stem}-runs"))
        });
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let header = summary_header(sweep);
    let identity = state::Identity::of(sweep, a.shard, ids);
    let progress_path = state::progress_path(&dir, a.shard);
    let summary = state::summary_path(&dir, a.shard);
    let _signals = interrupt::Guard::install();
    let resuming = a.resume.is_some() && progress_path.exists();
    let (progress, mut done) = if resuming {
        state::Progress::resume(&progress_path, &identity, &header, ids)?
    } else {
        if !a.quiet {
            if a.resume.is_some() {
                eprintln!(
                    "sweep: no progress file in {}: the sweep starts there",
                    dir.display()
                );
            } else if progress_path.exists() {
                eprintln!(
                    "sweep: {} of an earlier start is replaced (--resume {} goes on with it instead)",
                    progress_path.display(),
                    dir.display()
                );
            }
        }
        (
            state::Progress::create(&progress_path, &identity, &header)?,
            state::Done::new(),
        )
    };
    // A summary in the folder is a whole sweep's: none until this one is whole.
    match std::fs::remove_file(&summary) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(format!("cannot remove {}: {e}", summary.display()))
        }
        _ => {}
    }
    let todo: Vec<usize> = ids
        .iter()
        .copied()
        .filter(|id| !done.contains_key(id))
        .collect();
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut jobs = a.jobs.unwrap_or(cores);
    if let Some(cl) = &sweep.closed_loop {
        jobs = jobs.min(cl.domain_ids.len());
    }
    if !a.quiet {
        eprintln!(
            "sweep {}: {} of {} runs on {} thread(s){}, outputs in {}",
            a.file.display(),
            ids.len(),
            sweep.run_count(),
            jobs.min(todo.len().max(1)),
            a.shard
                .map(|(i, n)| format!(", shard {i}/{n}"))
                .unwrap_or_default(),
            dir.display()
        );
        if resuming {
            eprintln!(
                "sweep: resuming: {} of the {} runs done already ({}), {} to run",
                done.len(),
                ids.len(),
                progress_path.display(),
                todo.len()
            );
        }
    }
    let progress = Mutex::new(progress);
    let ran = run_all(sweep, &todo, jobs, &dir, a.quiet, Some(&progress))?;
    drop(progress);
    for (plan, o) in &ran.done {
        done.insert(plan.id, summary_row(plan, sweep.run_count(), o));
    }
    if done.len() < ids.len() {
        let Some(signal) = interrupt::requested() else {
            return Err(format!(
                "{} of {} runs did not end",
                ids.len() - done.len(),
                ids.len()
            ));
        };
        eprintln!(
            "sweep: stopped by {}: {} of {} runs done, their rows in {}{}; no summary until all are done. Resume with:\n  {}",
            interrupt::name(signal),
            done.len(),
            ids.len(),
            progress_path.display(),
            if ran.stopped > 0 {
                format!(
                    "; {} running run(s) stopped part-way (they run again)",
                    ran.stopped
                )
            } else {
                String::new()
            },
            resume_command(a, &dir)
        );
        return Ok(interrupt::exit_code(signal));
    }
    let summary_bytes = state::write_summary(&summary, &header, &done)?;
    let not_ok: Vec<(usize, String, String)> = done
        .iter()
        .filter_map(|(&id, row)| {
            let (status, detail) = status_and_detail(sweep, row);
            (status != "ok").then_some((id, status, detail))
        })
        .collect();
    let timeouts = not_ok.iter().filter(|(_, s, _)| s == "timeout").count();
    let counts = format!(
        "{} of {} runs not ok ({} failed, {timeouts} timed out)",
        not_ok.len(),
        done.len(),
        not_ok.len() - timeouts
    );
    if a.quiet {
        if let Some((id, status, detail)) = not_ok.first() {
            eprintln!(
                "sweep: {counts}, e.g. run {id} {status}: {detail}; summary in {}",
                summary.display()
            );
        }
    } else {
        eprintln!(
            "sweep: {} runs done in {:.1} s, {counts}; summary in {}",
            done.len(),
            started.elapsed().as_secs_f64(),
            summary.display()
        );
        for (id, status, detail) in not_ok.iter().take(3) {
            eprintln!("  run {id} {status}: {detail}");
        }
        if not_ok.len() > 3 {
            eprintln!(
                "  ... and {} more (the summary's detail column)",
                not_ok.len() - 3
            );
        }
        eprint!("{}", report::table(sweep, &done));
        eprintln!("({})", report::legend(sweep));
        let w = report::written(&dir, ids);
        let progress_bytes = std::fs::metadata(&progress_path)
            .map(|m| m.len())
            .unwrap_or(0);
        let total = w.tables.1 + w.bags.1 + w.other.1 + summary_bytes + progress_bytes;
        let mut parts = Vec::new();
        let span = |suffix: &str| match (ids.first(), ids.last()) {
            (Some(&f), Some(&l)) if f != l => format!("run-{f:06}{suffix} ... run-{l:06}{suffix}"),
            (Some(&f), _) => format!("run-{f:06}{suffix}"),
            _ => String::new(),
        };
        if w.tables.0 > 0 {
            parts.push(format!(
                "{} run tables {} ({})",
                w.tables.0,
                span(w.table_suffix.unwrap_or(".csv")),
                report::size(w.tables.1)
            ));
        }
        if w.bags.0 > 0 {
            parts.push(format!(
                "{} bags {} ({})",
                w.bags.0,
                span(".mcap"),
                report::size(w.bags.1)
            ));
        }
        parts.push(format!(
            "{} run scenarios and logs ({})",
            w.other.0,
            report::size(w.other.1)
        ));
        parts.push(format!(
            "{} ({}) and {} ({})",
            file_name(&summary),
            report::size(summary_bytes),
            file_name(&progress_path),
            report::size(progress_bytes)
        ));
        eprintln!(
            "sweep: {} written in {}: {}",
            report::size(total),
            dir.display(),
            parts.join(", ")
        );
    }
    Ok(if not_ok.is_empty() || a.allow_failures {
        0
    } else {
        1
    })
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Summary tables merged: every row once, sorted by run id, under the one header.
#[derive(Clone, Debug, PartialEq)]
pub struct Merged {
    pub table: String,
    /// The sweep's run count, as its rows record it (`runs`); None when no table has a row.
    pub runs: Option<usize>,
    /// The ids below `runs` that are in none of the tables.
    pub missing: Vec<usize>,
}

impl Merged {
    /// The table if it holds every run of the sweep, else what is missing.
    pub fn complete(self) -> Result<String, String> {
        match self.incomplete() {
            Some(e) => Err(e),
            None => Ok(self.table),
        }
    }

    /// Why the table is not the whole sweep: `N of the sweep's M runs are in none of the
    /// tables: ids` (and the shard they make up, when they are the ids of one shard).
    pub fn incomplete(&self) -> Option<String> {
        let Some(runs) = self.runs else {
            return Some("the tables have no rows: how many runs the sweep has is unknown".into());
        };
        let m = &self.missing;
        if m.is_empty() {
            return None;
        }
        let mut ids: Vec<String> = m.iter().take(12).map(|id| id.to_string()).collect();
        if m.len() > 12 {
            ids.push(format!("... ({} more)", m.len() - 12));
        }
        let mut text = format!(
            "{} of the sweep's {runs} runs are in none of the tables: {}",
            m.len(),
            ids.join(", ")
        );
        // Every n-th id from i < n to the end: the table of `--shard i+1/n`.
        if m.len() >= 2 {
            let n = m[1] - m[0];
            if n >= 2
                && m[0] < n
                && m.windows(2).all(|w| w[1] - w[0] == n)
                && m[m.len() - 1] + n >= runs
            {
                text.push_str(&format!(" (the runs of --shard {}/{n})", m[0] + 1));
            }
        }
        Some(text)
    }
}

/// Merge summary tables (the shards of one sweep): one header (all must be equal), the
/// rows sorted by run id; a run in two tables must have the same row in both, and every row
/// the same run count (`runs`), which tells the runs missing from all of them.
pub fn merge(tables: &[(String, String)]) -> Result<Merged, String> {
    let mut header: Option<(&str, &str)> = None;
    let mut runs: Option<(usize, &str)> = None;
    let mut rows: std::collections::BTreeMap<usize, (&str, &str)> = Default::default();
    for (name, text) in tables {
        let mut lines = text.lines();
        let h = lines
            .next()
            .ok_or_else(|| format!("{name}: empty, expected a summary table"))?;
        match header {
            None => {
                if !h.starts_with("run,runs,") {
                    return Err(format!(
                        "{name}: expected a summary table, its header beginning with run,runs, \
                         (the run id and the sweep's run count), got `{h}`"
                    ));
                }
                header = Some((name, h))
            }
            Some((first, h0)) if h0 != h => {
                return Err(format!(
                    "{name}: its header differs from {first}'s: not the same sweep\n  {h0}\n  {h}"
                ))
            }
            _ => {}
        }
        for (i, line) in lines.enumerate().filter(|(_, l)| !l.is_empty()) {
            let mut cells = line.split(',').map(|c| c.parse::<usize>().ok());
            let (Some(Some(id)), Some(Some(total))) = (cells.next(), cells.next()) else {
                return Err(format!(
                    "{name}:{}: expected a run id and the run count first, got `{line}`",
                    i + 2
                ));
            };
            match runs {
                None => runs = Some((total, name)),
                Some((n, first)) if n != total => {
                    return Err(format!(
                        "{name}:{}: a sweep of {total} runs, {first} is of {n}: not the same sweep",
                        i + 2
                    ))
                }
                _ => {}
            }
            if id >= total {
                return Err(format!(
                    "{name}:{}: run {id} of a sweep of {total} runs (0..={})",
                    i + 2,
                    total.saturating_sub(1)
                ));
            }
            if let Some((other, prev)) = rows.insert(id, (name, line)) {
                if prev != line {
                    return Err(format!(
                        "run {id} is in {other} and {name} with different rows"
                    ));
                }
            }
        }
    }
    let (_, h) = header.ok_or("no summary tables given")?;
    let mut table = String::from(h);
    table.push('\n');
    for (_, line) in rows.values() {
        table.push_str(line);
        table.push('\n');
    }
    let runs = runs.map(|(n, _)| n);
    let missing = (0..runs.unwrap_or(0))
        .filter(|id| !rows.contains_key(id))
        .collect();
    Ok(Merged {
        table,
        runs,
        missing,
    })
}

fn merge_main(args: &[String]) -> Result<(), String> {
    let mut files = Vec::new();
    let mut out = None;
    let mut partial = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--partial" => partial = true,
            "--out" | "-o" => out = Some(crate::io::cli::value("sweep merge", a, "FILE", &mut it)?),
            "-h" | "--help" => return Err(USAGE.into()),
            s if s.starts_with('-') => {
                let help = crate::io::cli::merge_help(USAGE);
                let known = crate::io::cli::options_in(&help);
                return Err(crate::io::cli::unexpected("sweep merge", s, &known));
            }
            s => files.push(s.to_string()),
        }
    }
    if files.is_empty() {
        return Err(format!("merge: which summary tables?\n{USAGE}"));
    }
    let tables = files
        .iter()
        .map(|f| {
            std::fs::read_to_string(f)
                .map(|t| (f.clone(), t))
                .map_err(|e| format!("cannot read {f}: {e}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let merged = merge(&tables)?;
    // A missing run (a shard not there, or not done) is refused unless asked for.
    if let Some(e) = merged.incomplete() {
        if !partial {
            return Err(format!("merge: {e}; `--partial` merges what there is"));
        }
        eprintln!("sweep merge: the table is incomplete: {e}");
    }
    let merged = merged.table;
    match out {
        Some(path) => {
            std::fs::write(&path, merged).map_err(|e| format!("cannot write {path}: {e}"))
        }
        None => std::io::stdout()
            .write_all(merged.as_bytes())
            .map_err(|e| e.to_string()),
    }
}
