//! Several craft in one sea (model::world, config::fleet): one environment advanced once
//! per step and evaluated at each craft's own position.
//! - Two different hulls put at the same place each step see the same elevation, wind and
//!   current to the last bit, and those are the values of an independent evaluation: the
//!   elevation summed here from the sea's components, wind and current from a separate
//!   single-vessel environment of the same configuration sampled at the same times.
//! - A World of one craft steps bit for bit as that craft's `Simulator` (the default
//!   scenario's sea, wind with gusts, Gauss-Markov current, ramp; a timeline), whether
//!   built from the single form or from a one-item `vessels:` list.
//! - Craft far apart behave each exactly as a single run of it in the same sea (same seed).
//! - The closest point of approach of two craft on crossing straight lines is the one
//!   worked out by hand, and overlaps of the bounding spheres are counted at their onset.
//! - `World::step` allocates nothing.

mod alloc_support;

use std::path::Path;

use vessel_sim::config::fleet::{bounding_radius_m, AnyScenario, FleetScenario};
use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::fleet_timeline::FleetTimeline;
use vessel_sim::io::timeline::Timeline;
use vessel_sim::model::simulator::Commands;
use vessel_sim::model::world::{closest_point_of_approach, World};
use vessel_sim::model::{Vector3, Vector6};

/// The default scenario's environment (wind with NORSOK gusts, a spread JONSWAP sea of
/// 500 components, a Gauss-Markov current, a 10 s ramp).
const ENVIRONMENT: &str = "\
environment:
  ramp_s: 10.0
  wind:
    speed_mps: 6.0
    direction_from_deg: 45.0
    gusts: {spectrum: norsok}
  waves:
    spectrum: jonswap
    hs_m: 1.25
    tp_s: 5.5
    gamma: 3.3
    direction_from_deg: 30.0
    n_frequencies: 100
    spreading: {s: 2.0, n_directions: 5}
  current:
    speed_mps: 0.3
    direction_to_deg: 90.0
    gauss_markov:
      speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.002, min_mps: 0.0, max_mps: 0.6}
";

fn base() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn fleet(text: &str) -> FleetScenario {
    match AnyScenario::from_yaml_str(text, "fleet.yaml", base()).unwrap() {
        AnyScenario::Fleet(f) => f,
        AnyScenario::Single(_) => panic!("expected a fleet"),
    }
}

fn single(text: &str) -> Scenario {
    Scenario::from_yaml_str(text, "single.yaml", base()).unwrap()
}

#[test]
fn two_hulls_at_one_place_see_one_sea() {
    let text = format!(
        "simulation: {{seed: 3}}\n{ENVIRONMENT}vessels:\n  - {{name: otter, vessel: otter_consistent}}\n  - {{name: supply, vessel: supply}}\n"
    );
    let f = fleet(&text);
    let mut world = f.build_world().unwrap();
    // The independent reference: one vessel's own environment of the same configuration.
    let reference_scenario = single(&format!(
        "simulation: {{seed: 3}}\n{ENVIRONMENT}vessel: otter_consistent\n"
    ));
    let mut reference = reference_scenario
        .build_environment(&reference_scenario.environment)
        .unwrap();
    let components = world
        .environment()
        .waves()
        .unwrap()
        .field
        .components()
        .to_vec();
    assert_eq!(components.len(), 500);
    let (mut max_elevation, mut max_wind, mut max_wave_load) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..1500 {
        let t = world.time_s();
        // A common pose on a curved path; different velocities for the two hulls.
        let eta = Vector6::new(
            2.0 * t,
            40.0 * (0.01 * t).sin(),
            0.0,
            0.0,
            0.0,
            0.3 * t.cos(),
        );
        world.place_vessel(0, eta, Vector6::new(2.0, 0.1, 0.0, 0.0, 0.0, 0.01));
        world.place_vessel(1, eta, Vector6::new(-0.5, 0.0, 0.0, 0.0, 0.0, 0.0));
        world.step().unwrap();
        let a = &world.vessel(0).output().environment;
        let b = &world.vessel(1).output().environment;
        assert_eq!(
            a.wave_elevation_m.to_bits(),
            b.wave_elevation_m.to_bits(),
            "step {k}"
        );
        for i in 0..3 {
            assert_eq!(a.wind_ned_mps[i].to_bits(), b.wind_ned_mps[i].to_bits());
            assert_eq!(
                a.current_ned_mps[i].to_bits(),
                b.current_ned_mps[i].to_bits()
            );
        }
        // Against the independent evaluation.
        let r = reference.sample(t, &eta, &Vector6::zeros());
        let ramp = world.environment().ramp_factor(t);
        let zeta: f64 = ramp
            * components
                .iter()
                .map(|c| c.amplitude_m * c.phase_at(t, eta[0], eta[1]).cos())
                .sum::<f64>();
        assert!(
            (a.wave_elevation_m - zeta).abs() <= 1e-12,
            "step {k}: elevation {} against {zeta}",
            a.wave_elevation_m
        );
        assert_eq!(a.wind_ned_mps, r.wind_ned_mps, "step {k}");
        assert_eq!(a.current_ned_mps, r.current_ned_mps, "step {k}");
        max_elevation = max_elevation.max(zeta.abs());
        max_wind = max_wind.max(a.wind_ned_mps.norm());
        let (la, lb) = (
            world.vessel(0).output().loads.waves,
            world.vessel(1).output().loads.waves,
        );
        max_wave_load = max_wave_load.max((la - lb).norm());
    }
    assert!(max_elevation > 0.2, "a sea: {max_elevation} m");
    assert!(max_wind > 5.0, "a wind: {max_wind} m/s");
    assert!(max_wave_load > 1.0, "different hulls, different wave loads");
    // Two hulls on the same spot all the time: one overlap, begun at the first step.
    assert_eq!(world.overlap_count(), 1);
}

