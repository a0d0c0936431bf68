//! The ROS 2 node: DDS participant, endpoints, service and parameter servers on a tokio
//! runtime, and the fixed-rate simulation loop on its own OS thread (precise sleeps; a
//! tokio timer has 1 ms granularity, more than the jitter budget).
//!
//! ros2-client's `Spinner` is not run: it always subscribes to /clock typed
//! builtin_interfaces/Time, which would give /clock two types beside our
//! rosgraph_msgs/Clock (ros2-client-notes pitfall 6) and break `ros2 bag record` and
//! use_sim_time peers. What it would serve, the parameter services, is served here in
//! the configured service mapping (so Cyclone users get parameters too).

use std::net::Ipv4Addr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

use futures::{pin_mut, StreamExt};
use log::{error, info, warn};
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::parameters::raw;
use ros2_client::{
    rcl_interfaces as rcl, Context, Name, Node, NodeName, NodeOptions, ParameterValue, Publisher,
    QosProfile, ServiceMapping, ServiceTypeName,
};
use serde::Serialize;

use super::args::RosArgs;
use super::commands::{self, parse_label_stamp, Shared};
use super::diagnostics::{Jitter, Report};
use super::frames::Frames;
use super::host::SimHost;
use super::messages::*;
use super::robot_description::StringMsg;
use super::sensors::{DelayLine, Endpoint, Pending as SensorPending, SensorInfo};
use super::tick_messages::{self as tm, TickMessages};
use super::topics::{ros_default, tf_static, Names};
use crate::config::ros::{DiscoveryRange, FrameConvention, RosConfig, ServiceMappingChoice};
use crate::model::sensors::suite::SensorParameters;
use crate::model::simulator::{State, StepOutput};

/// How the loop paces ticks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Ticks at wall-clock rate times the factor (1 = real time).
    Paced {
        factor: f64,
    },
    AsFastAsPossible,
    /// Starts paused; `~/step` advances, `~/pause false` resumes in real time.
    Paused,
    /// Publish tick k, wait (up to `timeout`) for a command stamped >= tick k, integrate.
    Lockstep {
        timeout: Duration,
    },
}

impl Mode {
    fn name(&self) -> &'static str {
        match self {
            Mode::Paced { factor } if *factor == 1.0 => "realtime",
            Mode::Paced { .. } => "faster_than_realtime",
            Mode::AsFastAsPossible => "as_fast_as_possible",
            Mode::Paused => "paused",
            Mode::Lockstep { .. } => "lockstep",
        }
    }
}

/// Everything the node needs besides the simulation itself.
#[derive(Clone, Debug)]
pub struct NodeSettings {
    pub ros: RosConfig,
    pub args: RosArgs,
    pub mode: Mode,
    pub rate_hz: f64,
    pub duration_s: Option<f64>,
    /// SCHED_FIFO priority of the tick thread, if asked for.
    pub realtime_priority: Option<u8>,
}

/// The resolved network and naming decisions, printed by `check`.
#[derive(Clone, Debug)]
pub struct Plan {
    pub domain_id: u16,
    pub localhost_only: bool,
    pub names: Names,
    pub frames: FrameIds,
    pub mapping: ServiceMapping,
    pub publish_every: u64,
}

#[derive(Clone, Debug)]
pub struct FrameIds {
    pub world: String,
    pub body: String,
    /// The other convention's frames, published on /tf_static.
    pub world_companion: String,
    pub body_companion: String,
    pub prefix: String,
}

fn env(name: &str) -> Option<String> {
    std::env::var(name).ok().filter(|v| !v.trim().is_empty())
}

impl Plan {
    pub fn new(s: &NodeSettings) -> Result<Self, String> {
        let domain_id = match env("ROS_DOMAIN_ID") {
            Some(v) => v
                .trim()
                .parse::<u16>()
                .ok()
                .filter(|d| *d <= 232)
                .ok_or_else(|| format!("ROS_DOMAIN_ID='{v}': expected 0..=232"))?,
            None => s.ros.domain_id.unwrap_or(0),
        };
        // ROS_AUTOMATIC_DISCOVERY_RANGE (Iron+) wins over ROS_LOCALHOST_ONLY (Humble).
        let localhost_only = match env("ROS_AUTOMATIC_DISCOVERY_RANGE").map(|v| v.to_uppercase()) {
            Some(v) if v == "LOCALHOST" || v == "OFF" => true,
            Some(v) if v == "SUBNET" || v == "SYSTEM_DEFAULT" => false,
            Some(v) => {
                return Err(format!(
                    "ROS_AUTOMATIC_DISCOVERY_RANGE='{v}': expected SUBNET, LOCALHOST, OFF or SYSTEM_DEFAULT"
                ))
            }
            None => match env("ROS_LOCALHOST_ONLY").as_deref() {
                Some("1") => true,
                Some("0") => false,
                Some(v) => return Err(format!("ROS_LOCALHOST_ONLY='{v}': expected 0 or 1")),
                None => s.ros.discovery_range == DiscoveryRange::Localhost,
            },
        };
        let ns = s
            .args
            .namespace
            .clone()
            .unwrap_or_else(|| s.ros.namespace.clone());
        let node = s
            .args
            .node_name
            .clone()
            .unwrap_or_else(|| s.ros.node_name.clone());
        let names = Names::new(&ns, &node, &s.args.remaps);
        let prefix = s.ros.frame_prefix.clone().unwrap_or_else(|| {
            let t = names.namespace.trim_start_matches('/');
            if t.is_empty() {
                String::new()
            } else {
                format!("{t}/")
            }
        });
        let (w, b) = (&s.ros.world_frame, format!("{prefix}{}", s.ros.body_frame));
        let frames = match s.ros.frames {
            FrameConvention::EnuFlu => FrameIds {
                world: w.clone(),
                body: b.clone(),
                world_companion: format!("{w}_ned"),
                body_companion: format!("{b}_frd"),
                prefix,
            },
            FrameConvention::NedFrd => FrameIds {
                world: format!("{w}_ned"),
                body: format!("{b}_frd"),
                world_companion: w.clone(),
                body_companion: b.clone(),
                prefix,
            },
        };
        let mapping = match s.ros.service_mapping {
            ServiceMappingChoice::Fastdds => ServiceMapping::Enhanced,
            ServiceMappingChoice::Cyclonedds => ServiceMapping::Cyclone,
            ServiceMappingChoice::Auto => match env("RMW_IMPLEMENTATION") {
                Some(r) if r.contains("cyclonedds") => ServiceMapping::Cyclone,
                _ => ServiceMapping::Enhanced,
            },
        };
        let ratio = s.rate_hz / s.ros.publish_rate_hz;
        let publish_every = ratio.round() as u64;
        if publish_every < 1 || (ratio - ratio.round()).abs() > 1e-9 {
            return Err(format!(
                "ros.publish_rate_hz = {} must divide simulation.rate_hz = {} (a whole number of ticks per publication)",
                s.ros.publish_rate_hz, s.rate_hz
            ));
        }
        Ok(Self {
            domain_id,
            localhost_only,
            names,
            frames,
            mapping,
            publish_every,
        })
    }

