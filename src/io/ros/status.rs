//! What /diagnostics says, once a second (wall clock) and at once after a fault: the
//! loop's status (mode, real-time factor, overruns, tick jitter, publish failures,
//! faults) and each craft's (commands received, dropped and saturated by kind, command
//! age, watchdog, lockstep timeouts, sensor drops; in a fleet also its nearest hull).
//! A single craft's values are folded into the loop's status, as one status. While a
//! lockstep tick has waited long, the loop's status warns with what it waits for.

use super::commands::Inbox;
use super::diagnostics::{array, Jitter, Report};
use super::host::WorldHost;
use super::messages::{DiagnosticArray, Time};
use super::vessel::VesselInlets;

/// Loop counters, reported on /diagnostics and in the exit summary.
#[derive(Default)]
pub struct Stats {
    pub ticks: u64,
    pub overruns: u64,
    pub jitter: Jitter,
    /// Longest physics step of one tick, us.
    pub max_step_us: f64,
    /// Ticks whose step failed (non-finite state), the newest cause, whether one failed
    /// since the last /diagnostics report, and whether that report is still to be sent.
    pub faults: u64,
    pub last_fault: Option<String>,
    pub fault_in_window: bool,
    pub fault_unreported: bool,
}

/// The loop's state at a report, besides its counters.
pub struct LoopView<'a> {
    pub node: &'a str,
    pub mode: &'a str,
    pub stamp: Time,
    pub tick: u64,
    pub step_s: f64,
    /// Over the report's window.
    pub real_time_factor: f64,
    pub fault: Option<&'a str>,
    pub publish_failures: u64,
    pub max_publish_us: f64,
    pub realtime_priority: &'a str,
    /// A fleet's values of the whole: hull overlaps, the smallest clearance.
    pub fleet: Vec<(&'static str, String)>,
    /// What a lockstep tick that has waited long waits for (tick_loop, lockstep_wait).
    pub lockstep_waiting: Option<&'a str>,
}

/// What one craft adds: the values of its sensors' drops and its encounters, if any.
pub struct CraftView<'a> {
    pub inlets: &'a VesselInlets,
    /// `name=count` per sensor, None without sensors.
    pub sensor_drops: Option<String>,
    /// The craft's nearest hull (values) and whether it overlaps another now.
    pub encounter: Vec<(&'static str, String)>,
    pub overlapping: bool,
}

/// The report: one status for a single craft, the loop's and one per craft in a fleet.
/// Clears the jitter window and the fault flags.
pub fn report(stats: &mut Stats, view: &LoopView<'_>, crafts: &[CraftView<'_>]) -> DiagnosticArray {
    let (p50, p99, max) = Jitter::stats(&stats.jitter.window);
    stats.jitter.window.clear();
    // A fault since the last report is reported at ERROR even if stepping went on.
    let fault = view.fault.or(if stats.fault_in_window {
        stats.last_fault.as_deref()
    } else {
        None
    });
    let head = vec![
        ("mode", view.mode.to_string()),
        (
            "sim_time_s",
            format!("{:.6}", view.tick as f64 * view.step_s),
        ),
        ("real_time_factor", format!("{:.3}", view.real_time_factor)),
        ("ticks", stats.ticks.to_string()),
        ("overruns", stats.overruns.to_string()),
        ("tick_jitter_p50_us", format!("{p50:.1}")),
        ("tick_jitter_p99_us", format!("{p99:.1}")),
        ("tick_jitter_max_us", format!("{max:.1}")),
    ];
    let tail = vec![
        ("publish_failures", view.publish_failures.to_string()),
        ("max_publish_us", format!("{:.1}", view.max_publish_us)),
        ("realtime_priority", view.realtime_priority.to_string()),
        ("faults", stats.faults.to_string()),
        (
            "last_fault",
            stats.last_fault.clone().unwrap_or_else(|| "none".into()),
        ),
    ];
    stats.fault_in_window = false;
    stats.fault_unreported = false;
    let single = crafts.len() == 1 && crafts[0].inlets.name.is_empty();
    if single {
        let c = &crafts[0];
        let mut values = head;
        values.extend(command_values(c.inlets, view));
        values.extend(tail);
        if let Some(d) = &c.sensor_drops {
            values.push(("sensor_samples_dropped", d.clone()));
        }
        if let Some(w) = view.lockstep_waiting {
            values.push(("lockstep_waiting", w.to_string()));
        }
        let report = Report {
            node: view.node,
            stamp: view.stamp,
            fault,
            values,
            warn: view
                .lockstep_waiting
                .map(str::to_string)
                .or_else(|| watchdog_warning(c.inlets)),
        };
        return report.to_msg();
    }
    let mut values = head;
    values.push(("vessels", crafts.len().to_string()));
    values.extend(tail);
    values.extend(view.fleet.iter().cloned());
    let tripped = crafts.iter().filter(|c| c.inlets.watchdog.tripped).count();
    let overlapping = crafts.iter().filter(|c| c.overlapping).count();
    if let Some(w) = view.lockstep_waiting {
        values.push(("lockstep_waiting", w.to_string()));
    }
    let warn = match (tripped, overlapping) {
        _ if view.lockstep_waiting.is_some() => view.lockstep_waiting.map(str::to_string),
        (0, 0) => None,
        (t, 0) => Some(format!(
            "{t} vessel(s) without commands: thrust and tau zeroed"
        )),
        (_, o) => Some(format!("{o} vessel(s) overlapping another hull")),
    };
    let mut status = vec![Report {
        node: view.node,
        stamp: view.stamp,
        fault,
        values,
        warn,
    }
    .status("simulation loop")];
    for c in crafts {
        let mut values = command_values(c.inlets, view);
        values.push(("faults", c.inlets.faults.to_string()));
        if let Some(d) = &c.sensor_drops {
            values.push(("sensor_samples_dropped", d.clone()));
        }
        values.extend(c.encounter.iter().cloned());
        let warn = if c.overlapping {
            Some("hull overlaps another (no contact forces are modelled)".to_string())
        } else {
            watchdog_warning(c.inlets)
        };
        status.push(
            Report {
                node: view.node,
                stamp: view.stamp,
                fault: None,
                values,
                warn,
            }
            .status(&format!("vessel {}", c.inlets.name)),
        );
    }
    array(view.stamp, status)
}

