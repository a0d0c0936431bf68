//! The fixed-rate loop on its own OS thread: between ticks it serves the requests of the
//! services and parameters, then waits for the tick's turn (the schedule: wall clock,
//! as fast as possible, paused, or every lockstep craft's answer), reads each craft's
//! newest commands through its watchdog, steps the world once, and hands the tick's
//! sensor samples and state to the outbox. Commands in -> world step -> messages out.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

use log::{error, info, warn};
use ros2_client::ParameterValue;

use super::diagnostics::Jitter;
use super::host::{HeldCommands, WorldHost};
use super::lockstep_wait::{self, Graph, REPORT_AFTER, REPORT_EVERY};
use super::messages::Time;
use super::outbox::{OutMsg, OutboxSender};
use super::parameters::Parameters;
use super::plan::{Mode, NodeSettings, Plan};
use super::services::Control;
use super::status::{self, CraftView, LoopView, Stats};
use super::vessel::VesselInlets;
use crate::config::scenario::StartTimeoutAction;
use crate::model::simulator::SimError;

pub struct Loop {
    pub host: Box<dyn WorldHost>,
    pub settings: NodeSettings,
    pub plan: Plan,
    pub out: OutboxSender,
    pub max_publish_us: Arc<AtomicU64>,
    pub vessels: Vec<VesselInlets>,
    pub ctl_rx: mpsc::Receiver<Control>,
    pub params: Parameters,
    pub stop: Arc<AtomicBool>,
    /// The node's fully qualified name.
    pub fqn: String,
    /// Stamp of the latest tick, ns.
    pub now_ns: i64,
    /// What became of `realtime_priority` (for /diagnostics).
    pub realtime: String,
    /// Each craft's commands held over the tick and its fault of the last step (sized
    /// with the fleet: no allocation per tick).
    pub held: Vec<HeldCommands>,
    pub faults: Vec<Option<SimError>>,
    /// Overlap onsets of each pair of hulls already logged.
    pub overlaps_seen: Vec<u64>,
    /// What discovery shows of the other participants, for what a lockstep wait says
    /// (None: not known).
    pub graph: Option<Box<dyn Fn() -> Graph + Send>>,
}

/// The loop's fixed time base: step length and the stamp of tick 0.
#[derive(Clone, Copy)]
struct Timebase {
    step_s: f64,
    epoch_ns: i64,
    step_ns: i64,
}

impl Timebase {
    fn stamp(&self, tick: u64) -> Time {
        Time::from_nanos(self.epoch_ns + tick as i64 * self.step_ns)
    }
}

/// Where the run is, between ticks.
struct Run {
    tick: u64,
    paused: bool,
    step_once: bool,
    /// Wall instant of tick `anchor.1`: the paced schedule counts from there.
    anchor: (Instant, u64),
    /// The newest cause while the world is in a fault (stepping failed), None once it steps.
    fault: Option<String>,
    last_diag: (Instant, u64),
    last_published_stamp: i64,
    lockstep_started: bool,
    /// The lockstep wait for the tick stamped `last_published_stamp`, if one is on.
    wait: Option<Wait>,
    /// When a long wait was last reported, and what it said (until answered).
    last_report: Option<Instant>,
    waiting: Option<String>,
}

/// A lockstep wait for the answers to one tick.
#[derive(Clone, Copy)]
struct Wait {
    stamp: i64,
    /// Wall instant the wait began (tick 0: its first offer).
    since: Instant,
    /// When the tick's `lockstep_timeout_s` runs out (tick 0: its next offer).
    deadline: Instant,
}

/// The longest a lockstep wait blocks the loop: between slices it serves requests,
/// /diagnostics and its report of the wait.
const WAIT_SLICE: Duration = Duration::from_millis(250);

/// What a lockstep wait came to.
enum Answer {
    /// Every lockstep craft answered, or the timeout passed for some (counted).
    Go,
    /// A request or the stop signal woke the loop: serve it, then wait again.
    Interrupted,
    /// Not every craft answered tick 0 yet: offer it again.
    NotStarted,
    /// Still waiting (a slice passed): serve what came, then wait on.
    Waiting,
    /// No controller answered tick 0 within the start timeout: the run ends with this.
    GiveUp(String),
}