    pub fn describe(&self) -> String {
        format!(
            "node {} on DDS domain {} ({}), frames {} -> {}, services framed for {}, state published every {} tick(s)",
            self.names.fully_qualified(),
            self.domain_id,
            if self.localhost_only { "discovery on localhost only" } else { "discovery on the subnet" },
            self.frames.world,
            self.frames.body,
            match self.mapping {
                ServiceMapping::Cyclone => "Cyclone DDS (rmw_cyclonedds_cpp)",
                _ => "Fast DDS (rmw_fastrtps_cpp)",
            },
            self.publish_every
        )
    }
}

/// Requests from the service/parameter tasks to the loop.
enum Control {
    Reset(tokio::sync::oneshot::Sender<Result<(), String>>),
    Pause(bool, tokio::sync::oneshot::Sender<String>),
    Step(tokio::sync::oneshot::Sender<Result<String, String>>),
    SetParams(
        Vec<(String, ParameterValue)>,
        tokio::sync::oneshot::Sender<Vec<Result<(), String>>>,
    ),
    /// All or nothing (`~/set_parameters_atomically`).
    SetParamsAtomically(
        Vec<(String, ParameterValue)>,
        tokio::sync::oneshot::Sender<Result<(), String>>,
    ),
}

type ParamTable = Arc<Mutex<Vec<(String, ParameterValue)>>>;

/// How long the writers outlive the loop at exit when remote readers are matched: one slow
/// heartbeat period of RustDDS (1 s), then time for the reader's ACKNACK and the repair.
const EXIT_LINGER: Duration = Duration::from_millis(1500);

