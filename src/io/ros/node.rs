//! The ROS 2 node: one DDS participant and node on a tokio runtime, the endpoints of the
//! world (/clock, /tf, /tf_static, /diagnostics, the services and parameters) and of each
//! craft (`vessel`), the publisher thread (`outbox`) and the fixed-rate loop on its own OS
//! thread (`tick_loop`: precise sleeps; a tokio timer has 1 ms granularity, more than the
//! jitter budget). Data flows one way: commands in (subscriptions -> each craft's inbox) ->
//! world step (the loop) -> messages out (the outbox).
//!
//! ros2-client's `Spinner` is not run: it always subscribes to /clock typed
//! builtin_interfaces/Time, which would give /clock two types beside our
//! rosgraph_msgs/Clock (ros2-client-notes pitfall 6) and break `ros2 bag record` and
//! use_sim_time peers. What it would serve, the parameter services, is served here in
//! the configured service mapping (so Cyclone users get parameters too).

use std::net::Ipv4Addr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;

use log::info;
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::{Context, NodeName, NodeOptions};

use super::frames::Frames;
use super::host::{SimHost, SingleHost, WorldHost};
use super::lockstep_wait::Graph;
use super::outbox::{OutMsg, Outbox, OutboxSender, SharedPubs};
use super::parameters::{spawn_parameter_services, ParamTable, Parameters};
use super::services::{spawn_craft_services, spawn_world_services, Control, Waker};
use super::tick_loop::Loop;
use super::tick_messages as tm;
use super::topics::{publisher, ros_default, tf_static};
use super::vessel::{self, EndpointSettings, VesselPlan};

pub use super::plan::{FrameIds, Mode, NodeSettings, Plan};

/// How long the writers outlive the loop at exit when remote readers are matched: one slow
/// heartbeat period of RustDDS (1 s), then time for the reader's ACKNACK and the repair.
const EXIT_LINGER: Duration = Duration::from_millis(1500);

/// Run the node for one craft until SIGINT/SIGTERM, the scenario's duration, or a fault:
/// its topics in the node's namespace, its frames prefixed by it.
pub fn run(host: Box<dyn SimHost>, settings: NodeSettings) -> Result<(), String> {
    let plan = Plan::new(&settings)?;
    let craft = VesselPlan {
        name: String::new(),
        names: plan.names.clone(),
        frames: plan.frames.clone(),
        lockstep: true,
    };
    run_world(Box::new(SingleHost(host)), settings, vec![craft])
}