/// The default scenario with a timeline, as a single vessel and as a fleet of one.
fn default_with_timeline(fleet_form: bool) -> String {
    let vessel = "vessel: otter_consistent\ninitial: {eta: {north_m: 3, yaw_deg: 20}}\ncommands: {thruster_speed: {port: 60, starboard: 55}}\n";
    let timeline = |name: &str| {
        format!(
            "timeline:\n  - {{at_s: 5, {name}thruster_speed: {{port: 90}}}}\n  - {{at_s: 8, {name}wrench: {{tau: {{n_nm: 20}}, duration_s: 3}}}}\n  - {{at_s: 12, wind: {{speed_mps: 10, direction_from_deg: 200, gusts: {{spectrum: harris}}}}}}\n  - {{at_s: 15, {name}fail_thrusters: [starboard]}}\n"
        )
    };
    if fleet_form {
        format!(
            "simulation: {{seed: 9}}\n{ENVIRONMENT}vessels:\n  - name: alpha\n    vessel: otter_consistent\n    initial: {{eta: {{north_m: 3, yaw_deg: 20}}}}\n    commands: {{thruster_speed: {{port: 60, starboard: 55}}}}\n{}",
            timeline("vessel: alpha, ")
        )
    } else {
        format!(
            "simulation: {{seed: 9}}\n{ENVIRONMENT}{vessel}{}",
            timeline("")
        )
    }
}

#[test]
fn a_world_of_one_steps_as_its_simulator() {
    let scenario = single(&default_with_timeline(false));
    for fleet in [
        FleetScenario::from_single(scenario.clone()),
        fleet(&default_with_timeline(true)),
    ] {
        let mut world = fleet.build_world().unwrap();
        let mut fleet_timeline = FleetTimeline::new(&fleet);
        let mut held = vec![fleet.members[0].scenario.initial_commands()];
        let mut fleet_env = fleet.environment.clone();
        let mut sim = scenario.build_simulator().unwrap();
        let mut timeline = Timeline::new(&scenario);
        let mut commands = scenario.initial_commands();
        let mut env_cfg = scenario.environment.clone();
        for k in 0..2500 {
            timeline
                .apply(
                    sim.time_s(),
                    &mut commands,
                    &mut sim,
                    &mut env_cfg,
                    &scenario,
                )
                .unwrap();
            sim.step(&commands).unwrap();
            fleet_timeline
                .apply(
                    world.time_s(),
                    &mut held,
                    &mut world,
                    &mut fleet_env,
                    &fleet,
                )
                .unwrap();
            world.set_commands(0, &held[0]);
            world.step().unwrap();
            assert_eq!(world.vessel(0).state(), sim.state(), "step {k}");
            assert_eq!(world.vessel(0).output(), sim.last_output(), "step {k}");
        }
        assert_eq!(fleet_env, env_cfg);
        let s = sim.state();
        assert!(
            (s.eta[0] - 3.0).hypot(s.eta[1]) > 10.0,
            "it sailed: {}",
            s.eta
        );
        assert!(sim.last_output().loads.waves.norm() > 0.0);
    }
}

