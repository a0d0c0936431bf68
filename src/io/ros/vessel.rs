//! One craft's endpoints, made once per craft: its state publishers and sensors (handed to
//! the outbox), its command subscriptions feeding its inbox, its watchdog and counters
//! (kept by the loop), its robot_description and markers. Topics resolve in the craft's
//! namespace: the node's for a single craft, `/<name>` (or the scenario's) in a fleet.

use std::thread::JoinHandle;

use log::{info, warn};
use ros2_client::{Node, Publisher, QosProfile};

use super::commands::{Inbox, Shared};
use super::frames::Frames;
use super::host::{HeldCommands, WorldHost};
use super::markers::{MarkerFeed, MarkerPubs, Scene};
use super::messages::*;
use super::plan::FrameIds;
use super::robot_description::StringMsg;
use super::sensors::{DelayLine, Endpoint, SensorInfo};
use super::tick_messages::{self as tm, TickMessages};
use super::topics::{publisher, tf_static, Names};
use crate::config::ros::{FrameConvention, RosConfig};
use crate::model::sensors::suite::SensorParameters;

/// Who a craft is on ROS.
#[derive(Clone, Debug)]
pub struct VesselPlan {
    /// The scenario's name of the craft (empty for the single-craft form).
    pub name: String,
    /// Resolves its topics: its namespace, the node's name and the remaps.
    pub names: Names,
    pub frames: FrameIds,
    /// Whether the loop waits for its answer in lockstep.
    pub lockstep: bool,
}

/// A craft's state publishers, in `tick_messages` order.
pub struct VesselPubs {
    pub odom: Publisher<Odometry>,
    pub pose: Publisher<PoseStamped>,
    pub twist: Publisher<TwistStamped>,
    pub accel: Publisher<AccelStamped>,
    /// In `tick_messages::WRENCH_TOPICS` order.
    pub wrenches: Vec<Publisher<WrenchStamped>>,
    pub wind: Publisher<Vector3Stamped>,
    pub current: Publisher<Vector3Stamped>,
    pub elevation: Publisher<PointStamped>,
}

/// What the outbox needs of a craft: its publishers and how its messages are built.
pub struct VesselOutlets {
    pub pubs: VesselPubs,
    pub sensors: Vec<SensorInfo>,
    pub messages: TickMessages,
    /// Its topics for `--record` (the same messages into a bag).
    pub recording: crate::io::output::recorder::CraftTopics,
}

/// Zeroes a craft's thrust and tau (fins neutral) when its commands go stale.
pub struct Watchdog {
    timeout_s: f64,
    timeout_ns: i64,
    pub tripped: bool,
    pub trips: u64,
}

impl Watchdog {
    pub fn new(timeout_s: f64) -> Self {
        Self {
            timeout_s,
            timeout_ns: (timeout_s * 1e9) as i64,
            tripped: false,
            trips: 0,
        }
    }

    pub fn timeout_s(&self) -> f64 {
        self.timeout_s
    }

    /// Into `held`, what the craft holds over the tick starting at `now_ns` (simulation
    /// time since the start): the inbox's newest commands, or, once none came for the
    /// timeout, every thruster stopped (the scenario's held speeds too), tau zero and the
    /// fins neutral. `name` names the craft in the log (empty: the only one).
    pub fn hold(&mut self, inbox: &Inbox, now_ns: i64, name: &str, held: &mut HeldCommands) {
        let who = || {
            if name.is_empty() {
                String::new()
            } else {
                format!("{name}: ")
            }
        };
        let stale = match inbox.last_rx_ns {
            Some(t) => now_ns - t > self.timeout_ns,
            None => false,
        };
        held.commands.clone_from(&inbox.commands);
        held.angle_set.clone_from(&inbox.angle_set);
        if stale {
            if !self.tripped {
                warn!(
                    "{}no command for {} s (simulation time): thrust and tau set to zero",
                    who(),
                    self.timeout_s
                );
                self.trips += 1;
                self.tripped = true;
            }
            let c = &mut held.commands;
            c.tau_body.fill(0.0);
            c.thruster_speed.iter_mut().for_each(|s| *s = 0.0);
            c.fin_angle_rad.iter_mut().for_each(|a| *a = 0.0);
            held.speed_set.clear();
            held.speed_set.resize(c.thruster_speed.len(), true);
            held.fin_set.clear();
            held.fin_set.resize(c.fin_angle_rad.len(), true);
        } else {
            if self.tripped && inbox.last_rx_ns.is_some() {
                info!("{}commands resumed", who());
            }
            self.tripped = false;
            held.speed_set.clone_from(&inbox.speed_set);
            held.fin_set.clone_from(&inbox.fin_set);
        }
    }
}

