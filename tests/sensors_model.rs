//! Sensor measurement functions and the suite against physical laws and values derived
//! here by hand: the IMU level at rest, the IMU at a lever arm in a steady turn against a
//! reconstruction from the state, the magnetometer, pressure, DVL, wind sensor and GNSS
//! fix conditions, faults, and random streams that do not depend on other sensors.

use std::path::Path;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::environment::EnvironmentSample;
use vessel_sim::model::kinematics::{frd_to_flu, rotation_zyx};
use vessel_sim::model::sensors::imu::ideal_imu;
use vessel_sim::model::sensors::{Mounting, Reading, SensorInput, SensorSuite};
use vessel_sim::model::{Vector3, Vector6};

fn scenario(text: &str) -> Scenario {
    Scenario::from_yaml_str(text, "test.yaml", Path::new(".")).unwrap()
}

fn input<'a>(
    eta: &'a Vector6,
    nu: &'a Vector6,
    nu_dot: &'a Vector6,
    rot: &'a vessel_sim::model::Matrix3,
    env: &'a EnvironmentSample,
) -> SensorInput<'a> {
    SensorInput {
        eta,
        nu,
        nu_dot,
        rotation: rot,
        environment: env,
    }
}

#[test]
fn imu_noiseless_level_at_rest_reads_g_up_in_flu() {
    let (eta, nu, nu_dot) = (Vector6::zeros(), Vector6::zeros(), Vector6::zeros());
    let rot = rotation_zyx(0.0, 0.0, 0.0);
    let env = EnvironmentSample::default();
    let i = input(&eta, &nu, &nu_dot, &rot, &env);
    let m = Mounting {
        position_m: Vector3::new(1.2, -0.4, -0.7),
        ..Mounting::default()
    };
    let (f, w) = ideal_imu(&i, &m, 9.81, None);
    let f_flu = frd_to_flu(&f);
    assert!(
        (f_flu - Vector3::new(0.0, 0.0, 9.81)).norm() < 1e-9,
        "{f_flu}"
    );
    assert!(w.norm() < 1e-15);
    // Mounted rolled +90 deg (sensor y along body down): g up appears along sensor -y FRD.
    let m = Mounting {
        sensor_to_body: rotation_zyx(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        ..m
    };
    let (f, _) = ideal_imu(&i, &m, 9.81, None);
    assert!((f - Vector3::new(0.0, -9.81, 0.0)).norm() < 1e-9, "{f}");
}

/// r x (a) with plain arrays, written out for the reconstruction.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[test]
fn imu_in_a_steady_turn_at_a_lever_arm_equals_the_reconstruction_from_the_state() {
    let s = scenario(
        "simulation: {rate_hz: 50}\nvessel: otter_consistent\n\
         commands: {thruster_speed: {port: 100, starboard: 40}}\n\
         sensors:\n  - {name: imu_arm, type: imu, rate_hz: 50, position_m: [1.0, 0.4, -0.5], rpy_deg: [0, 0, 30]}\n",
    );
    let mut sim = s.build_simulator().unwrap();
    let mut suite = s.build_sensor_suite();
    let c = s.initial_commands();
    let k = suite
        .sensors()
        .iter()
        .position(|x| x.name() == "imu_arm")
        .unwrap();
    for _ in 0..(120 * 50) {
        sim.step(&c).unwrap();
        suite.sample_state(sim.state(), &sim.last_output().environment);
    }
    let st = sim.state();
    // A steady turn: yaw rate well away from 0, the acceleration small but not zero.
    assert!(st.nu[5].abs() > 0.05, "r = {}", st.nu[5]);
    let Reading::Imu {
        specific_force_mps2: f,
        angular_rate_rad_s: w,
        ..
    } = suite.sensors()[k].latest().unwrap().reading
    else {
        panic!("not an IMU")
    };
    // Reconstruction: a = v_dot + w x v + w_dot x r + w x (w x r) - R^T [0, 0, g], then
    // into the sensor axes rotated 30 deg about body z.
    let v = [st.nu[0], st.nu[1], st.nu[2]];
    let om = [st.nu[3], st.nu[4], st.nu[5]];
    let vd = [st.nu_dot[0], st.nu_dot[1], st.nu_dot[2]];
    let omd = [st.nu_dot[3], st.nu_dot[4], st.nu_dot[5]];
    let r = [1.0, 0.4, -0.5];
    let (phi, theta) = (st.eta[3], st.eta[4]);
    // R^T [0, 0, g] = g [-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi)].
    let gb = [
        -9.81 * theta.sin(),
        9.81 * theta.cos() * phi.sin(),
        9.81 * theta.cos() * phi.cos(),
    ];
    let wv = cross(om, v);
    let wdr = cross(omd, r);
    let wwr = cross(om, cross(om, r));
    let a: Vec<f64> = (0..3)
        .map(|i| vd[i] + wv[i] + wdr[i] + wwr[i] - gb[i])
        .collect();
    let (s30, c30) = 30f64.to_radians().sin_cos();
    let to_sensor = |x: &[f64]| [c30 * x[0] + s30 * x[1], -s30 * x[0] + c30 * x[1], x[2]];
    let f_ref = to_sensor(&a);
    let w_ref = to_sensor(&om);
    for i in 0..3 {
        assert!(
            (f[i] - f_ref[i]).abs() <= 1e-6 * f_ref[i].abs().max(1e-3),
            "f[{i}] {} vs {}",
            f[i],
            f_ref[i]
        );
        assert!(
            (w[i] - w_ref[i]).abs() <= 1e-6 * w_ref[i].abs().max(1e-6),
            "w[{i}]"
        );
    }
    // The centripetal term is really there (the lever arm matters at this tolerance).
    assert!(wwr[0].abs() > 1e-3, "centripetal {}", wwr[0]);
}

#[test]
fn magnetometer_pressure_dvl_wind_and_gnss_fix_follow_their_laws() {
    let s = scenario(
        "simulation: {rate_hz: 10}\nvessel: remus100\n\
         magnetic_field: {intensity_nt: 50000, declination_deg: 10, inclination_deg: 60}\n\
         water_depth_m: 20\n\
         sensors:\n  - {name: mag, type: magnetometer, rate_hz: 10}\n\
         \x20 - {name: p, type: pressure, rate_hz: 10, position_m: [0, 0, 0.5]}\n\
         \x20 - {name: dvl2, type: dvl, rate_hz: 10, position_m: [1, 0, 0], max_range_m: 15}\n\
         \x20 - {name: wind, type: wind_sensor, rate_hz: 10, position_m: [0, 0, -2]}\n\
         \x20 - {name: g2, type: gnss, rate_hz: 10, position_m: [0, 0, -0.2]}\n",
    );
    let mut suite = SensorSuite::new(
        s.sensors
            .specs
            .iter()
            .filter(|x| ["mag", "p", "dvl2", "wind", "g2"].contains(&x.name.as_str()))
            .cloned()
            .collect(),
        s.sensors.model_world(&s.vessel),
        1,
        0.1,
    );
    let psi = 0.7f64;
    let eta = Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, psi);
    let nu = Vector6::new(1.5, 0.0, 0.0, 0.0, 0.0, 0.1);
    let rot = rotation_zyx(0.0, 0.0, psi);
    let env = EnvironmentSample {
        wind_ned_mps: Vector3::new(0.0, 5.0, 0.0),
        ..Default::default()
    };
    suite.sample(0.0, &input(&eta, &nu, &Vector6::zeros(), &rot, &env));
    let get = |n: &str| {
        let x = suite.sensors().iter().find(|x| x.name() == n).unwrap();
        (x.latest().map(|s| s.reading), x.valid())
    };
    // Compass: the horizontal field points at magnetic north, 10 deg east of true north.
    let Some(Reading::Magnetometer { field_t }) = get("mag").0 else {
        panic!()
    };
    let heading = -(field_t.y.atan2(field_t.x)) + 10f64.to_radians();
    assert!((heading - psi).abs() < 1e-12, "{heading}");
    assert!((field_t.norm() - 5e-5).abs() < 1e-15);
    // Pressure at 10.5 m: p_atm + rho g z with the REMUS file's rho = 1026, g = 9.81.
    let Some(Reading::Pressure { pressure_pa }) = get("p").0 else {
        panic!()
    };
    assert!((pressure_pa - (101_325.0 + 1026.0 * 9.81 * 10.5)).abs() < 1e-8);
    // DVL 1 m ahead, altitude 10 m < 15 m: v + w x r = [1.5, 0.1, 0].
    let Some(Reading::Dvl { velocity_mps }) = get("dvl2").0 else {
        panic!()
    };
    assert!((velocity_mps - Vector3::new(1.5, 0.1, 0.0)).norm() < 1e-12);
    // Apparent wind: the air (0, 5) NED in BODY, less the sensor's own velocity.
    let Some(Reading::Wind { velocity_mps }) = get("wind").0 else {
        panic!()
    };
    let air = rot.transpose() * Vector3::new(0.0, 5.0, 0.0);
    assert!((velocity_mps - (air - Vector3::new(1.5, 0.0, 0.0))).norm() < 1e-12);
    // The GNSS antenna is 9.8 m under water: no fix.
    let Some(Reading::Gnss(g)) = get("g2").0 else {
        panic!()
    };
    assert!(!g.fix);
    // Deeper than the DVL's range: no lock, no sample, counted.
    let eta = Vector6::new(0.0, 0.0, 2.0, 0.0, 0.0, psi);
    suite.sample(0.1, &input(&eta, &nu, &Vector6::zeros(), &rot, &env));
    let dvl = suite.sensors().iter().find(|x| x.name() == "dvl2").unwrap();
    assert!(!dvl.valid());
    assert_eq!(dvl.dropped, 1);
    assert!(dvl.fresh().is_none());
}

