//! A step reuses values of the step before (the end attitude's sines and cosines) only when
//! they belong to its own start state: after the craft is placed elsewhere, reset, or given a
//! new state mid-run, its steps are the same, to the bit, as those of a fresh simulator
//! started there. Thrusters whose load does not read the flow are evaluated once for RK4's
//! two mid-step stages: the result matches the same thrust curve written as a propeller (a
//! load that reads the flow, evaluated at every stage).

use vessel_sim::config::vessel::VesselConfig;
use vessel_sim::model::environment::Environment;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::thrusters::{AdvanceSpeed, Propeller, ThrustCurve};
use vessel_sim::model::Vector6;

fn simulator(name: &str) -> (Simulator, Commands) {
    let v = VesselConfig::from_catalogue(name).unwrap().unwrap();
    let n = v.thrusters.len();
    let commands = Commands {
        tau_body: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1),
        thruster_speed: vec![60.0; n],
        thruster_angle_rad: vec![0.3; n],
        fin_angle_rad: vec![0.05; v.fins.len()],
    };
    let sim = Simulator::new(
        v.vessel,
        v.thrusters,
        Environment::calm(),
        State::at_rest(),
        0.01,
    )
    .with_fins(v.fins);
    (sim, commands)
}

fn run(sim: &mut Simulator, commands: &Commands, steps: usize) {
    for _ in 0..steps {
        sim.step(commands).unwrap();
    }
}

fn assert_same(a: &State, b: &State, what: &str) {
    let bits = |s: &State| -> Vec<u64> {
        s.eta
            .iter()
            .chain(s.nu.iter())
            .chain(s.nu_dot.iter())
            .chain(s.attitude_wxyz.iter())
            .map(|x| x.to_bits())
            .collect()
    };
    assert_eq!(bits(a), bits(b), "{what}: {a:?} != {b:?}");
}

#[test]
fn placed_reset_or_set_mid_run_steps_like_a_fresh_simulator() {
    for name in ["otter", "supply", "remus100"] {
        let eta = Vector6::new(3.0, -2.0, 0.5, 0.05, -0.03, 2.0);
        let nu = Vector6::new(1.2, 0.1, 0.0, 0.01, 0.0, -0.05);

        // Placed after a run of its own (the last step's end attitude is elsewhere).
        let (mut used, commands) = simulator(name);
        run(&mut used, &commands, 150);
        used.place(eta, nu);
        let (mut fresh, _) = simulator(name);
        fresh.set_time_s(used.time_s());
        fresh.place(eta, nu);
        run(&mut used, &commands, 30);
        run(&mut fresh, &commands, 30);
        assert_same(used.state(), fresh.state(), &format!("{name}, placed"));

        // Back to the initial state after a run.
        let (mut used, commands) = simulator(name);
        let (mut fresh, _) = simulator(name);
        run(&mut used, &commands, 150);
        used.reset_state();
        fresh.set_time_s(used.time_s());
        run(&mut used, &commands, 30);
        run(&mut fresh, &commands, 30);
        assert_same(used.state(), fresh.state(), &format!("{name}, reset"));

        // A whole new state given mid-run.
        let (mut used, commands) = simulator(name);
        let (mut fresh, _) = simulator(name);
        run(&mut used, &commands, 150);
        let mut state = State::new(eta, nu);
        state.time_s = 7.0;
        used.set_state(state.clone());
        fresh.set_state(state);
        run(&mut used, &commands, 30);
        run(&mut fresh, &commands, 30);
        assert_same(used.state(), fresh.state(), &format!("{name}, set_state"));
    }
}

#[test]
fn flow_free_thrust_shared_by_the_mid_stages_matches_a_propeller_of_the_same_curve() {
    let v = VesselConfig::from_catalogue("otter").unwrap().unwrap();
    // K n|n| as a propeller: rho D^4 K_T n|n| with rho = D = 1, K_T = K at any advance ratio.
    let mut propellers = v.thrusters.clone();
    for t in &mut propellers {
        let k = match t.curve {
            ThrustCurve::Quadratic { k_ahead, .. } => k_ahead,
            _ => panic!("the Otter's thrusters are quadratic"),
        };
        t.curve = ThrustCurve::Propeller(Propeller {
            diameter_m: 1.0,
            water_density_kg_m3: 1.0,
            kt_bollard: k,
            kt_design: k,
            kq_bollard: 0.0,
            kq_design: 0.0,
            j_design: 1.0,
            wake_fraction: 0.0,
            thrust_deduction: 0.0,
            torque_moment_scale: 0.0,
            advance_speed: AdvanceSpeed::AxialThroughWater,
            speed_per_rps: 1.0,
        });
    }
    let make = |thrusters| {
        Simulator::new(
            v.vessel.clone(),
            thrusters,
            Environment::calm(),
            State::at_rest(),
            0.01,
        )
    };
    let (mut quadratic, mut propeller) = (make(v.thrusters.clone()), make(propellers));
    // Shaft speeds always in transient (time constant 0.1 s): commands change every 0.2 s.
    for k in 0..600 {
        let port = if (k / 20) % 2 == 0 { 100.0 } else { 30.0 };
        let commands = Commands {
            thruster_speed: vec![port, 70.0],
            ..Commands::default()
        };
        quadratic.step(&commands).unwrap();
        propeller.step(&commands).unwrap();
    }
    let (a, b) = (quadratic.state(), propeller.state());
    let scale = 1.0 + a.nu.norm() + a.eta.norm();
    assert!(
        a.nu.norm() > 0.5 && a.eta[5].abs() > 0.1,
        "under way and turning: {a:?}"
    );
    assert!(
        (a.eta - b.eta).norm() < 1e-12 * scale && (a.nu - b.nu).norm() < 1e-12 * scale,
        "quadratic {a:?}\npropeller {b:?}"
    );
}
