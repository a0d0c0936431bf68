//! A step allocates nothing: counted by a global allocator around 10,000 steps of each
//! catalogue vessel (thrusters, tau, current, quaternion attitude, masked C_A).

mod alloc_support;

use alloc_support::count_allocations;
use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::{Vector3, Vector6};

#[test]
fn steps_do_not_allocate() {
    for name in ["otter", "remus100", "supply"] {
        let v = VesselConfig::from_catalogue(name).unwrap().unwrap();
        let n = v.thrusters.len();
        let n_fins = v.fins.len();
        let mut sim = Simulator::new(
            v.vessel,
            v.thrusters,
            Environment::calm(),
            State::at_rest(),
            0.01,
        )
        .with_fins(v.fins);
        let c = Commands {
            tau_body: Vector6::new(1.0, 0.5, 0.0, 0.0, 0.0, 0.2),
            thruster_speed: vec![20.0; n],
            thruster_angle_rad: vec![0.0; n],
            fin_angle_rad: vec![0.1; n_fins],
        };
        let sample = EnvironmentSample {
            current_ned_mps: Vector3::new(0.2, 0.1, 0.0),
            ..Default::default()
        };
        sim.step(&c).unwrap();
        let ((), n) = count_allocations(|| {
            for k in 0..10_000 {
                if k % 2 == 0 {
                    sim.step(&c).unwrap();
                } else {
                    sim.step_with_sample(&c, sample.clone()).unwrap();
                }
            }
        });
        assert_eq!(n, 0, "{name}: {n} allocations in 10,000 steps");
    }
}
