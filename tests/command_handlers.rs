//! The node's command handlers (the functions its subscriptions call on each decoded
//! sample), offered to an inbox as the subscription tasks do: REP 103 ENU/FLU commands
//! turned into BODY (FRD) by the flips written here (y and z of a force or torque, the
//! sign of an azimuth angle about z), NED/FRD ones unchanged; the thruster array's
//! optional azimuth angles; fins' deflections unchanged in either convention; wrong
//! lengths and non-finite values dropped and counted by kind.

use vessel_sim::config::ros::FrameConvention;
use vessel_sim::io::ros::commands::{CommandLimits, Shared};
use vessel_sim::io::ros::frames::Frames;
use vessel_sim::io::ros::messages::{
    Float64, Float64MultiArray, MultiArrayDimension, MultiArrayLayout, Vector3, Wrench,
};
use vessel_sim::io::ros::subscriptions::{handle, CommandLayout, Handled};
use vessel_sim::model::Vector6;

fn layout() -> CommandLayout {
    // Three thrusters, the second and third azimuth thrusters, two fins.
    CommandLayout {
        n_thrusters: 3,
        azimuth: vec![1, 2],
        n_fins: 2,
    }
}

fn inbox() -> Shared {
    let s = Shared::new(3, 2);
    s.set_limits(CommandLimits::unlimited(3, 2));
    s
}

fn offer(s: &Shared, h: Handled) {
    let (valid, stamp, apply) = h;
    s.offer(valid, stamp, apply);
}

fn array(data: &[f64], label: &str) -> Float64MultiArray {
    Float64MultiArray {
        layout: MultiArrayLayout {
            dim: vec![MultiArrayDimension {
                label: label.into(),
                size: data.len() as u32,
                stride: data.len() as u32,
            }],
            data_offset: 0,
        },
        data: data.to_vec(),
    }
}

#[test]
fn each_handler_applies_its_command_in_the_frame_convention() {
    let enu = Frames::new(FrameConvention::EnuFlu);
    let ned = Frames::new(FrameConvention::NedFrd);
    let w = Wrench {
        force: Vector3 {
            x: 10.0,
            y: 20.0,
            z: 30.0,
        },
        torque: Vector3 {
            x: 1.0,
            y: 2.0,
            z: 3.0,
        },
    };
    for (frames, sign) in [(enu, -1.0), (ned, 1.0)] {
        let s = inbox();
        offer(&s, handle::wrench(&frames, &w));
        assert_eq!(
            s.inbox.0.lock().unwrap().commands.tau_body,
            Vector6::new(10.0, 20.0 * sign, 30.0 * sign, 1.0, 2.0 * sign, 3.0 * sign)
        );
        // Speeds for all three, angles for the two azimuth thrusters (file order), stamped.
        offer(
            &s,
            handle::thruster_array(
                &frames,
                &layout(),
                array(&[5.0, 6.0, 7.0, 0.25, -0.5], "stamp=3.000000007"),
            ),
        );
        {
            let g = s.inbox.0.lock().unwrap();
            assert_eq!(g.commands.thruster_speed, [5.0, 6.0, 7.0]);
            assert_eq!(
                g.commands.thruster_angle_rad,
                [0.0, 0.25 * sign, -0.5 * sign]
            );
            assert_eq!(
                (g.angle_set.clone(), g.answered_ns),
                (vec![false, true, true], 3_000_000_007)
            );
        }
        offer(&s, handle::thruster_speed(2, &Float64 { data: -4.0 }));
        offer(
            &s,
            handle::thruster_angle(&frames, 1, &Float64 { data: 0.1 }),
        );
        offer(&s, handle::fin_array(&layout(), array(&[0.05, -0.07], "")));
        offer(&s, handle::fin_angle(1, &Float64 { data: 0.02 }));
        let g = s.inbox.0.lock().unwrap();
        assert_eq!(g.commands.thruster_speed, [5.0, 6.0, -4.0]);
        assert_eq!(g.commands.thruster_angle_rad[1], 0.1 * sign);
        assert_eq!(g.commands.fin_angle_rad, [0.05, 0.02]);
        assert_eq!((g.received, g.dropped), (6, 0));
        assert!(g.fin_set.iter().all(|f| *f) && g.speed_set.iter().all(|f| *f));
    }
}

#[test]
fn malformed_commands_are_dropped_by_kind() {
    let frames = Frames::new(FrameConvention::EnuFlu);
    let s = inbox();
    // The array takes n speeds or n speeds and every azimuth angle, nothing between.
    for bad in [&[1.0, 2.0][..], &[1.0, 2.0, 3.0, 0.1], &[1.0; 6]] {
        offer(
            &s,
            handle::thruster_array(&frames, &layout(), array(bad, "")),
        );
    }
    offer(&s, handle::fin_array(&layout(), array(&[0.1], "")));
    let nan = Float64 { data: f64::NAN };
    offer(&s, handle::thruster_speed(0, &nan));
    offer(
        &s,
        handle::thruster_angle(
            &frames,
            1,
            &Float64 {
                data: f64::INFINITY,
            },
        ),
    );
    offer(&s, handle::fin_angle(0, &nan));
    let mut w = Wrench::default();
    w.torque.z = f64::NEG_INFINITY;
    offer(&s, handle::wrench(&frames, &w));
    let g = s.inbox.0.lock().unwrap();
    assert_eq!((g.received, g.dropped), (0, 8));
    assert_eq!((g.counts.wrong_length, g.counts.non_finite), (4, 4));
    assert_eq!(g.commands.thruster_speed, [0.0; 3]);
    assert_eq!(g.commands.tau_body, Vector6::zeros());
}
