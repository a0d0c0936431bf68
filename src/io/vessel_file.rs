//! `vessel-sim vessel clarke83 --length-m L --beam-m B --draft-m T --block-coefficient Cb
//! [--speed-mps U] [--name NAME] [--out FILE]`: a complete, commented vessel file for a ship
//! known only by its main dimensions. Surge, sway and yaw are Clarke, Gedling and Hine's
//! (1983) linear manoeuvring model at the design speed U (model::vessel::clarke83); heave,
//! roll and pitch, the rudder and the propeller are sized from the dimensions by the
//! estimates each line of the file names.

use std::fmt::Write as _;

use crate::model::vessel::clarke83::{clarke83, yaw_radius_of_gyration_m, MainDimensions};

pub const USAGE: &str = "usage: vessel-sim vessel clarke83 --length-m L --beam-m B --draft-m T --block-coefficient Cb [--speed-mps U] [--name NAME] [--out FILE]";

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

/// The generators of `vessel-sim vessel`.
pub const GENERATORS: &[&str] = &["clarke83"];

/// Entry point of `vessel-sim vessel ...` (the arguments after `vessel`).
pub fn main(argv: &[String]) -> Result<(), String> {
    use crate::io::cli;
    match argv.first().map(String::as_str) {
        Some("clarke83") => {}
        Some(other) => {
            let hint = cli::closest(other, GENERATORS.iter().copied())
                .map(|g| format!("\n  did you mean '{g}'?"))
                .unwrap_or_default();
            return Err(format!(
                "unknown generator '{other}' (the generators: {}){hint}\n  {}",
                GENERATORS.join(", "),
                cli::see_help("vessel")
            ));
        }
        None => {
            return Err(format!(
                "which generator? ({})\n  {}",
                GENERATORS.join(", "),
                cli::see_help("vessel")
            ))
        }
    }
    let command = "vessel clarke83";
    let mut dims = [None; 4];
    let keys = ["--length-m", "--beam-m", "--draft-m", "--block-coefficient"];
    let (mut speed, mut name, mut out) = (None, "clarke83_ship".to_string(), None);
    let mut it = argv[1..].iter();
    while let Some(k) = it.next() {
        // Which dimension, or None for the other options; an unknown one before its value.
        let dim = match k.as_str() {
            "--speed-mps" | "--name" | "--out" => None,
            s => Some(
                keys.iter()
                    .position(|key| *key == s)
                    .ok_or_else(|| cli::unexpected(command, k, &cli::options_in(USAGE)))?,
            ),
        };
        let what = match k.as_str() {
            "--name" => "NAME",
            "--out" => "FILE",
            _ => "a number",
        };
        let v = cli::value(command, k, what, &mut it)?;
        let number = || -> Result<f64, String> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{k}: expected a number, got `{v}`"))
        };
        match (dim, k.as_str()) {
            (Some(i), _) => dims[i] = Some(number()?),
            (None, "--speed-mps") => speed = Some(number()?),
            (None, "--name") => name = v.clone(),
            (None, _) => out = Some(v.clone()),
        }
    }
    let mut d = [0.0; 4];
    for (i, key) in keys.iter().enumerate() {
        d[i] = dims[i].ok_or_else(|| {
            format!(
                "missing {key}\n  {}",
                crate::io::cli::see_help("vessel clarke83")
            )
        })?;
    }
    let dims = MainDimensions {
        length_m: d[0],
        beam_m: d[1],
        draft_m: d[2],
        block_coefficient: d[3],
    };
    let text = clarke83_vessel_yaml(&dims, speed, &name)?;
    // The file must load as any vessel file does (ranges, positive definiteness).
    crate::config::vessel::VesselConfig::from_yaml_str(
        &text,
        "generated",
        std::path::Path::new("."),
    )
    .map_err(|e| format!("the generated file does not load: {e}"))?;
    match out {
        Some(path) => std::fs::write(&path, text).map_err(|e| format!("{path}: {e}")),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// The vessel file's text for a ship of `dims` at design speed `speed_mps` (default Froude
/// number 0.2: U = 0.2 sqrt(g L)).
pub fn clarke83_vessel_yaml(
    dims: &MainDimensions,
    speed_mps: Option<f64>,
    name: &str,
) -> Result<String, String> {
    let MainDimensions {
        length_m: l,
        beam_m: b,
        draft_m: t,
        block_coefficient: cb,
    } = *dims;
    for (key, v, lo, hi) in [
        ("--length-m", l, 1.0, 500.0),
        ("--beam-m", b, 0.2, 150.0),
        ("--draft-m", t, 0.05, 30.0),
        ("--block-coefficient", cb, 0.3, 0.95),
    ] {
        if !(v.is_finite() && v >= lo && v <= hi) {
            return Err(format!("{key}: expected {lo} to {hi}, got {v}"));
        }
    }
    // Clarke's regressions come from ship models: L/B 4-10, B/T 1.4-5 roughly.
    if !(3.0..=12.0).contains(&(l / b)) || !(1.0..=6.0).contains(&(b / t)) {
        return Err(format!(
            "expected a ship's proportions (L/B 3-12, B/T 1-6), got L/B = {:.2}, B/T = {:.2}",
            l / b,
            b / t
        ));
    }
    let u = speed_mps.unwrap_or(0.2 * (G * l).sqrt());
    if !(u.is_finite() && u > 0.0 && u <= 0.4 * (G * l).sqrt()) {
        return Err(format!(
            "--speed-mps: expected 0 < U <= 0.4 sqrt(g L) = {:.2} m/s (a displacement ship), got {u}",
            0.4 * (G * l).sqrt()
        ));
    }
    let r66 = yaw_radius_of_gyration_m(l);
    let model = clarke83(dims, u, RHO, r66, 0.0, l);
    let m = model.mass_kg;
    let volume = cb * l * b * t;

    // Hydrostatics (ESTIMATES from the block coefficient).
    let c_wp = (1.0 + 2.0 * cb) / 3.0;
    let a_wp = c_wp * l * b;
    let kb = t * (5.0 / 6.0 - cb / (3.0 * c_wp));
    let bm_t = c_wp * c_wp * b * b / (12.0 * cb * t);
    let bm_l = c_wp * c_wp * l * l / (12.0 * cb * t);
    let gm_t = (0.1 * b).min(0.5 * (kb + bm_t));
    let kg = kb + bm_t - gm_t;
    let gm_l = kb + bm_l - kg;
    let z_g = t - kg;

    let ixx = m * (0.4 * b).powi(2);
    let iyy = m * r66 * r66;
    // Heave, roll and pitch added mass (ESTIMATES).
    let (a33, a44, a55) = (m, 0.3 * ixx, iyy);
    let a_sy = 0.5 * (model.m_a[(1, 2)] + model.m_a[(2, 1)]);
    // Heave, roll, pitch damping from damping ratios (ESTIMATES).
    let c33 = RHO * G * a_wp;
    let c44 = RHO * G * volume * gm_t;
    let c55 = RHO * G * volume * gm_l;
    let i44_co = ixx + m * z_g * z_g;
    let i55_co = iyy + m * z_g * z_g;
    let d33 = 2.0 * 0.2 * (c33 * (m + a33)).sqrt();
    let d44 = 2.0 * 0.05 * (c44 * (i44_co + a44)).sqrt();
    let d55 = 2.0 * 0.2 * (c55 * (i55_co + a55)).sqrt();
    let n = &model.n;

    // Rudder (PVS shipClarke83 / Fossen 2021, Section 9.5): height 0.7 T, aspect ratio 0.7,
    // area A_R = (0.7 T)^2 / 0.7, normal-force slope C_N = 6.13 Lambda / (Lambda + 2.25); with
    // the hull's share a_H = 0.4 acting at x_H = -L, the pair acts as one fin of area
    // (1 + a_H) A_R at x = (x_R + a_H x_H) / (1 + a_H), x_R = -0.45 L.
    let lambda = 0.7;
    let a_r = (0.7 * t).powi(2) / lambda;
    let c_n = 6.13 * lambda / (lambda + 2.25);
    let a_h = 0.4;
    let x_rudder = (-0.45 * l + a_h * -l) / (1.0 + a_h);

    // Propeller (ESTIMATE): D = 0.6 T, at J = 0.7 with wake fraction 0.2 at U, the design
    // point at 85 % of the top speed; K = N_11 U / n^2 so that it holds U straight ahead.
    let d_p = 0.6 * t;
    let n_design = 2.0 * std::f64::consts::PI * (1.0 - 0.2) * u / (0.7 * d_p);
    let n_max = n_design / 0.85;
    let k_ahead = n[(0, 0)] * u / (n_design * n_design);

    let mut y = String::new();
    let w = &mut y;
    let _ = writeln!(
        w,
        "# {name}: a ship from its main dimensions, written by `vessel-sim vessel clarke83`."
    );
    let _ = writeln!(
        w,
        "# L = {l} m, B = {b} m, T = {t} m, C_b = {cb}, design speed U = {u:.4} m/s. SI; CO on the"
    );
    let _ = writeln!(w, "# centreline at midships on the waterline. Surge, sway and yaw: Clarke, Gedling and Hine (1983)");
    let _ = writeln!(w, "# at U, checked against PVS shipClarke83/clarke83 (tests/vessel_clarke83.rs): a linear model,");
    let _ = writeln!(w, "# its N(U) holds the linear damping with the linearised Coriolis terms, so Coriolis is neglected");
    let _ = writeln!(
        w,
        "# below; valid near U. Everything marked ESTIMATE is a rule of thumb, not Clarke's."
    );
    let _ = writeln!(w, "name: {name}");
    let _ = writeln!(w, "description: >\n  Ship of L = {l} m, B = {b} m, T = {t} m, C_b = {cb} (Clarke 1983 manoeuvring model at {u:.2} m/s).");
    let _ = writeln!(w, "sources:");
    let _ = writeln!(w, "  - \"D. Clarke, P. Gedling, G. Hine, The application of manoeuvring criteria in hull design using linear theory, Trans. RINA 125 (1983) 45-68\"");
    let _ = writeln!(w, "  - \"T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021, Sections 6.5 and 9.5, Appendix D\"");
    let _ = writeln!(w, "  - \"PythonVehicleSimulator vehicles/shipClarke83.py and lib/models.py (commit c717e073d7a839dcb5956cf20c595132f1fa249a): R66, X_udot, T_surge, the rudder\"");
    let _ = writeln!(
        w,
        "attitude: euler\nwater_density_kg_m3: {RHO:?}\ngravity_mps2: {G:?}\n"
    );
    let _ = writeln!(w, "rigid_body:");
    let _ = writeln!(
        w,
        "  # m = rho C_b L B T. KG = KB + BM_T - GM_T (ESTIMATE: GM_T = 0.1 B), so z_g = T - KG."
    );
    let _ = writeln!(w, "  # About CG: I_xx = m (0.4 B)^2 (ESTIMATE), I_yy = I_zz = m R66^2, R66 = {:.2} L (PVS's rule).", r66 / l);
    let _ = writeln!(
        w,
        "  mass_kg: {m:?}\n  cg_m: [0.0, 0.0, {z_g:?}]\n  inertia_about: cg"
    );
    let _ = writeln!(w, "  inertia_kg_m2:\n    - [{ixx:?}, 0.0, 0.0]\n    - [0.0, {iyy:?}, 0.0]\n    - [0.0, 0.0, {iyy:?}]");
    let _ = writeln!(w, "  coriolis: neglected\n");
    let _ = writeln!(w, "added_mass:");
    let _ = writeln!(w, "  # Surge 0.1 m (Fossen); sway and yaw Clarke's, its Y_rdot and N_vdot averaged (the model needs");
    let _ = writeln!(w, "  # a symmetric M_A: they were {:?} and {:?}); heave m, roll 0.3 I_xx, pitch I_yy (ESTIMATES).", model.m_a[(1, 2)], model.m_a[(2, 1)]);
    let _ = writeln!(w, "  matrix:");
    let rows = [
        [model.m_a[(0, 0)], 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, model.m_a[(1, 1)], 0.0, 0.0, 0.0, a_sy],
        [0.0, 0.0, a33, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, a44, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, a55, 0.0],
        [0.0, a_sy, 0.0, 0.0, 0.0, model.m_a[(2, 2)]],
    ];
    write_rows(w, &rows);
    let _ = writeln!(w, "  coriolis: neglected\n");
    let _ = writeln!(w, "damping:");
    let _ = writeln!(w, "  # Surge, sway, yaw: Clarke's N(U) (surge (m - X_udot) / T_surge, T_surge = L s as PVS). Heave,");
    let _ = writeln!(
        w,
        "  # roll, pitch: 2 zeta sqrt(C_ii M_ii) with zeta = 0.2, 0.05, 0.2 (ESTIMATES)."
    );
    let _ = writeln!(w, "  linear:");
    let rows = [
        [n[(0, 0)], 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, n[(1, 1)], 0.0, 0.0, 0.0, n[(1, 2)]],
        [0.0, 0.0, d33, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, d44, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, d55, 0.0],
        [0.0, n[(2, 1)], 0.0, 0.0, 0.0, n[(2, 2)]],
    ];
    write_rows(w, &rows);
    let _ = writeln!(w, "\nrestoring:");
    let _ = writeln!(w, "  # ESTIMATES from C_b: C_wp = (1 + 2 C_b)/3, KB = T (5/6 - C_b/(3 C_wp)) (Morrish), BM = C_wp^2 x^2/(12 C_b T)");
    let _ = writeln!(w, "  # with x = B (transverse) or L (longitudinal): the waterplane's inertia taken as C_wp^2 times the rectangle's.");
    let _ = writeln!(w, "  surface: {{waterplane_area_m2: {a_wp:?}, displacement_m3: {volume:?}, gm_t_m: {gm_t:?}, gm_l_m: {gm_l:?}, lcf_m: 0.0}}\n");
    let _ = writeln!(w, "thrusters:");
    let _ = writeln!(w, "  # ESTIMATE: one propeller of D = 0.6 T at the stern, f = K n|n| (K includes the thrust deduction),");
    let _ = writeln!(w, "  # K from the surge damping at U: K n_d^2 = N_11 U at n_d = 2 pi (1 - w) U / (J D), w = 0.2, J = 0.7;");
    let _ = writeln!(
        w,
        "  # n_d is 85 % of the top speed; astern 60 % of the ahead K; shaft time constant 2 s."
    );
    let _ = writeln!(
        w,
        "  - name: propeller\n    position_m: [{:?}, 0.0, {:?}]\n    direction: [1.0, 0.0, 0.0]",
        -0.5 * l,
        0.5 * t
    );
    let _ = writeln!(
        w,
        "    thrust: {{k_ahead: {k_ahead:?}, k_astern: {:?}}}",
        0.6 * k_ahead
    );
    let _ = writeln!(
        w,
        "    time_constant_s: 2.0\n    speed_min: {:?}\n    speed_max: {n_max:?}\n",
        -n_max
    );
    let _ = writeln!(w, "fins:");
    let _ = writeln!(w, "  # The rudder as Fossen 2021 (Section 9.5) and PVS shipClarke83 size it: height 0.7 T, aspect ratio 0.7,");
    let _ = writeln!(w, "  # area A_R = {a_r:.4} m^2, C_N = 6.13 L/(L + 2.25) = {c_n:.4}; with the hull's share a_H = 0.4 at x_H = -L it");
    let _ = writeln!(w, "  # acts as one fin of (1 + a_H) A_R at x = (x_R + a_H x_H)/(1 + a_H), x_R = -0.45 L, half a draft down.");
    let _ = writeln!(w, "  # A positive deflection lifts to port at the stern: the bow turns to starboard. Limit 30 deg, 1 s.");
    let _ = writeln!(w, "  # Linear in delta (PVS: sin 2 delta); induced drag against x (PVS's surge term adds thrust instead).");
    let _ = writeln!(w, "  - name: rudder\n    position_m: [{x_rudder:?}, 0.0, {:?}]\n    span_axis: [0.0, 0.0, 1.0]\n    lift_direction: [0.0, -1.0, 0.0]", 0.5 * t);
    let _ = writeln!(w, "    area_m2: {:?}\n    lift_slope_per_rad: {c_n:?}\n    max_angle_deg: 30\n    time_constant_s: 1.0", (1.0 + a_h) * a_r);
    write_sensor_suite(w, l, t);
    Ok(y)
}

/// A merchant ship's suite, as the supply vessel's in the catalogue (figures from the same
/// data sheets): two GNSS antennas a half length apart on the superstructure (the forward one
/// a moving base giving the baseline's heading), an AHRS on deck amidships and an anemometer
/// on the mast. Where they sit is an ESTIMATE from L and T (deck T/2 above the waterline,
/// antennas 0.05 L and the mast top 0.1 L above the deck).
fn write_sensor_suite(w: &mut String, l: f64, t: f64) {
    let deck = -0.5 * t;
    let antennas = deck - 0.05 * l;
    let baseline = 0.5 * l;
    // ZED-F9P moving base: 0.4 deg at a 1 m baseline, scaling with 1 / baseline.
    let heading_sigma = 0.4_f64.to_radians() / baseline;
    let gnss = |w: &mut String, name: &str, x: f64| {
        let _ = writeln!(w, "  - name: {name}\n    type: gnss");
        let _ = writeln!(w, "    data_sheet: \"u-blox ZED-F9P data sheet: horizontal accuracy 1.0 m CEP with SBAS, velocity 0.05 m/s; as a moving base the baseline's heading, 0.4 deg at 1 m baseline\"");
        let _ = writeln!(
            w,
            "    position_m: [{x:?}, 0.0, {antennas:?}]\n    rate_hz: 5"
        );
        let _ = writeln!(w, "    horizontal: {{white_sigma: 0.3, bias_sigma: 0.8, bias_correlation_s: 300.0}}   # m; 1.0 m CEP = 0.85 m per axis");
        let _ = writeln!(w, "    vertical: {{white_sigma: 0.6, bias_sigma: 1.6, bias_correlation_s: 300.0}}     # m; ESTIMATE: twice the horizontal");
        let _ = writeln!(w, "    velocity: {{white_sigma: 0.05}}");
    };
    let _ = writeln!(w, "\nsensors:");
    let _ = writeln!(w, "  # Positions are ESTIMATES from L and T: deck T/2 above the waterline, antennas 0.05 L above it,");
    let _ = writeln!(
        w,
        "  # a half length apart; the mast top 0.1 L above the deck."
    );
    gnss(w, "gnss_fwd", 0.25 * l);
    let _ = writeln!(
        w,
        "    dual_antenna:\n      baseline_m: [{:?}, 0.0, 0.0]    # to gnss_aft",
        -baseline
    );
    let _ = writeln!(
        w,
        "      heading: {{white_sigma: {heading_sigma:?}}}   # rad: 0.4 deg / baseline in m"
    );
    gnss(w, "gnss_aft", -0.25 * l);
    let _ = writeln!(w, "  - name: imu\n    type: imu");
    let _ = writeln!(w, "    data_sheet: \"Xsens MTi-630 AHRS, MTi 600-series data sheet: gyro noise density 0.007 deg/s/sqrt(Hz), in-run bias stability 8 deg/h; accelerometer noise density 60 ug/sqrt(Hz), in-run bias stability 10 ug; roll/pitch 0.2 deg RMS\"");
    let _ = writeln!(w, "    position_m: [0.0, 0.0, {deck:?}]\n    rate_hz: 10");
    let _ = writeln!(w, "    accelerometer: {{noise_density: 5.884e-4, bias_sigma: 9.81e-5, bias_correlation_s: 100.0, range: 98.07}}");
    let _ = writeln!(w, "    gyro: {{noise_density: 1.2217e-4, bias_sigma: 3.878e-5, bias_correlation_s: 100.0, range: 34.9}}");
    let _ = writeln!(w, "    orientation: {{white_sigma: 3.49e-3}}");
    let _ = writeln!(w, "  - name: anemometer\n    type: wind_sensor");
    let _ = writeln!(w, "    data_sheet: \"Gill WindSonic data sheet: speed accuracy 2 % at 12 m/s, resolution 0.01 m/s, range 0-60 m/s, output 0.25-4 Hz\"");
    let _ = writeln!(
        w,
        "    position_m: [{:?}, 0.0, {:?}]\n    rate_hz: 2",
        0.3 * l,
        deck - 0.1 * l
    );
    let _ = writeln!(
        w,
        "    noise: {{white_sigma: 0.24, resolution: 0.01, range: 60.0}}   # m/s"
    );
}

fn write_rows(w: &mut String, rows: &[[f64; 6]; 6]) {
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        let _ = writeln!(w, "    - [{}]", cells.join(", "));
    }
}