fn imu_series(s: &Scenario, name: &str, n: usize) -> Vec<[f64; 6]> {
    let mut suite = s.build_sensor_suite();
    let k = suite
        .sensors()
        .iter()
        .position(|x| x.name() == name)
        .unwrap();
    let (eta, nu, nu_dot) = (Vector6::zeros(), Vector6::zeros(), Vector6::zeros());
    let rot = rotation_zyx(0.0, 0.0, 0.0);
    let env = EnvironmentSample::default();
    let mut out = Vec::new();
    for i in 0..n {
        suite.sample(
            i as f64 * s.step_s(),
            &input(&eta, &nu, &nu_dot, &rot, &env),
        );
        if let Some(smp) = suite.sensors()[k].fresh() {
            if let Reading::Imu {
                specific_force_mps2: f,
                angular_rate_rad_s: w,
                ..
            } = smp.reading
            {
                out.push([f.x, f.y, f.z, w.x, w.y, w.z]);
            }
        }
    }
    out
}

#[test]
fn each_sensor_has_its_own_stream_same_seed_same_samples() {
    let base = "simulation: {rate_hz: 10, seed: 4}\nvessel: otter_consistent\n";
    let a = scenario(base);
    let b = scenario(&format!(
        "{base}sensors:\n  - {{name: extra, type: imu, rate_hz: 10, gyro: {{white_sigma: 0.1}}}}\n  - {{name: compass, enabled: false}}\n"
    ));
    assert_eq!(b.sensors.specs.len(), a.sensors.specs.len());
    let (xa, xb, xa2) = (
        imu_series(&a, "imu", 200),
        imu_series(&b, "imu", 200),
        imu_series(&a, "imu", 200),
    );
    assert_eq!(xa.len(), 200);
    assert_eq!(xa, xb, "another sensor changed the imu's stream");
    assert_eq!(xa, xa2);
    let c = scenario(&base.replace("seed: 4", "seed: 5"));
    assert_ne!(xa, imu_series(&c, "imu", 200));
}