/// The stamp an array command carries in `layout.dim[0].label` (`stamp=<sec>.<nanosec>`).
fn array_stamp(m: &Float64MultiArray) -> Option<i64> {
    m.layout
        .dim
        .first()
        .and_then(|d| parse_label_stamp(&d.label))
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

fn topic_name(s: &str) -> Result<Name, String> {
    Name::parse(s).map_err(|e| format!("bad topic name {s}: {e:?}"))
}

struct Pubs {
    clock: Publisher<Clock>,
    odom: Publisher<Odometry>,
    pose: Publisher<PoseStamped>,
    twist: Publisher<TwistStamped>,
    accel: Publisher<AccelStamped>,
    /// In `tick_messages::WRENCH_TOPICS` order.
    wrenches: Vec<Publisher<WrenchStamped>>,
    wind: Publisher<Vector3Stamped>,
    current: Publisher<Vector3Stamped>,
    elevation: Publisher<PointStamped>,
    tf: Option<Publisher<TFMessage>>,
    diagnostics: Publisher<DiagnosticArray>,
}

/// A publisher on `name` (resolved in the node's namespace and remaps); its full name goes
/// into `published`, for the exit linger's check for remote readers.
fn publisher<M: RosMsg + Serialize>(
    node: &mut Node,
    names: &Names,
    name: &str,
    qos: &QosProfile,
    published: &mut Vec<String>,
) -> Result<Publisher<M>, String> {
    let full = names.resolve(name);
    let t = node
        .create_topic(&topic_name(&full)?, M::type_name(), qos)
        .map_err(|e| format!("topic {name}: {e:?}"))?;
    let p = node
        .create_publisher(&t, None)
        .map_err(|e| format!("publisher {name}: {e:?}"))?;
    published.push(full);
    Ok(p)
}

/// The publishers of the host's sensors (super::sensors), in the suite's order.
fn sensor_endpoints(
    node: &mut Node,
    names: &Names,
    qos: &QosProfile,
    published: &mut Vec<String>,
    host: &dyn SimHost,
    plan: &Plan,
    convention: FrameConvention,
) -> Result<Vec<SensorInfo>, String> {
    let Some((suite, bases, _)) = host.sensors() else {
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

fn publish<M: Serialize>(p: &Publisher<M>, m: M, fails: &mut u64) {
    if p.publish(m).is_err() {
        *fails += 1;
    }
}

/// Run the node until SIGINT/SIGTERM, the scenario's duration, or a fault.
pub fn run(host: Box<dyn SimHost>, settings: NodeSettings) -> Result<(), String> {
    let plan = Plan::new(&settings)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| format!("tokio runtime: {e}"))?;
    let _guard = runtime.enter();

    let mut builder = DomainParticipantBuilder::new(plan.domain_id);
    if plan.localhost_only {
        builder = builder.with_only_networks([Ipv4Addr::LOCALHOST]);
    }
    let dp = builder
        .build()
        .map_err(|e| format!("DDS participant on domain {}: {e:?}", plan.domain_id))?;
    let ctx = Context::from_domain_participant(dp).map_err(|e| format!("ROS context: {e:?}"))?;
    let node_name = NodeName::new(&plan.names.namespace, &plan.names.node_name)
        .map_err(|e| format!("node name: {e:?}"))?;
    let mut node = ctx
        .new_node(
            node_name,
            NodeOptions::new()
                .enable_rosout(true)
                .start_parameter_services(false),
        )
        .map_err(|e| format!("node: {e:?}"))?;
    super::rosout::attach(node.logging_handle());
    info!("{}", plan.describe());

    let lossless = !matches!(settings.mode, Mode::Paced { .. });
    let qos = ros_default(if lossless {
        Some(Duration::from_millis(200))
    } else {
        None
    });
    let sub_qos = ros_default(None);
    let names = plan.names.clone();
    let thrusters = host.thrusters();
    let frames = Frames::new(settings.ros.frames);

    let mut published = Vec::new();
    let pubs = Pubs {
        clock: publisher(&mut node, &names, tm::CLOCK, &qos, &mut published)?,
        odom: publisher(&mut node, &names, tm::ODOM, &qos, &mut published)?,
        pose: publisher(&mut node, &names, tm::POSE, &qos, &mut published)?,
        twist: publisher(&mut node, &names, tm::TWIST, &qos, &mut published)?,
        accel: publisher(&mut node, &names, tm::ACCEL, &qos, &mut published)?,
        wrenches: {
            let mut v = Vec::new();
            for w in tm::WRENCH_TOPICS {
                v.push(publisher(&mut node, &names, w, &qos, &mut published)?);
            }
            v
        },
        wind: publisher(&mut node, &names, tm::WIND, &qos, &mut published)?,
        current: publisher(&mut node, &names, tm::CURRENT, &qos, &mut published)?,
        elevation: publisher(&mut node, &names, tm::WAVE_ELEVATION, &qos, &mut published)?,
        tf: if settings.ros.publish_tf {
            Some(publisher(&mut node, &names, tm::TF, &qos, &mut published)?)
        } else {
            None
        },
        diagnostics: publisher(&mut node, &names, "/diagnostics", &qos, &mut published)?,
    };
    let tf_static_pub: Option<Publisher<TFMessage>> = if settings.ros.publish_tf {
        Some(publisher(
            &mut node,
            &names,
            tm::TF_STATIC,
            &tf_static(),
            &mut published,
        )?)
    } else {
        None
    };

    let sensor_infos = sensor_endpoints(
        &mut node,
        &names,
        &qos,
        &mut published,
        &*host,
        &plan,
        settings.ros.frames,
    )?;

    // robot_description once (transient local: late joiners get it) and the markers.
    let robot_description = match host.vessel_config() {
        Some(vessel) => {
            let p: Publisher<StringMsg> = publisher(
                &mut node,
                &names,
                "robot_description",
                &tf_static(),
                &mut published,
            )?;
            let sensor_frames = super::sensors::static_transforms(
                &sensor_infos,
                &frames,
                &plan.frames.body,
                Time::default(),
            );
            let data = super::robot_description::urdf(
                vessel,
                &frames,
                &plan.frames,
                &thrusters,
                &host.fins(),
                &sensor_frames,
            );
            let _ = p.publish(StringMsg { data });
            Some(p)
        }
        None => None,
    };
    let markers = super::markers::start(
        &mut node,
        &names,
        &qos,
        &mut published,
        super::markers::Scene::new(
            host.vessel_config(),
            frames,
            plan.frames.clone(),
            thrusters.clone(),
        ),
        settings.ros.markers_rate_hz,
        settings.ros.publish_rate_hz,
        plan.publish_every,
    )?;
    let (marker_feed, marker_thread) = match markers {
        Some((feed, thread)) => (Some(feed), Some(thread)),
        None => (None, None),
    };

    // --- commands -------------------------------------------------------------------
    let fins = host.fins();
    let shared = Shared::new(thrusters.len(), fins.len());
    shared.set_limits(host.command_limits());
    let n = thrusters.len();
    let azimuth_idx: Vec<usize> = thrusters
        .iter()
        .enumerate()
        .filter(|(_, t)| t.azimuth)
        .map(|(i, _)| i)
        .collect();
    macro_rules! subscribe {
        ($ty:ty, $name:expr, |$m:ident| $body:expr) => {{
            let t = node
                .create_topic(
                    &topic_name(&names.resolve(AsRef::<str>::as_ref(&$name)))?,
                    <$ty>::type_name(),
                    &sub_qos,
                )
                .map_err(|e| format!("topic {}: {e:?}", $name))?;
            let sub = node
                .create_subscription::<$ty>(&t, None)
                .map_err(|e| format!("subscription {}: {e:?}", $name))?;
            let shared = shared.clone();
            runtime.spawn(async move {
                let stream = sub.async_stream();
                pin_mut!(stream);
                while let Some(r) = stream.next().await {
                    match r {
                        Ok(($m, _info)) => {
                            let (valid, stamp, apply): (
                                super::commands::Verdict,
                                Option<i64>,
                                Box<dyn FnOnce(&mut super::commands::Inbox) + Send>,
                            ) = $body;
                            shared.offer(valid, stamp, apply);
                        }
                        // Undecodable samples are dropped commands too.
                        Err(_) => shared.drop_undecodable(),
                    }
                }
            });
        }};
    }
    subscribe!(Wrench, "cmd_wrench", |m| {
        let tau = frames.tau_in(&m.force, &m.torque);
        (
            commands::finite(tau.as_slice()),
            None,
            Box::new(move |c| c.commands.tau_body = tau),
        )
    });
    subscribe!(WrenchStamped, "cmd_wrench_stamped", |m| {
        let tau = frames.tau_in(&m.wrench.force, &m.wrench.torque);
        (
            commands::finite(tau.as_slice()),
            Some(m.header.stamp.to_nanos()),
            Box::new(move |c| c.commands.tau_body = tau),
        )
    });
    let az_for_array = azimuth_idx.clone();
    subscribe!(Float64MultiArray, "thrusters/cmd", |m| {
        // n speeds, optionally followed by one angle per azimuth thruster (file order).
        let valid = commands::array(&m.data, &[n, n + az_for_array.len()]);
        let stamp = array_stamp(&m);
        let data = m.data;
        let az = az_for_array.clone();
        (
            valid,
            stamp,
            Box::new(move |c| {
                c.commands.thruster_speed.copy_from_slice(&data[..n]);
                c.speed_set.iter_mut().for_each(|s| *s = true);
                for (j, &i) in az.iter().enumerate() {
                    if let Some(a) = data.get(n + j) {
                        c.commands.thruster_angle_rad[i] = frames.azimuth_in(*a);
                        c.angle_set[i] = true;
                    }
                }
            }),
        )
    });
    for (i, t) in thrusters.iter().enumerate() {
        subscribe!(Float64, format!("thrusters/{}/cmd", t.name), |m| {
            let v = m.data;
            (
                commands::finite(&[v]),
                None,
                Box::new(move |c| {
                    c.commands.thruster_speed[i] = v;
                    c.speed_set[i] = true;
                }),
            )
        });
        if t.azimuth {
            subscribe!(Float64, format!("thrusters/{}/angle", t.name), |m| {
                let v = frames.azimuth_in(m.data);
                (
                    commands::finite(&[v]),
                    None,
                    Box::new(move |c| {
                        c.commands.thruster_angle_rad[i] = v;
                        c.angle_set[i] = true;
                    }),
                )
            });
        }
    }

    // Fins: deflections in rad, positive as the vessel file's lift_direction says (the same
    // in ENU/FLU and NED/FRD: a deflection is the fin's own coordinate, not a frame's).
    let n_fins = fins.len();
    subscribe!(Float64MultiArray, "fins/cmd", |m| {
        let valid = commands::array(&m.data, &[n_fins]);
        let stamp = array_stamp(&m);
        let data = m.data;
        (
            valid,
            stamp,
            Box::new(move |c| {
                c.commands.fin_angle_rad.copy_from_slice(&data);
                c.fin_set.iter_mut().for_each(|s| *s = true);
            }),
        )
    });
    for (i, f) in fins.iter().enumerate() {
        subscribe!(Float64, format!("fins/{}/cmd", f.name), |m| {
            let v = m.data;
            (
                commands::finite(&[v]),
                None,
                Box::new(move |c| {
                    c.commands.fin_angle_rad[i] = v;
                    c.fin_set[i] = true;
                }),
            )
        });
    }

    // --- services and parameters ------------------------------------------------------
    let (ctl_tx, ctl_rx) = mpsc::channel::<Control>();
    let params: ParamTable = Arc::new(Mutex::new(Vec::new()));
    let srv_qos = ros_default(Some(Duration::from_millis(100)));
    macro_rules! server {
        ($req:ty, $resp:ty, $name:expr, $ty:expr) => {
            node.create_server::<$req, $resp>(
                plan.mapping,
                &topic_name(&names.resolve($name))?,
                &$ty,
                srv_qos.clone(),
                srv_qos.clone(),
            )
            .map_err(|e| format!("service {}: {e:?}", $name))?
        };
    }
    let ask = |tx: &mpsc::Sender<Control>| (tx.clone(), shared.clone());
    serve_by_loop(
        &runtime,
        server!(TriggerRequest, TriggerResponse, "~/reset", trigger_type()),
        ask(&ctl_tx),
        |_, reply| (Control::Reset(reply), Err("simulation stopped".into())),
        |r| TriggerResponse {
            success: r.is_ok(),
            message: r
                .err()
                .unwrap_or_else(|| "reset to the initial state".into()),
        },
    );
    serve_by_loop(
        &runtime,
        server!(SetBoolRequest, SetBoolResponse, "~/pause", set_bool_type()),
        ask(&ctl_tx),
        |req, reply| (Control::Pause(req.data, reply), "simulation stopped".into()),
        |message| SetBoolResponse {
            success: true,
            message,
        },
    );
    serve_by_loop(
        &runtime,
        server!(TriggerRequest, TriggerResponse, "~/step", trigger_type()),
        ask(&ctl_tx),
        |_, reply| (Control::Step(reply), Err("simulation stopped".into())),
        |r| {
            let (success, message) = match r {
                Ok(m) => (true, m),
                Err(m) => (false, m),
            };
            TriggerResponse { success, message }
        },
    );
    // Parameter changes are announced by the loop, which sees every one (a set, a reset, a
    // timeline event), through the outbox.
    let parameter_events = spawn_parameter_services(
        &mut node,
        &runtime,
        &names,
        plan.mapping,
        &srv_qos,
        params.clone(),
        ctl_tx.clone(),
        shared.clone(),
        &ctx,
    )?;

    // --- stop on SIGINT / SIGTERM --------------------------------------------------------
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let sh = shared.clone();
        runtime.spawn(async move {
            let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()).ok();
            tokio::select! {
                _ = tokio::signal::ctrl_c() => {},
                _ = async { match term.as_mut() { Some(t) => { t.recv().await; }, None => std::future::pending::<()>().await } } => {},
            }
            stop.store(true, Ordering::Release);
            sh.notify_control();
        });
    }

    // --- the loop ------------------------------------------------------------------------
    let fqn = names.fully_qualified();
    let failures = Arc::new(AtomicU64::new(0));
    let max_publish_us = Arc::new(AtomicU64::new(0));
    let (out_tx, out_rx) = mpsc::sync_channel::<OutMsg>(256);
    let messages = TickMessages::new(
        frames,
        plan.frames.clone(),
        thrusters,
        fins,
        settings.ros.publish_tf,
        sensor_infos
            .iter()
            .map(|i| (i.frame_id.clone(), i.mounting))
            .collect(),
    );
    let outbox = Outbox {
        pubs,
        parameter_events,
        tf_static: tf_static_pub,
        messages,
        sensors: sensor_infos,
        failures: failures.clone(),
        max_publish_us: max_publish_us.clone(),
    };
    let publisher_thread = std::thread::Builder::new()
        .name("sim-publish".into())
        .spawn(move || outbox.run(out_rx))
        .map_err(|e| format!("publisher thread: {e}"))?;
    let sensor_delay = {
        let hs = host.sensors();
        DelayLine::new(hs.map(|x| x.0), hs.map(|x| x.2).unwrap_or(1))
    };
    let mut lp = Loop {
        host,
        settings: settings.clone(),
        plan: plan.clone(),
        out: out_tx,
        failures,
        max_publish_us,
        shared,
        ctl_rx,
        params,
        stop,
        fqn,
        use_sim_time: false,
        param_generation: 0,
        now_ns: 0,
        realtime: String::new(),
        sensor_delay,
        markers: marker_feed,
    };
    let result = std::thread::Builder::new()
        .name("sim-loop".into())
        .spawn(move || lp.run())
        .map_err(|e| format!("loop thread: {e}"))?
        .join()
        .map_err(|_| "the simulation loop panicked".to_string())?;
    // The loop dropped its sender: the publisher drains what is queued and ends.
    let outbox = publisher_thread.join();
    let marker_pubs = marker_thread.map(|t| t.join());
    // The last tick's samples are written, but RustDDS sends them later from its event loop,
    // and drops what a removed writer has not sent (a recorder missed the last tick in 2 of 4
    // runs on a loaded machine). A datagram lost on the way is repaired only after the
    // writer's next heartbeat (every 1 s once its readers look caught up). So the writers
    // outlive the loop by that much whenever anyone listens.
    if published.iter().any(|t| node.subscription_count(t) > 0) {
        std::thread::sleep(EXIT_LINGER);
    }
    drop(outbox);
    drop(marker_pubs);
    drop(robot_description);
    drop(node);
    runtime.shutdown_timeout(Duration::from_millis(200));
    result
}

