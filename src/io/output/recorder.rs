//! What the node publishes, written to a rosbag2 MCAP file instead of (or besides) DDS:
//! /clock, each craft's state topics, one /tf for all craft, /tf_static, and the sensor
//! messages, built by the node's own code (`ros::tick_messages`, `ros::sensors::messages`)
//! and composed as its publisher thread composes them. `vessel-sim batch --out x.mcap`
//! drives it with the node's tick loop; the node can record its own publications
//! (`vessel-sim run --record`), and then also the commands it receives, as
//! `ros2 bag record -a` beside it would: each command topic it subscribes, every sample
//! that decoded (valid or not: as received), in its own message type, logged at its
//! receive time on the simulation clock.

use std::io::Write;

use super::bag::{BagWriter, Qos};
use crate::config::scenario::Scenario;
use crate::io::ros::args::RosArgs;
use crate::io::ros::frames::Frames;
use crate::io::ros::host::SimHost;
use crate::io::ros::messages::{TFMessage, Time};
use crate::io::ros::plan::{Mode, NodeSettings, Plan};
use crate::io::ros::sensors::{self, DelayLine, Pending};
use crate::io::ros::sim_host::ScenarioHost;
use crate::io::ros::tick_messages::{TickMessages, CLOCK, TF, TF_STATIC};
use crate::io::ros::topics::Names;
use crate::model::sensors::SensorSuite;
use crate::model::simulator::{Commands, State, StepOutput};

/// One sensor's frame, variances, absolute topics (in `sensors::topics` order) and its
/// latency on the node's clock (whole ticks, as `sensors::DelayLine` delivers).
#[derive(Clone, Debug)]
pub struct SensorTopics {
    pub frame_id: String,
    pub variances: [f64; 4],
    pub topics: Vec<String>,
    pub latency_ns: i64,
}

/// One craft as the node publishes it: its names, message builder and sensors.
#[derive(Clone, Debug)]
pub struct CraftTopics {
    pub names: Names,
    pub messages: TickMessages,
    pub sensors: Vec<SensorTopics>,
}

/// A command sample the node received: its topic (absolute), type (`package/msg/Name`),
/// CDR bytes (as `bag::cdr` writes them) and receive time (ns of simulation time since the
/// run's start, the inbox's clock).
#[derive(Clone, Debug)]
pub struct ReceivedCommand {
    pub topic: String,
    pub type_name: String,
    pub data: Vec<u8>,
    pub received_ns: i64,
}

type Tap = (
    std::sync::Mutex<std::sync::mpsc::Sender<ReceivedCommand>>,
    std::sync::Mutex<Option<std::sync::mpsc::Receiver<ReceivedCommand>>>,
);

/// The node's received commands on their way to its recorder (one node per process).
static COMMAND_TAP: std::sync::OnceLock<Tap> = std::sync::OnceLock::new();

/// Where a subscription hands each command it receives, when the node records (`--record`);
/// None otherwise (nothing is copied).
pub fn command_tap() -> Option<std::sync::mpsc::Sender<ReceivedCommand>> {
    NODE_RECORDING.get()?;
    let (tx, _) = COMMAND_TAP.get_or_init(|| {
        let (tx, rx) = std::sync::mpsc::channel();
        (std::sync::Mutex::new(tx), std::sync::Mutex::new(Some(rx)))
    });
    Some(tx.lock().unwrap().clone())
}

/// The node's publications going into a bag.
pub struct Recorder<W: Write> {
    bag: BagWriter<W>,
    crafts: Vec<CraftTopics>,
    /// The commands the node received (`command_tap`), if it records them.
    commands: Option<std::sync::mpsc::Receiver<ReceivedCommand>>,
    /// The stamp of tick 0 (the recorded /tf_static's), ns: receive times are from there.
    epoch_ns: i64,
}

impl<W: Write> Recorder<W> {
    /// `file_name`: the bag file's name, for its metadata.
    pub fn new(out: W, file_name: &str, crafts: Vec<CraftTopics>) -> Result<Self, String> {
        if crafts.is_empty() {
            return Err("nothing to record: no craft".into());
        }
        Ok(Self {
            bag: BagWriter::new(out, file_name)?,
            crafts,
            commands: None,
            epoch_ns: 0,
        })
    }

    /// Records the commands `commands` delivers too (`record_commands`).
    pub fn with_commands(mut self, commands: std::sync::mpsc::Receiver<ReceivedCommand>) -> Self {
        self.commands = Some(commands);
        self
    }

    /// Writes the commands received since the last call, at their receive times.
    pub fn record_commands(&mut self) -> Result<(), String> {
        let Some(rx) = &self.commands else {
            return Ok(());
        };
        while let Ok(c) = rx.try_recv() {
            self.bag.write_raw(
                &c.topic,
                &c.type_name,
                Qos::Default,
                self.epoch_ns + c.received_ns,
                &c.data,
            )?;
        }
        Ok(())
    }

