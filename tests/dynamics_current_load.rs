//! The zero-speed current coefficients (39)-(41) of a DP-type vessel: the current acts as
//! that load alone, not also through the relative velocity nu_r.

use std::path::Path;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::config::vessel::catalogue;
use vessel_sim::model::simulator::Commands;
use vessel_sim::model::Vector6;

const RHO: f64 = 1025.0;
const A_FC: f64 = 0.3;
const A_LC: f64 = 0.5;
const L_OA: f64 = 2.0;

fn scenario(current_mps: f64, with_current_load: bool) -> Scenario {
    let mut vessel = catalogue("otter_consistent").unwrap().to_string();
    if with_current_load {
        vessel.push_str(&format!(
            "current_load:\n  frontal_area_m2: {A_FC}\n  lateral_area_m2: {A_LC}\n  \
             length_overall_m: {L_OA}\n  water_density_kg_m3: {RHO}\n  symmetric: true\n  \
             rows: [{{angle_deg: 0, cx: -0.07}}, {{angle_deg: 90, cy: 0.6, cn: 0.02}}, \
             {{angle_deg: 180, cx: 0.08}}]\n"
        ));
    }
    let dir = std::env::temp_dir().join(format!(
        "vessel_sim_cl_{}_{with_current_load}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("vessel.yaml"), vessel).unwrap();
    let text = format!(
        "simulation: {{rate_hz: 100}}\nvessel: vessel.yaml\nenvironment:\n  current: {{speed_mps: {current_mps}, direction_to_deg: 90.0}}\n"
    );
    Scenario::from_yaml_str(&text, "s.yaml", Path::new(&dir)).unwrap()
}

#[test]
fn beam_current_load_is_eq_40_and_replaces_the_relative_velocity() {
    let v = 0.5;
    let mut with_load = scenario(v, true).build_simulator().unwrap();
    let out = with_load.step(&Commands::default()).unwrap().clone();
    // Heading north, the water flows east: the flow comes from port (gamma_c = +90 deg),
    // C_Y = 0.6 and C_N = 0.02 from the table, C_X = 0.
    let q = 0.5 * RHO * v * v;
    let expected = Vector6::new(0.0, q * A_LC * 0.6, 0.0, 0.0, 0.0, q * A_LC * L_OA * 0.02);
    assert!(
        (out.loads.current - expected).norm() < 1e-9 * expected.norm(),
        "{:?}",
        out.loads.current
    );
    assert!((out.loads.environment - expected).norm() < 1e-9 * expected.norm());

    // The same first step as a craft in still water pushed by that load: nu_r = nu.
    let mut pushed = scenario(0.0, false).build_simulator().unwrap();
    let commands = Commands {
        tau_body: expected,
        ..Commands::default()
    };
    pushed.step(&commands).unwrap();
    let (a, b) = (with_load.state(), pushed.state());
    assert!((a.nu - b.nu).norm() < 1e-12, "{} vs {}", a.nu, b.nu);
    assert!((a.eta - b.eta).norm() < 1e-12);
    assert!(a.nu[1] > 0.0, "pushed to starboard");

    // Without the coefficients the current acts through nu_r instead: another load.
    let mut relative = scenario(v, false).build_simulator().unwrap();
    let out = relative.step(&Commands::default()).unwrap();
    assert!(out.loads.current[1] > 0.0);
    assert!((out.loads.current - expected).norm() > 1e-3 * expected.norm());
}