#[allow(clippy::too_many_arguments)]
fn spawn_parameter_services(
    node: &mut Node,
    runtime: &tokio::runtime::Runtime,
    names: &Names,
    mapping: ServiceMapping,
    qos: &QosProfile,
    table: ParamTable,
    ctl: mpsc::Sender<Control>,
    shared: Shared,
    ctx: &Context,
) -> Result<Publisher<raw::ParameterEvent>, String> {
    let ty = |n: &str| ServiceTypeName::new("rcl_interfaces", n);
    macro_rules! srv {
        ($req:ty, $resp:ty, $name:literal, $tn:literal) => {
            node.create_server::<$req, $resp>(
                mapping,
                &topic_name(&names.resolve(concat!("~/", $name)))?,
                &ty($tn),
                qos.clone(),
                qos.clone(),
            )
            .map_err(|e| format!("service ~/{}: {e:?}", $name))?
        };
    }
    let events: Publisher<raw::ParameterEvent> = node
        .create_publisher(&ctx.get_parameter_events_topic(), None)
        .map_err(|e| format!("/parameter_events: {e:?}"))?;

    // The four read-only services answer from the parameter table.
    serve_from_table(
        runtime,
        srv!(
            rcl::GetParametersRequest,
            rcl::GetParametersResponse,
            "get_parameters",
            "GetParameters"
        ),
        table.clone(),
        |req, g| rcl::GetParametersResponse {
            values: req
                .names
                .iter()
                .map(|n| {
                    g.iter()
                        .find(|(k, _)| k == n)
                        .map(|(_, v)| v.clone())
                        .unwrap_or(ParameterValue::NotSet)
                })
                .map(raw::ParameterValue::from)
                .collect(),
        },
    );
    serve_from_table(
        runtime,
        srv!(
            rcl::GetParameterTypesRequest,
            rcl::GetParameterTypesResponse,
            "get_parameter_types",
            "GetParameterTypes"
        ),
        table.clone(),
        |req, g| rcl::GetParameterTypesResponse {
            values: req
                .names
                .iter()
                .map(|n| {
                    g.iter()
                        .find(|(k, _)| k == n)
                        .map(|(_, v)| ParameterValue::to_parameter_type_raw(v))
                        .unwrap_or(0)
                })
                .collect(),
        },
    );
    serve_from_table(
        runtime,
        srv!(
            rcl::ListParametersRequest,
            rcl::ListParametersResponse,
            "list_parameters",
            "ListParameters"
        ),
        table.clone(),
        |req, g| {
            let names: Vec<String> = g
                .iter()
                .map(|(k, _)| k.clone())
                .filter(|k| {
                    req.prefixes.is_empty()
                        || req
                            .prefixes
                            .iter()
                            .any(|p| k == p || k.starts_with(&format!("{p}.")))
                })
                .collect();
            let mut prefixes: Vec<String> = names
                .iter()
                .filter_map(|k| k.rsplit_once('.').map(|(p, _)| p.to_string()))
                .collect();
            prefixes.dedup();
            rcl::ListParametersResponse {
                result: rcl::ListParametersResult { names, prefixes },
            }
        },
    );
    serve_from_table(
        runtime,
        srv!(
            rcl::DescribeParametersRequest,
            rcl::DescribeParametersResponse,
            "describe_parameters",
            "DescribeParameters"
        ),
        table,
        |req, g| {
            rcl::DescribeParametersResponse {
            values: req
                .names
                .iter()
                .map(|n| match g.iter().find(|(k, _)| k == n) {
                    Some((k, v)) => {
                        let mut d = ros2_client::parameters::ParameterDescriptor::from_value(k, v);
                        d.description = if k == "use_sim_time" {
                            "ROS convention; this node is the clock and always stamps from simulation time".into()
                        } else {
                            "scenario environment field; validated like the scenario file".into()
                        };
                        d.dynamic_typing = v.to_parameter_type() == ros2_client::parameters::ParameterType::Double;
                        raw::ParameterDescriptor::from(d)
                    }
                    None => raw::ParameterDescriptor::from(
                        ros2_client::parameters::ParameterDescriptor::unknown(n),
                    ),
                })
                .collect(),
        }
        },
    );
    let list_of = |req: rcl::SetParametersRequest| -> Vec<(String, ParameterValue)> {
        req.parameter
            .into_iter()
            .map(|p| (p.name, ParameterValue::from(p.value)))
            .collect()
    };
    serve_by_loop(
        runtime,
        srv!(
            rcl::SetParametersRequest,
            rcl::SetParametersResponse,
            "set_parameters",
            "SetParameters"
        ),
        (ctl.clone(), shared.clone()),
        move |req, reply| {
            let list = list_of(req);
            let stopped = vec![Err("simulation stopped".into()); list.len()];
            (Control::SetParams(list, reply), stopped)
        },
        |results: Vec<Result<(), String>>| rcl::SetParametersResponse {
            results: results.into_iter().map(set_result).collect(),
        },
    );
    serve_by_loop(
        runtime,
        srv!(
            rcl::SetParametersRequest,
            rcl::SetParametersAtomicallyResponse,
            "set_parameters_atomically",
            "SetParametersAtomically"
        ),
        (ctl, shared),
        move |req, reply| {
            let list = list_of(req);
            (
                Control::SetParamsAtomically(list, reply),
                Err("simulation stopped".into()),
            )
        },
        |r| rcl::SetParametersAtomicallyResponse {
            result: set_result(r),
        },
    );
    Ok(events)
}

