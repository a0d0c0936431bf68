//! The newest command per input, shared between the subscription tasks (writers) and
//! the loop (reader). Invalid commands (NaN/Inf, wrong length, undecodable bytes) are
//! counted by kind and dropped here, before anything reaches the model; a valid command
//! beyond the vessel's limits (direct tau beyond `tau_max`, a shaft speed outside
//! [speed_min, speed_max], a fin deflection beyond `max_angle_deg`) is saturated to the
//! limit and counted; the first of each kind (shaft speed, fin deflection) is also logged
//! with the likely unit mistake, if any (rpm for rad/s, degrees for radians). Receive times are simulation time, so the watchdog behaves the same
//! in every mode and a lockstep run stays deterministic.

use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use crate::config::command_limits;
use crate::model::simulator::Commands;
use crate::model::Vector6;

/// Why a command was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    /// A NaN or an infinity in it.
    NonFinite,
    /// An array of a length the vessel does not take.
    WrongLength,
    /// Bytes that do not decode as the topic's type.
    Undecodable,
}

/// The verdict on a decoded command: `Ok` to apply it.
pub type Verdict = Result<(), Rejection>;

/// `Ok` if every value is finite.
pub fn finite(values: &[f64]) -> Verdict {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Rejection::NonFinite)
    }
}

/// An array command: its length one of `lengths`, every value finite.
pub fn array(values: &[f64], lengths: &[usize]) -> Verdict {
    if !lengths.contains(&values.len()) {
        return Err(Rejection::WrongLength);
    }
    finite(values)
}

/// What the vessel can take: commands beyond these are saturated to them.
#[derive(Clone, Debug, PartialEq)]
pub struct CommandLimits {
    /// |tau_i| <= tau_max_i, BODY at CO, [N, N, N, N m, N m, N m].
    pub tau_max: Vector6,
    /// Per thruster (vessel file order): shaft speed range, rad/s.
    pub speed_range: Vec<(f64, f64)>,
    /// Per fin (vessel file order): |deflection| <= max, rad.
    pub fin_max_rad: Vec<f64>,
    /// The thrusters' and fins' names (vessel file order), for what the log says.
    pub thruster_names: Vec<String>,
    pub fin_names: Vec<String>,
}

impl CommandLimits {
    /// No limit (every finite command passes unchanged).
    pub fn unlimited(n_thrusters: usize, n_fins: usize) -> Self {
        Self {
            tau_max: Vector6::repeat(f64::INFINITY),
            speed_range: vec![(f64::NEG_INFINITY, f64::INFINITY); n_thrusters],
            fin_max_rad: vec![f64::INFINITY; n_fins],
            thruster_names: Vec::new(),
            fin_names: Vec::new(),
        }
    }

    /// What the first shaft speed and the first fin deflection of `c` beyond the limits
    /// are, with the likely unit mistake (config::command_limits), for the log.
    pub fn beyond(&self, c: &Commands) -> [Option<String>; 2] {
        let name = |names: &[String], what: &str, i: usize| {
            names
                .get(i)
                .map(|n| format!("{what}/{n}"))
                .unwrap_or_else(|| format!("{what}[{i}]"))
        };
        let speed = c
            .thruster_speed
            .iter()
            .zip(&self.speed_range)
            .position(|(s, (lo, hi))| s < lo || s > hi)
            .map(|i| {
                let (v, (lo, hi)) = (c.thruster_speed[i], self.speed_range[i]);
                format!(
                    "{}: a ROS shaft-speed command of {v} rad/s is beyond the thruster's range {lo:.1} to {hi:.1} rad/s: saturated to it (counted on /diagnostics as commands_saturated_thruster_speed; said once){}",
                    name(&self.thruster_names, "thrusters", i),
                    command_limits::rpm_hint(v, lo, hi).unwrap_or_default()
                )
            });
        let fin = c
            .fin_angle_rad
            .iter()
            .zip(&self.fin_max_rad)
            .position(|(a, m)| a.abs() > *m)
            .map(|i| {
                let (v, m) = (c.fin_angle_rad[i], self.fin_max_rad[i]);
                format!(
                    "{}: a ROS deflection command of {v} rad is beyond the fin's limit of {m:.4} rad: saturated to it (counted on /diagnostics as commands_saturated_fin_angle; said once){}",
                    name(&self.fin_names, "fins", i),
                    command_limits::degrees_hint(v, m).unwrap_or_default()
                )
            });
        [speed, fin]
    }

