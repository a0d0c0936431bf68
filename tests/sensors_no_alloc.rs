//! A physics step with the sensors sampled after it allocates nothing: counted by a global
//! allocator around 10,000 steps of each catalogue vessel with its whole sensor suite.

mod alloc_support;

use std::path::Path;

use alloc_support::count_allocations;

use vessel_sim::config::scenario::Scenario;

#[test]
fn steps_with_sensors_do_not_allocate() {
    for vessel in ["otter_consistent", "supply", "remus100"] {
        // Every sensor at every step, the REMUS within DVL range, a fault in the window.
        let text = format!(
            "simulation: {{rate_hz: 10}}\nvessel: {vessel}\nwater_depth_m: 25\n\
             commands: {{thruster_speed: {{}}, tau: {{x_n: 5, n_nm: 1}}}}\n\
             timeline:\n  - at_s: 100\n    sensor_faults: [{{sensor: imu, fault: bias_step, duration_s: 100, bias: [0.1, 0, 0]}}]\n"
        );
        let s = Scenario::from_yaml_str(&text, "t.yaml", Path::new(".")).unwrap();
        let mut sim = s.build_simulator().unwrap();
        let mut suite = s.build_sensor_suite();
        assert!(suite.sensors().len() >= 3);
        let c = s.initial_commands();
        sim.step(&c).unwrap();
        suite.sample_state(sim.state(), &sim.last_output().environment);
        let ((), n) = count_allocations(|| {
            for _ in 0..10_000 {
                sim.step(&c).unwrap();
                suite.sample_state(sim.state(), &sim.last_output().environment);
            }
        });
        assert_eq!(
            n, 0,
            "{vessel}: {n} allocations in 10,000 steps with sensors"
        );
        assert!(suite.sensors().iter().all(|x| x.latest().is_some()));
    }
}