/// A set's outcome as rcl_interfaces reports it.
fn set_result(r: Result<(), String>) -> raw::SetParametersResult {
    raw::SetParametersResult {
        successful: r.is_ok(),
        reason: r.err().unwrap_or_default(),
    }
}

/// Serve `server` until the runtime stops through the loop: each request becomes a
/// `Control` (built by `ask` around the reply channel, with the reply to give if the loop is
/// gone), the loop is woken, and its reply becomes the response (`answer`).
fn serve_by_loop<Req, Resp, R>(
    runtime: &tokio::runtime::Runtime,
    server: ros2_client::Server<Req, Resp>,
    (ctl, shared): (mpsc::Sender<Control>, Shared),
    ask: impl Fn(Req, tokio::sync::oneshot::Sender<R>) -> (Control, R) + Send + 'static,
    answer: impl Fn(R) -> Resp + Send + 'static,
) where
    Req: ros2_client::message::Message + Clone + Send + Sync + 'static,
    Resp: ros2_client::message::Message + Send + Sync + 'static,
    R: Send + 'static,
{
    runtime.spawn(async move {
        loop {
            let Ok((id, req)) = server.async_receive_request().await else {
                continue;
            };
            let (reply, wait) = tokio::sync::oneshot::channel();
            let (control, stopped) = ask(req, reply);
            let _ = ctl.send(control);
            shared.notify_control();
            let reply = wait.await.unwrap_or(stopped);
            let response = answer(reply);
            let _ = server.async_send_response(id, response).await;
        }
    });
}

/// Serve `server` until the runtime stops, answering each request from the parameter
/// table (locked only while `answer` runs, never across an await).
fn serve_from_table<Req, Resp>(
    runtime: &tokio::runtime::Runtime,
    server: ros2_client::Server<Req, Resp>,
    table: ParamTable,
    answer: impl Fn(&Req, &[(String, ParameterValue)]) -> Resp + Send + 'static,
) where
    Req: ros2_client::message::Message + Clone + Send + Sync + 'static,
    Resp: ros2_client::message::Message + Send + Sync + 'static,
{
    runtime.spawn(async move {
        loop {
            let Ok((id, req)) = server.async_receive_request().await else {
                continue;
            };
            let response = answer(&req, &table.lock().unwrap());
            let _ = server.async_send_response(id, response).await;
        }
    });
}

/// What the loop hands to the publisher thread, in order.
enum OutMsg {
    Static(Time),
    /// The state at the stamp, the step's output, and where (north, east, m) the step's
    /// environment sample was read.
    State(Time, Box<(State, StepOutput, [f64; 2])>),
    Diagnostics(DiagnosticArray),
    Parameters(raw::ParameterEvent),
    /// Sensor samples due for delivery at this tick.
    Sensors(Vec<SensorPending>),
}

/// The publishers, owned by their own thread: a DDS write that stalls (locks shared with
/// RustDDS's event loop, a full reliable window) delays messages, never the tick schedule.
struct Outbox {
    pubs: Pubs,
    parameter_events: Publisher<raw::ParameterEvent>,
    tf_static: Option<Publisher<TFMessage>>,
    messages: TickMessages,
    sensors: Vec<SensorInfo>,
    failures: Arc<AtomicU64>,
    /// Longest publication of one tick, us (as f64 bits).
    max_publish_us: Arc<AtomicU64>,
}

impl Outbox {
    /// Publishes until the loop hangs up; hands the writers back, so that the caller decides
    /// when they go (see EXIT_LINGER).
    fn run(self, rx: mpsc::Receiver<OutMsg>) -> Self {
        while let Ok(m) = rx.recv() {
            match m {
                OutMsg::Static(stamp) => self.publish_static(stamp),
                OutMsg::State(stamp, b) => {
                    let t = Instant::now();
                    self.publish_state(stamp, &b.0, &b.1, b.2);
                    let us = t.elapsed().as_secs_f64() * 1e6;
                    let prev = f64::from_bits(self.max_publish_us.load(Ordering::Relaxed));
                    if us > prev {
                        self.max_publish_us.store(us.to_bits(), Ordering::Relaxed);
                    }
                }
                OutMsg::Diagnostics(d) => {
                    let _ = self.pubs.diagnostics.publish(d);
                }
                OutMsg::Parameters(e) => {
                    let _ = self.parameter_events.publish(e);
                }
                OutMsg::Sensors(list) => {
                    let mut fails = 0;
                    for p in &list {
                        if let Some(info) = self.sensors.get(p.index) {
                            fails += super::sensors::publish(
                                info,
                                p,
                                &self.messages.frames,
                                &self.messages.ids.world,
                            );
                        }
                    }
                    self.failures.fetch_add(fails, Ordering::Relaxed);
                }
            }
        }
        self
    }

    fn publish_static(&self, stamp: Time) {
        if let (Some(p), Some(m)) = (&self.tf_static, self.messages.static_tf(stamp)) {
            let _ = p.publish(m);
        }
    }

    fn publish_state(&self, stamp: Time, s: &State, out: &StepOutput, sampled_at: [f64; 2]) {
        let m = self.messages.state(stamp, s, out, sampled_at);
        let p = &self.pubs;
        let mut failures = 0u64;
        let fails = &mut failures;
        publish(&p.clock, m.clock, fails);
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
        if let (Some(tf), Some(msg)) = (&p.tf, m.tf) {
            publish(tf, msg, fails);
        }
        self.failures.fetch_add(failures, Ordering::Relaxed);
    }
}