/// Put the calling thread under SCHED_FIFO at `priority` (Linux: pid 0 is this thread).
fn set_fifo_priority(priority: u8) -> Result<(), String> {
    let param = libc::sched_param {
        sched_priority: i32::from(priority),
    };
    // SAFETY: a plain syscall on the calling thread with a valid, initialised sched_param.
    let r = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error().to_string())
    }
}

impl Loop {
    pub fn run(&mut self) -> Result<(), String> {
        self.realtime = match self.settings.realtime_priority {
            None => "off".to_string(),
            Some(p) => match set_fifo_priority(p) {
                Ok(()) => {
                    info!("tick thread at SCHED_FIFO priority {p}");
                    format!("SCHED_FIFO {p}")
                }
                Err(e) => {
                    warn!("real-time priority {p} refused ({e}); running at normal priority (needs root or CAP_SYS_NICE)");
                    format!("refused: {e}")
                }
            },
        };
        let step_s = self.host.step_s();
        let step_ns = (step_s * 1e9).round() as i64;
        let configured = self.settings.mode;
        // Real time starts the clock at the wall time of start-up (peers without use_sim_time
        // still agree); the other modes start at 0 so that a run is reproducible.
        let realtime = matches!(configured, Mode::Paced { factor } if factor == 1.0);
        let epoch_ns = if realtime {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos() as i64)
                .unwrap_or(0)
        } else {
            0
        };
        let tb = Timebase {
            step_s,
            epoch_ns,
            step_ns,
        };
        // The environment parameters were applied (and validated) by `launch::load`.
        for (name, value) in crate::io::ros::args::resolve_params(
            &self.settings.args.params,
            &self.fqn,
            &self.plan.names.node_name,
        )? {
            if name == "use_sim_time" {
                self.params.use_sim_time = matches!(value, ParameterValue::Boolean(true));
            }
        }
        self.now_ns = epoch_ns;
        self.sync_params(false);

        let mut stats = Stats::default();
        let factor = match configured {
            Mode::Paced { factor } => factor,
            _ => 1.0,
        };
        let started = Instant::now();
        let duration_ticks = self
            .settings
            .duration_s
            .map(|d| (d / step_s).round() as u64);
        let mut r = Run {
            tick: 0,
            paused: configured == Mode::Paused,
            step_once: false,
            anchor: (Instant::now(), 0),
            fault: None,
            last_diag: (Instant::now(), 0),
            last_published_stamp: tb.stamp(0).to_nanos(),
            lockstep_started: false,
            wait: None,
            last_report: None,
            waiting: None,
        };
        let mut gave_up = None;

        self.out.send(OutMsg::Static(tb.stamp(0)));
        self.publish_state(tb.stamp(0));