fn watchdog_warning(v: &VesselInlets) -> Option<String> {
    v.watchdog.tripped.then(|| {
        format!(
            "no command for {} s: thrust and tau zeroed",
            v.watchdog.timeout_s()
        )
    })
}

/// A craft's command health: what came, what was dropped or saturated, the watchdog.
fn command_values(v: &VesselInlets, view: &LoopView<'_>) -> Vec<(&'static str, String)> {
    let g = v.inbox.inbox.0.lock().unwrap();
    let Inbox {
        last_rx_ns,
        received,
        dropped,
        counts,
        ..
    } = &*g;
    let age = last_rx_ns.map(|t| (view.tick as f64 * view.step_s) - t as f64 * 1e-9);
    vec![
        ("commands_received", received.to_string()),
        ("commands_dropped", dropped.to_string()),
        ("commands_dropped_non_finite", counts.non_finite.to_string()),
        (
            "commands_dropped_wrong_length",
            counts.wrong_length.to_string(),
        ),
        (
            "commands_dropped_undecodable",
            counts.undecodable.to_string(),
        ),
        ("commands_saturated_tau", counts.saturated_tau.to_string()),
        (
            "commands_saturated_thruster_speed",
            counts.saturated_thruster_speed.to_string(),
        ),
        (
            "commands_saturated_fin_angle",
            counts.saturated_fin_angle.to_string(),
        ),
        (
            "command_age_s",
            age.map(|a| format!("{a:.3}"))
                .unwrap_or_else(|| "none".into()),
        ),
        (
            "watchdog",
            if v.watchdog.tripped {
                "tripped".into()
            } else {
                "ok".to_string()
            },
        ),
        ("watchdog_trips", v.watchdog.trips.to_string()),
        ("lockstep_timeouts", v.lockstep_timeouts.to_string()),
    ]
}

/// Craft `k`'s most critical pair of hulls (smallest clearance at the closest point of
/// approach, both keeping their velocity over ground), for /diagnostics.
pub fn encounter_values(
    host: &dyn WorldHost,
    vessels: &[VesselInlets],
    k: usize,
) -> Vec<(&'static str, String)> {
    let Some(e) = host.nearest(k).and_then(|e| host.encounters().get(e)) else {
        return Vec::new();
    };
    let other = if e.a == k { e.b } else { e.a };
    vec![
        ("nearest_vessel", vessels[other].name.clone()),
        ("distance_m", format!("{:.3}", e.distance_m)),
        ("clearance_m", format!("{:.3}", e.clearance_m)),
        ("cpa_time_s", format!("{:.3}", e.t_cpa_s)),
        ("cpa_distance_m", format!("{:.3}", e.d_cpa_m)),
        ("cpa_clearance_m", format!("{:.3}", e.cpa_clearance_m)),
        ("overlapping", e.overlapping.to_string()),
        ("overlaps", host.overlap_count(k).to_string()),
    ]
}

/// Hull overlaps begun since the start (every pair) and the smallest clearance now.
pub fn fleet_values(host: &dyn WorldHost) -> Vec<(&'static str, String)> {
    let e = host.encounters();
    if e.is_empty() {
        return Vec::new();
    }
    let min = e
        .iter()
        .map(|e| e.clearance_m)
        .fold(f64::INFINITY, f64::min);
    vec![
        (
            "hull_overlaps",
            e.iter().map(|e| e.overlaps).sum::<u64>().to_string(),
        ),
        ("min_clearance_m", format!("{min:.3}")),
    ]
}
