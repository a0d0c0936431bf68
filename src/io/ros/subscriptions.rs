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
    let n = thrusters.len();
    let azimuth_idx: Vec<usize> = thrusters
        .iter()
        .enumerate()
        .filter(|(_, t)| t.azimuth)
        .map(|(i, _)| i)
        .collect();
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
                            let (valid, stamp, apply): (
                                commands::Verdict,
                                Option<i64>,
                                Box<dyn FnOnce(&mut Inbox) + Send>,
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
    Ok(())
}