#[test]
fn craft_far_apart_sail_as_single_runs_in_the_same_sea() {
    // Three craft kilometres apart, each with commands of its own.
    let craft = [
        (
            "a",
            "otter_consistent",
            0.0,
            0.0,
            0.0,
            "{port: 80, starboard: 80}",
        ),
        (
            "b",
            "otter_consistent",
            3000.0,
            -2000.0,
            120.0,
            "{port: 40, starboard: 70}",
        ),
        ("c", "supply", -2500.0, 4000.0, 250.0, "{}"),
    ];
    let mut text = format!("simulation: {{seed: 21}}\n{ENVIRONMENT}vessels:\n");
    for (name, vessel, n, e, yaw, speed) in craft {
        text += &format!(
            "  - {{name: {name}, vessel: {vessel}, initial: {{eta: {{north_m: {n}, east_m: {e}, yaw_deg: {yaw}}}}}, commands: {{thruster_speed: {speed}}}}}\n"
        );
    }
    let f = fleet(&text);
    let mut world = f.build_world().unwrap();
    // The two Otters share one copy of their RAO tables; the supply vessel has its own.
    let raos = |i: usize| world.vessel(i).hull().raos().unwrap().clone();
    assert!(std::sync::Arc::ptr_eq(&raos(0), &raos(1)));
    assert!(!std::sync::Arc::ptr_eq(&raos(0), &raos(2)));
    let mut singles: Vec<_> = craft
        .iter()
        .map(|(_, vessel, n, e, yaw, speed)| {
            let s = single(&format!(
                "simulation: {{seed: 21}}\n{ENVIRONMENT}vessel: {vessel}\ninitial: {{eta: {{north_m: {n}, east_m: {e}, yaw_deg: {yaw}}}}}\ncommands: {{thruster_speed: {speed}}}\n"
            ));
            (s.build_simulator().unwrap(), s.initial_commands())
        })
        .collect();
    for k in 0..1000 {
        world.step().unwrap();
        for (i, (sim, commands)) in singles.iter_mut().enumerate() {
            sim.step(commands).unwrap();
            assert_eq!(world.vessel(i).state(), sim.state(), "craft {i}, step {k}");
            assert_eq!(
                world.vessel(i).output(),
                sim.last_output(),
                "craft {i}, step {k}"
            );
        }
    }
    assert_eq!(world.overlap_count(), 0);
    let e = world.encounter(0, 1).unwrap();
    assert!(e.distance_m > 3000.0 && e.clearance_m > 3000.0);
}

