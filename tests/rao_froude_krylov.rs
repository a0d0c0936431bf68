//! Froude-Krylov box pontoons: physical limits (long waves: hydrostatics; short waves:
//! nothing), port/starboard symmetry, and Capytaine's panel-integrated Froude-Krylov
//! force for the 20 x 8 x 3 m barge as an independent peer.

mod rao_support;

use std::f64::consts::PI;

use rao_support::raos_dir;
use vessel_sim::config::rao_files::{
    load_vessel_raos_with_text, read_wamit_excitation, FirstColumn, VesselWaveConfig,
    WamitScaling,
};
use vessel_sim::model::environment::rao::froude_krylov::{froude_krylov_force, BoxPontoon};
use vessel_sim::model::environment::rao::{Complex, MIRROR_Y_SIGN};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;

/// Fossen's Otter: two pontoons with its waterplane and displacement (module docs of
/// config::rao_files).
const OTTER_YAML: &str = "\
waves:
  format: froude_krylov_pontoons
  rho_kg_m3: 1025.0
  g_mps2: 9.81
  pontoons:
    - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: -0.395 }
    - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: 0.395 }
";

fn otter() -> [BoxPontoon; 2] {
    let p = |y| BoxPontoon {
        length_m: 2.0,
        beam_m: 0.1875,
        draft_m: 0.104,
        x_m: -0.2,
        y_m: y,
    };
    [p(-0.395), p(0.395)]
}

#[test]
fn long_waves_give_the_hydrostatic_loads() {
    let boxes = otter();
    let omega = 0.02; // k = 4e-5 rad/m: wavelength 150 km
    let k = omega * omega / G;
    let a_wp: f64 = boxes.iter().map(|b| b.length_m * b.beam_m).sum();
    // Waterplane moments about CO (independent of the face-by-face integration).
    let i_t: f64 = boxes
        .iter()
        .map(|b| b.length_m * b.beam_m * (b.beam_m * b.beam_m / 12.0 + b.y_m * b.y_m))
        .sum();
    let i_l: f64 = boxes
        .iter()
        .map(|b| b.length_m * b.beam_m * (b.length_m * b.length_m / 12.0 + b.x_m * b.x_m))
        .sum();
    let vol_zb: f64 = boxes
        .iter()
        .map(|b| b.length_m * b.beam_m * b.draft_m * b.draft_m / 2.0)
        .sum();
    for beta_deg in [0.0_f64, 30.0, 90.0, 135.0, 180.0, 250.0] {
        let beta = beta_deg.to_radians();
        let f = froude_krylov_force(&boxes, omega, beta, RHO, G);
        // Heave: the crest lifts the hull (z down), -rho g A_wp per metre.
        let c33 = RHO * G * a_wp;
        assert!((f[2] + c33).norm() <= 1e-3 * c33, "heave {} vs {}", f[2], -c33);
        // Roll and pitch: the wave slope tilts the water under a hull whose restoring is
        // rho g (I_wp - V z_B) (buoyancy part): K = C44 * (i ky A), M = -C55 * (i kx A)
        // (slope of the wave surface in the roll and pitch senses).
        let c44 = RHO * G * (i_t - vol_zb);
        let c55 = RHO * G * (i_l - vol_zb);
        let (kx, ky) = (k * beta.cos(), k * beta.sin());
        let k_expect = Complex::new(0.0, ky) * c44;
        let scale = c44 * k;
        assert!((f[3] - k_expect).norm() <= 1e-3 * scale, "{beta_deg}: roll {} vs {}", f[3], k_expect);
        // Pitch: the lift at the flotation centre x_f (M = -x F_z, the waterplane's first
        // moment) plus the slope term.
        let x_f = boxes[0].x_m;
        let m0 = RHO * G * a_wp * x_f;
        assert!((f[4].re - m0).abs() <= 1e-3 * m0.abs(), "{beta_deg}: pitch {} vs {m0}", f[4]);
        let m_slope = -kx * c55;
        assert!(
            (f[4].im - m_slope).abs() <= 1e-3 * c55 * k,
            "{beta_deg}: pitch slope part {} vs {m_slope}",
            f[4].im
        );
        // Surge and sway: the pressure difference over the ends (sides): rho g V i kx (ky).
        let vol: f64 = boxes.iter().map(|b| b.length_m * b.beam_m * b.draft_m).sum();
        let fx = Complex::new(0.0, kx) * (RHO * G * vol);
        let fy = Complex::new(0.0, ky) * (RHO * G * vol);
        assert!((f[0] - fx).norm() <= 1e-3 * RHO * G * vol * k, "surge {} vs {fx}", f[0]);
        assert!((f[1] - fy).norm() <= 1e-3 * RHO * G * vol * k, "sway {} vs {fy}", f[1]);
    }
}

