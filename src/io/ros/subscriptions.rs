//! Commands in: one craft's command topics (`cmd_wrench`, `cmd_wrench_stamped`,
//! `thrusters/...`, `fins/...`), each read by a task of its own that checks a sample
//! (finite, the right length), and offers it to the craft's inbox, where the loop reads
//! the newest per input at each tick. When the node records (`--record`), each task first
//! hands a copy of the sample, as received, to the recorder.

use futures::{pin_mut, StreamExt};
use ros2_client::{Node, QosProfile};

use super::commands::{self, parse_label_stamp, Inbox, Shared};
use super::frames::Frames;
use super::host::WorldHost;
use super::messages::*;
use super::topics::{topic_name, Names};

/// The stamp an array command carries in `layout.dim[0].label` (`stamp=<sec>.<nanosec>`).
fn array_stamp(m: &Float64MultiArray) -> Option<i64> {
    m.layout
        .dim
        .first()
        .and_then(|d| parse_label_stamp(&d.label))
}

/// What a decoded command sample does: its verdict, the stamp it answers (lockstep) and the
/// change it makes to the inbox if the verdict is `Ok` (`Shared::offer` takes all three).
pub type Handled = (
    commands::Verdict,
    Option<i64>,
    Box<dyn FnOnce(&mut Inbox) + Send>,
);

/// A craft's command inputs: its thruster count, which of them (vessel file order) take
/// an azimuth angle, and its fin count.
#[derive(Clone, Debug, PartialEq)]
pub struct CommandLayout {
    pub n_thrusters: usize,
    pub azimuth: Vec<usize>,
    pub n_fins: usize,
}

/// The handler of each command topic, as the node's subscriptions call them: pure
/// functions of the decoded sample (so they are fuzzed as they run).
pub mod handle {
    use super::*;

    /// `cmd_wrench`: tau in the ROS frame convention, turned into BODY (FRD).
    pub fn wrench(frames: &Frames, m: &Wrench) -> Handled {
        let tau = frames.tau_in(&m.force, &m.torque);
        (
            commands::finite(tau.as_slice()),
            None,
            Box::new(move |c| c.commands.tau_body = tau),
        )
    }

    /// `cmd_wrench_stamped`: as `cmd_wrench`, answering the tick of its stamp.
    pub fn wrench_stamped(frames: &Frames, m: &WrenchStamped) -> Handled {
        let tau = frames.tau_in(&m.wrench.force, &m.wrench.torque);
        (
            commands::finite(tau.as_slice()),
            Some(m.header.stamp.to_nanos()),
            Box::new(move |c| c.commands.tau_body = tau),
        )
    }

    /// `thrusters/cmd`: n speeds, optionally followed by one angle per azimuth thruster
    /// (file order).
    pub fn thruster_array(
        frames: &Frames,
        layout: &CommandLayout,
        m: Float64MultiArray,
    ) -> Handled {
        let n = layout.n_thrusters;
        let valid = commands::array(&m.data, &[n, n + layout.azimuth.len()]);
        let stamp = array_stamp(&m);
        let data = m.data;
        let az = layout.azimuth.clone();
        let frames = *frames;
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
    }

    /// `thrusters/<name>/cmd`: thruster `i`'s shaft speed.
    pub fn thruster_speed(i: usize, m: &Float64) -> Handled {
        let v = m.data;
        (
            commands::finite(&[v]),
            None,
            Box::new(move |c| {
                c.commands.thruster_speed[i] = v;
                c.speed_set[i] = true;
            }),
        )
    }

    /// `thrusters/<name>/angle`: azimuth thruster `i`'s angle about body z.
    pub fn thruster_angle(frames: &Frames, i: usize, m: &Float64) -> Handled {
        let v = frames.azimuth_in(m.data);
        (
            commands::finite(&[v]),
            None,
            Box::new(move |c| {
                c.commands.thruster_angle_rad[i] = v;
                c.angle_set[i] = true;
            }),
        )
    }

    /// `fins/cmd`: every fin's deflection, rad, positive as the vessel file's
    /// lift_direction says (the same in ENU/FLU and NED/FRD: a deflection is the fin's own
    /// coordinate, not a frame's).
    pub fn fin_array(layout: &CommandLayout, m: Float64MultiArray) -> Handled {
        let valid = commands::array(&m.data, &[layout.n_fins]);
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
    }