struct Loop {
    host: Box<dyn SimHost>,
    settings: NodeSettings,
    plan: Plan,
    out: mpsc::SyncSender<OutMsg>,
    /// Publications lost (full window in real time, full queue to the publisher thread).
    failures: Arc<AtomicU64>,
    max_publish_us: Arc<AtomicU64>,
    shared: Shared,
    ctl_rx: mpsc::Receiver<Control>,
    params: ParamTable,
    stop: Arc<AtomicBool>,
    fqn: String,
    use_sim_time: bool,
    /// The host's `parameters_generation` when the table was last re-read.
    param_generation: u64,
    /// Stamp of the latest tick, ns.
    now_ns: i64,
    /// What became of `realtime_priority` (for /diagnostics).
    realtime: String,
    /// Sensor samples waiting out their latency.
    sensor_delay: DelayLine,
    /// Snapshots for the marker thread, on marker ticks.
    markers: Option<super::markers::MarkerFeed>,
}

/// The loop's fixed time base: step length and the stamp of tick 0.
#[derive(Clone, Copy)]
struct Timebase {
    step_s: f64,
    epoch_ns: i64,
    step_ns: i64,
}

/// What /diagnostics reports of the loop besides its counters.
struct LoopStatus<'a> {
    tick: u64,
    paused: bool,
    watchdog: bool,
    fault: Option<&'a str>,
}

impl<'a> LoopStatus<'a> {
    fn new(tick: u64, paused: bool, watchdog: bool, fault: &'a Option<String>) -> Self {
        Self {
            tick,
            paused,
            watchdog,
            fault: fault.as_deref(),
        }
    }
}

/// Loop counters, reported on /diagnostics and in the exit summary.
#[derive(Default)]
struct Stats {
    ticks: u64,
    overruns: u64,
    lockstep_timeouts: u64,
    watchdog_trips: u64,
    jitter: Jitter,
    /// Longest physics step of one tick, us.
    max_step_us: f64,
    /// Ticks whose step failed (non-finite state), the newest cause, whether one failed
    /// since the last /diagnostics report, and whether that report is still to be sent.
    faults: u64,
    last_fault: Option<String>,
    fault_in_window: bool,
    fault_unreported: bool,
}

impl Loop {
    fn stamp(&self, epoch_ns: i64, tick: u64, step_ns: i64) -> Time {
        Time::from_nanos(epoch_ns + tick as i64 * step_ns)
    }

    /// `use_sim_time` and environment fields together: all of them, or none (then the
    /// reason).
    fn set_parameters_atomically(
        &mut self,
        list: &[(String, ParameterValue)],
    ) -> Result<(), String> {
        let mut use_sim_time = None;
        let mut environment = Vec::with_capacity(list.len());
        for (name, value) in list {
            match (name.as_str(), value) {
                ("use_sim_time", ParameterValue::Boolean(b)) => use_sim_time = Some(*b),
                ("use_sim_time", _) => return Err("use_sim_time must be a bool".into()),
                _ => environment.push((name.clone(), value.clone())),
            }
        }
        if !environment.is_empty() {
            self.host.set_parameters(&environment)?;
        }
        if let Some(b) = use_sim_time {
            self.use_sim_time = b;
        }
        Ok(())
    }

