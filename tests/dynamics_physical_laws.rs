//! Physical laws the model must obey whatever its parameters: skew-symmetric C,
//! conservation of kinetic energy without damping, dissipation with it, and
//! Theorem 2 (eq. 32 and eqs. 37-38 give the same motion in a constant current).

use nalgebra::SVector;
use vessel_sim::config::vessel::{LoadedVessel, VesselConfig};
use vessel_sim::model::environment::{Environment, EnvironmentSample};
use vessel_sim::model::integrator::rk4;
use vessel_sim::model::kinematics::{eta_dot, rotation_zyx};
use vessel_sim::model::rng::Rng;
use vessel_sim::model::simulator::{Commands, Simulator, State};
use vessel_sim::model::vessel::{
    m2c, AttitudeRepresentation, CoriolisForm, Damping, ExtraWeights, Restoring, Vessel,
};
use vessel_sim::model::{Vector3, Vector6};

fn catalogue(name: &str) -> LoadedVessel {
    VesselConfig::from_catalogue(name).unwrap().unwrap()
}

fn random6(rng: &mut Rng, scale: [f64; 6]) -> Vector6 {
    Vector6::from_iterator((0..6).map(|i| scale[i] * rng.uniform_in(-1.0, 1.0)))
}

#[test]
fn coriolis_matrices_are_skew_symmetric() {
    let mut rng = Rng::new(11);
    for name in ["otter", "supply", "remus100"] {
        let mut v = catalogue(name).vessel;
        for _ in 0..200 {
            let nu = random6(&mut rng, [3.0, 1.0, 0.5, 0.5, 0.5, 1.0]);
            for form in [
                CoriolisForm::LinearVelocityIndependent,
                CoriolisForm::Lagrangian,
            ] {
                v.rigid_body.coriolis_form = form;
                let c = v.rigid_body.c_rb(&nu);
                let scale = c.abs().max().max(1e-300);
                assert!(
                    (c + c.transpose()).abs().max() <= 1e-12 * scale,
                    "{name} C_RB {form:?}"
                );
                // nu^T C nu = 0 through the matrix-free product too.
                let f = v.rigid_body.coriolis_force(&nu);
                assert!(nu.dot(&f).abs() <= 1e-12 * scale * nu.norm_squared());
            }
            let c = v.c_a(&nu);
            let scale = c.abs().max().max(1e-300);
            assert!(
                (c + c.transpose()).abs().max() <= 1e-12 * scale,
                "{name} C_A"
            );
            let c = m2c(&v.m, &nu);
            assert!((c + c.transpose()).abs().max() <= 1e-12 * c.abs().max());
        }
    }
}

/// A vessel with only inertia: no damping, no restoring, no extra weights.
fn inertia_only(mut v: Vessel) -> Vessel {
    v.damping = Damping::none();
    v.restoring = Restoring::None;
    v.extra_weights = ExtraWeights::default();
    v.attitude = AttitudeRepresentation::Quaternion;
    // The full C_A of Theorem 1 (REMUS's file neglects its Munk moments).
    v.c_a_keep = None;
    v
}

#[test]
fn kinetic_energy_is_conserved_without_damping_restoring_or_forces() {
    for name in ["otter", "remus100", "supply"] {
        let v = inertia_only(catalogue(name).vessel);
        let nu0 = match name {
            "supply" => Vector6::new(3.0, 1.0, 0.2, 0.02, 0.01, 0.03),
            // Free of damping, the Munk moment tumbles a torpedo: keep its rates moderate.
            "remus100" => Vector6::new(1.0, 0.05, 0.05, 0.1, 0.05, 0.05),
            _ => Vector6::new(1.5, 0.4, 0.2, 0.3, -0.2, 0.5),
        };
        let e0 = v.kinetic_energy_j(&nu0);
        // The small REMUS spins fastest: a smaller step for it.
        let h = if name == "remus100" { 0.002 } else { 0.005 };
        let mut sim = Simulator::new(
            v.clone(),
            vec![],
            Environment::calm(),
            State::new(Vector6::zeros(), nu0),
            h,
        );
        let commands = Commands::default();
        let mut worst: f64 = 0.0;
        for _ in 0..(1000.0 / h).round() as usize {
            sim.step(&commands).unwrap();
            let e = v.kinetic_energy_j(&sim.state().nu);
            worst = worst.max((e - e0).abs() / e0);
        }
        assert!((sim.time_s() - 1000.0).abs() < 1e-6);
        println!("{name}: max relative energy error over 1000 s: {worst:e}");
        assert!(worst < 1e-8, "{name}: energy drift {worst:e}");
    }
}

