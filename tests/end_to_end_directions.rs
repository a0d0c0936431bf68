//! Directions and signs end to end: scenario YAML -> config -> environment -> simulator ->
//! batch CSV, against physical expectations (physics.md sections 1, 3, 4, 5).
//!
//! YAML conventions (config/environment.rs): wind and waves give where they come FROM,
//! the current where it flows TO, degrees clockwise from North. NED world, FRD body.
//! Every check below flips if one of those conventions (or a BODY/NED rotation) flips.

use std::path::Path;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::io::batch;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::vessel::Restoring;
use vessel_sim::model::Vector6;

mod dynamics_support;
use dynamics_support::{parse_csv, reference_dir, Table};

const RHO_WATER: f64 = 1025.0;
const G: f64 = 9.81;

fn scenario(text: &str) -> Scenario {
    Scenario::from_yaml_str(text, "s.yaml", Path::new(".")).unwrap()
}

fn simulator(text: &str) -> Simulator {
    scenario(text).build_simulator().unwrap()
}

/// A scenario on `vessel` at rest, heading `yaw_deg`, with `environment` (YAML mapping).
fn yaml(vessel: &str, rate_hz: f64, yaw_deg: f64, environment: &str) -> String {
    format!(
        "simulation: {{rate_hz: {rate_hz}, seed: 3}}\nvessel: {vessel}\n\
         initial:\n  eta: {{yaw_deg: {yaw_deg}}}\nenvironment:\n{environment}"
    )
}

/// The CSV of a batch run.
fn batch_csv(s: &Scenario, duration_s: f64, every: usize) -> Table<f64> {
    let mut buf = Vec::new();
    batch::run(s, duration_s, every, &mut buf).unwrap();
    parse_csv(&String::from_utf8(buf).unwrap(), "batch output").unwrap()
}

/// Step a vessel held at `eta` (velocity zero, heading fixed) for `n` steps; returns each
/// step's output (loads, elevation). Resetting the state each step keeps the heading and
/// position exactly, so the loads are those of a moored/held hull.
fn held_outputs(
    sim: &mut Simulator,
    eta: Vector6,
    n: usize,
) -> Vec<vessel_sim::model::simulator::StepOutput> {
    let h = sim.step_s();
    (0..n)
        .map(|k| {
            let mut st = State::new(eta, Vector6::zeros());
            st.time_s = k as f64 * h;
            sim.set_state(st);
            sim.step(&Commands::default()).unwrap().clone()
        })
        .collect()
}

fn eta_heading(yaw_deg: f64) -> Vector6 {
    Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, yaw_deg.to_radians())
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = (mean(a), mean(b));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Least-squares slope of y on x (through the means).
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

// ---------------------------------------------------------------------------------------
// 1. Wind: FROM direction, load signs in BODY, drift over ground, wind velocity columns.

/// Wind load on a vessel at rest, heading `yaw_deg`, wind 15 m/s from `from_deg`.
fn wind_load(vessel: &str, yaw_deg: f64, from_deg: f64) -> Vector6 {
    let env = format!("  wind: {{speed_mps: 15.0, direction_from_deg: {from_deg}}}\n");
    let mut sim = simulator(&yaml(vessel, 10.0, yaw_deg, &env));
    sim.step(&Commands::default()).unwrap().loads.wind
}

#[test]
fn head_wind_pushes_astern_and_beam_winds_push_to_lee() {
    for vessel in ["supply", "otter_consistent"] {
        // Heading North, wind from North: head wind, X < 0; no side force by symmetry.
        let w = wind_load(vessel, 0.0, 0.0);
        assert!(w[0] < 0.0, "{vessel}: head wind X = {}", w[0]);
        assert!(
            w[1].abs() < 1e-6 * w[0].abs(),
            "{vessel}: head wind Y = {}",
            w[1]
        );
        // Heading North, wind from East (starboard beam): pushed to port, Y < 0.
        let w = wind_load(vessel, 0.0, 90.0);
        assert!(w[1] < 0.0, "{vessel}: wind from starboard Y = {}", w[1]);
        println!("{vessel}: wind from starboard {w:?}");
        assert!(w[1].abs() > 5.0 * w[0].abs(), "{vessel}: beam wind {w:?}");
        // The sail area is above the waterline (z < 0): the wind heels the hull to lee,
        // K = -z_c Y with the sign of Y (port side down here).
        assert!(
            w[3] < 0.0,
            "{vessel}: wind from starboard heels to port, K = {}",
            w[3]
        );
        // Heading East, wind from North (port beam): pushed South = starboard, Y > 0.
        let w = wind_load(vessel, 90.0, 0.0);
        assert!(w[1] > 0.0, "{vessel}: wind from port Y = {}", w[1]);
        // Heading South, wind from North: following wind, X > 0.
        let w = wind_load(vessel, 180.0, 0.0);
        assert!(w[0] > 0.0, "{vessel}: following wind X = {}", w[0]);
        // Heading North, wind from West: port beam, Y > 0; mirror of from East.
        let e = wind_load(vessel, 0.0, 90.0);
        let wst = wind_load(vessel, 0.0, 270.0);
        assert!(
            (wst[1] + e[1]).abs() < 1e-9 * e[1].abs() && (wst[5] + e[5]).abs() <= 1e-9 * e[1].abs(),
            "{vessel}: port/starboard mirror {wst:?} vs {e:?}"
        );
    }
}