    /// `fins/<name>/cmd`: fin `i`'s deflection, rad.
    pub fn fin_angle(i: usize, m: &Float64) -> Handled {
        let v = m.data;
        (
            commands::finite(&[v]),
            None,
            Box::new(move |c| {
                c.commands.fin_angle_rad[i] = v;
                c.fin_set[i] = true;
            }),
        )
    }
}

/// The craft's command topics, each feeding `shared` from a task of its own.
#[allow(clippy::too_many_arguments)]
pub fn subscribe_commands(
    node: &mut Node,
    runtime: &tokio::runtime::Runtime,
    names: &Names,
    sub_qos: &QosProfile,
    shared: &Shared,
    frames: &Frames,
    host: &dyn WorldHost,
    i: usize,
) -> Result<(), String> {
    let frames = *frames;
    let thrusters = host.thrusters(i);
    let fins = host.fins(i);
    let layout = CommandLayout {
        n_thrusters: thrusters.len(),
        azimuth: thrusters
            .iter()
            .enumerate()
            .filter(|(_, t)| t.azimuth)
            .map(|(i, _)| i)
            .collect(),
        n_fins: fins.len(),
    };
    let tap = crate::io::output::recorder::command_tap();
    macro_rules! subscribe {
        ($ty:ty, $name:expr, |$m:ident| $body:expr) => {{
            let absolute = names.resolve(AsRef::<str>::as_ref(&$name));
            let t = node
                .create_topic(&topic_name(&absolute)?, <$ty>::type_name(), sub_qos)
                .map_err(|e| format!("topic {}: {e:?}", $name))?;
            let sub = node
                .create_subscription::<$ty>(&t, None)
                .map_err(|e| format!("subscription {}: {e:?}", $name))?;
            let shared = shared.clone();
            let tap = tap.clone();
            let type_name = format!("{}/msg/{}", <$ty>::PACKAGE, <$ty>::NAME);
            runtime.spawn(async move {
                let stream = sub.async_stream();
                pin_mut!(stream);
                while let Some(r) = stream.next().await {
                    match r {
                        Ok(($m, _info)) => {
                            if let Some(tap) = &tap {
                                if let Ok(data) = crate::io::output::bag::cdr(&$m) {
                                    let _ =
                                        tap.send(crate::io::output::recorder::ReceivedCommand {
                                            topic: absolute.clone(),
                                            type_name: type_name.clone(),
                                            data,
                                            received_ns: shared
                                                .sim_now_ns
                                                .load(std::sync::atomic::Ordering::Acquire),
                                        });
                                }
                            }
                            let (valid, stamp, apply): Handled = $body;
                            shared.offer(valid, stamp, apply);
                        }
                        // Undecodable samples are dropped commands too.
                        Err(_) => shared.drop_undecodable(),
                    }
                }
            });
        }};
    }
    subscribe!(Wrench, "cmd_wrench", |m| handle::wrench(&frames, &m));
    subscribe!(WrenchStamped, "cmd_wrench_stamped", |m| {
        handle::wrench_stamped(&frames, &m)
    });
    let array_layout = layout.clone();
    subscribe!(Float64MultiArray, "thrusters/cmd", |m| {
        handle::thruster_array(&frames, &array_layout, m)
    });
    for (i, t) in thrusters.iter().enumerate() {
        subscribe!(Float64, format!("thrusters/{}/cmd", t.name), |m| {
            handle::thruster_speed(i, &m)
        });
        if t.azimuth {
            subscribe!(Float64, format!("thrusters/{}/angle", t.name), |m| {
                handle::thruster_angle(&frames, i, &m)
            });
        }
    }
    let fin_layout = layout.clone();
    subscribe!(Float64MultiArray, "fins/cmd", |m| {
        handle::fin_array(&fin_layout, m)
    });
    for (i, f) in fins.iter().enumerate() {
        subscribe!(Float64, format!("fins/{}/cmd", f.name), |m| {
            handle::fin_angle(i, &m)
        });
    }
    Ok(())
}