    /// Clamp `c` into the limits; which kinds had to be clamped: (tau, speed, fin).
    pub fn saturate(&self, c: &mut Commands) -> (bool, bool, bool) {
        let clamp = |x: &mut f64, lo: f64, hi: f64| {
            let y = x.clamp(lo, hi);
            let changed = y != *x;
            *x = y;
            changed
        };
        let mut tau = false;
        for (t, m) in c.tau_body.iter_mut().zip(self.tau_max.iter()) {
            tau |= clamp(t, -m, *m);
        }
        let mut speed = false;
        for (s, (lo, hi)) in c.thruster_speed.iter_mut().zip(&self.speed_range) {
            speed |= clamp(s, *lo, *hi);
        }
        let mut fin = false;
        for (a, m) in c.fin_angle_rad.iter_mut().zip(&self.fin_max_rad) {
            fin |= clamp(a, -m, *m);
        }
        (tau, speed, fin)
    }
}

/// Commands dropped and saturated, by kind (for /diagnostics).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CommandCounts {
    pub non_finite: u64,
    pub wrong_length: u64,
    pub undecodable: u64,
    pub saturated_tau: u64,
    pub saturated_thruster_speed: u64,
    pub saturated_fin_angle: u64,
}

#[derive(Debug)]
pub struct Inbox {
    /// The newest ROS command per input (tau in BODY FRD, speeds, azimuth angles).
    pub commands: Commands,
    /// Which thrusters' speed / angle (fins' deflection) ROS has commanded: those override
    /// the scenario's.
    pub speed_set: Vec<bool>,
    pub angle_set: Vec<bool>,
    pub fin_set: Vec<bool>,
    /// Simulation time (ns since the run's start) of the newest valid command.
    pub last_rx_ns: Option<i64>,
    /// Newest stamp (ns, the /clock's time base) carried by a stamped command:
    /// lockstep's answer to a tick.
    pub answered_ns: i64,
    pub received: u64,
    /// Every dropped command (the sum of `counts`' drops).
    pub dropped: u64,
    pub counts: CommandCounts,
    pub limits: CommandLimits,
    /// A service or parameter request waits for the loop (wakes a lockstep wait).
    pub control_pending: bool,
    /// A saturated shaft speed and fin deflection have been logged (once each).
    pub said_beyond: [bool; 2],
}

impl Inbox {
    fn count_drop(&mut self, why: Rejection) {
        self.dropped += 1;
        match why {
            Rejection::NonFinite => self.counts.non_finite += 1,
            Rejection::WrongLength => self.counts.wrong_length += 1,
            Rejection::Undecodable => self.counts.undecodable += 1,
        }
    }

    /// Forget every ROS command: the scenario's own commands apply again.
    pub fn clear_commands(&mut self) {
        self.commands.tau_body.fill(0.0);
        self.commands
            .thruster_speed
            .iter_mut()
            .for_each(|s| *s = 0.0);
        self.commands
            .fin_angle_rad
            .iter_mut()
            .for_each(|a| *a = 0.0);
        self.speed_set.iter_mut().for_each(|s| *s = false);
        self.angle_set.iter_mut().for_each(|s| *s = false);
        self.fin_set.iter_mut().for_each(|s| *s = false);
    }
}

/// The inbox, its wake-up, and the loop's current simulation time for receive stamps.
#[derive(Clone)]
pub struct Shared {
    pub inbox: Arc<(Mutex<Inbox>, Condvar)>,
    pub sim_now_ns: Arc<AtomicI64>,
}

impl Shared {
    pub fn new(n_thrusters: usize, n_fins: usize) -> Self {
        Self {
            inbox: Arc::new((
                Mutex::new(Inbox {
                    commands: Commands {
                        tau_body: Vector6::zeros(),
                        thruster_speed: vec![0.0; n_thrusters],
                        thruster_angle_rad: vec![0.0; n_thrusters],
                        fin_angle_rad: vec![0.0; n_fins],
                    },
                    speed_set: vec![false; n_thrusters],
                    angle_set: vec![false; n_thrusters],
                    fin_set: vec![false; n_fins],
                    last_rx_ns: None,
                    answered_ns: i64::MIN,
                    received: 0,
                    dropped: 0,
                    counts: CommandCounts::default(),
                    limits: CommandLimits::unlimited(n_thrusters, n_fins),
                    control_pending: false,
                    said_beyond: [false; 2],
                }),
                Condvar::new(),
            )),
            sim_now_ns: Arc::new(AtomicI64::new(0)),
        }
    }

