//! Any bytes as a serialized command sample (encapsulation header + CDR body) of each
//! topic the node subscribes to (`cmd_wrench`, `cmd_wrench_stamped`, `thrusters/cmd` with
//! and without azimuth angles, `thrusters/<n>/cmd`, `thrusters/<n>/angle`, `fins/cmd`,
//! `fins/<n>/cmd`), decoded as RustDDS decodes a subscription's samples, then handed to
//! the node's own handler for that topic and offered to the inbox as its subscription
//! task does: undecodable bytes are counted, a decoded command is dropped (NaN/Inf, wrong
//! length) or applied saturated to the vessel's limits; the inbox stays finite and within
//! the limits whatever arrives, and a command applied is the value sent.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rustdds::no_key::DeserializerAdapter;
use rustdds::{CDRDeserializerAdapter, RepresentationIdentifier};
use vessel_sim::config::ros::FrameConvention;
use vessel_sim::io::ros::commands::{CommandLimits, Shared};
use vessel_sim::io::ros::frames::Frames;
use vessel_sim::io::ros::messages::{Float64, Float64MultiArray, Wrench, WrenchStamped};
use vessel_sim::io::ros::subscriptions::{handle, CommandLayout, Handled};
use vessel_sim::model::Vector6;

fn decode<T: serde::de::DeserializeOwned + 'static>(sample: &[u8]) -> Option<T> {
    if sample.len() < 4 {
        return None;
    }
    let repr = RepresentationIdentifier::from_bytes(&sample[..2]).ok()?;
    CDRDeserializerAdapter::<T>::from_bytes(&sample[4..], repr).ok()
}

/// Three thrusters, the last an azimuth thruster, and two fins.
const N_THRUSTERS: usize = 3;
const N_FINS: usize = 2;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, sample)) = data.split_first() else {
        return;
    };
    let layout = CommandLayout {
        n_thrusters: N_THRUSTERS,
        azimuth: vec![2],
        n_fins: N_FINS,
    };
    let shared = Shared::new(N_THRUSTERS, N_FINS);
    let limits = CommandLimits {
        tau_max: Vector6::new(800.0, 800.0, 800.0, 1700.0, 1700.0, 1700.0),
        speed_range: vec![(-101.7, 103.9), (-101.7, 103.9), (0.0, 60.0)],
        fin_max_rad: vec![0.26, 0.35],
        thruster_names: vec!["port".into(), "starboard".into(), "bow".into()],
        fin_names: vec!["rudder".into(), "plane".into()],
    };
    shared.set_limits(limits.clone());
    // The high bit picks the ROS (ENU/FLU) or the NED/FRD convention.
    let frames = Frames::new(if selector & 0x80 != 0 {
        FrameConvention::EnuFlu
    } else {
        FrameConvention::NedFrd
    });
    let i = usize::from(selector >> 3 & 0x0f);
    let handled: Option<Handled> = match selector & 0x07 {
        0 => decode::<Wrench>(sample).map(|m| handle::wrench(&frames, &m)),
        1 => decode::<WrenchStamped>(sample).map(|m| handle::wrench_stamped(&frames, &m)),
        2 => {
            decode::<Float64MultiArray>(sample).map(|m| handle::thruster_array(&frames, &layout, m))
        }
        3 => decode::<Float64>(sample).map(|m| handle::thruster_speed(i % N_THRUSTERS, &m)),
        4 => decode::<Float64>(sample).map(|m| handle::thruster_angle(&frames, 2, &m)),
        5 => decode::<Float64MultiArray>(sample).map(|m| handle::fin_array(&layout, m)),
        _ => decode::<Float64>(sample).map(|m| handle::fin_angle(i % N_FINS, &m)),
    };
    let sent: Option<f64> = match selector & 0x07 {
        3 | 4 | 6 | 7 => decode::<Float64>(sample).map(|m| m.data),
        _ => None,
    };
    match handled {
        Some((valid, stamp, apply)) => shared.offer(valid, stamp, apply),
        None => shared.drop_undecodable(),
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
    for a in &c.thruster_angle_rad {
        assert!(a.is_finite(), "angle {a}");
    }
    // Only the azimuth thruster turns.
    assert!(c.thruster_angle_rad[..2].iter().all(|a| *a == 0.0) && !g.angle_set[0]);
    for (a, m) in c.fin_angle_rad.iter().zip(&limits.fin_max_rad) {
        assert!(a.is_finite() && a.abs() <= *m, "fin {a}");
    }
    // A single value applied is the value sent, saturated (the angle in the convention's
    // sign).
    if let (Some(v), 1) = (sent, g.received) {
        let (got, lo, hi) = match selector & 0x07 {
            3 => {
                let (lo, hi) = limits.speed_range[i % N_THRUSTERS];
                (c.thruster_speed[i % N_THRUSTERS], lo, hi)
            }
            4 => (
                frames.azimuth_in(c.thruster_angle_rad[2]),
                f64::MIN,
                f64::MAX,
            ),
            _ => {
                let m = limits.fin_max_rad[i % N_FINS];
                (c.fin_angle_rad[i % N_FINS], -m, m)
            }
        };
        assert_eq!(got, v.clamp(lo, hi), "sent {v}");
    }
});