/// Run the node over `host`'s craft, each on ROS as `crafts[i]` says.
pub fn run_world(
    host: Box<dyn WorldHost>,
    settings: NodeSettings,
    crafts: Vec<VesselPlan>,
) -> Result<(), String> {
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
    let ctx =
        Context::from_domain_participant(dp.clone()).map_err(|e| format!("ROS context: {e:?}"))?;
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
    let names = &plan.names;

    // --- the world's publishers, then each craft's endpoints ----------------------------
    let mut published = Vec::new();
    let clock = publisher(&mut node, names, tm::CLOCK, &qos, &mut published)?;
    let tf = match settings.ros.publish_tf {
        true => Some(publisher(&mut node, names, tm::TF, &qos, &mut published)?),
        false => None,
    };
    let diagnostics = publisher(&mut node, names, "/diagnostics", &qos, &mut published)?;
    let tf_static_pub = match settings.ros.publish_tf {
        true => Some(publisher(
            &mut node,
            names,
            tm::TF_STATIC,
            &tf_static(),
            &mut published,
        )?),
        false => None,
    };
    let endpoint_settings = EndpointSettings {
        ros: &settings.ros,
        qos: &qos,
        sub_qos: &sub_qos,
        publish_every: plan.publish_every,
        publish_rate_hz: plan.publish_rate.hz,
    };
    let (mut outlets, mut inlets, mut kept) = (Vec::new(), Vec::new(), Vec::new());
    for (i, craft) in crafts.iter().enumerate() {
        let e = vessel::create(
            &mut node,
            &runtime,
            &*host,
            i,
            craft,
            &endpoint_settings,
            &mut published,
        )?;
        outlets.push(e.outlets);
        inlets.push(e.inlets);
        kept.push((e.robot_description, e.marker_thread));
    }

    // --- services and parameters ---------------------------------------------------------
    let (ctl_tx, ctl_rx) = mpsc::channel::<Control>();
    let waker = Waker::new(ctl_tx, inlets.iter().map(|v| v.inbox.clone()).collect());
    spawn_world_services(&mut node, &runtime, names, plan.mapping, &waker)?;
    // A fleet's craft each have a reset of their own.
    if crafts.len() > 1 || crafts.iter().any(|c| !c.name.is_empty()) {
        for (i, craft) in crafts.iter().enumerate() {
            spawn_craft_services(
                &mut node,
                &runtime,
                &craft.names,
                plan.mapping,
                &waker,
                i,
                Frames::new(settings.ros.frames),
            )?;
        }
    }
    // Parameter changes are announced by the loop, which sees every one (a set, a reset, a
    // timeline event), through the outbox.
    let table: ParamTable = Arc::new(Mutex::new(Vec::new()));
    let parameter_events = spawn_parameter_services(
        &mut node,
        &runtime,
        names,
        plan.mapping,
        table.clone(),
        waker.clone(),
        &ctx,
    )?;

    // --- stop on SIGINT / SIGTERM --------------------------------------------------------
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let waker = waker.clone();
        runtime.spawn(async move {
            let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()).ok();
            tokio::select! {
                _ = tokio::signal::ctrl_c() => {},
                _ = async { match term.as_mut() { Some(t) => { t.recv().await; }, None => std::future::pending::<()>().await } } => {},
            }
            stop.store(true, Ordering::Release);
            waker.notify();
        });
    }

    // --- the outbox and the loop -----------------------------------------------------------
    let fqn = names.fully_qualified();
    let failures = Arc::new(AtomicU64::new(0));
    let max_publish_us = Arc::new(AtomicU64::new(0));
    let (out_tx, out_rx) = mpsc::sync_channel::<OutMsg>(256);
    let outbox = Outbox {
        shared: SharedPubs {
            clock,
            tf,
            tf_static: tf_static_pub,
            diagnostics,
            parameter_events,
        },
        vessels: outlets,
        failures: failures.clone(),
        max_publish_us: max_publish_us.clone(),
    };
    let publisher_thread = std::thread::Builder::new()
        .name("sim-publish".into())
        .spawn(move || outbox.run(out_rx))
        .map_err(|e| format!("publisher thread: {e}"))?;
    let n = inlets.len();
    let mut lp = Loop {
        host,
        settings: settings.clone(),
        plan: plan.clone(),
        out: OutboxSender {
            tx: out_tx,
            paced: matches!(settings.mode, Mode::Paced { .. }),
            failures,
        },
        max_publish_us,
        vessels: inlets,
        ctl_rx,
        params: Parameters::new(table, fqn.clone()),
        stop,
        fqn,
        now_ns: 0,
        realtime: String::new(),
        held: vec![Default::default(); n],
        faults: vec![None; n],
        overlaps_seen: Vec::new(),
        graph: Some(Box::new(move || {
            let (w, r) = (dp.discovered_writers(), dp.discovered_readers());
            Graph::from_dds(
                w.iter()
                    .map(|w| w.publication_topic_data.topic_name.as_str()),
                r.iter()
                    .map(|r| r.subscription_topic_data.topic_name.as_str()),
            )
        })),
    };
    let result = std::thread::Builder::new()
        .name("sim-loop".into())
        .spawn(move || lp.run())
        .map_err(|e| format!("loop thread: {e}"))?
        .join()
        .map_err(|_| "the simulation loop panicked".to_string())?;
    // The loop dropped its sender: the publisher drains what is queued and ends.
    let outbox = publisher_thread.join();
    let kept: Vec<_> = kept
        .into_iter()
        .map(|(description, markers)| (description, markers.map(|t| t.join())))
        .collect();
    // The last tick's samples are written, but RustDDS sends them later from its event loop,
    // and drops what a removed writer has not sent (a recorder missed the last tick in 2 of 4
    // runs on a loaded machine). A datagram lost on the way is repaired only after the
    // writer's next heartbeat (every 1 s once its readers look caught up). So the writers
    // outlive the loop by that much whenever anyone listens.
    if published.iter().any(|t| node.subscription_count(t) > 0) {
        std::thread::sleep(EXIT_LINGER);
    }
    drop(outbox);
    drop(kept);
    drop(node);
    runtime.shutdown_timeout(Duration::from_millis(200));
    result
}