    /// A node-wide topic (/clock, /tf, /tf_static) after the node's remaps.
    fn node_topic(&self, name: &str) -> String {
        self.crafts[0].names.resolve(name)
    }

    /// /tf_static: the world's companion once, then every craft's static frames.
    pub fn record_static(&mut self, stamp: Time) -> Result<(), String> {
        self.epoch_ns = stamp.to_nanos();
        if !self.crafts[0].messages.publish_tf {
            return Ok(());
        }
        let mut transforms = vec![self.crafts[0].messages.static_world_transform(stamp)];
        for c in &self.crafts {
            transforms.extend(c.messages.static_body_transforms(stamp));
        }
        let topic = self.node_topic(TF_STATIC);
        self.bag.write(
            &topic,
            "tf2_msgs/msg/TFMessage",
            Qos::Latched,
            stamp.to_nanos(),
            &TFMessage { transforms },
        )
    }

    /// /clock, each craft's state topics, then one /tf with every craft's frames.
    pub fn record_state(
        &mut self,
        stamp: Time,
        crafts: &[(State, StepOutput, [f64; 2])],
    ) -> Result<(), String> {
        let t = stamp.to_nanos();
        let clock = self.node_topic(CLOCK);
        let mut tf: Option<TFMessage> = None;
        let mut first = true;
        for (c, (s, out, sampled_at)) in self.crafts.iter().zip(crafts) {
            let m = c.messages.state(stamp, s, out, *sampled_at);
            for item in m.iter() {
                if item.topic == CLOCK {
                    if first {
                        self.bag
                            .write(&clock, item.type_name, Qos::Default, t, &item.message)?;
                    }
                } else if item.topic != TF {
                    let topic = c.names.resolve(item.topic);
                    self.bag
                        .write(&topic, item.type_name, Qos::Default, t, &item.message)?;
                }
            }
            first = false;
            if let Some(x) = m.tf {
                match &mut tf {
                    None => tf = Some(x),
                    Some(all) => all.transforms.extend(x.transforms),
                }
            }
        }
        if let Some(msg) = tf {
            let topic = self.node_topic(TF);
            self.bag
                .write(&topic, "tf2_msgs/msg/TFMessage", Qos::Default, t, &msg)?;
        }
        Ok(())
    }

    /// The messages of craft `craft`'s samples delivered at this tick, logged at their
    /// delivery (their stamp, the measurement's time, plus the latency), as a recorder on
    /// the simulation clock receives them.
    pub fn record_sensors(&mut self, craft: usize, list: &[Pending]) -> Result<(), String> {
        let Some(c) = self.crafts.get(craft) else {
            return Ok(());
        };
        for p in list {
            let Some(s) = c.sensors.get(p.index) else {
                continue;
            };
            let msgs = sensors::messages(
                &s.frame_id,
                s.variances,
                p,
                &c.messages.frames,
                &c.messages.ids.world,
            );
            for (i, m) in msgs {
                let Some(topic) = s.topics.get(i) else {
                    continue;
                };
                let delivered = p.stamp.to_nanos() + s.latency_ns;
                self.bag
                    .write(topic, m.type_name(), Qos::Default, delivered, &m)?;
            }
        }
        Ok(())
    }

    /// Writes the commands still queued, the bag's index and footer; returns the output.
    pub fn finish(mut self) -> Result<W, String> {
        self.record_commands()?;
        self.bag.finish()
    }
}

/// The node's view of a scenario's one craft: names, frames and sensor topics as
/// `vessel-sim run` would have them without ROS arguments.
pub fn craft_of(host: &ScenarioHost, scenario: &Scenario) -> Result<(CraftTopics, u64), String> {
    let settings = NodeSettings {
        ros: scenario.ros.clone(),
        args: RosArgs::default(),
        mode: Mode::AsFastAsPossible,
        rate_hz: scenario.simulation.rate_hz,
        duration_s: None,
        realtime_priority: None,
    };
    let plan = Plan::new(&settings)?;
    Ok((
        craft_topics(host, &plan.names, &plan, &settings),
        plan.publish_every,
    ))
}

/// The craft's topics under `names` (its namespace and remaps) and the plan's frames.
pub fn craft_topics(
    host: &dyn SimHost,
    names: &Names,
    plan: &Plan,
    settings: &NodeSettings,
) -> CraftTopics {
    let mounts = host
        .sensors()
        .map(|(suite, _, _)| {
            suite
                .sensors()
                .iter()
                .map(|s| {
                    let id = sensors::frame_id(&plan.frames.prefix, s.name(), settings.ros.frames);
                    (id, s.spec.mounting)
                })
                .collect()
        })
        .unwrap_or_default();
    let messages = TickMessages::new(
        Frames::new(settings.ros.frames),
        plan.frames.clone(),
        host.thrusters(),
        host.fins(),
        settings.ros.publish_tf,
        mounts,
    );
    craft(names, &messages, host.sensors(), host.step_s())
}