/// What the loop keeps of a craft: its inbox, watchdog, counters, sensor delays, markers.
pub struct VesselInlets {
    pub name: String,
    pub inbox: Shared,
    pub watchdog: Watchdog,
    pub lockstep: bool,
    pub lockstep_timeouts: u64,
    /// Its command and state topics, for what a lockstep wait says.
    pub topics: super::lockstep_wait::CraftTopics,
    /// Ticks whose step failed for this craft.
    pub faults: u64,
    /// Sensor samples waiting out their latency.
    pub sensor_delay: DelayLine,
    /// Snapshots for the marker thread, on marker ticks.
    pub markers: Option<MarkerFeed>,
}

impl VesselInlets {
    /// `"alpha: "` in a fleet, nothing for the only craft: a log line's prefix.
    pub fn who(&self) -> String {
        if self.name.is_empty() {
            String::new()
        } else {
            format!("{}: ", self.name)
        }
    }

    /// Forget every ROS command and when the last came (a reset).
    pub fn clear_commands(&mut self) {
        let mut g = self.inbox.inbox.0.lock().unwrap();
        g.clear_commands();
        g.last_rx_ns = None;
        drop(g);
        if let Some(m) = &mut self.markers {
            m.reset();
        }
    }
}

/// Everything made for one craft; `run` keeps what neither the loop nor the outbox owns.
pub struct VesselEndpoints {
    pub outlets: VesselOutlets,
    pub inlets: VesselInlets,
    pub robot_description: Option<Publisher<StringMsg>>,
    pub marker_thread: Option<JoinHandle<MarkerPubs>>,
}

/// How the endpoints are made: the node's QoS and rates.
pub struct EndpointSettings<'a> {
    pub ros: &'a RosConfig,
    pub qos: &'a QosProfile,
    pub sub_qos: &'a QosProfile,
    pub publish_every: u64,
    /// The state topics' rate, Hz (`publish_every` ticks).
    pub publish_rate_hz: f64,
}

