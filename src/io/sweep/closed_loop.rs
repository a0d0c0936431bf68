//! One closed-loop run: the node in lockstep (`vessel-sim run RUN.yaml --csv RUN.csv`) and
//! the controller command (`sh -c`), both on one ROS_DOMAIN_ID, each in a process group of
//! its own (killed as a group: a shell's children go too) that also dies with the sweep
//! (PR_SET_PDEATHSIG). The run ends when the node reaches the scenario's duration; a
//! controller that exits first, or a run that outlives `timeout_s`, ends it as failed; a
//! signal to the sweep (`interrupt`) stops both and the run is not done.

use std::fs::File;
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use super::spec::{ClosedLoop, RunPlan, Sweep};
use super::{interrupt, metrics_of_file, run_file, Outcome};

/// How long a process gets after SIGINT before its group is killed.
const GRACE: Duration = Duration::from_secs(3);

fn spawn(mut cmd: Command, log: &Path) -> Result<Child, String> {
    let out = File::create(log).map_err(|e| format!("cannot create {}: {e}", log.display()))?;
    let err = out.try_clone().map_err(|e| e.to_string())?;
    cmd.stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .process_group(0);
    // SAFETY: prctl is async-signal-safe; nothing else runs between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
            Ok(())
        });
    }
    cmd.spawn()
        .map_err(|e| format!("cannot start {cmd:?}: {e}"))
}

/// SIGINT to the group, up to GRACE for the leader to exit, then SIGKILL to the group
/// (whatever is left of it, a shell's children included). Returns the leader's status.
fn stop(child: &mut Child) -> Option<ExitStatus> {
    let pgid = child.id() as i32;
    let mut status = child.try_wait().ok().flatten();
    if status.is_none() {
        // SAFETY: signalling a process group we created.
        unsafe { libc::kill(-pgid, libc::SIGINT) };
        let deadline = Instant::now() + GRACE;
        while status.is_none() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
            status = child.try_wait().ok().flatten();
        }
    }
    // SAFETY: as above; ESRCH when the group is gone already.
    unsafe { libc::kill(-pgid, libc::SIGKILL) };
    status.or_else(|| child.wait().ok())
}

/// The last non-empty line of a log, shortened.
fn last_line(log: &Path) -> String {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    let line = text
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .trim();
    let mut s: String = line.chars().take(200).collect();
    if s.len() < line.len() {
        s.push('…');
    }
    s
}

fn describe(status: Option<ExitStatus>) -> String {
    use std::os::unix::process::ExitStatusExt;
    match status {
        Some(s) if s.code().is_some() => format!("exit code {}", s.code().unwrap_or(0)),
        Some(s) => format!("signal {}", s.signal().unwrap_or(0)),
        None => "unknown status".into(),
    }
}

/// `"lockstep_timeouts":N` of the node's exit summary line.
fn lockstep_timeouts(log: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(log).ok()?;
    let line = text
        .lines()
        .rev()
        .find(|l| l.contains("\"summary\":\"vessel-sim\""))?;
    let key = "\"lockstep_timeouts\":";
    let rest = &line[line.find(key)? + key.len()..];
    rest.split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

pub fn run(sweep: &Sweep, cl: &ClosedLoop, plan: &RunPlan, dir: &Path, domain: u32) -> Outcome {
    let n = sweep.metrics.len();
    let fail = |detail: String| Outcome::failed("failed", detail, n);
    let (text, _) = match sweep.scenario_for(plan) {
        Ok(v) => v,
        Err(e) => return fail(e),
    };
    let scenario = run_file(dir, plan.id, ".yaml");
    if let Err(e) = std::fs::write(&scenario, &text) {
        return fail(format!("cannot write {}: {e}", scenario.display()));
    }
    let csv = run_file(dir, plan.id, ".csv");
    let sim_log = run_file(dir, plan.id, ".sim.log");
    let controller_log = run_file(dir, plan.id, ".controller.log");
    let name = |p: &Path| {
        p.file_name()
            .map(|f| f.to_string_lossy().to_string())
            .unwrap_or_default()
    };
    let _ = std::fs::remove_file(&csv);

    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => return fail(format!("cannot find the vessel-sim executable: {e}")),
    };
    let mut sim_cmd = Command::new(exe);
    sim_cmd.arg("run").arg(&scenario).arg("--csv").arg(&csv);
    if sweep.bag {
        sim_cmd.arg("--record").arg(run_file(dir, plan.id, ".mcap"));
    }
    sim_cmd
        .args(&cl.sim_args)
        .env("ROS_DOMAIN_ID", domain.to_string());
    if std::env::var_os("RUST_LOG").is_none() {
        sim_cmd.env("RUST_LOG", "warn");
    }
    let mut controller_cmd = Command::new("sh");
    controller_cmd
        .arg("-c")
        .arg(&cl.controller)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env("VESSEL_SIM_RUN", plan.id.to_string())
        .env("VESSEL_SIM_OUT", dir)
        .env(
            "VESSEL_SIM_SEED",
            plan.seed.map(|s| s.to_string()).unwrap_or_default(),
        );

    let started = Instant::now();
    let mut sim = match spawn(sim_cmd, &sim_log) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let mut controller = match spawn(controller_cmd, &controller_log) {
        Ok(c) => c,
        Err(e) => {
            stop(&mut sim);
            return fail(e);
        }
    };
    let timeout = Duration::from_secs_f64(cl.timeout_s);
    enum End {
        Sim(ExitStatus),
        Controller(ExitStatus),
        Timeout,
        Interrupted(i32),
    }
    let end = loop {
        if let Some(signal) = interrupt::requested() {
            break End::Interrupted(signal);
        }
        if let Ok(Some(s)) = sim.try_wait() {
            break End::Sim(s);
        }
        if let Ok(Some(s)) = controller.try_wait() {
            break End::Controller(s);
        }
        if started.elapsed() > timeout {
            break End::Timeout;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let controller_status = stop(&mut controller);
    let sim_status = stop(&mut sim);
    match end {
        End::Interrupted(signal) => {
            return Outcome::failed(
                "interrupted",
                format!("stopped by {}", interrupt::name(signal)),
                n,
            )
        }
        End::Timeout => {
            return Outcome::failed(
                "timeout",
                format!(
                    "the run outlived {} s (wall clock): both stopped; logs {} ({}), {}",
                    cl.timeout_s,
                    name(&controller_log),
                    last_line(&controller_log),
                    name(&sim_log)
                ),
                n,
            )
        }
        End::Controller(s) => {
            return fail(format!(
                "the controller ended with {} before the run's end; {}: {}",
                describe(Some(s)),
                name(&controller_log),
                last_line(&controller_log)
            ))
        }
        End::Sim(s) if !s.success() => {
            return fail(format!(
                "the simulator ended with {}; {}: {}",
                describe(sim_status.or(Some(s))),
                name(&sim_log),
                last_line(&sim_log)
            ))
        }
        End::Sim(_) => {}
    }
    let _ = controller_status;
    match metrics_of_file(sweep, &csv) {
        Ok(metrics) => Outcome {
            status: "ok",
            detail: match lockstep_timeouts(&sim_log) {
                Some(t) => format!("lockstep_timeouts={t}"),
                None => String::new(),
            },
            metrics,
        },
        Err(e) => fail(e),
    }
}