/// A craft to record from the node's message builder `messages` (its sensors' frames in
/// `sensor_mounts`), its names, and its sensors (the suite, base topics and physics steps
/// per tick, as `SimHost::sensors` gives them) on ticks of `tick_s`.
pub fn craft(
    names: &Names,
    messages: &TickMessages,
    suite: Option<(&SensorSuite, &[String], u32)>,
    tick_s: f64,
) -> CraftTopics {
    let tick_ns = (tick_s * 1e9).round() as i64;
    let mut sensor_topics = Vec::new();
    if let Some((suite, bases, substeps)) = suite {
        for ((s, base), (frame_id, _)) in suite
            .sensors()
            .iter()
            .zip(bases)
            .zip(&messages.sensor_mounts)
        {
            sensor_topics.push(SensorTopics {
                frame_id: frame_id.clone(),
                variances: s.variances(),
                topics: sensors::topics(&s.spec.parameters, base)
                    .iter()
                    .map(|t| names.resolve(t))
                    .collect(),
                latency_ns: (s.spec.latency_steps / u64::from(substeps.max(1))) as i64 * tick_ns,
            });
        }
    }
    CraftTopics {
        names: names.clone(),
        messages: messages.clone(),
        sensors: sensor_topics,
    }
}

/// `vessel-sim run --record FILE.mcap`: where the node records what it publishes.
static NODE_RECORDING: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();

/// Makes the node record its publications to `path` (the command line's `--record`);
/// checks now that the file can be created.
pub fn record_node_to(path: &std::path::Path) -> Result<(), String> {
    std::fs::File::create(path)
        .map_err(|e| format!("--record: cannot create {}: {e}", path.display()))?;
    NODE_RECORDING
        .set(path.to_path_buf())
        .map_err(|_| "--record given twice".to_string())
}

/// The node's recorder of `crafts`, if `--record` asked for one.
pub fn node_recorder(
    crafts: impl Iterator<Item = CraftTopics>,
) -> Option<Recorder<std::io::BufWriter<std::fs::File>>> {
    let path = NODE_RECORDING.get()?;
    let opened = std::fs::File::create(path)
        .map_err(|e| e.to_string())
        .and_then(|f| {
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            Recorder::new(
                std::io::BufWriter::with_capacity(1 << 20, f),
                &name,
                crafts.collect(),
            )
        })
        .map(|r| {
            let rx = COMMAND_TAP
                .get()
                .and_then(|(_, rx)| rx.lock().unwrap().take());
            match rx {
                Some(rx) => r.with_commands(rx),
                None => r,
            }
        });
    match opened {
        Ok(r) => Some(r),
        Err(e) => {
            log::error!("--record {}: {e}; not recording", path.display());
            None
        }
    }
}

/// `vessel-sim batch --out x.mcap`: the scenario's craft under its own commands and
/// timeline (no controller), tick by tick as the node runs it, its publications at the
/// publish rate written to `out`, stamped from t = 0.
pub fn run(
    scenario: &Scenario,
    duration_s: f64,
    file_name: &str,
    out: &mut dyn Write,
) -> Result<u64, String> {
    let mut host = ScenarioHost::new(scenario.clone()).map_err(|e| e.to_string())?;
    let (craft, publish_every) = craft_of(&host, scenario)?;
    let mut rec = Recorder::new(out, file_name, vec![craft])?;
    let step_s = host.step_s();
    let step_ns = (step_s * 1e9).round() as i64;
    let ticks = (duration_s / step_s).round() as u64;
    let substeps = host.sensors().map(|s| s.2).unwrap_or(1);
    let mut delay = DelayLine::new(host.sensors().map(|s| s.0), substeps);
    let snapshot = |h: &ScenarioHost| {
        vec![(
            h.state().clone(),
            h.output().clone(),
            h.sample_position_ned_m(),
        )]
    };
    rec.record_static(Time::from_nanos(0))?;
    rec.record_state(Time::from_nanos(0), &snapshot(&host))?;
    // No controller: no ROS command, the scenario's commands and timeline alone.
    let n = host.thrusters().len();
    let f = host.fins().len();
    let none = Commands {
        tau_body: crate::model::Vector6::zeros(),
        thruster_speed: vec![0.0; n],
        thruster_angle_rad: vec![0.0; n],
        fin_angle_rad: vec![0.0; f],
    };
    let (unset, unset_fins) = (vec![false; n], vec![false; f]);
    for tick in 1..=ticks {
        host.step(&none, &unset, &unset, &unset_fins)
            .map_err(|e| format!("at tick {tick}: {e}"))?;
        let stamp = Time::from_nanos(tick as i64 * step_ns);
        let due = delay.advance(host.sensors().map(|s| s.0), tick, stamp);
        rec.record_sensors(0, &due)?;
        if tick.is_multiple_of(publish_every) {
            rec.record_state(stamp, &snapshot(&host))?;
        }
    }
    rec.finish()?;
    Ok(ticks)
}