#[test]
fn one_pontoon_off_centre_gives_waterplane_first_moments() {
    // A single box at (x, y): the long-wave heave force acts at its waterplane centre.
    let b = BoxPontoon {
        length_m: 3.0,
        beam_m: 0.5,
        draft_m: 0.3,
        x_m: 0.7,
        y_m: -1.2,
    };
    let f = froude_krylov_force(&[b], 1e-3, 0.4, RHO, G);
    let a = b.length_m * b.beam_m;
    let fz = -RHO * G * a;
    // K = y F_z, M = -x F_z (Fossen: z down, r x F).
    assert!((f[3].re - b.y_m * fz).abs() <= 1e-4 * (b.y_m * fz).abs(), "roll {}", f[3]);
    assert!((f[4].re + b.x_m * fz).abs() <= 1e-4 * (b.x_m * fz).abs(), "pitch {}", f[4]);
}

#[test]
fn short_waves_excite_nothing() {
    let boxes = otter();
    let c33 = RHO * G * 2.0 * 2.0 * 0.1875;
    // Short waves: |p| <= rho g e^{-k z}, so each end or side face feels the pressure only
    // within 1/k of the surface (|F_x|, |F_y| <= rho g (face lengths) / k) and the bottom
    // only through e^{-k T}: the loads vanish as the waves shorten.
    let faces: f64 = boxes.iter().map(|b| 2.0 * (b.length_m + b.beam_m)).sum();
    let a_wp: f64 = boxes.iter().map(|b| b.length_m * b.beam_m).sum();
    for omega in [20.0, 40.0, 80.0, 160.0] {
        let k = omega * omega / G;
        for beta_deg in [0.0_f64, 30.0, 45.0, 90.0, 180.0, 300.0] {
            let f = froude_krylov_force(&boxes, omega, beta_deg.to_radians(), RHO, G);
            let side = RHO * G * faces / k;
            assert!(f[0].norm() <= side && f[1].norm() <= side, "{omega} {beta_deg}: {f:?}");
            let bottom = RHO * G * a_wp * (-k * boxes[0].draft_m).exp();
            assert!(f[2].norm() <= bottom * 1.000001, "{omega} {beta_deg}: heave {}", f[2]);
            if omega >= 160.0 {
                for (d, x) in f.iter().enumerate() {
                    assert!(x.norm() < 0.01 * c33, "{omega} {beta_deg} dof {d}: {x}");
                }
            }
        }
    }
}

#[test]
fn catamaran_is_symmetric_port_starboard() {
    let cfg = VesselWaveConfig::from_yaml(OTTER_YAML, "otter.yaml").unwrap();
    let raos = load_vessel_raos_with_text(&cfg, &raos_dir(), "otter.yaml", OTTER_YAML).unwrap();
    assert!(raos.drift.is_none(), "Froude-Krylov: no mean drift");
    for omega in [0.3, 1.1, 2.7, 6.0] {
        for beta_deg in [10.0_f64, 47.0, 90.0, 133.0, 180.0] {
            let beta = beta_deg.to_radians();
            let a = raos.force.interpolate(omega, beta);
            let b = raos.force.interpolate(omega, 2.0 * PI - beta);
            let scale = a.iter().map(|x| x.norm()).fold(0.0, f64::max);
            for d in 0..6 {
                let diff = (a[d] - b[d] * MIRROR_Y_SIGN[d]).norm();
                assert!(diff <= 1e-9 * scale.max(1.0), "omega {omega} beta {beta_deg} dof {d}");
            }
            // Head and following seas have no sway, roll or yaw.
        }
        let h = raos.force.interpolate(omega, PI);
        for d in [1, 3, 5] {
            assert!(h[d].norm() < 1e-9 * h[2].norm().max(1.0), "head sea dof {d}: {}", h[d]);
        }
    }
    // The table reproduces the closed form between its grid points.
    let exact = froude_krylov_force(&otter(), 1.234, 0.9, RHO, G);
    let table = raos.force.interpolate(1.234, 0.9);
    for d in 0..6 {
        let scale = exact.iter().map(|x| x.norm()).fold(0.0, f64::max);
        assert!((exact[d] - table[d]).norm() <= 0.01 * scale, "dof {d}: {} vs {}", exact[d], table[d]);
    }
}

#[test]
fn barge_matches_capytaine_froude_krylov() {
    let s = WamitScaling {
        ulen_m: 1.0,
        rho_kg_m3: RHO,
        g_mps2: G,
        first_column: FirstColumn::PeriodS,
    };
    let peer = read_wamit_excitation(&raos_dir().join("capytaine_barge/barge.3fk"), &s).unwrap();
    let barge = [BoxPontoon {
        length_m: 20.0,
        beam_m: 8.0,
        draft_m: 3.0,
        x_m: 0.0,
        y_m: 0.0,
    }];
    let mut worst = [0.0_f64; 6];
    for d in 0..6 {
        let max = (0..peer.freqs_rad_s.len())
            .flat_map(|i| (0..peer.headings_rad.len()).map(move |j| (i, j)))
            .map(|(i, j)| peer.at(i, j)[d].norm())
            .fold(0.0, f64::max);
        for (i, &w) in peer.freqs_rad_s.iter().enumerate() {
            for (j, &b) in peer.headings_rad.iter().enumerate() {
                let ours = froude_krylov_force(&barge, w, b, RHO, G)[d];
                let err = (ours - peer.at(i, j)[d]).norm() / max;
                worst[d] = worst[d].max(err);
            }
        }
    }
    println!("barge FK vs Capytaine, worst error / DOF max: {worst:?}");
    // 0.5 m panels: Capytaine's midpoint integration is good to a fraction of a percent;
    // roll about the waterline is a small difference of large terms (README: 6.5 %).
    // Roll: 0.5 m panels leave ~10 % of the (small) roll maximum; see the test below.
    for (d, tol) in [0.005, 0.005, 0.005, 0.1, 0.005, 0.005].iter().enumerate() {
        assert!(worst[d] <= *tol, "dof {d}: {} > {tol}", worst[d]);
    }
}