    /// The vessel's limits, which every command applied from now on is saturated to.
    pub fn set_limits(&self, limits: CommandLimits) {
        self.inbox.0.lock().unwrap().limits = limits;
    }

    /// Apply `f` to the inbox if `verdict` is `Ok` (then saturate to the limits, counting
    /// what had to be), else count a drop of that kind. `stamp_ns`: the command answers the
    /// tick with that stamp (lockstep).
    pub fn offer(&self, verdict: Verdict, stamp_ns: Option<i64>, f: impl FnOnce(&mut Inbox)) {
        let (lock, cv) = &*self.inbox;
        let mut g = lock.lock().unwrap();
        if let Err(why) = verdict {
            g.count_drop(why);
            return;
        }
        f(&mut g);
        if g.said_beyond != [true; 2] {
            let said = g.said_beyond;
            for (k, line) in g.limits.beyond(&g.commands).into_iter().enumerate() {
                if let Some(line) = line.filter(|_| !said[k]) {
                    log::warn!("{line}");
                    g.said_beyond[k] = true;
                }
            }
        }
        let g_ref = &mut *g;
        let (tau, speed, fin) = g_ref.limits.saturate(&mut g_ref.commands);
        g.counts.saturated_tau += u64::from(tau);
        g.counts.saturated_thruster_speed += u64::from(speed);
        g.counts.saturated_fin_angle += u64::from(fin);
        g.received += 1;
        g.last_rx_ns = Some(self.sim_now_ns.load(Ordering::Acquire));
        if let Some(s) = stamp_ns {
            g.answered_ns = g.answered_ns.max(s);
        }
        cv.notify_all();
    }

    /// A sample that did not decode as its topic's type.
    pub fn drop_undecodable(&self) {
        self.inbox
            .0
            .lock()
            .unwrap()
            .count_drop(Rejection::Undecodable);
    }

    pub fn notify_control(&self) {
        let (lock, cv) = &*self.inbox;
        lock.lock().unwrap().control_pending = true;
        cv.notify_all();
    }

    /// Wait until a stamped command answers `tick_stamp_ns`, a control request arrives,
    /// or `timeout` passes. Returns true if answered.
    pub fn wait_answer(&self, tick_stamp_ns: i64, timeout: Duration) -> bool {
        let (lock, cv) = &*self.inbox;
        let g = lock.lock().unwrap();
        let (g, _) = cv
            .wait_timeout_while(g, timeout, |i| {
                i.answered_ns < tick_stamp_ns && !i.control_pending
            })
            .unwrap();
        g.answered_ns >= tick_stamp_ns
    }
}