        loop {
            if self.stop.load(Ordering::Acquire) || duration_ticks.is_some_and(|d| r.tick >= d) {
                break;
            }
            // Service and parameter requests, between ticks.
            while let Ok(c) = self.ctl_rx.try_recv() {
                self.handle(c, &mut r);
            }
            for v in &self.vessels {
                v.inbox.inbox.0.lock().unwrap().control_pending = false;
            }

            if r.last_diag.0.elapsed() >= Duration::from_secs(1) {
                self.publish_diagnostics(&mut stats, &mut r, tb);
            }
            if r.paused && !r.step_once {
                // Wait for a request (or the stop signal) without spinning.
                match self.ctl_rx.recv_timeout(Duration::from_millis(50)) {
                    Ok(c) => self.handle(c, &mut r),
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    Err(mpsc::RecvTimeoutError::Disconnected) => break,
                }
                continue;
            }

            if !r.step_once {
                match configured {
                    Mode::Paced { .. } | Mode::Paused => {
                        // Tick k+1 is due at anchor + (k+1-k0) h / factor: no drift, ever.
                        let due = r.anchor.0
                            + Duration::from_nanos(
                                (((r.tick + 1 - r.anchor.1) as f64) * step_ns as f64 / factor)
                                    as u64,
                            );
                        let now = Instant::now();
                        if now > due {
                            // Late: run the tick now (never skipped), and count it.
                            stats.overruns += 1;
                        } else {
                            std::thread::sleep(due - now);
                        }
                        let late = Instant::now().saturating_duration_since(due);
                        stats.jitter.push(late.as_secs_f64() * 1e6);
                    }
                    Mode::AsFastAsPossible => {}
                    Mode::Lockstep {
                        timeout,
                        start_timeout,
                        start_action,
                    } => match self.wait_answers(&mut r, timeout, start_timeout, start_action) {
                        Answer::Interrupted | Answer::Waiting => continue,
                        Answer::GiveUp(why) => {
                            // On /rosout too; the whole (with the fix) is the exit's message.
                            error!("{}", why.lines().next().unwrap_or_default());
                            gave_up = Some(why);
                            break;
                        }
                        Answer::NotStarted => {
                            // The run starts with its controllers: until each answered,
                            // tick 0 is offered again (same stamp, same state) to late joiners.
                            self.publish_state(Time::from_nanos(r.last_published_stamp));
                            continue;
                        }
                        Answer::Go => r.lockstep_started = true,
                    },
                }
            }
            let stepped = std::mem::take(&mut r.step_once);
            let before = r.tick;
            self.tick(&mut stats, &mut r, tb);
            if stats.fault_unreported {
                // A fault is on /diagnostics at once, at ERROR, not at the next second.
                self.publish_diagnostics(&mut stats, &mut r, tb);
            }
            // A `~/step` shows the state it reached (/clock included) even between
            // publishing ticks: a user stepping a paused run sees every step.
            if stepped && r.tick > before && !r.tick.is_multiple_of(self.plan.publish_every) {
                let stamp = tb.stamp(r.tick);
                self.publish_state(stamp);
                r.last_published_stamp = stamp.to_nanos();
            }
        }

