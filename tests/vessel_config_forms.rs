//! The alternative forms of a vessel file describe the same model: G given directly or
//! from hydrostatics, matrices or diagonals, inertia about CG or about CO.

use std::path::Path;

use vessel_sim::config::vessel::{catalogue, VesselConfig};
use vessel_sim::model::kinematics::skew;
use vessel_sim::model::vessel::{Restoring, Vessel};
use vessel_sim::model::Vector3;

fn load(text: &str) -> Vessel {
    VesselConfig::from_yaml_str(text, "forms.yaml", Path::new("."))
        .unwrap_or_else(|e| panic!("{e}"))
        .vessel
}

fn rows(m: &nalgebra::DMatrix<f64>) -> String {
    let r: Vec<String> = (0..m.nrows())
        .map(|i| {
            let c: Vec<String> = (0..m.ncols()).map(|j| format!("{:e}", m[(i, j)])).collect();
            format!("      - [{}]", c.join(", "))
        })
        .collect();
    r.join("\n")
}

#[test]
fn direct_and_derived_forms_agree() {
    let text = catalogue("otter").unwrap();
    let base = load(text);
    let Restoring::Surface { g } = &base.restoring else {
        panic!()
    };

    // G given directly.
    let i = text.find("  surface:\n").unwrap();
    let j = text.find("    lcf_m: -0.2\n").unwrap() + "    lcf_m: -0.2\n".len();
    let g_dyn = nalgebra::DMatrix::from_fn(6, 6, |r, c| g[(r, c)]);
    let direct = format!(
        "{}  surface:\n    matrix:\n{}\n{}",
        &text[..i],
        rows(&g_dyn),
        &text[j..]
    );
    let v = load(&direct);
    assert_eq!(v.restoring, base.restoring);

    // Added mass and linear damping as full matrices.
    let ma = nalgebra::DMatrix::from_fn(6, 6, |r, c| base.m_a[(r, c)]);
    let d = nalgebra::DMatrix::from_fn(6, 6, |r, c| base.damping.linear[(r, c)]);
    let a0 = text.find("  diagonal: [5.5").unwrap();
    let a1 = a0 + text[a0..].find('\n').unwrap() + 1;
    let d0 = text.find("  linear_diagonal:\n").unwrap();
    let d1 = text.find("  # PVS's nonlinear yaw damping").unwrap();
    let full = format!(
        "{}  matrix:\n{}\n{}  linear:\n{}\n{}",
        &text[..a0],
        rows(&ma).replace("      -", "    -"),
        &text[a1..d0],
        rows(&d).replace("      -", "    -"),
        &text[d1..]
    );
    let v = load(&full);
    assert_eq!(v.m_a, base.m_a);
    assert_eq!(v.damping.linear, base.damping.linear);

    // Inertia about CO: I_b = I_g - m S(r_g)^2 gives the same M_RB.
    let rb = &base.rigid_body;
    let s = skew(&rb.r_g_m);
    let i_co = rb.inertia_cg - rb.mass_kg * s * s;
    let i0 = text.find("  inertia_about: cg").unwrap();
    let i1 = text.find("  coriolis:").unwrap();
    let co = format!(
        "{}  inertia_about: co\n  inertia_kg_m2:\n{}\n{}",
        &text[..i0],
        rows(&nalgebra::DMatrix::from_fn(3, 3, |r, c| i_co[(r, c)])).replace("      -", "    -"),
        &text[i1..]
    );
    let v = load(&co);
    assert!((v.rigid_body.m_rb - rb.m_rb).abs().max() < 1e-12 * rb.m_rb.abs().max());
}

#[test]
fn underwater_buoyancy_from_displaced_volume() {
    let text = catalogue("remus100").unwrap();
    let t = text.replace(
        "    buoyancy_n: 304.3982666126004\n",
        "    displaced_volume_m3: 0.0302\n",
    );
    let v = load(&t);
    let Restoring::Underwater {
        buoyancy_n, r_b_m, ..
    } = v.restoring
    else {
        panic!()
    };
    assert!((buoyancy_n - 1026.0 * 9.81 * 0.0302).abs() < 1e-9);
    assert_eq!(r_b_m, Vector3::zeros());
    // Neither given: neutrally buoyant, B = W.
    let t = text.replace("    buoyancy_n: 304.3982666126004\n", "");
    let Restoring::Underwater {
        buoyancy_n,
        weight_n,
        ..
    } = load(&t).restoring
    else {
        panic!()
    };
    assert_eq!(buoyancy_n, weight_n);
}
