//! The publishers, owned by a thread of their own: the loop hands over each tick's
//! state, sensor samples, diagnostics and parameter events in order, the outbox builds the
//! messages (`tick_messages`) and writes them. A DDS write that stalls (locks shared with
//! RustDDS's event loop, a full reliable window) delays messages, never the tick schedule.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

use ros2_client::parameters::raw;
use ros2_client::Publisher;
use serde::Serialize;

use super::messages::*;
use super::sensors::Pending as SensorPending;
use super::vessel::VesselOutlets;
use crate::model::simulator::{State, StepOutput};

/// One craft at a tick: its state, the step's output, and where (north, east, m) the
/// step's environment sample was read.
pub type CraftSnapshot = (State, StepOutput, [f64; 2]);

/// What the loop hands to the publisher thread, in order.
pub enum OutMsg {
    Static(Time),
    /// Every craft's snapshot at the stamp, in the world's order.
    State(Time, Box<Vec<CraftSnapshot>>),
    Diagnostics(DiagnosticArray),
    Parameters(raw::ParameterEvent),
    /// Sensor samples of craft `.0` due for delivery at this tick.
    Sensors(usize, Vec<SensorPending>),
}

/// The node-wide publishers: one /clock, one tf tree, one /diagnostics.
pub struct SharedPubs {
    pub clock: Publisher<Clock>,
    pub tf: Option<Publisher<TFMessage>>,
    pub tf_static: Option<Publisher<TFMessage>>,
    pub diagnostics: Publisher<DiagnosticArray>,
    pub parameter_events: Publisher<raw::ParameterEvent>,
}

pub struct Outbox {
    pub shared: SharedPubs,
    pub vessels: Vec<VesselOutlets>,
    /// Publications lost (full window in real time, full queue to the publisher thread).
    pub failures: Arc<AtomicU64>,
    /// Longest publication of one tick, us (as f64 bits).
    pub max_publish_us: Arc<AtomicU64>,
}

fn publish<M: Serialize>(p: &Publisher<M>, m: M, fails: &mut u64) {
    if p.publish(m).is_err() {
        *fails += 1;
    }
}

impl Outbox {
    /// Publishes until the loop hangs up; hands the writers back, so that the caller decides
    /// when they go (see `node::EXIT_LINGER`).
    pub fn run(self, rx: mpsc::Receiver<OutMsg>) -> Self {
        // `--record`: what is published goes into a bag too.
        let mut bag = crate::io::output::recorder::node_recorder(
            self.vessels.iter().map(|v| v.recording.clone()),
        );
        let record = |r: Result<(), String>, bag: &mut Option<_>| {
            if let Err(e) = r {
                log::error!("--record: {e}; recording stopped");
                *bag = None;
            }
        };
        while let Ok(m) = rx.recv() {
            // The commands received since the last message, before what this one brings.
            if let Some(b) = &mut bag {
                record(b.record_commands(), &mut bag);
            }
            match m {
                OutMsg::Static(stamp) => {
                    self.publish_static(stamp);
                    if let Some(b) = &mut bag {
                        record(b.record_static(stamp), &mut bag);
                    }
                }
                OutMsg::State(stamp, crafts) => {
                    let t = Instant::now();
                    self.publish_state(stamp, &crafts);
                    if let Some(b) = &mut bag {
                        record(b.record_state(stamp, &crafts), &mut bag);
                    }
                    let us = t.elapsed().as_secs_f64() * 1e6;
                    let prev = f64::from_bits(self.max_publish_us.load(Ordering::Relaxed));
                    if us > prev {
                        self.max_publish_us.store(us.to_bits(), Ordering::Relaxed);
                    }
                }
                OutMsg::Diagnostics(d) => {
                    let _ = self.shared.diagnostics.publish(d);
                }
                OutMsg::Parameters(e) => {
                    let _ = self.shared.parameter_events.publish(e);
                }
                OutMsg::Sensors(craft, list) => {
                    let Some(v) = self.vessels.get(craft) else {
                        continue;
                    };
                    let mut fails = 0;
                    for p in &list {
                        if let Some(info) = v.sensors.get(p.index) {
                            fails += super::sensors::publish(
                                info,
                                p,
                                &v.messages.frames,
                                &v.messages.ids.world,
                            );
                        }
                    }
                    self.failures.fetch_add(fails, Ordering::Relaxed);
                    if let Some(b) = &mut bag {
                        record(b.record_sensors(craft, &list), &mut bag);
                    }
                }
            }
        }
        if let Some(b) = bag {
            if let Err(e) = b.finish() {
                log::error!("--record: {e}");
            }
        }
        self
    }

    /// One /tf_static message for the whole tree (transient local, keep-last 1: a late
    /// joiner gets only the last one): the world's companion once, then every craft's.
    fn publish_static(&self, stamp: Time) {
        let Some(p) = &self.shared.tf_static else {
            return;
        };
        let mut transforms = Vec::new();
        for (k, v) in self.vessels.iter().enumerate() {
            if k == 0 {
                transforms.push(v.messages.static_world_transform(stamp));
            }
            transforms.extend(v.messages.static_body_transforms(stamp));
        }
        let _ = p.publish(TFMessage { transforms });
    }

    /// /clock, then each craft's state topics, then one /tf with every craft's frames.
    fn publish_state(&self, stamp: Time, crafts: &[CraftSnapshot]) {
        let mut failures = 0u64;
        let fails = &mut failures;
        publish(&self.shared.clock, Clock { clock: stamp }, fails);
        let mut tf: Option<TFMessage> = None;
        for (v, (s, out, sampled_at)) in self.vessels.iter().zip(crafts) {
            let m = v.messages.state(stamp, s, out, *sampled_at);
            let p = &v.pubs;
            publish(&p.odom, m.odom, fails);
            publish(&p.pose, m.pose, fails);
            publish(&p.twist, m.twist, fails);
            publish(&p.accel, m.accel, fails);
            for (w, msg) in p.wrenches.iter().zip(m.wrenches) {
                publish(w, msg, fails);
            }
            publish(&p.wind, m.wind, fails);
            publish(&p.current, m.current, fails);
            publish(&p.elevation, m.wave_elevation, fails);
            if let Some(t) = m.tf {
                match &mut tf {
                    None => tf = Some(t),
                    Some(all) => all.transforms.extend(t.transforms),
                }
            }
        }
        if let (Some(p), Some(msg)) = (&self.shared.tf, tf) {
            publish(p, msg, fails);
        }
        self.failures.fetch_add(failures, Ordering::Relaxed);
    }
}

/// The loop's end of the outbox's queue. Paced modes never wait for the publisher (a full
/// queue is a lost publication, counted); the other modes wait (lossless bags).
pub struct OutboxSender {
    pub tx: mpsc::SyncSender<OutMsg>,
    pub paced: bool,
    pub failures: Arc<AtomicU64>,
}

impl OutboxSender {
    pub fn send(&self, msg: OutMsg) {
        if self.paced {
            if self.tx.try_send(msg).is_err() {
                self.failures.fetch_add(1, Ordering::Relaxed);
            }
        } else {
            let _ = self.tx.send(msg);
        }
    }
}