        let wall = started.elapsed().as_secs_f64();
        let (p50, p99, max) = Jitter::stats(&stats.jitter.run);
        let sim_s = r.tick as f64 * step_s;
        let lockstep_timeouts: u64 = self.vessels.iter().map(|v| v.lockstep_timeouts).sum();
        let watchdog_trips: u64 = self.vessels.iter().map(|v| v.watchdog.trips).sum();
        eprintln!(
            "{{\"summary\":\"vessel-sim\",\"mode\":\"{}\",\"ticks\":{},\"sim_time_s\":{:.6},\"wall_s\":{:.6},\"real_time_factor\":{:.3},\"overruns\":{},\"jitter_us\":{{\"p50\":{:.1},\"p99\":{:.1},\"max\":{:.1}}},\"publish_failures\":{},\"lockstep_timeouts\":{},\"watchdog_trips\":{},\"max_step_us\":{:.1},\"max_publish_us\":{:.1}}}",
            configured.name(), r.tick, sim_s, wall, if wall > 0.0 { sim_s / wall } else { 0.0 },
            stats.overruns, p50, p99, max, self.out.failures.load(Ordering::Relaxed), lockstep_timeouts, watchdog_trips,
            stats.max_step_us, f64::from_bits(self.max_publish_us.load(Ordering::Relaxed))
        );
        if let Some(why) = gave_up {
            return Err(why);
        }
        match stats.last_fault {
            Some(f) if self.settings.duration_s.is_some() => Err(f),
            _ => Ok(()),
        }
    }

    /// Wait until every lockstep craft answered the last published tick (a command stamped
    /// at or after it), each up to `timeout` from the tick's publication, in slices of at
    /// most `WAIT_SLICE`; a craft that does not answer in time has a timeout counted (once
    /// the run has started) and the tick goes on without it. Tick 0 is offered again until
    /// every craft answered it, for up to `start_timeout`, then `start_action`. A wait
    /// longer than `REPORT_AFTER` is reported (log and /diagnostics).
    fn wait_answers(
        &mut self,
        r: &mut Run,
        timeout: Duration,
        start_timeout: Duration,
        start_action: StartTimeoutAction,
    ) -> Answer {
        let stamp = r.last_published_stamp;
        let now = Instant::now();
        let w = match r.wait {
            Some(w) if w.stamp == stamp => w,
            _ => {
                let w = Wait {
                    stamp,
                    since: now,
                    deadline: now + timeout,
                };
                r.wait = Some(w);
                w
            }
        };
        let slice_end = w.deadline.min(now + WAIT_SLICE);
        let mut all = true;
        for k in 0..self.vessels.len() {
            let v = &self.vessels[k];
            if !v.lockstep {
                continue;
            }
            let left = slice_end.saturating_duration_since(Instant::now());
            if v.inbox.wait_answer(stamp, left) {
                continue;
            }
            // A request woke us (serve it first), or the controller did not answer.
            let pending = self
                .vessels
                .iter()
                .any(|v| v.inbox.inbox.0.lock().unwrap().control_pending);
            if pending || self.stop.load(Ordering::Acquire) {
                return Answer::Interrupted;
            }
            all = false;
        }
        if all {
            r.wait = None;
            if r.waiting.take().is_some() {
                info!(
                    "lockstep: answered after {:.1} s; running",
                    w.since.elapsed().as_secs_f64()
                );
                r.last_report = None;
            }
            return Answer::Go;
        }
        let now = Instant::now();
        let waited = now - w.since;
        if waited >= REPORT_AFTER && r.last_report.is_none_or(|t| now - t >= REPORT_EVERY) {
            let text = self.describe_wait(stamp, waited);
            for line in text.lines() {
                warn!("{line}");
            }
            r.waiting = Some(text.replace('\n', " | "));
            r.last_report = Some(now);
        }
        if !r.lockstep_started && waited >= start_timeout {
            let who = self.unanswered(stamp);
            match start_action {
                StartTimeoutAction::Exit => {
                    // What discovery shows now, with the fix, as the last word.
                    return Answer::GiveUp(format!(
                        "lockstep: no command answered tick 0 within simulation.lockstep_start_timeout_s = {} s (waiting for {who}); exiting (simulation.lockstep_start_timeout_action: exit).\n{}",
                        start_timeout.as_secs_f64(),
                        self.describe_wait(stamp, waited)
                    ));
                }
                StartTimeoutAction::Continue => {
                    warn!(
                        "lockstep: no command answered tick 0 within simulation.lockstep_start_timeout_s = {} s (waiting for {who}); running on without it, each tick waiting up to {} s (simulation.lockstep_start_timeout_action: continue)",
                        start_timeout.as_secs_f64(),
                        timeout.as_secs_f64()
                    );
                    r.lockstep_started = true;
                    self.count_timeouts(stamp, timeout);
                    r.wait = None;
                    return Answer::Go;
                }
            }
        }
        if now < w.deadline {
            return Answer::Waiting;
        }
        if !r.lockstep_started {
            // Offered again at the next pass; the wait (since) goes on.
            r.wait = Some(Wait {
                deadline: now + timeout,
                ..w
            });
            return Answer::NotStarted;
        }
        r.wait = None;
        self.count_timeouts(stamp, timeout);
        Answer::Go
    }

    /// Count a lockstep timeout for each craft that did not answer the tick `stamp`.
    fn count_timeouts(&mut self, stamp: i64, timeout: Duration) {
        for v in self.vessels.iter_mut().filter(|v| v.lockstep) {
            if v.inbox.inbox.0.lock().unwrap().answered_ns < stamp {
                v.lockstep_timeouts += 1;
                warn!(
                    "{}lockstep: no command stamped >= {} ns within {:?}; going on",
                    v.who(),
                    stamp,
                    timeout
                );
            }
        }
    }

    /// The lockstep craft that have not answered the tick `stamp`, by name.
    fn unanswered(&self, stamp: i64) -> String {
        let names: Vec<String> = self
            .vessels
            .iter()
            .filter(|v| v.lockstep && v.inbox.inbox.0.lock().unwrap().answered_ns < stamp)
            .map(|v| {
                if v.name.is_empty() {
                    v.topics
                        .stamped
                        .iter()
                        .map(|(_, f)| f.clone())
                        .collect::<Vec<_>>()
                        .join(" or ")
                } else {
                    v.name.clone()
                }
            })
            .collect();
        names.join(", ")
    }

    /// What the wait for the tick `stamp` is for, one line per craft still unanswered.
    fn describe_wait(&self, stamp: i64, waited: Duration) -> String {
        let graph = self.graph.as_ref().map(|g| g()).unwrap_or_default();
        // The /clock time of the tick (lockstep's clock starts at 0).
        let stamp_s = stamp as f64 * 1e-9;
        self.vessels
            .iter()
            .filter(|v| v.lockstep && v.inbox.inbox.0.lock().unwrap().answered_ns < stamp)
            .map(|v| {
                lockstep_wait::describe(
                    &v.who(),
                    &v.topics,
                    &graph,
                    stamp_s,
                    waited.as_secs_f64(),
                    self.plan.domain_id,
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// One tick: newest commands (or zeros after the watchdog), one step, publish.
    fn tick(&mut self, stats: &mut Stats, r: &mut Run, tb: Timebase) {
        let now_ns = r.tick as i64 * tb.step_ns;
        for (v, held) in self.vessels.iter_mut().zip(&mut self.held) {
            let g = v.inbox.inbox.0.lock().unwrap();
            v.watchdog.hold(&g, now_ns, &v.name, held);
        }
        let t_step = Instant::now();
        self.host.step(&self.held, &mut self.faults);
        let mut failed = None;
        for (v, f) in self.vessels.iter_mut().zip(&self.faults) {
            if let Some(e) = f {
                // Recovery: the host held the craft's last finite pose at rest over this
                // tick; its ROS commands (the likely cause) are cleared; the clock and the
                // publications go on, and the next tick steps again from there.
                v.inbox.inbox.0.lock().unwrap().clear_commands();
                v.faults += 1;
                failed = Some(format!(
                    "{}simulation fault: {e}; held at the last finite pose at rest, ROS commands cleared",
                    v.who()
                ));
            }
        }
        match failed {
            Some(cause) => {
                if r.fault.is_none() {
                    error!("{cause}");
                }
                stats.faults += 1;
                stats.fault_unreported |= r.fault.is_none();
                stats.fault_in_window = true;
                stats.last_fault = Some(cause.clone());
                r.fault = Some(cause);
            }
            None => {
                if r.fault.take().is_some() {
                    info!("simulation stepping again after a fault");
                }
            }
        }
        stats.max_step_us = stats.max_step_us.max(t_step.elapsed().as_secs_f64() * 1e6);
        self.log_overlaps();
        r.tick += 1;
        stats.ticks += 1;
        self.now_ns = tb.epoch_ns + r.tick as i64 * tb.step_ns;
        if self.params.stale(&*self.host) {
            self.sync_params(true); // a timeline event changed the environment
        }
        for v in &self.vessels {
            v.inbox
                .sim_now_ns
                .store(r.tick as i64 * tb.step_ns, Ordering::Release);
        }
        // Sensor samples of this tick, stamped now, and those whose latency is over: sent
        // before the tick's /clock and state, so that a controller that answers a tick on
        // its /clock (lockstep) has that tick's samples in hand.
        let stamp = tb.stamp(r.tick);
        for k in 0..self.vessels.len() {
            let due = self.vessels[k].sensor_delay.advance(
                self.host.sensors(k).map(|x| x.0),
                r.tick,
                stamp,
            );
            if !due.is_empty() {
                self.out.send(OutMsg::Sensors(k, due));
            }
        }
        if r.tick.is_multiple_of(self.plan.publish_every) {
            self.publish_state(stamp);
            r.last_published_stamp = stamp.to_nanos();
            for (k, v) in self.vessels.iter_mut().enumerate() {
                if let Some(m) = &mut v.markers {
                    m.after_tick_of(
                        self.host.state(k),
                        self.host.output(k),
                        self.host.wave_surface(k),
                        r.tick,
                        stamp,
                    );
                }
            }
        }
    }

    /// Log each overlap of two hulls as it begins (the World counts them; no contact
    /// forces are modelled).
    fn log_overlaps(&mut self) {
        let e = self.host.encounters();
        if self.overlaps_seen.len() != e.len() {
            self.overlaps_seen = e.iter().map(|e| e.overlaps).collect();
            return;
        }
        for (seen, e) in self.overlaps_seen.iter_mut().zip(e) {
            if e.overlaps > *seen {
                warn!(
                    "hulls of {} and {} overlap (centres {:.2} m apart); no contact forces are modelled",
                    self.vessels[e.a].name, self.vessels[e.b].name, e.distance_m
                );
            }
            *seen = e.overlaps;
        }
    }

    fn handle(&mut self, c: Control, r: &mut Run) {
        match c {
            Control::Reset(reply) => {
                let result = self.host.reset();
                if result.is_ok() {
                    r.fault = None;
                    for v in &mut self.vessels {
                        v.clear_commands();
                    }
                    self.sync_params(true); // the timeline's environment changes are undone
                }
                let _ = reply.send(result);
            }
            Control::ResetCraft(k, eta, reply) => {
                let result = if k < self.vessels.len() {
                    self.host.reset_craft(k, eta)
                } else {
                    Err(format!("no vessel {k}"))
                };
                if result.is_ok() {
                    self.vessels[k].clear_commands();
                }
                let _ = reply.send(result);
            }
            Control::Pause(p, reply) => {
                let msg = if p { "paused" } else { "running" };
                if r.paused && !p {
                    r.anchor = (Instant::now(), r.tick);
                }
                r.paused = p;
                let _ = reply.send(msg.to_string());
            }
            Control::Step(reply) => {
                if r.paused {
                    r.step_once = true;
                    let _ = reply.send(Ok(format!(
                        "stepped one tick from t = {:.6} s",
                        r.tick as f64 * self.host.step_s()
                    )));
                } else {
                    let _ = reply.send(Err(
                        "not paused: ~/step advances one tick while paused".into()
                    ));
                }
            }
            Control::SetParams(list, reply) => {
                let results = self.params.set_each(&mut *self.host, &list);
                self.sync_params(true);
                let _ = reply.send(results);
            }
            Control::SetParamsAtomically(list, reply) => {
                let result = self.params.set_atomically(&mut *self.host, &list);
                self.sync_params(true);
                let _ = reply.send(result);
            }
        }
    }

    /// Re-read the parameters and, if `announce`, publish what changed.
    fn sync_params(&mut self, announce: bool) {
        if let Some(e) = self.params.sync(&*self.host, self.now_ns, announce) {
            self.out.send(OutMsg::Parameters(e));
        }
    }

    /// Queue tick `stamp`'s state of every craft for publication.
    fn publish_state(&self, stamp: Time) {
        let crafts = (0..self.vessels.len())
            .map(|k| {
                (
                    self.host.state(k).clone(),
                    self.host.output(k).clone(),
                    self.host.sample_position_ned_m(k),
                )
            })
            .collect();
        self.out.send(OutMsg::State(stamp, Box::new(crafts)));
    }

    fn publish_diagnostics(&self, stats: &mut Stats, r: &mut Run, tb: Timebase) {
        let wall = r.last_diag.0.elapsed().as_secs_f64();
        let rtf = (r.tick - r.last_diag.1) as f64 * tb.step_s / wall;
        let mode = if r.paused {
            "paused"
        } else {
            self.settings.mode.name()
        };
        // Stamped with the last published tick, so that the stamp is a /clock value.
        let published = r.tick - r.tick % self.plan.publish_every;
        let view = LoopView {
            node: &self.fqn,
            mode,
            stamp: tb.stamp(published),
            tick: r.tick,
            step_s: tb.step_s,
            real_time_factor: rtf,
            fault: r.fault.as_deref(),
            publish_failures: self.out.failures.load(Ordering::Relaxed),
            max_publish_us: f64::from_bits(self.max_publish_us.load(Ordering::Relaxed)),
            realtime_priority: &self.realtime,
            fleet: status::fleet_values(&*self.host),
            lockstep_waiting: r.waiting.as_deref(),
        };
        let crafts: Vec<CraftView<'_>> = self
            .vessels
            .iter()
            .enumerate()
            .map(|(k, v)| CraftView {
                inlets: v,
                // Samples not delivered (outages, a DVL without bottom lock), per sensor.
                sensor_drops: self.host.sensors(k).map(|(suite, _, _)| {
                    suite
                        .sensors()
                        .iter()
                        .map(|x| format!("{}={}", x.name(), x.dropped))
                        .collect::<Vec<_>>()
                        .join(" ")
                }),
                encounter: status::encounter_values(&*self.host, &self.vessels, k),
                overlapping: self
                    .host
                    .nearest(k)
                    .and_then(|e| self.host.encounters().get(e))
                    .is_some_and(|e| e.overlapping),
            })
            .collect();
        let msg = status::report(stats, &view, &crafts);
        self.out.send(OutMsg::Diagnostics(msg));
        r.last_diag = (Instant::now(), r.tick);
    }
}
