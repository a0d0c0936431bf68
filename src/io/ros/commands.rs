//! The newest command per input, shared between the subscription tasks (writers) and
//! the loop (reader). Invalid commands (NaN/Inf, wrong length) are counted and dropped
//! here, before anything reaches the model. Receive times are simulation time, so the
//! watchdog behaves the same in every mode and a lockstep run stays deterministic.

use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use crate::model::simulator::Commands;
use crate::model::Vector6;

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
    pub dropped: u64,
    /// A service or parameter request waits for the loop (wakes a lockstep wait).
    pub control_pending: bool,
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
                    control_pending: false,
                }),
                Condvar::new(),
            )),
            sim_now_ns: Arc::new(AtomicI64::new(0)),
        }
    }

    /// Apply `f` to the inbox if `valid`, else count a drop. `stamp_ns`: the command answers
    /// the tick with that stamp (lockstep).
    pub fn offer(&self, valid: bool, stamp_ns: Option<i64>, f: impl FnOnce(&mut Inbox)) {
        let (lock, cv) = &*self.inbox;
        let mut g = lock.lock().unwrap();
        if !valid {
            g.dropped += 1;
            return;
        }
        f(&mut g);
        g.received += 1;
        g.last_rx_ns = Some(self.sim_now_ns.load(Ordering::Acquire));
        if let Some(s) = stamp_ns {
            g.answered_ns = g.answered_ns.max(s);
        }
        cv.notify_all();
    }

    pub fn drop_one(&self) {
        self.inbox.0.lock().unwrap().dropped += 1;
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
    Some(sec * 1_000_000_000 + frac)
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
    }

    #[test]
    fn invalid_commands_are_counted_not_applied() {
        let s = Shared::new(2, 0);
        s.offer(false, None, |c| c.commands.tau_body[0] = f64::NAN);
        s.offer(true, Some(5), |c| c.commands.tau_body[0] = 3.0);
        let g = s.inbox.0.lock().unwrap();
        assert_eq!(
            (g.dropped, g.received, g.commands.tau_body[0], g.answered_ns),
            (1, 1, 3.0, 5)
        );
    }
}