/// The endpoints of craft `i` of `host`.
pub fn create(
    node: &mut Node,
    runtime: &tokio::runtime::Runtime,
    host: &dyn WorldHost,
    i: usize,
    plan: &VesselPlan,
    s: &EndpointSettings<'_>,
    published: &mut Vec<String>,
) -> Result<VesselEndpoints, String> {
    let (names, qos) = (&plan.names, s.qos);
    let frames = Frames::new(s.ros.frames);
    let thrusters = host.thrusters(i);
    let fins = host.fins(i);
    let pubs = VesselPubs {
        odom: publisher(node, names, tm::ODOM, qos, published)?,
        pose: publisher(node, names, tm::POSE, qos, published)?,
        twist: publisher(node, names, tm::TWIST, qos, published)?,
        accel: publisher(node, names, tm::ACCEL, qos, published)?,
        wrenches: {
            let mut v = Vec::new();
            for w in tm::WRENCH_TOPICS {
                v.push(publisher(node, names, w, qos, published)?);
            }
            v
        },
        wind: publisher(node, names, tm::WIND, qos, published)?,
        current: publisher(node, names, tm::CURRENT, qos, published)?,
        elevation: publisher(node, names, tm::WAVE_ELEVATION, qos, published)?,
    };
    let sensors = sensor_endpoints(node, names, qos, published, host, i, plan, s.ros.frames)?;

    // robot_description once (transient local: late joiners get it) and the markers.
    let robot_description = match host.vessel_config(i) {
        Some(vessel) => {
            let p: Publisher<StringMsg> =
                publisher(node, names, "robot_description", &tf_static(), published)?;
            let sensor_frames = super::sensors::static_transforms(
                &sensors,
                &frames,
                &plan.frames.body,
                Time::default(),
            );
            let data = super::robot_description::urdf(
                vessel,
                &frames,
                &plan.frames,
                &thrusters,
                &fins,
                &sensor_frames,
            );
            let _ = p.publish(StringMsg { data });
            Some(p)
        }
        None => None,
    };
    let markers = super::markers::start(
        node,
        names,
        qos,
        published,
        Scene::new(
            host.vessel_config(i),
            frames,
            plan.frames.clone(),
            thrusters.clone(),
        ),
        s.ros.markers_rate_hz,
        s.publish_rate_hz,
        s.publish_every,
    )?;
    let (marker_feed, marker_thread) = match markers {
        Some((feed, thread)) => (Some(feed), Some(thread)),
        None => (None, None),
    };

    let shared = Shared::new(thrusters.len(), fins.len());
    shared.set_limits(host.command_limits(i));
    super::subscriptions::subscribe_commands(
        node, runtime, names, s.sub_qos, &shared, &frames, host, i,
    )?;

    let topics = super::lockstep_wait::CraftTopics::new(
        names,
        &thrusters
            .iter()
            .map(|t| (t.name.clone(), t.azimuth))
            .collect::<Vec<_>>(),
        &fins.iter().map(|f| f.name.clone()).collect::<Vec<_>>(),
    );
    let messages = TickMessages::new(
        frames,
        plan.frames.clone(),
        thrusters,
        fins,
        s.ros.publish_tf,
        sensors
            .iter()
            .map(|x| (x.frame_id.clone(), x.mounting))
            .collect(),
    );
    let sensor_delay = {
        let hs = host.sensors(i);
        DelayLine::new(hs.map(|x| x.0), hs.map(|x| x.2).unwrap_or(1))
    };
    let recording =
        crate::io::output::recorder::craft(names, &messages, host.sensors(i), host.step_s());
    Ok(VesselEndpoints {
        outlets: VesselOutlets {
            pubs,
            sensors,
            messages,
            recording,
        },
        inlets: VesselInlets {
            name: plan.name.clone(),
            inbox: shared,
            watchdog: Watchdog::new(s.ros.command_timeout_s),
            lockstep: plan.lockstep,
            lockstep_timeouts: 0,
            topics,
            faults: 0,
            sensor_delay,
            markers: marker_feed,
        },
        robot_description,
        marker_thread,
    })
}

/// The publishers of craft `i`'s sensors (super::sensors), in the suite's order.
#[allow(clippy::too_many_arguments)]
fn sensor_endpoints(
    node: &mut Node,
    names: &Names,
    qos: &QosProfile,
    published: &mut Vec<String>,
    host: &dyn WorldHost,
    i: usize,
    plan: &VesselPlan,
    convention: FrameConvention,
) -> Result<Vec<SensorInfo>, String> {
    let Some((suite, bases, _)) = host.sensors(i) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(suite.sensors().len());
    for (s, base) in suite.sensors().iter().zip(bases) {
        let t = super::sensors::topics(&s.spec.parameters, base);
        let p = |i: usize| t.get(i).cloned().unwrap_or_default();
        let endpoint = match &s.spec.parameters {
            SensorParameters::Imu(_) => {
                Endpoint::Imu(publisher(node, names, &p(0), qos, published)?)
            }
            SensorParameters::Gnss(g) => Endpoint::Gnss {
                fix: publisher(node, names, &p(0), qos, published)?,
                vel: publisher(node, names, &p(1), qos, published)?,
                heading: match g.dual_antenna {
                    Some(_) => Some(publisher(node, names, &p(2), qos, published)?),
                    None => None,
                },
            },
            SensorParameters::Magnetometer(_) => {
                Endpoint::Magnetometer(publisher(node, names, &p(0), qos, published)?)
            }
            SensorParameters::Pressure(_) => {
                Endpoint::Pressure(publisher(node, names, &p(0), qos, published)?)
            }
            SensorParameters::Dvl(_) => {
                Endpoint::Dvl(publisher(node, names, &p(0), qos, published)?)
            }
            SensorParameters::WindSensor(_) => {
                Endpoint::Wind(publisher(node, names, &p(0), qos, published)?)
            }
        };
        out.push(SensorInfo {
            frame_id: super::sensors::frame_id(&plan.frames.prefix, s.name(), convention),
            mounting: s.spec.mounting,
            variances: s.variances(),
            endpoint,
        });
    }
    Ok(out)
}