#[test]
fn closest_point_of_approach_of_two_crossing_craft() {
    // A sails east at 2 m/s from 100 m west of the origin; B north at 2 m/s from 80 m south.
    // p = p_B - p_A = (-80, 100), v = v_B - v_A = (2, -2): t_cpa = -p.v / |v|^2 = 360 / 8
    // = 45 s, and then p + v t = (10, 10): d_cpa = 10 sqrt(2) m.
    let (t, d) = closest_point_of_approach(
        &Vector3::new(0.0, -100.0, 0.0),
        &Vector3::new(0.0, 2.0, 0.0),
        &Vector3::new(-80.0, 0.0, 0.0),
        &Vector3::new(2.0, 0.0, 0.0),
    );
    assert!((t - 45.0).abs() < 1e-12 && (d - 200f64.sqrt()).abs() < 1e-12);
    // Moving apart: the CPA is now.
    let (t, d) = closest_point_of_approach(
        &Vector3::zeros(),
        &Vector3::new(-1.0, 0.0, 0.0),
        &Vector3::new(10.0, 0.0, 0.0),
        &Vector3::new(1.0, 0.0, 0.0),
    );
    assert_eq!((t, d), (0.0, 10.0));

    // The same geometry in a World, in calm water: headings and BODY velocities give the
    // velocities over ground.
    let text = "vessels:\n  - {name: a, vessel: otter_consistent, bounding_radius_m: 1.5, initial: {eta: {east_m: -100, yaw_deg: 90}, nu: {u_mps: 2}}}\n  - {name: b, vessel: otter_consistent, bounding_radius_m: 2.0, initial: {eta: {north_m: -80}, nu: {u_mps: 2}}}\n  - {name: c, vessel: otter_consistent, initial: {eta: {north_m: 500}}}\n";
    let f = fleet(text);
    let mut world = f.build_world().unwrap();
    let e = *world.encounter(0, 1).unwrap();
    assert!((e.t_cpa_s - 45.0).abs() < 1e-9, "{e:?}");
    assert!((e.d_cpa_m - 200f64.sqrt()).abs() < 1e-9, "{e:?}");
    assert!((e.cpa_clearance_m - (200f64.sqrt() - 3.5)).abs() < 1e-9);
    assert!((e.distance_m - (80f64.powi(2) + 100f64.powi(2)).sqrt()).abs() < 1e-9);
    assert_eq!(world.vessel(0).nearest(), Some(0), "a's nearest is b");
    // c's radius from the Otter's pontoons: the corner (1.2, 0.48875, 0.104) m from CO.
    let otter = &f.members[2].scenario.vessel.config;
    let r = (1.2f64.powi(2) + 0.48875f64.powi(2) + 0.104f64.powi(2)).sqrt();
    assert!((bounding_radius_m(otter) - r).abs() < 1e-12);
    assert!((world.vessel(2).bounding_radius_m() - r).abs() < 1e-12);

    // Overlaps: counted when they begin, not while they last.
    world.place_vessel(
        1,
        Vector6::new(0.5, -100.0, 0.0, 0.0, 0.0, 0.0),
        Vector6::zeros(),
    );
    assert_eq!(world.overlap_count(), 0, "a placement is not a step");
    world.step().unwrap();
    world.step().unwrap();
    assert_eq!(world.overlap_count(), 1);
    assert!(world.encounter(1, 0).unwrap().overlapping);
    world.place_vessel(
        1,
        Vector6::new(50.0, -100.0, 0.0, 0.0, 0.0, 0.0),
        Vector6::zeros(),
    );
    world.step().unwrap();
    world.place_vessel(
        1,
        Vector6::new(3.0, -100.0, 0.0, 0.0, 0.0, 0.0),
        Vector6::zeros(),
    );
    world.step().unwrap();
    assert_eq!(world.overlap_count(), 2);
    assert_eq!(world.vessel(0).overlap_count(), 2);
    assert_eq!(world.vessel(2).overlap_count(), 0);
    assert_eq!(world.encounter(0, 1).unwrap().overlaps, 2);
}

#[test]
fn a_world_step_does_not_allocate() {
    let mut text = format!("simulation: {{seed: 2}}\n{ENVIRONMENT}vessels:\n");
    for i in 0..4 {
        text += &format!(
            "  - {{name: v{i}, vessel: otter_consistent, initial: {{eta: {{north_m: {}}}}}, commands: {{thruster_speed: {{port: 70}}}}}}\n",
            10 * i
        );
    }
    let f = fleet(&text);
    let mut world: World = f.build_world().unwrap();
    let mut held: Vec<Commands> = f
        .members
        .iter()
        .map(|m| m.scenario.initial_commands())
        .collect();
    let mut timeline = FleetTimeline::new(&f);
    let mut env = f.environment.clone();
    world.step().unwrap();
    let (_, n) = alloc_support::count_allocations(|| {
        for _ in 0..200 {
            world.step().unwrap();
        }
    });
    assert_eq!(n, 0, "allocations in 200 steps of 4 craft");
    let (_, n) = alloc_support::count_allocations(|| {
        for _ in 0..200 {
            timeline
                .apply(world.time_s(), &mut held, &mut world, &mut env, &f)
                .unwrap();
            for (i, c) in held.iter().enumerate() {
                world.set_commands(i, c);
            }
        }
    });
    assert_eq!(
        n, 0,
        "allocations in 200 ticks of the timeline and commands"
    );
}