/// Brute-force -(integral of p n) and -(integral of p r x n) over the wetted faces of a box
/// (midpoint rule on n panels per edge), independent of the closed form.
fn panel_integration(b: &BoxPontoon, omega: f64, beta: f64, n: [usize; 3]) -> [Complex<f64>; 6] {
    let k = omega * omega / G;
    let (kx, ky) = (k * beta.cos(), k * beta.sin());
    let p = |x: f64, y: f64, z: f64| {
        Complex::from_polar(RHO * G * (-k * z).exp(), -(kx * x + ky * y))
    };
    let (x0, y0) = (b.x_m - b.length_m / 2.0, b.y_m - b.beam_m / 2.0);
    let (dx, dy, dz) = (
        b.length_m / n[0] as f64,
        b.beam_m / n[1] as f64,
        b.draft_m / n[2] as f64,
    );
    let mut f = [Complex::new(0.0, 0.0); 6];
    let mut add = |r: [f64; 3], nrm: [f64; 3], area: f64| {
        let pa = p(r[0], r[1], r[2]) * area;
        let m = [
            r[1] * nrm[2] - r[2] * nrm[1],
            r[2] * nrm[0] - r[0] * nrm[2],
            r[0] * nrm[1] - r[1] * nrm[0],
        ];
        for d in 0..3 {
            f[d] -= pa * nrm[d];
            f[d + 3] -= pa * m[d];
        }
    };
    let mid = |o: f64, d: f64, i: usize| o + (i as f64 + 0.5) * d;
    for i in 0..n[0] {
        for j in 0..n[1] {
            add([mid(x0, dx, i), mid(y0, dy, j), b.draft_m], [0.0, 0.0, 1.0], dx * dy);
        }
        for m in 0..n[2] {
            let (x, z) = (mid(x0, dx, i), mid(0.0, dz, m));
            add([x, y0, z], [0.0, -1.0, 0.0], dx * dz);
            add([x, y0 + b.beam_m, z], [0.0, 1.0, 0.0], dx * dz);
        }
    }
    for j in 0..n[1] {
        for m in 0..n[2] {
            let (y, z) = (mid(y0, dy, j), mid(0.0, dz, m));
            add([x0, y, z], [-1.0, 0.0, 0.0], dy * dz);
            add([x0 + b.length_m, y, z], [1.0, 0.0, 0.0], dy * dz);
        }
    }
    f
}

/// The roll difference above is the peer's mesh: midpoint integration on Capytaine's own
/// 0.5 m panels (40 x 16 x 6) reproduces barge.3fk's roll, and refining the panels
/// converges to the closed form.
#[test]
fn closed_form_is_the_converged_panel_integral() {
    let s = WamitScaling {
        ulen_m: 1.0,
        rho_kg_m3: RHO,
        g_mps2: G,
        first_column: FirstColumn::PeriodS,
    };
    let peer = read_wamit_excitation(&raos_dir().join("capytaine_barge/barge.3fk"), &s).unwrap();
    let barge = BoxPontoon {
        length_m: 20.0,
        beam_m: 8.0,
        draft_m: 3.0,
        x_m: 0.0,
        y_m: 0.0,
    };
    let roll_max = (0..peer.freqs_rad_s.len())
        .flat_map(|i| (0..peer.headings_rad.len()).map(move |j| (i, j)))
        .map(|(i, j)| peer.at(i, j)[3].norm())
        .fold(0.0, f64::max);
    for i in [0, 8, 16, 24] {
        let w = peer.freqs_rad_s[i];
        for j in [1, 3, 8] {
            let b = peer.headings_rad[j];
            let coarse = panel_integration(&barge, w, b, [40, 16, 6]);
            assert!(
                (coarse[3] - peer.at(i, j)[3]).norm() <= 1e-4 * roll_max,
                "omega {w} beta {b}: 0.5 m panels {} vs Capytaine {}",
                coarse[3],
                peer.at(i, j)[3]
            );
            let fine = panel_integration(&barge, w, b, [400, 160, 60]);
            let exact = froude_krylov_force(&[barge], w, b, RHO, G);
            for d in 0..6 {
                let scale = exact.iter().map(|x| x.norm()).fold(0.0, f64::max);
                assert!(
                    (fine[d] - exact[d]).norm() <= 2e-3 * scale,
                    "omega {w} beta {b} dof {d}: panels {} vs closed form {}",
                    fine[d],
                    exact[d]
                );
            }
        }
    }
}