#[test]
fn kinetic_energy_only_decreases_with_damping() {
    let mut rng = Rng::new(5);
    for name in ["otter", "remus100", "supply"] {
        let mut v = inertia_only(catalogue(name).vessel);
        v.damping = catalogue(name).vessel.damping;
        for _ in 0..5 {
            let nu0 = random6(&mut rng, [2.0, 1.0, 0.5, 0.3, 0.3, 0.5]);
            let mut sim = Simulator::new(
                v.clone(),
                vec![],
                Environment::calm(),
                State::new(Vector6::zeros(), nu0),
                0.01,
            );
            let mut e_prev = v.kinetic_energy_j(&nu0);
            let e0 = e_prev;
            for _ in 0..2000 {
                sim.step(&Commands::default()).unwrap();
                let e = v.kinetic_energy_j(&sim.state().nu);
                assert!(
                    e <= e_prev * (1.0 + 1e-12),
                    "{name}: energy rose {e_prev} -> {e}"
                );
                e_prev = e;
            }
            assert!(e_prev < 0.999 * e0, "{name}: damping dissipated nothing");
        }
    }
}

/// Theorem 2: in a current constant in NED, integrating eq. (32) in nu (our simulator,
/// the current rotated into BODY at each stage) and eqs. (37)-(38) in nu_r (written out
/// here) gives the same trajectory.
#[test]
fn theorem_2_relative_velocity_form_gives_the_same_trajectory() {
    for name in ["otter", "supply"] {
        let loaded = catalogue(name);
        let v = loaded.vessel.clone();
        let scale_tau = v.m[(0, 0)];
        let tau = Vector6::new(1.0, 0.3, 0.0, 0.05, 0.0, 0.2) * scale_tau;
        let current_ned = Vector3::new(0.3, -0.4, 0.02) * if name == "supply" { 3.0 } else { 1.0 };
        let eta0 = Vector6::new(0.0, 0.0, 0.0, 0.05, -0.02, 0.3);
        let nu0 = Vector6::new(1.0, 0.1, 0.0, 0.0, 0.0, 0.05);
        let h = 0.01;
        let steps = 6000;

        let mut sim = Simulator::new(
            v.clone(),
            vec![],
            Environment::calm(),
            State::new(eta0, nu0),
            h,
        );
        let commands = Commands {
            tau_body: tau,
            ..Default::default()
        };
        let sample = EnvironmentSample {
            current_ned_mps: current_ned,
            ..Default::default()
        };

        // (37)-(38): x = [eta, nu_r].
        let rot0 = rotation_zyx(eta0[3], eta0[4], eta0[5]);
        let vc0 = rot0.transpose() * current_ned;
        let mut x = SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&eta0);
        x.fixed_rows_mut::<6>(6)
            .copy_from(&(nu0 - Vector6::new(vc0.x, vc0.y, vc0.z, 0.0, 0.0, 0.0)));
        let f = |_: vessel_sim::model::integrator::Stage, x: &SVector<f64, 12>| {
            let eta: Vector6 = x.fixed_rows::<6>(0).into_owned();
            let nu_r: Vector6 = x.fixed_rows::<6>(6).into_owned();
            let rot = rotation_zyx(eta[3], eta[4], eta[5]);
            let mut d = eta_dot(&eta, &nu_r);
            d[0] += current_ned.x;
            d[1] += current_ned.y;
            d[2] += current_ned.z;
            let a = v.relative_acceleration(&eta, &rot, &nu_r, &tau);
            let mut dx = SVector::<f64, 12>::zeros();
            dx.fixed_rows_mut::<6>(0).copy_from(&d);
            dx.fixed_rows_mut::<6>(6).copy_from(&a);
            dx
        };
        let (mut worst_eta, mut worst_nu): (f64, f64) = (0.0, 0.0);
        for _ in 0..steps {
            sim.step_with_sample(&commands, sample.clone()).unwrap();
            x = rk4(&x, h, f).0;
            let s = sim.state();
            let eta: Vector6 = x.fixed_rows::<6>(0).into_owned();
            let rot = rotation_zyx(eta[3], eta[4], eta[5]);
            let vc = rot.transpose() * current_ned;
            let nu =
                x.fixed_rows::<6>(6).into_owned() + Vector6::new(vc.x, vc.y, vc.z, 0.0, 0.0, 0.0);
            worst_eta = worst_eta.max((s.eta - eta).abs().max() / eta.abs().max().max(1.0));
            worst_nu = worst_nu.max((s.nu - nu).abs().max() / nu.abs().max());
        }
        println!("{name}: Theorem 2, max relative difference eta {worst_eta:e}, nu {worst_nu:e}");
        assert!(
            worst_eta < 1e-8 && worst_nu < 1e-8,
            "{name}: {worst_eta:e} {worst_nu:e}"
        );
        // The current did move the craft: the two forms agree on a non-trivial motion.
        let mut calm = Simulator::new(
            v.clone(),
            vec![],
            Environment::calm(),
            State::new(eta0, nu0),
            h,
        );
        for _ in 0..steps {
            calm.step(&commands).unwrap();
        }
        assert!(
            (calm.state().eta - sim.state().eta)
                .fixed_rows::<2>(0)
                .norm()
                > 1.0
        );
    }
}