    /// Re-read the parameters into the table the services answer from and, if `announce`,
    /// publish on /parameter_events what differs (new, changed, deleted), stamped with the
    /// simulation clock. Every change passes here: a set, a reset, a timeline event.
    fn sync_params(&mut self, announce: bool) {
        self.param_generation = self.host.parameters_generation();
        let mut now = vec![(
            "use_sim_time".to_string(),
            ParameterValue::Boolean(self.use_sim_time),
        )];
        now.extend(self.host.parameters());
        let before = std::mem::replace(&mut *self.params.lock().unwrap(), now.clone());
        if !announce {
            return;
        }
        let find = |table: &[(String, ParameterValue)], name: &str| {
            table
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v.clone())
        };
        let msg = |(n, v): &(String, ParameterValue)| raw::Parameter {
            name: n.clone(),
            value: v.clone().into(),
        };
        let new_parameters: Vec<_> = now
            .iter()
            .filter(|(n, _)| find(&before, n).is_none())
            .map(msg)
            .collect();
        let changed_parameters: Vec<_> = now
            .iter()
            .filter(|(n, v)| find(&before, n).is_some_and(|b| b != *v))
            .map(msg)
            .collect();
        let deleted_parameters: Vec<_> = before
            .iter()
            .filter(|(n, _)| find(&now, n).is_none())
            .map(msg)
            .collect();
        if new_parameters.is_empty()
            && changed_parameters.is_empty()
            && deleted_parameters.is_empty()
        {
            return;
        }
        let _ = self.out.send(OutMsg::Parameters(raw::ParameterEvent {
            stamp: ros2_client::builtin_interfaces::Time::from_nanos(self.now_ns),
            node: self.fqn.clone(),
            new_parameters,
            changed_parameters,
            deleted_parameters,
        }));
    }

    fn run(&mut self) -> Result<(), String> {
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
        let epoch_ns = if let Mode::Paced { factor } = configured {
            if factor == 1.0 {
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map(|d| d.as_nanos() as i64)
                    .unwrap_or(0)
            } else {
                0
            }
        } else {
            0
        };
        let timebase = Timebase {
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
                self.use_sim_time = matches!(value, ParameterValue::Boolean(true));
            }
        }
        self.now_ns = epoch_ns;
        self.sync_params(false);

        let mut paused = configured == Mode::Paused;
        let mut stats = Stats::default();
        let mut tick: u64 = 0;
        let mut anchor = (Instant::now(), 0u64); // wall instant of tick `anchor.1`
        let factor = match configured {
            Mode::Paced { factor } => factor,
            _ => 1.0,
        };
        let timeout_ns = (self.settings.ros.command_timeout_s * 1e9) as i64;
        let mut watchdog_tripped = false;
        let mut fault: Option<String> = None;
        let started = Instant::now();
        let mut last_diag = (Instant::now(), 0u64);
        let duration_ticks = self
            .settings
            .duration_s
            .map(|d| (d / step_s).round() as u64);
        let mut step_once = false;
        let mut lockstep_started = false;

        self.publish_static(self.stamp(epoch_ns, 0, step_ns));
        self.publish_state(self.stamp(epoch_ns, 0, step_ns), &mut stats);
        let mut last_published_stamp = self.stamp(epoch_ns, 0, step_ns).to_nanos();

        loop {
            if self.stop.load(Ordering::Acquire) || duration_ticks.is_some_and(|d| tick >= d) {
                break;
            }
            // Service and parameter requests, between ticks.
            while let Ok(c) = self.ctl_rx.try_recv() {
                self.handle(
                    c,
                    &mut paused,
                    &mut step_once,
                    &mut anchor,
                    tick,
                    &mut fault,
                );
            }
            self.shared.inbox.0.lock().unwrap().control_pending = false;

            if last_diag.0.elapsed() >= Duration::from_secs(1) {
                self.publish_diagnostics(
                    &mut stats,
                    &mut last_diag,
                    timebase,
                    LoopStatus::new(tick, paused, watchdog_tripped, &fault),
                );
            }
            if paused && !step_once {
                // Wait for a request (or the stop signal) without spinning.
                match self.ctl_rx.recv_timeout(Duration::from_millis(50)) {
                    Ok(c) => self.handle(
                        c,
                        &mut paused,
                        &mut step_once,
                        &mut anchor,
                        tick,
                        &mut fault,
                    ),
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    Err(mpsc::RecvTimeoutError::Disconnected) => break,
                }
                continue;
            }

            if !step_once {
                match configured {
                    Mode::Paced { .. } | Mode::Paused => {
                        // Tick k+1 is due at anchor + (k+1-k0) h / factor: no drift, ever.
                        let due = anchor.0
                            + Duration::from_nanos(
                                (((tick + 1 - anchor.1) as f64) * step_ns as f64 / factor) as u64,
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
                    Mode::Lockstep { timeout } => {
                        if !self.shared.wait_answer(last_published_stamp, timeout) {
                            // A request woke us (serve it first), or the controller did not answer.
                            if self.shared.inbox.0.lock().unwrap().control_pending
                                || self.stop.load(Ordering::Acquire)
                            {
                                continue;
                            }
                            if !lockstep_started {
                                // The run starts with its controller: until the first answer,
                                // tick 0 is offered again (same stamp, same state) to late joiners.
                                self.publish_state(
                                    Time::from_nanos(last_published_stamp),
                                    &mut stats,
                                );
                                continue;
                            }
                            stats.lockstep_timeouts += 1;
                            warn!(
                                "lockstep: no command stamped >= {} ns within {:?}; going on",
                                last_published_stamp, timeout
                            );
                        }
                        lockstep_started = true;
                    }
                }
            }
            let stepped = std::mem::take(&mut step_once);
            let before = tick;
            self.tick(
                &mut stats,
                &mut tick,
                step_ns,
                epoch_ns,
                &mut watchdog_tripped,
                timeout_ns,
                &mut fault,
                &mut last_published_stamp,
            );
            if stats.fault_unreported {
                // A fault is on /diagnostics at once, at ERROR, not at the next second.
                self.publish_diagnostics(
                    &mut stats,
                    &mut last_diag,
                    timebase,
                    LoopStatus::new(tick, paused, watchdog_tripped, &fault),
                );
            }
            // A `~/step` shows the state it reached (/clock included) even between
            // publishing ticks: a user stepping a paused run sees every step.
            if stepped && tick > before && !tick.is_multiple_of(self.plan.publish_every) {
                let stamp = self.stamp(epoch_ns, tick, step_ns);
                self.publish_state(stamp, &mut stats);
                last_published_stamp = stamp.to_nanos();
            }
        }

        let wall = started.elapsed().as_secs_f64();
        let (p50, p99, max) = Jitter::stats(&stats.jitter.run);
        let sim_s = tick as f64 * step_s;
        eprintln!(
            "{{\"summary\":\"vessel-sim\",\"mode\":\"{}\",\"ticks\":{},\"sim_time_s\":{:.6},\"wall_s\":{:.6},\"real_time_factor\":{:.3},\"overruns\":{},\"jitter_us\":{{\"p50\":{:.1},\"p99\":{:.1},\"max\":{:.1}}},\"publish_failures\":{},\"lockstep_timeouts\":{},\"watchdog_trips\":{},\"max_step_us\":{:.1},\"max_publish_us\":{:.1}}}",
            configured.name(), tick, sim_s, wall, if wall > 0.0 { sim_s / wall } else { 0.0 },
            stats.overruns, p50, p99, max, self.failures.load(Ordering::Relaxed), stats.lockstep_timeouts, stats.watchdog_trips,
            stats.max_step_us, f64::from_bits(self.max_publish_us.load(Ordering::Relaxed))
        );
        match stats.last_fault {
            Some(f) if self.settings.duration_s.is_some() => Err(f),
            _ => Ok(()),
        }
    }

    /// One tick: newest commands (or zeros after the watchdog), one step, publish.
    #[allow(clippy::too_many_arguments)]
    fn tick(
        &mut self,
        stats: &mut Stats,
        tick: &mut u64,
        step_ns: i64,
        epoch_ns: i64,
        watchdog_tripped: &mut bool,
        timeout_ns: i64,
        fault: &mut Option<String>,
        last_published_stamp: &mut i64,
    ) {
        let now_ns = *tick as i64 * step_ns;
        let commands = {
            let g = self.shared.inbox.0.lock().unwrap();
            let stale = match g.last_rx_ns {
                Some(t) => now_ns - t > timeout_ns,
                None => false,
            };
            if stale {
                if !*watchdog_tripped {
                    warn!(
                        "no command for {} s (simulation time): thrust and tau set to zero",
                        self.settings.ros.command_timeout_s
                    );
                    stats.watchdog_trips += 1;
                    *watchdog_tripped = true;
                }
                // Every thruster stops (the scenario's held speeds too), tau is zero and the
                // fins go neutral.
                let mut c = g.commands.clone();
                c.tau_body.fill(0.0);
                c.thruster_speed.iter_mut().for_each(|s| *s = 0.0);
                c.fin_angle_rad.iter_mut().for_each(|a| *a = 0.0);
                let all = vec![true; c.thruster_speed.len()];
                let all_fins = vec![true; c.fin_angle_rad.len()];
                (c, all, g.angle_set.clone(), all_fins)
            } else {
                if *watchdog_tripped && g.last_rx_ns.is_some() {
                    info!("commands resumed");
                }
                *watchdog_tripped = false;
                (
                    g.commands.clone(),
                    g.speed_set.clone(),
                    g.angle_set.clone(),
                    g.fin_set.clone(),
                )
            }
        };
        let t_step = Instant::now();
        match self
            .host
            .step(&commands.0, &commands.1, &commands.2, &commands.3)
        {
            Err(e) => {
                // Recovery: the host held the last finite pose at rest over this tick; the
                // ROS commands (the likely cause) are cleared; the clock and the
                // publications go on, and the next tick steps again from there.
                let cause = format!(
                    "simulation fault: {e}; held at the last finite pose at rest, ROS commands cleared"
                );
                if fault.is_none() {
                    error!("{cause}");
                }
                self.shared.inbox.0.lock().unwrap().clear_commands();
                stats.faults += 1;
                stats.fault_unreported |= fault.is_none();
                stats.fault_in_window = true;
                stats.last_fault = Some(cause.clone());
                *fault = Some(cause);
            }
            Ok(()) => {
                if fault.take().is_some() {
                    info!("simulation stepping again after a fault");
                }
            }
        }
        stats.max_step_us = stats.max_step_us.max(t_step.elapsed().as_secs_f64() * 1e6);
        *tick += 1;
        stats.ticks += 1;
        self.now_ns = epoch_ns + *tick as i64 * step_ns;
        if self.host.parameters_generation() != self.param_generation {
            self.sync_params(true); // a timeline event changed the environment
        }
        self.shared
            .sim_now_ns
            .store(*tick as i64 * step_ns, Ordering::Release);
        // Sensor samples of this tick, stamped now, and those whose latency is over: sent
        // before the tick's /clock and state, so that a controller that answers a tick on
        // its /clock (lockstep) has that tick's samples in hand.
        let stamp = self.stamp(epoch_ns, *tick, step_ns);
        let due = self
            .sensor_delay
            .advance(self.host.sensors().map(|x| x.0), *tick, stamp);
        if !due.is_empty() {
            self.send(OutMsg::Sensors(due));
        }
        if (*tick).is_multiple_of(self.plan.publish_every) {
            self.publish_state(stamp, stats);
            *last_published_stamp = stamp.to_nanos();
            if let Some(m) = &mut self.markers {
                m.after_tick(&*self.host, *tick, stamp);
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn handle(
        &mut self,
        c: Control,
        paused: &mut bool,
        step_once: &mut bool,
        anchor: &mut (Instant, u64),
        tick: u64,
        fault: &mut Option<String>,
    ) {
        match c {
            Control::Reset(reply) => {
                let r = self.host.reset();
                if r.is_ok() {
                    *fault = None;
                    let mut g = self.shared.inbox.0.lock().unwrap();
                    g.commands.tau_body.fill(0.0);
                    g.commands.thruster_speed.iter_mut().for_each(|s| *s = 0.0);
                    g.speed_set.iter_mut().for_each(|s| *s = false);
                    g.angle_set.iter_mut().for_each(|s| *s = false);
                    g.commands.fin_angle_rad.iter_mut().for_each(|a| *a = 0.0);
                    g.fin_set.iter_mut().for_each(|s| *s = false);
                    g.last_rx_ns = None;
                    drop(g);
                    if let Some(m) = &mut self.markers {
                        m.reset();
                    }
                    self.sync_params(true); // the timeline's environment changes are undone
                }
                let _ = reply.send(r);
            }
            Control::Pause(p, reply) => {
                let msg = if p { "paused" } else { "running" };
                if *paused && !p {
                    *anchor = (Instant::now(), tick);
                }
                *paused = p;
                let _ = reply.send(msg.to_string());
            }
            Control::Step(reply) => {
                if *paused {
                    *step_once = true;
                    let _ = reply.send(Ok(format!(
                        "stepped one tick from t = {:.6} s",
                        tick as f64 * self.host.step_s()
                    )));
                } else {
                    let _ = reply.send(Err(
                        "not paused: ~/step advances one tick while paused".into()
                    ));
                }
            }
            Control::SetParams(list, reply) => {
                let results = list
                    .iter()
                    .map(|(name, value)| {
                        if name == "use_sim_time" {
                            match value {
                                ParameterValue::Boolean(b) => {
                                    self.use_sim_time = *b;
                                    Ok(())
                                }
                                _ => Err("use_sim_time must be a bool".into()),
                            }
                        } else {
                            self.host.set_parameter(name, value)
                        }
                    })
                    .collect();
                self.sync_params(true);
                let _ = reply.send(results);
            }
            Control::SetParamsAtomically(list, reply) => {
                let r = self.set_parameters_atomically(&list);
                self.sync_params(true);
                let _ = reply.send(r);
            }
        }
    }

    /// Queue tick `stamp`'s state for publication. Real time never waits for the
    /// publisher (a full queue is a lost publication, counted); the other modes wait.
    fn publish_state(&self, stamp: Time, _stats: &mut Stats) {
        let state = self.host.state().clone();
        let sampled_at = self.host.sample_position_ned_m();
        let msg = OutMsg::State(
            stamp,
            Box::new((state, self.host.output().clone(), sampled_at)),
        );
        self.send(msg);
    }

    fn publish_static(&self, stamp: Time) {
        self.send(OutMsg::Static(stamp));
    }

    fn send(&self, msg: OutMsg) {
        if matches!(self.settings.mode, Mode::Paced { .. }) {
            if self.out.try_send(msg).is_err() {
                self.failures.fetch_add(1, Ordering::Relaxed);
            }
        } else {
            let _ = self.out.send(msg);
        }
    }

    fn publish_diagnostics(
        &self,
        stats: &mut Stats,
        last: &mut (Instant, u64),
        timebase: Timebase,
        status: LoopStatus<'_>,
    ) {
        let Timebase {
            step_s,
            epoch_ns,
            step_ns,
        } = timebase;
        let LoopStatus {
            tick,
            paused,
            watchdog,
            fault,
        } = status;
        let wall = last.0.elapsed().as_secs_f64();
        let rtf = (tick - last.1) as f64 * step_s / wall;
        let (p50, p99, max) = Jitter::stats(&stats.jitter.window);
        stats.jitter.window.clear();
        let g = self.shared.inbox.0.lock().unwrap();
        let age = g
            .last_rx_ns
            .map(|t| (tick as f64 * step_s) - t as f64 * 1e-9);
        let (received, dropped, counts) = (g.received, g.dropped, g.counts.clone());
        drop(g);
        // A fault since the last report is reported at ERROR even if stepping went on.
        let fault = fault.or(if stats.fault_in_window {
            stats.last_fault.as_deref()
        } else {
            None
        });
        let (faults, last_fault) = (
            stats.faults.to_string(),
            stats.last_fault.clone().unwrap_or_else(|| "none".into()),
        );
        let mode = if paused {
            "paused"
        } else {
            self.settings.mode.name()
        };
        let warn = if watchdog {
            Some(format!(
                "no command for {} s: thrust and tau zeroed",
                self.settings.ros.command_timeout_s
            ))
        } else {
            None
        };
        let mut values = vec![
            ("mode", mode.to_string()),
            ("sim_time_s", format!("{:.6}", tick as f64 * step_s)),
            ("real_time_factor", format!("{rtf:.3}")),
            ("ticks", stats.ticks.to_string()),
            ("overruns", stats.overruns.to_string()),
            ("tick_jitter_p50_us", format!("{p50:.1}")),
            ("tick_jitter_p99_us", format!("{p99:.1}")),
            ("tick_jitter_max_us", format!("{max:.1}")),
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
                if watchdog {
                    "tripped".into()
                } else {
                    "ok".to_string()
                },
            ),
            ("watchdog_trips", stats.watchdog_trips.to_string()),
            ("lockstep_timeouts", stats.lockstep_timeouts.to_string()),
            (
                "publish_failures",
                self.failures.load(Ordering::Relaxed).to_string(),
            ),
            (
                "max_publish_us",
                format!(
                    "{:.1}",
                    f64::from_bits(self.max_publish_us.load(Ordering::Relaxed))
                ),
            ),
            ("realtime_priority", self.realtime.clone()),
            ("faults", faults),
            ("last_fault", last_fault),
        ];
        if let Some((suite, _, _)) = self.host.sensors() {
            // Samples not delivered (outages, a DVL without bottom lock), per sensor.
            let dropped: Vec<String> = suite
                .sensors()
                .iter()
                .map(|x| format!("{}={}", x.name(), x.dropped))
                .collect();
            values.push(("sensor_samples_dropped", dropped.join(" ")));
        }
        // Stamped with the last published tick, so that the stamp is a /clock value.
        let published = tick - tick % self.plan.publish_every;
        let report = Report {
            node: &self.fqn,
            stamp: self.stamp(epoch_ns, published, step_ns),
            fault,
            values,
            warn,
        };
        self.send(OutMsg::Diagnostics(report.to_msg()));
        stats.fault_in_window = false;
        stats.fault_unreported = false;
        *last = (Instant::now(), tick);
    }
}
