//! Any bytes as a serialized command sample (encapsulation header + CDR body) of each type
//! the node subscribes to, decoded as RustDDS decodes a subscription's samples, then checked
//! and applied as the node does: undecodable bytes are counted, a decoded command is
//! dropped (NaN/Inf, wrong length) or applied saturated to the vessel's limits; the
//! commands in the inbox stay finite and within the limits whatever arrives.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rustdds::no_key::DeserializerAdapter;
use rustdds::{CDRDeserializerAdapter, RepresentationIdentifier};
use vessel_sim::io::ros::commands::{self, parse_label_stamp, CommandLimits, Shared};
use vessel_sim::io::ros::frames::Frames;
use vessel_sim::io::ros::messages::{Float64, Float64MultiArray, Wrench, WrenchStamped};
use vessel_sim::model::Vector6;

fn decode<T: serde::de::DeserializeOwned + 'static>(sample: &[u8]) -> Option<T> {
    if sample.len() < 4 {
        return None;
    }
    let repr = RepresentationIdentifier::from_bytes(&sample[..2]).ok()?;
    CDRDeserializerAdapter::<T>::from_bytes(&sample[4..], repr).ok()
}

fuzz_target!(|data: &[u8]| {
    let Some((&kind, sample)) = data.split_first() else {
        return;
    };
    let (n_thrusters, n_fins, n_azimuth) = (2, 2, 1);
    let shared = Shared::new(n_thrusters, n_fins);
    let limits = CommandLimits {
        tau_max: Vector6::new(800.0, 800.0, 800.0, 1700.0, 1700.0, 1700.0),
        speed_range: vec![(-101.7, 103.9); n_thrusters],
        fin_max_rad: vec![0.26; n_fins],
    };
    shared.set_limits(limits.clone());
    let frames = Frames::new(Default::default());
    match kind % 4 {
        0 => match decode::<Wrench>(sample) {
            Some(m) => {
                let tau = frames.tau_in(&m.force, &m.torque);
                shared.offer(commands::finite(tau.as_slice()), None, |c| {
                    c.commands.tau_body = tau
                });
            }
            None => shared.drop_undecodable(),
        },
        1 => match decode::<WrenchStamped>(sample) {
            Some(m) => {
                let tau = frames.tau_in(&m.wrench.force, &m.wrench.torque);
                let stamp = Some(m.header.stamp.to_nanos());
                shared.offer(commands::finite(tau.as_slice()), stamp, |c| {
                    c.commands.tau_body = tau
                });
            }
            None => shared.drop_undecodable(),
        },
        2 => match decode::<Float64>(sample) {
            Some(m) => shared.offer(commands::finite(&[m.data]), None, |c| {
                c.commands.thruster_speed[0] = m.data
            }),
            None => shared.drop_undecodable(),
        },
        _ => match decode::<Float64MultiArray>(sample) {
            Some(m) => {
                let stamp = m
                    .layout
                    .dim
                    .first()
                    .and_then(|d| parse_label_stamp(&d.label));
                let verdict = commands::array(&m.data, &[n_thrusters, n_thrusters + n_azimuth]);
                shared.offer(verdict, stamp, |c| {
                    c.commands
                        .thruster_speed
                        .copy_from_slice(&m.data[..n_thrusters]);
                })
            }
            None => shared.drop_undecodable(),
        },
    }
    let g = shared.inbox.0.lock().unwrap();
    assert_eq!(g.received + g.dropped, 1);
    let c = &g.commands;
    for (t, m) in c.tau_body.iter().zip(limits.tau_max.iter()) {
        assert!(t.is_finite() && t.abs() <= *m, "tau {t}");
    }
    for (s, (lo, hi)) in c.thruster_speed.iter().zip(&limits.speed_range) {
        assert!(s.is_finite() && lo <= s && s <= hi, "speed {s}");
    }
});