#[test]
fn wind_drives_the_vessel_downwind_and_the_csv_shows_where_the_air_goes() {
    // (yaw, from) -> expected unit drift direction over ground (N, E) = where the air goes.
    for (yaw, from) in [(0.0f64, 0.0f64), (0.0, 90.0), (90.0, 0.0), (45.0, 225.0)] {
        let env = format!("  wind: {{speed_mps: 15.0, direction_from_deg: {from}}}\n");
        let s = scenario(&yaml("otter_consistent", 20.0, yaw, &env));
        let h = batch_csv(&s, 20.0, 20);
        let rows = &h.rows;
        let last = rows.last().unwrap();
        let to = (from + 180.0).to_radians();
        let (tn, te) = (to.cos(), to.sin());
        // Wind velocity columns: the air moves TO (opposite of FROM), at 15 m/s.
        let (wn, we) = (last[h.col("wind_vel_N")], last[h.col("wind_vel_E")]);
        assert!(
            (wn - 15.0 * tn).abs() < 1e-9 && (we - 15.0 * te).abs() < 1e-9,
            "yaw {yaw} from {from}: wind_vel ({wn}, {we})"
        );
        // Displacement over ground after 20 s: downwind, mostly.
        let (dn, de) = (last[h.col("N")], last[h.col("E")]);
        let d = (dn * dn + de * de).sqrt();
        let along = (dn * tn + de * te) / d;
        println!("wind yaw {yaw} from {from}: moved {d:.2} m, cos to downwind {along:.4}");
        assert!(d > 0.5, "yaw {yaw} from {from}: moved only {d} m");
        assert!(
            along > 0.7,
            "yaw {yaw} from {from}: moved ({dn:.2}, {de:.2}) m, cos to downwind {along:.3}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// 2. Current: TO direction; a free vessel is carried with the water.

#[test]
fn a_free_vessel_is_carried_toward_where_the_current_flows() {
    for (to, yaw) in [(90.0f64, 0.0), (90.0, 135.0), (200.0, 90.0)] {
        let env = format!("  current: {{speed_mps: 0.5, direction_to_deg: {to}}}\n");
        let s = scenario(&yaml("otter_consistent", 20.0, yaw, &env));
        let h = batch_csv(&s, 200.0, 20);
        let rows = &h.rows;
        let (a, b) = (&rows[rows.len() - 11], &rows[rows.len() - 1]);
        let dt = b[0] - a[0];
        let (vn, ve) = (
            (b[h.col("N")] - a[h.col("N")]) / dt,
            (b[h.col("E")] - a[h.col("E")]) / dt,
        );
        let tor = to.to_radians();
        let (cn, ce) = (b[h.col("current_vel_N")], b[h.col("current_vel_E")]);
        assert!(
            (cn - 0.5 * tor.cos()).abs() < 1e-9 && (ce - 0.5 * tor.sin()).abs() < 1e-9,
            "to {to}: current_vel ({cn}, {ce})"
        );
        let err = ((vn - cn).powi(2) + (ve - ce).powi(2)).sqrt();
        println!("current to {to} yaw {yaw}: ground ({vn:.5}, {ve:.5}), error {err:.2e} m/s");
        assert!(
            err < 0.02 * 0.5,
            "to {to} yaw {yaw}: ground velocity ({vn:.4}, {ve:.4}) vs current ({cn:.4}, {ce:.4})"
        );
    }
    // The plain case of the brief: to East, current_vel_E > 0 and the craft moves East.
    let env = "  current: {speed_mps: 0.5, direction_to_deg: 90.0}\n";
    let s = scenario(&yaml("otter_consistent", 20.0, 0.0, env));
    let h = batch_csv(&s, 100.0, 20);
    let rows = &h.rows;
    let last = rows.last().unwrap();
    assert!(last[h.col("current_vel_E")] > 0.49);
    assert!(last[h.col("E")] > 40.0, "E = {}", last[h.col("E")]);
    assert!(last[h.col("N")].abs() < 1.0, "N = {}", last[h.col("N")]);
}

// ---------------------------------------------------------------------------------------
// 3. Second-order drift: FROM direction of the waves; drift pushes along the travel.

/// MSS's supply-vessel mean drift table (reference copy): F2[dof][freq][heading] in N/m^2,
/// frequencies (rad/s) and headings (rad, 0 = following, pi = head sea).
struct MssDrift {
    w: Vec<f64>,
    headings: Vec<f64>,
    amp: Vec<Vec<Vec<f64>>>,
}

fn mss_drift() -> MssDrift {
    let path = reference_dir().join("raos/mss_supply_veres/supply_mss_vessel.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let flat = |x: &serde_json::Value| -> Vec<f64> {
        let mut out = Vec::new();
        let mut stack = vec![x];
        while let Some(y) = stack.pop() {
            match y {
                serde_json::Value::Array(a) => stack.extend(a.iter().rev()),
                n => out.push(n.as_f64().unwrap()),
            }
        }
        out
    };
    let amp = v["driftfrc"]["amp"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d.as_array().unwrap().iter().map(&flat).collect())
        .collect();
    MssDrift {
        w: flat(&v["driftfrc"]["w"]),
        headings: flat(&v["headings_rad"]),
        amp,
    }
}

impl MssDrift {
    /// F2 at a tabulated heading (index j), linear in omega, end values held.
    fn at(&self, dof: usize, omega: f64, j: usize) -> f64 {
        let w = &self.w;
        if omega <= w[0] {
            return self.amp[dof][0][j];
        }
        if omega >= w[w.len() - 1] {
            return self.amp[dof][w.len() - 1][j];
        }
        let i = w.iter().rposition(|x| *x <= omega).unwrap();
        let t = (omega - w[i]) / (w[i + 1] - w[i]);
        (1.0 - t) * self.amp[dof][i][j] + t * self.amp[dof][i + 1][j]
    }
}

/// Mean drift load (BODY) on the supply vessel held at heading `yaw_deg`, waves from
/// `from_deg`, over 900 s at 10 Hz; and the expected mean sum_k F2(omega_k, beta) A_k^2
/// from the MSS reference table when beta falls on a tabulated heading.
fn mean_drift(yaw_deg: f64, from_deg: f64) -> (Vector6, Option<Vector6>) {
    let env = format!(
        "  waves: {{spectrum: jonswap, hs_m: 3.0, tp_s: 9.0, direction_from_deg: {from_deg}, n_frequencies: 20}}\n"
    );
    let mut sim = simulator(&yaml("supply", 10.0, yaw_deg, &env));
    let out = held_outputs(&mut sim, eta_heading(yaw_deg), 9000);
    let mut m = Vector6::zeros();
    for o in &out {
        m += o.loads.drift;
    }
    m /= out.len() as f64;
    // beta = direction of travel - heading, in [0, 360).
    let beta_deg = (from_deg + 180.0 - yaw_deg).rem_euclid(360.0);
    let table = mss_drift();
    let expected = table
        .headings
        .iter()
        .position(|b| (b.to_degrees() - beta_deg).abs() < 1e-6)
        .map(|j| {
            let mut e = Vector6::zeros();
            for c in sim.environment().waves().unwrap().field.components() {
                // MSS DOF cells: surge, sway, yaw (the others are zero).
                for (cell, dof) in [(0, 0), (1, 1), (2, 5)] {
                    e[dof] += table.at(cell, c.omega_rad_s, j) * c.amplitude_m.powi(2);
                }
            }
            e
        });
    (m, expected)
}

fn assert_matches_table(what: &str, got: &Vector6, expected: &Option<Vector6>, dof: usize) {
    let e = expected.unwrap_or_else(|| panic!("{what}: heading not tabulated"))[dof];
    println!(
        "{what}: mean drift[{dof}] {:.0} N, table {e:.0} N, ratio {:.4}",
        got[dof],
        got[dof] / e
    );
    assert!(
        (got[dof] - e).abs() < 0.1 * e.abs(),
        "{what}: mean drift[{dof}] {} vs table sum F2 A^2 {e}",
        got[dof]
    );
}

#[test]
fn mean_wave_drift_pushes_the_hull_the_way_the_waves_travel() {
    // Head sea (from North, heading North, beta = 180): pushed astern.
    let (head, e) = mean_drift(0.0, 0.0);
    assert!(head[0] < 0.0, "head sea mean drift X = {}", head[0]);
    assert!(head[1].abs() < 0.05 * head[0].abs(), "head sea Y {head:?}");
    assert_matches_table("head sea", &head, &e, 0);
    // Beam sea from starboard (from East, heading North, beta = 270): pushed to port =
    // West, Y < 0.
    let (beam_stbd, e) = mean_drift(0.0, 90.0);
    assert!(
        beam_stbd[1] < 0.0,
        "beam sea from East Y = {}",
        beam_stbd[1]
    );
    assert!(
        beam_stbd[1].abs() > 3.0 * beam_stbd[0].abs(),
        "{beam_stbd:?}"
    );
    assert_matches_table("beam sea from East", &beam_stbd, &e, 1);
    // Beam sea from port (from West, heading North, beta = 90): Y > 0, the mirror image.
    let (beam_port, _) = mean_drift(0.0, 270.0);
    assert!(
        beam_port[1] > 0.0,
        "beam sea from West Y = {}",
        beam_port[1]
    );
    assert!((beam_port[1] + beam_stbd[1]).abs() < 0.02 * beam_stbd[1].abs());
    // Following quartering seas (from North, heading 150 or 210 deg: waves travel South,
    // beta = 30 or 330 deg): pushed ahead, and toward the side the waves go to
    // (starboard for 150: South is to starboard of heading 150).
    let (q150, e) = mean_drift(150.0, 0.0);
    assert!(
        q150[0] > 0.0 && q150[1] > 0.0,
        "heading 150, waves to South: {q150:?}"
    );
    assert_matches_table("quartering 30", &q150, &e, 0);
    let (q210, _) = mean_drift(210.0, 0.0);
    assert!(
        q210[0] > 0.0 && q210[1] < 0.0,
        "heading 210, waves to South: {q210:?}"
    );
    // Oblique: in NED the mean drift has a positive component along the travel direction.
    for (yaw, from) in [(30.0, 100.0), (200.0, 340.0), (-60.0, 45.0)] {
        let (d, _) = mean_drift(yaw, from);
        let psi = yaw.to_radians();
        let (fn_, fe) = (
            psi.cos() * d[0] - psi.sin() * d[1],
            psi.sin() * d[0] + psi.cos() * d[1],
        );
        let to = (from + 180.0).to_radians();
        let along = fn_ * to.cos() + fe * to.sin();
        println!(
            "drift yaw {yaw} from {from}: cos to travel {:.3}",
            along / fn_.hypot(fe)
        );
        assert!(
            along > 0.3 * (fn_.hypot(fe)),
            "yaw {yaw} from {from}: drift NED ({fn_:.0}, {fe:.0}) N"
        );
    }
}

/// The MSS/VERES table itself has, at exactly beta = 0 (following sea), a NEGATIVE surge
/// drift over the wave band (e.g. -23 kN/m^2 at 0.74 rad/s; MSS reads VERES's "added
/// resistance" file, likely a resistance whatever the heading), where the waves' momentum
/// would push the hull ahead (and the 30 deg column does: positive). The simulator carries
/// the table as it is: the test pins that it is read at the right heading (beta = 0 from
/// a vessel heading South in waves from North), not that the data is physical.
#[test]
fn following_sea_reads_the_tables_beta_zero_column() {
    let (follow, e) = mean_drift(180.0, 0.0);
    assert_matches_table("following sea", &follow, &e, 0);
    assert!(follow[1].abs() < 0.05 * follow[0].abs(), "{follow:?}");
}

// ---------------------------------------------------------------------------------------
// 4. and 5. First-order Froude-Krylov loads on the Otter in long waves.

/// A long-crested sea of long waves (Tp 8 s, ~100 m against a 2 m hull), few components.
fn long_sea(from_deg: f64) -> String {
    format!(
        "  waves: {{spectrum: jonswap, hs_m: 1.0, tp_s: 8.0, direction_from_deg: {from_deg}, \
         n_frequencies: 12, omega_min_rad_s: 0.6, omega_max_rad_s: 1.0}}\n"
    )
}

#[test]
fn heave_force_is_upward_under_a_crest() {
    for (yaw, from) in [(0.0, 0.0), (0.0, 270.0), (120.0, 45.0)] {
        let mut sim = simulator(&yaml("otter_consistent", 10.0, yaw, &long_sea(from)));
        let g33 = match &sim.vessel().restoring {
            Restoring::Surface { g } => g[(2, 2)],
            _ => panic!("Otter has a surface G"),
        };
        let out = held_outputs(&mut sim, eta_heading(yaw), 3000);
        let zeta: Vec<f64> = out.iter().map(|o| o.environment.wave_elevation_m).collect();
        let z: Vec<f64> = out.iter().map(|o| o.loads.waves[2]).collect();
        let r = correlation(&zeta, &z);
        assert!(r < -0.99, "yaw {yaw} from {from}: corr(zeta, Z) = {r}");
        // Long waves: Z -> -rho g A_wp zeta, the hydrostatic G33 on the wave's surface
        // (pressure decays as e^{-k T} over the draft: a few % less).
        let k = slope(&zeta, &z) / -g33;
        println!("heave yaw {yaw} from {from}: corr {r:.5}, slope/(-G33) {k:.4}");
        assert!(
            (0.9..1.0).contains(&k),
            "yaw {yaw} from {from}: dZ/dzeta = {k} x (-G33)"
        );
    }
}

#[test]
fn sway_force_pushes_down_the_wave_slope_in_a_beam_sea() {
    // Beam sea from port: from West on a vessel heading North, so the waves travel East
    // = toward starboard (beta = 90 deg). The incident pressure p = rho g zeta e^{-kz}
    // acts on the port side (normal -y) and the starboard side (normal +y):
    // F_y = -int p n_y dS ~ -rho g V d(zeta)/dy, pushing from the high side to the low
    // side. With zeta = A cos(w t - k y + e), -d(zeta)/dy = -A k sin(.) = (1/c) d(zeta)/dt:
    // the sway force is positive (toward starboard, the way the waves go) while the
    // surface rises at the hull, in quadrature with the elevation.
    let mut sim = simulator(&yaml("otter_consistent", 10.0, 0.0, &long_sea(270.0)));
    let volume = sim.vessel().rigid_body.mass_kg / RHO_WATER;
    let out = held_outputs(&mut sim, eta_heading(0.0), 3000);
    let field = &sim.environment().waves().unwrap().field;
    let h = sim.step_s();
    let de = 0.01; // m, for the slope by central difference
    let mut minus_slope = Vec::new();
    let mut rising = Vec::new();
    let mut y = Vec::new();
    let mut zeta = Vec::new();
    for (k, o) in out.iter().enumerate() {
        let t = k as f64 * h;
        minus_slope
            .push(-(field.elevation(t, 0.0, de) - field.elevation(t, 0.0, -de)) / (2.0 * de));
        rising.push(
            (field.elevation(t + 1e-3, 0.0, 0.0) - field.elevation(t - 1e-3, 0.0, 0.0)) / 2e-3,
        );
        y.push(o.loads.waves[1]);
        zeta.push(o.environment.wave_elevation_m);
    }
    let r = correlation(&minus_slope, &y);
    assert!(r > 0.99, "corr(-dzeta/dE, Y) = {r}");
    let r_rise = correlation(&rising, &y);
    assert!(r_rise > 0.95, "corr(dzeta/dt, Y) = {r_rise}");
    let r_zeta = correlation(&zeta, &y);
    assert!(
        r_zeta.abs() < 0.2,
        "sway in quadrature with elevation: corr {r_zeta}"
    );
    // Magnitude: rho g V per unit slope (long waves; e^{-kz} over the draft: a few % less).
    let k = slope(&minus_slope, &y) / (RHO_WATER * G * volume);
    println!("sway: corr(-slope) {r:.5}, corr(dzeta/dt) {r_rise:.5}, corr(zeta) {r_zeta:.4}, slope/(rho g V) {k:.4}");
    assert!((0.9..1.02).contains(&k), "dY/d(-slope) = {k} x rho g V");
    // Same sea from East (beam sea from starboard): the sign of the relation holds, the
    // force still pushes down-slope; in time it is now opposite to d(zeta)/dt.
    let mut sim = simulator(&yaml("otter_consistent", 10.0, 0.0, &long_sea(90.0)));
    let out = held_outputs(&mut sim, eta_heading(0.0), 3000);
    let field = &sim.environment().waves().unwrap().field;
    let mut minus_slope = Vec::new();
    let mut rising = Vec::new();
    let mut y = Vec::new();
    for (k, o) in out.iter().enumerate() {
        let t = k as f64 * h;
        minus_slope
            .push(-(field.elevation(t, 0.0, de) - field.elevation(t, 0.0, -de)) / (2.0 * de));
        rising.push(
            (field.elevation(t + 1e-3, 0.0, 0.0) - field.elevation(t - 1e-3, 0.0, 0.0)) / 2e-3,
        );
        y.push(o.loads.waves[1]);
    }
    assert!(correlation(&minus_slope, &y) > 0.99);
    assert!(correlation(&rising, &y) < -0.95);
}