/// Neglected C_A entries (REMUS): the fast product equals the masked matrix times nu_r,
/// and the masked C_A is still skew-symmetric.
#[test]
fn neglected_added_mass_coriolis_terms() {
    let v = catalogue("remus100").vessel;
    assert!(v.c_a_keep.is_some());
    let mut rng = Rng::new(3);
    for _ in 0..100 {
        let nu_r = random6(&mut rng, [2.0, 0.5, 0.5, 0.5, 0.5, 0.5]);
        let c = v.c_a(&nu_r);
        assert!((c + c.transpose()).abs().max() <= 1e-14 * c.abs().max());
        assert_eq!(c[(4, 0)], 0.0);
        assert_eq!(c[(0, 5)], 0.0);
        let f = v.c_a_force(&nu_r);
        assert!(
            (f - c * nu_r).abs().max() <= 1e-13 * c.abs().max() * nu_r.abs().max(),
            "{:?} vs {:?}",
            f,
            c * nu_r
        );
    }
}

/// A free-floating craft in a uniform current ends up drifting with it (nu_r -> 0), and
/// the reported current load points along the current while it is still at rest.
/// (PVS's Otter, `otter`, does not: its separate payload weight propels it when trimmed;
/// see config/vessels/otter_consistent.yaml.)
#[test]
fn free_craft_drifts_with_the_current() {
    let v = catalogue("otter_consistent").vessel;
    let current_ned = Vector3::new(0.3, 0.4, 0.0);
    // Heading 30 deg: the current is not along a body axis.
    let eta0 = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 30f64.to_radians());
    let mut sim = Simulator::new(
        v,
        vec![],
        Environment::calm(),
        State::new(eta0, Vector6::zeros()),
        0.02,
    );
    let sample = EnvironmentSample {
        current_ned_mps: current_ned,
        ..Default::default()
    };
    let out = sim
        .step_with_sample(&Commands::default(), sample.clone())
        .unwrap();
    let rot = rotation_zyx(0.0, 0.0, 30f64.to_radians());
    let f_ned = rot * out.loads.current.fixed_rows::<3>(0);
    assert!(
        f_ned.dot(&current_ned) > 0.9 * f_ned.norm() * current_ned.norm(),
        "{f_ned:?}"
    );
    assert_eq!(out.loads.environment, out.loads.current);
    for _ in 0..15_000 {
        sim.step_with_sample(&Commands::default(), sample.clone())
            .unwrap();
    }
    let s = sim.state();
    let r = rotation_zyx(s.eta[3], s.eta[4], s.eta[5]);
    let v_ned = r * s.nu.fixed_rows::<3>(0);
    assert!(
        (v_ned - current_ned).norm() < 1e-3,
        "drift {v_ned:?} vs current {current_ned:?}"
    );
    assert!(s.nu.fixed_rows::<3>(3).norm() < 1e-6);
}
