//! Environment models against Fossen's MSS numbers (tests/data/reference/fossen, see its README):
//! wave spectra, Blendermann and Isherwood wind coefficients and loads, encounter frequency.

use std::f64::consts::PI;

use vessel_sim::config::environment::{
    build_environment, EnvironmentConfig, VesselWindConfig, WindConfig,
};
use vessel_sim::model::environment::spectra::WaveSpectrum;
use vessel_sim::model::environment::waves::encounter_frequency;
use vessel_sim::model::environment::wind_coefficients::{
    blendermann_class, Blendermann, Isherwood,
};
use vessel_sim::model::Vector6;

mod dynamics_support;
use dynamics_support::{read_text_csv, reference_dir, Table};

/// A CSV file in tests/data/reference/fossen, as text cells (some columns are names).
fn csv(name: &str) -> Table<String> {
    read_text_csv(&reference_dir().join("fossen").join(name))
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

#[test]
fn spectra_equal_mss_wave_spectrum() {
    let h = csv("wave_spectra_mss.csv");
    let rows = &h.rows;
    let w0 = 2.0 * PI / 9.0;
    let cases = [
        (
            "S_type3_ITTC_Hs3_T0_9",
            WaveSpectrum::ittc_t0(3.0, 9.0).unwrap(),
        ),
        (
            "S_type5_ITTC_Hs3_Tz_6p39",
            WaveSpectrum::ittc_tz(3.0, 6.39).unwrap(),
        ),
        (
            "S_type7_JONSWAP_Hs3_w0_0p698_gamma3p3",
            WaveSpectrum::jonswap(3.0, w0, 3.3).unwrap(),
        ),
        (
            "S_type8_Torsethaugen_Hs3_w0_0p698",
            WaveSpectrum::torsethaugen(3.0, w0).unwrap(),
        ),
        (
            "S_type2_PM_Vwind20_15",
            WaveSpectrum::pierson_moskowitz(15.0).unwrap(),
        ),
        (
            "S_type6_JONSWAP_Vwind10_15_fetch100km",
            WaveSpectrum::jonswap_fetch(15.0, 100e3).unwrap(),
        ),
    ];
    let iw = h.col("omega_rad_s");
    for (name, s) in &cases {
        let ic = h.col(name);
        let mut worst: f64 = 0.0;
        for r in rows {
            let (w, expect) = (num(&r[iw]), num(&r[ic]));
            let got = s.density(w);
            worst = worst.max((got - expect).abs() / expect.abs().max(1e-300));
            assert!(
                rel_close(got, expect, 1e-9),
                "{name} at omega {w}: {got} vs {expect}"
            );
        }
        println!("{name}: worst relative error {worst:.2e}");
    }
    // Component amplitudes A_k = sqrt(2 S(omega_k) d_omega) with d_omega = 0.05.
    for (name, s) in [
        ("Amp_type3_dw0p05", &cases[0].1),
        ("Amp_type7_dw0p05", &cases[2].1),
    ] {
        let ic = h.col(name);
        for r in rows {
            let w = num(&r[iw]);
            assert!(rel_close(
                (2.0 * s.density(w) * 0.05).sqrt(),
                num(&r[ic]),
                1e-9
            ));
        }
    }
}

#[test]
fn encounter_frequency_equals_mss_encounter() {
    let h = csv("encounter_frequency_mss.csv");
    let rows = &h.rows;
    let (iw, iu, ic, ie) = (
        h.col("omega_rad_s"),
        h.col("U_m_s"),
        h.col("chi_deg"),
        h.col("omega_e_rad_s"),
    );
    assert!(rows.len() > 100);
    for r in rows {
        let got = encounter_frequency(num(&r[iw]), num(&r[iu]), num(&r[ic]).to_radians());
        let expect = num(&r[ie]);
        assert!(
            (got - expect).abs() <= 1e-12 * (1.0 + expect.abs()),
            "{r:?}: {got}"
        );
    }
}

fn blendermann_case(case: &str) -> (Blendermann, f64) {
    // The parameters of the README's two cases: (AFw, ALw, sH, sL, Loa, vessel_no, V_r).
    let (a_f, a_l, s_h, s_l, l, no, v) = match case {
        "research_vessel_exWindForce" => (160.7, 434.8, 5.1, 1.48, 55.0, 13, 20.0),
        "offshore_supply_vessel_example" => (350.0, 1100.0, 7.0, 2.5, 82.8, 11, 15.0),
        _ => panic!("unknown case {case}"),
    };
    (
        Blendermann {
            class: blendermann_class(&no.to_string()).unwrap(),
            frontal_area_m2: a_f,
            lateral_area_m2: a_l,
            length_overall_m: l,
            lateral_centroid_height_m: s_h,
            lateral_centroid_x_m: s_l,
        },
        v,
    )
}

/// The wind load of `Environment::sample` for a craft at rest heading North, in a wind of
/// `speed` at relative angle `gamma_deg` (from port positive): the wind comes FROM -gamma.
fn sampled_wind_load(vessel_yaml: &str, speed: f64, gamma_deg: f64) -> Vector6 {
    let vw: VesselWindConfig = serde_yaml::from_str(vessel_yaml).unwrap();
    let cfg = EnvironmentConfig {
        wind: Some(WindConfig {
            speed_mps: speed,
            direction_from_deg: -gamma_deg,
            air_density_kg_m3: 1.224,
            gusts: None,
            direction_wander: None,
        }),
        ..Default::default()
    };
    let mut env = build_environment(&cfg, Some(&vw), None, 1, "test", "").unwrap();
    env.sample(0.0, &Vector6::zeros(), &Vector6::zeros())
        .tau_wind
}

#[test]
fn blendermann_equals_mss_blendermann94() {
    let h = csv("wind_blendermann94_mss.csv");
    let rows = &h.rows;
    let c = |n: &str| h.col(n);
    let mut checked = 0;
    for r in rows {
        let (b, v) = blendermann_case(&r[c("case")]);
        assert_eq!(num(&r[c("V_r_m_s")]), v);
        let gamma_deg = num(&r[c("gamma_r_deg")]);
        let [cx, cy, ck, cn] = b.coefficients_half(gamma_deg.to_radians());
        for (got, name) in [(cx, "CX"), (cy, "CY"), (ck, "CK"), (cn, "CN")] {
            let expect = num(&r[c(name)]);
            assert!((got - expect).abs() <= 1e-12, "{r:?} {name}: {got}");
        }
        // The same through the scenario/vessel configuration and Environment::sample.
        let yaml = format!(
            "coefficients: {{model: blendermann, vessel_class: {}}}\nfrontal_area_m2: {}\n\
             lateral_area_m2: {}\nlength_overall_m: {}\nlateral_centroid_height_m: {}\n\
             lateral_centroid_x_m: {}\n",
            b.class.name,
            b.frontal_area_m2,
            b.lateral_area_m2,
            b.length_overall_m,
            b.lateral_centroid_height_m,
            b.lateral_centroid_x_m
        );
        let tau = sampled_wind_load(&yaml, v, gamma_deg);
        for (i, name) in [(0, "tauX_N"), (1, "tauY_N"), (5, "tauN_Nm")] {
            let expect = num(&r[c(name)]);
            assert!(
                (tau[i] - expect).abs() <= 1e-9 * (1.0 + expect.abs()),
                "{r:?} {name}: {}",
                tau[i]
            );
        }
        // Roll: K = q C_K A_Lw H_M with H_M = A_Lw / L_oa (Blendermann's normalisation).
        let q = 0.5 * 1.224 * v * v;
        let h_m = b.lateral_area_m2 / b.length_overall_m;
        let k = q * num(&r[c("CK")]) * b.lateral_area_m2 * h_m;
        assert!((tau[3] - k).abs() <= 1e-9 * (1.0 + k.abs()));
        checked += 1;
    }
    assert_eq!(checked, 38);
}

#[test]
fn wind_loads_obey_the_physical_signs_and_port_starboard_symmetry() {
    let yaml = "coefficients: {model: blendermann, vessel_class: 13}\nfrontal_area_m2: 160.7\n\
                lateral_area_m2: 434.8\nlength_overall_m: 55\nlateral_centroid_height_m: 5.1\n\
                lateral_centroid_x_m: 1.48\n";
    let head = sampled_wind_load(yaml, 10.0, 0.0);
    assert!(
        head[0] < 0.0 && head[1].abs() < 1e-9,
        "a head wind pushes astern"
    );
    let port = sampled_wind_load(yaml, 10.0, 90.0);
    assert!(
        port[1] > 0.0 && port[3] > 0.0,
        "a wind from port pushes to starboard, heels to starboard"
    );
    for g in [20.0, 60.0, 110.0, 160.0] {
        let (p, s) = (
            sampled_wind_load(yaml, 10.0, g),
            sampled_wind_load(yaml, 10.0, -g),
        );
        for i in [0usize, 2, 4] {
            assert!((p[i] - s[i]).abs() < 1e-9 * (1.0 + p[i].abs()));
        }
        for i in [1usize, 3, 5] {
            assert!((p[i] + s[i]).abs() < 1e-9 * (1.0 + p[i].abs()));
        }
    }
}

#[test]
fn isherwood_equals_mss_isherwood72() {
    let ish = Isherwood {
        length_overall_m: 100.0,
        beam_m: 30.0,
        lateral_area_m2: 900.0,
        frontal_area_m2: 300.0,
        superstructure_lateral_area_m2: 100.0,
        lateral_perimeter_m: 100.0,
        lateral_centroid_from_bow_m: 50.0,
        mast_groups: 2.0,
    };
    let yaml = "coefficients: {model: isherwood, beam_m: 30, superstructure_lateral_area_m2: 100, \
                lateral_perimeter_m: 100, lateral_centroid_from_bow_m: 50, mast_groups: 2}\n\
                frontal_area_m2: 300\nlateral_area_m2: 900\nlength_overall_m: 100\n";
    let h = csv("wind_isherwood72_mss.csv");
    let rows = &h.rows;
    let c = |n: &str| h.col(n);
    assert_eq!(rows.len(), 19);
    for r in rows {
        let g = num(&r[c("gamma_r_deg")]);
        let v = num(&r[c("V_r_m_s")]);
        let [cx, cy, cn] = ish.coefficients_half(g.to_radians());
        for (got, name) in [(cx, "CX"), (cy, "CY"), (cn, "CN")] {
            let expect = num(&r[c(name)]);
            assert!(
                (got - expect).abs() <= 1e-12,
                "{g} {name}: {got} vs {expect}"
            );
        }
        let tau = sampled_wind_load(yaml, v, g);
        for (i, name) in [(0, "tauX_N"), (1, "tauY_N"), (5, "tauN_Nm")] {
            let expect = num(&r[c(name)]);
            // MSS multiplies by sign(gamma), which is 0 at gamma = 0 and 180 where CY, CN are 0.
            assert!(
                (tau[i] - expect).abs() <= 1e-9 * (1.0 + expect.abs()),
                "{g} {name}"
            );
        }
    }
    // The README's extra point at -60 deg.
    let tau = sampled_wind_load(yaml, 20.0, -60.0);
    for (got, expect) in tau
        .iter()
        .zip([-22761.504, -173200.9, 0.0, 0.0, 0.0, -974548.8])
    {
        assert!(
            (got - expect).abs() <= 1e-6 * (1.0 + f64::abs(expect)),
            "{got} vs {expect}"
        );
    }
}