#[test]
fn faults_freeze_offset_and_scale() {
    let s = scenario(
        "simulation: {rate_hz: 10}\nvessel: otter_consistent\n\
         sensors:\n  - {name: imu, accelerometer: {white_sigma: 0.01}, gyro: {white_sigma: 0.001}}\n\
         timeline:\n  - at_s: 1\n    sensor_faults:\n      - {sensor: imu, fault: frozen, duration_s: 1}\n\
         \x20 - at_s: 3\n    sensor_faults:\n      - {sensor: imu, fault: bias_step, duration_s: 1, bias: [0.5, 0, 0], gyro_bias: [0, 0, 0.2]}\n\
         \x20 - at_s: 5\n    sensor_faults:\n      - {sensor: imu, fault: noise_scale, duration_s: 1, scale: 0}\n",
    );
    let x = imu_series(&s, "imu", 70);
    assert_eq!(x.len(), 70);
    // Frozen from 1 s to 2 s: the sample before repeats.
    for i in 10..20 {
        assert_eq!(x[i], x[9]);
    }
    assert_ne!(x[20], x[9]);
    // Bias step 3-4 s: +0.5 m/s^2 on x, +0.2 rad/s on z, far beyond the noise.
    for y in &x[30..40] {
        assert!((y[0] - 0.5).abs() < 0.06 && (y[5] - 0.2).abs() < 0.006);
    }
    assert!(x[40][0].abs() < 0.06);
    // Noise scale 0 from 5 to 6 s: the true values exactly (no other error configured).
    for y in &x[50..60] {
        assert_eq!(*y, [0.0, 0.0, -9.81, 0.0, 0.0, 0.0]);
    }
    assert_ne!(x[60], [0.0, 0.0, -9.81, 0.0, 0.0, 0.0]);
}
