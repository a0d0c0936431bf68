//! The world's services, `~/reset`, `~/pause` and `~/step` (and a craft's reset in a
//! fleet), and the way every service request reaches the loop: a `Control` on a channel,
//! the loop woken wherever it waits, its reply the response.

use std::sync::mpsc;
use std::time::Duration;

use ros2_client::{Node, ParameterValue, QosProfile, ServiceMapping};

use super::commands::Shared;
use super::messages::*;
use super::topics::{ros_default, topic_name, Names};
use crate::model::Vector6;

/// Requests from the service and parameter tasks to the loop.
pub enum Control {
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
    /// One craft (index) back to its initial state, or to a pose (NED eta) at rest.
    ResetCraft(
        usize,
        Option<Vector6>,
        tokio::sync::oneshot::Sender<Result<(), String>>,
    ),
}

/// Hands a request to the loop and wakes it: the loop may be asleep on any craft's inbox
/// (a lockstep wait).
#[derive(Clone)]
pub struct Waker {
    tx: mpsc::Sender<Control>,
    inboxes: Vec<Shared>,
}

impl Waker {
    pub fn new(tx: mpsc::Sender<Control>, inboxes: Vec<Shared>) -> Self {
        Self { tx, inboxes }
    }

    pub fn send(&self, c: Control) {
        let _ = self.tx.send(c);
        self.notify();
    }

    /// Wake the loop without a request (the stop signal).
    pub fn notify(&self) {
        for s in &self.inboxes {
            s.notify_control();
        }
    }
}

/// The QoS of every service's request and reply topics.
pub fn service_qos() -> QosProfile {
    ros_default(Some(Duration::from_millis(100)))
}

/// Serve `server` until the runtime stops through the loop: each request becomes a
/// `Control` (built by `ask` around the reply channel, with the reply to give if the loop is
/// gone), the loop is woken, and its reply becomes the response (`answer`).
pub fn serve_by_loop<Req, Resp, R>(
    runtime: &tokio::runtime::Runtime,
    server: ros2_client::Server<Req, Resp>,
    waker: Waker,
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
            waker.send(control);
            let reply = wait.await.unwrap_or(stopped);
            let response = answer(reply);
            let _ = server.async_send_response(id, response).await;
        }
    });
}

fn trigger_answer(r: Result<String, String>) -> TriggerResponse {
    let (success, message) = match r {
        Ok(m) => (true, m),
        Err(m) => (false, m),
    };
    TriggerResponse { success, message }
}

/// `~/reset`, `~/pause`, `~/step` in the node's private namespace, acting on the world.
pub fn spawn_world_services(
    node: &mut Node,
    runtime: &tokio::runtime::Runtime,
    names: &Names,
    mapping: ServiceMapping,
    waker: &Waker,
) -> Result<(), String> {
    let qos = service_qos();
    macro_rules! server {
        ($req:ty, $resp:ty, $name:expr, $ty:expr) => {
            node.create_server::<$req, $resp>(
                mapping,
                &topic_name(&names.resolve($name))?,
                &$ty,
                qos.clone(),
                qos.clone(),
            )
            .map_err(|e| format!("service {}: {e:?}", $name))?
        };
    }
    serve_by_loop(
        runtime,
        server!(TriggerRequest, TriggerResponse, "~/reset", trigger_type()),
        waker.clone(),
        |_, reply| (Control::Reset(reply), Err("simulation stopped".into())),
        |r| TriggerResponse {
            success: r.is_ok(),
            message: r
                .err()
                .unwrap_or_else(|| "reset to the initial state".into()),
        },
    );
    serve_by_loop(
        runtime,
        server!(SetBoolRequest, SetBoolResponse, "~/pause", set_bool_type()),
        waker.clone(),
        |req, reply| (Control::Pause(req.data, reply), "simulation stopped".into()),
        |message| SetBoolResponse {
            success: true,
            message,
        },
    );
    serve_by_loop(
        runtime,
        server!(TriggerRequest, TriggerResponse, "~/step", trigger_type()),
        waker.clone(),
        |_, reply| (Control::Step(reply), Err("simulation stopped".into())),
        trigger_answer,
    );
    Ok(())
}

/// A craft's own services in its namespace (a fleet): `reset` (std_srvs/Trigger: the
/// craft back to its initial state, the others and the clock go on) and `set_pose`
/// (robot_localization/srv/SetPose: the craft placed at a pose in the world frame, at rest).
pub fn spawn_craft_services(
    node: &mut Node,
    runtime: &tokio::runtime::Runtime,
    names: &Names,
    mapping: ServiceMapping,
    waker: &Waker,
    craft: usize,
    frames: super::frames::Frames,
) -> Result<(), String> {
    let qos = service_qos();
    let reset = node
        .create_server::<TriggerRequest, TriggerResponse>(
            mapping,
            &topic_name(&names.resolve("reset"))?,
            &trigger_type(),
            qos.clone(),
            qos.clone(),
        )
        .map_err(|e| format!("service reset: {e:?}"))?;
    serve_by_loop(
        runtime,
        reset,
        waker.clone(),
        move |_, reply| {
            (
                Control::ResetCraft(craft, None, reply),
                Err("simulation stopped".into()),
            )
        },
        |r| TriggerResponse {
            success: r.is_ok(),
            message: r
                .err()
                .unwrap_or_else(|| "vessel reset to its initial state".into()),
        },
    );
    let set_pose = node
        .create_server::<SetPoseRequest, SetPoseResponse>(
            mapping,
            &topic_name(&names.resolve("set_pose"))?,
            &set_pose_type(),
            qos.clone(),
            qos,
        )
        .map_err(|e| format!("service set_pose: {e:?}"))?;
    serve_by_loop(
        runtime,
        set_pose,
        waker.clone(),
        move |req: SetPoseRequest, reply| {
            let p = &req.pose.pose.pose;
            let position = Vector3::new(p.position.x, p.position.y, p.position.z);
            let eta = frames.eta_in(&position, &p.orientation);
            (
                Control::ResetCraft(craft, Some(eta), reply),
                Err("simulation stopped".into()),
            )
        },
        |r: Result<(), String>| {
            if let Err(e) = r {
                log::warn!("set_pose refused: {e}");
            }
            SetPoseResponse::default()
        },
    );
    Ok(())
}