/// Parse the stamp a `thrusters/cmd` array carries in `layout.dim[0].label`:
/// `stamp=<sec>.<nanosec, 9 digits>`, the same time base as /clock.
pub fn parse_label_stamp(label: &str) -> Option<i64> {
    let v = label.trim().strip_prefix("stamp=")?;
    let (s, ns) = v.split_once('.').unwrap_or((v, "0"));
    let sec: i64 = s.parse().ok()?;
    if ns.is_empty() || ns.len() > 9 || !ns.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let frac: i64 = format!("{ns:0<9}").parse().ok()?;
    // A stamp beyond i64 nanoseconds (year 2262) is no stamp, not a wrapped one.
    sec.checked_mul(1_000_000_000)?.checked_add(frac)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_stamps() {
        assert_eq!(
            parse_label_stamp("stamp=12.000000500"),
            Some(12_000_000_500)
        );
        assert_eq!(parse_label_stamp("stamp=3.5"), Some(3_500_000_000));
        assert_eq!(parse_label_stamp("stamp=7"), Some(7_000_000_000));
        assert_eq!(parse_label_stamp("thrusters"), None);
        assert_eq!(parse_label_stamp("stamp=1.x"), None);
        // Found by fuzzing (command_cdr): seconds whose nanoseconds overflow i64.
        assert_eq!(parse_label_stamp("stamp=-333333333333333333.50"), None);
        assert_eq!(parse_label_stamp("stamp=9223372037.0"), None);
        assert_eq!(
            parse_label_stamp("stamp=9223372036.854775807"),
            Some(i64::MAX)
        );
    }

    #[test]
    fn invalid_commands_are_counted_not_applied() {
        let s = Shared::new(2, 0);
        s.offer(Err(Rejection::NonFinite), None, |c| {
            c.commands.tau_body[0] = f64::NAN
        });
        s.offer(Ok(()), Some(5), |c| c.commands.tau_body[0] = 3.0);
        let g = s.inbox.0.lock().unwrap();
        assert_eq!(
            (g.dropped, g.received, g.commands.tau_body[0], g.answered_ns),
            (1, 1, 3.0, 5)
        );
        assert_eq!(g.counts.non_finite, 1);
    }

    #[test]
    fn verdicts_by_kind() {
        assert_eq!(array(&[1.0, 2.0], &[2, 3]), Ok(()));
        assert_eq!(array(&[1.0], &[2, 3]), Err(Rejection::WrongLength));
        assert_eq!(array(&[1.0, f64::NAN], &[2]), Err(Rejection::NonFinite));
        assert_eq!(finite(&[f64::NEG_INFINITY]), Err(Rejection::NonFinite));
    }

    #[test]
    fn what_is_beyond_the_limits_is_named_with_the_unit_hint() {
        let limits = CommandLimits {
            tau_max: Vector6::repeat(1.0),
            speed_range: vec![(-101.7, 103.9)],
            fin_max_rad: vec![15f64.to_radians()],
            thruster_names: vec!["port".into()],
            fin_names: vec!["rudder".into()],
        };
        let mut c = Commands {
            tau_body: Vector6::zeros(),
            thruster_speed: vec![1500.0],
            thruster_angle_rad: vec![0.0],
            fin_angle_rad: vec![10.0],
        };
        let [speed, fin] = limits.beyond(&c);
        let (speed, fin) = (speed.unwrap(), fin.unwrap());
        assert!(speed.starts_with("thrusters/port: a ROS shaft-speed command of 1500 rad/s is beyond the thruster's range -101.7 to 103.9 rad/s: saturated"), "{speed}");
        assert!(
            speed.contains("rpm given where rad/s is expected?"),
            "{speed}"
        );
        assert!(
            fin.starts_with("fins/rudder: a ROS deflection command of 10 rad"),
            "{fin}"
        );
        assert!(
            fin.contains("degrees given where radians are expected? (10 deg = 0.1745 rad"),
            "{fin}"
        );
        c.thruster_speed[0] = 103.9;
        c.fin_angle_rad[0] = -0.2;
        assert_eq!(limits.beyond(&c), [None, None]);
    }

    #[test]
    fn commands_beyond_the_limits_are_saturated_and_counted() {
        let s = Shared::new(1, 1);
        s.set_limits(CommandLimits {
            tau_max: Vector6::new(100.0, 100.0, 100.0, 10.0, 10.0, 10.0),
            speed_range: vec![(-50.0, 60.0)],
            fin_max_rad: vec![0.25],
            thruster_names: vec!["main".into()],
            fin_names: vec!["rudder".into()],
        });
        s.offer(Ok(()), None, |c| {
            c.commands.tau_body = Vector6::new(1e308, -250.0, 5.0, 0.0, 0.0, -1e9)
        });
        s.offer(Ok(()), None, |c| c.commands.thruster_speed[0] = -80.0);
        s.offer(Ok(()), None, |c| c.commands.fin_angle_rad[0] = 0.5);
        s.offer(Ok(()), None, |c| c.commands.tau_body[2] = 7.0); // within: not counted
        s.drop_undecodable();
        let g = s.inbox.0.lock().unwrap();
        assert_eq!(
            g.commands.tau_body,
            Vector6::new(100.0, -100.0, 7.0, 0.0, 0.0, -10.0)
        );
        assert_eq!(
            (g.commands.thruster_speed[0], g.commands.fin_angle_rad[0]),
            (-50.0, 0.25)
        );
        assert_eq!(
            g.counts,
            CommandCounts {
                undecodable: 1,
                saturated_tau: 1,
                saturated_thruster_speed: 1,
                saturated_fin_angle: 1,
                ..Default::default()
            }
        );
        assert_eq!((g.received, g.dropped), (4, 1));
    }
}
