//! Sensor outputs by value against computations written here from geometry alone, never
//! from the model's own formulas: the dual-antenna heading against the azimuth of the
//! vector between the two antennas' NED positions; the wind sensor and the accelerometer
//! against numerical derivatives of the sensor point's NED position along a prescribed
//! motion (so v + omega x r and v_dot + omega x v + omega_dot x r + omega x (omega x r)
//! are never written down); the magnetometer's north, east and down components against
//! F cos I cos D, F cos I sin D, F sin I for the inclination and declination of a scenario.
//! The rotations are built here too (zyx Euler angles, R = Rz(psi) Ry(theta) Rx(phi)).

use std::path::Path;

use vessel_sim::config::scenario::Scenario;
use vessel_sim::model::environment::EnvironmentSample;
use vessel_sim::model::rng::Rng;
use vessel_sim::model::sensors::imu::{Imu, ImuParameters};
use vessel_sim::model::sensors::wind_sensor::{WindSensor, WindSensorParameters};
use vessel_sim::model::sensors::{Mounting, Reading, SensorInput, World};
use vessel_sim::model::{Matrix3, Vector3, Vector6};

/// BODY -> NED for roll, pitch, yaw (rad): Rz(psi) Ry(theta) Rx(phi), element by element.
fn rot(phi: f64, theta: f64, psi: f64) -> Matrix3 {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let rz = Matrix3::new(cp, -sp, 0.0, sp, cp, 0.0, 0.0, 0.0, 1.0);
    let ry = Matrix3::new(ct, 0.0, st, 0.0, 1.0, 0.0, -st, 0.0, ct);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cf, -sf, 0.0, sf, cf);
    rz * ry * rx
}

fn eta_of(p: Vector3, phi: f64, theta: f64, psi: f64) -> Vector6 {
    Vector6::new(p.x, p.y, p.z, phi, theta, psi)
}

fn scenario(text: &str) -> Scenario {
    Scenario::from_yaml_str(text, "test.yaml", Path::new(".")).unwrap()
}

/// The angle a - b in (-pi, pi].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

#[test]
fn dual_antenna_heading_is_the_true_azimuth_of_the_baseline() {
    // Antenna 1 at the mounting position, antenna 2 at position + baseline (BODY): a
    // baseline off the x axis, so its azimuth is not the yaw even when level.
    let (a1, baseline) = ([0.8, -0.3, -1.5], [1.6, 0.35, -0.1]);
    let s = scenario(&format!(
        "simulation: {{rate_hz: 10}}\nvessel: otter\n\
         sensors:\n  - {{name: gnss2, type: gnss, rate_hz: 10, position_m: {a1:?}, \
         dual_antenna: {{baseline_m: {baseline:?}, heading: {{}}}}}}\n"
    ));
    let mut suite = s.build_sensor_suite();
    let k = suite
        .sensors()
        .iter()
        .position(|x| x.name() == "gnss2")
        .unwrap();
    let (a1, a2) = (
        Vector3::from(a1),
        Vector3::from(a1) + Vector3::from(baseline),
    );
    let env = EnvironmentSample::default();
    let (nu, nu_dot) = (Vector6::zeros(), Vector6::zeros());
    let p0 = Vector3::new(120.0, -45.0, 0.0);
    let mut worst: f64 = 0.0;
    let mut n = 0;
    // Yaws across the +-180 deg seam and round the circle, level and with roll and pitch.
    for yaw_deg in [
        0.0, 37.0, 90.0, 135.0, 172.0, 179.5, 180.0, -179.5, -172.0, -100.0, -45.0, -5.0,
    ] {
        for (roll_deg, pitch_deg) in [(0.0, 0.0), (12.0, -7.0), (-25.0, 15.0)] {
            let (phi, theta, psi): (f64, f64, f64) = (
                f64::to_radians(roll_deg),
                f64::to_radians(pitch_deg),
                f64::to_radians(yaw_deg),
            );
            let r = rot(phi, theta, psi);
            let eta = eta_of(p0, phi, theta, psi);
            suite.sample(
                n as f64 * 0.1,
                &SensorInput {
                    eta: &eta,
                    nu: &nu,
                    nu_dot: &nu_dot,
                    rotation: &r,
                    environment: &env,
                },
            );
            n += 1;
            let Reading::Gnss(g) = suite.sensors()[k].latest().unwrap().reading else {
                panic!("not a GNSS reading")
            };
            let heading = g
                .heading_rad
                .expect("a dual-antenna receiver gives a heading");
            // The two antennas in NED and the azimuth (from North, clockwise) of 1 -> 2.
            let (n1, n2) = (p0 + r * a1, p0 + r * a2);
            let d = n2 - n1;
            let azimuth = d.y.atan2(d.x);
            let err = angle_diff(heading, azimuth).abs();
            worst = worst.max(err);
            assert!(
                err < 1e-12,
                "yaw {yaw_deg} roll {roll_deg} pitch {pitch_deg} deg: heading {:.6} deg, \
                 the baseline's azimuth {:.6} deg",
                heading.to_degrees(),
                azimuth.to_degrees()
            );
            assert!(
                (-std::f64::consts::PI..=std::f64::consts::PI).contains(&heading),
                "heading {heading} outside [-pi, pi]"
            );
        }
    }
    println!("dual-antenna heading: {n} attitudes, worst error {worst:.3e} rad");
}

/// Rotation by angle |w| t about the BODY axis w, applied after R0 (constant body rate).
fn rotated(r0: &Matrix3, w: &Vector3, t: f64) -> Matrix3 {
    let angle = w.norm() * t;
    let k = w / w.norm();
    let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    // Rodrigues: exp(angle [k]x) = I + sin(angle) [k]x + (1 - cos(angle)) [k]x^2.
    let e = Matrix3::identity() + kx * angle.sin() + kx * kx * (1.0 - angle.cos());
    r0 * e
}

#[test]
fn wind_sensor_off_every_axis_under_rotation_and_translation() {
    // Lever arm off every axis, the sensor itself tilted, every rate component non-zero.
    let r_arm = Vector3::new(1.2, -0.7, -2.5);
    let r_bs = rot(0.1, -0.15, 0.6);
    let mounting = Mounting {
        position_m: r_arm,
        sensor_to_body: r_bs,
    };
    let (phi, theta, psi) = (0.2, -0.1, 2.5);
    let r0 = rot(phi, theta, psi);
    let v = Vector3::new(3.0, -0.5, 0.2);
    let w = Vector3::new(0.3, -0.2, 0.4);
    let wind_ned = Vector3::new(-4.0, 6.0, 0.5);
    let eta = eta_of(Vector3::new(10.0, 20.0, 0.0), phi, theta, psi);
    let nu = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
    let nu_dot = Vector6::zeros();
    let env = EnvironmentSample {
        wind_ned_mps: wind_ned,
        ..EnvironmentSample::default()
    };
    let input = SensorInput {
        eta: &eta,
        nu: &nu,
        nu_dot: &nu_dot,
        rotation: &r0,
        environment: &env,
    };
    let mut rng = Rng::new(7);
    let mut sensor = WindSensor::new(WindSensorParameters::default(), 0.1, &mut rng);
    let Reading::Wind { velocity_mps: m } =
        sensor.measure(&input, &mounting, &Vector3::zeros(), 1.0, &mut rng)
    else {
        panic!("not a wind reading")
    };
    // The sensor point's NED velocity: the CO's R v plus the rate of change of R(t) r,
    // R(t) the attitude turning at the body rate w, by a central difference.
    let h = 1e-5;
    let dr = (rotated(&r0, &w, h) * r_arm - rotated(&r0, &w, -h) * r_arm) / (2.0 * h);
    let point_ned = r0 * v + dr;
    // The air relative to the sensor, in NED, then in the sensor's axes.
    let reference = r_bs.transpose() * (r0.transpose() * (wind_ned - point_ned));
    let err = (m - reference).norm();
    println!(
        "wind sensor: measured {m:?}, reference {reference:?}, error {err:.3e} m/s; \
         the lever arm's own velocity {:.3} m/s",
        dr.norm()
    );
    assert!(
        err < 1e-8,
        "apparent wind {m:?} m/s, expected {reference:?} (error {err:.3e})"
    );
    // The rotation's share is large against the bound.
    assert!(dr.norm() > 0.5, "|d(R r)/dt| {}", dr.norm());
}

#[test]
fn magnetometer_components_follow_inclination_and_declination() {
    let mut checked = 0;
    // (intensity nT, declination deg, inclination deg): high north, mid-latitude west
    // declination, near the equator, southern hemisphere (field pointing up).
    for (f_nt, d_deg, i_deg) in [
        (50_600.0, 3.5, 75.3),
        (48_000.0, -12.0, 62.0),
        (33_000.0, -1.5, 8.0),
        (58_500.0, 16.0, -68.5),
    ] {
        let s = scenario(&format!(
            "simulation: {{rate_hz: 10}}\nvessel: otter\n\
             magnetic_field: {{intensity_nt: {f_nt}, declination_deg: {d_deg}, inclination_deg: {i_deg}}}\n\
             sensors:\n  - {{name: mag, type: magnetometer, rate_hz: 10, rpy_deg: [0, 0, 0]}}\n"
        ));
        let mut suite = s.build_sensor_suite();
        let k = suite
            .sensors()
            .iter()
            .position(|x| x.name() == "mag")
            .unwrap();
        let (f, d, i) = (f_nt * 1e-9, f64::to_radians(d_deg), f64::to_radians(i_deg));
        let expected_ned = Vector3::new(f * i.cos() * d.cos(), f * i.cos() * d.sin(), f * i.sin());
        let env = EnvironmentSample::default();
        let (nu, nu_dot) = (Vector6::zeros(), Vector6::zeros());
        // Level heading north the sensor's FRD axes are N, E, D; then a tilted craft,
        // whose axes see R^T of the field.
        for (t, (phi, theta, psi)) in [(0.0, 0.0, 0.0), (0.3, -0.2, 2.2)].iter().enumerate() {
            let r = rot(*phi, *theta, *psi);
            let eta = eta_of(Vector3::zeros(), *phi, *theta, *psi);
            suite.sample(
                t as f64 * 0.1,
                &SensorInput {
                    eta: &eta,
                    nu: &nu,
                    nu_dot: &nu_dot,
                    rotation: &r,
                    environment: &env,
                },
            );
            let Reading::Magnetometer { field_t } = suite.sensors()[k].latest().unwrap().reading
            else {
                panic!("not a magnetometer reading")
            };
            let expected = r.transpose() * expected_ned;
            for axis in 0..3 {
                assert!(
                    (field_t[axis] - expected[axis]).abs() < 1e-9 * f,
                    "F {f_nt} nT, D {d_deg} deg, I {i_deg} deg, attitude {t}: axis {axis} \
                     {:.3} nT, expected {:.3} nT (N, E, D = {:.3?} nT)",
                    field_t[axis] * 1e9,
                    expected[axis] * 1e9,
                    (expected_ned * 1e9).as_slice()
                );
            }
            checked += 1;
        }
        // The world the suite was given holds the same NED field.
        let w: &World = suite.world();
        assert!((w.magnetic_field_ned_t - expected_ned).norm() < 1e-9 * f);
    }
    println!("magnetometer: {checked} (field, attitude) cases within 1e-9 F");
}

/// A prescribed motion of the CO: NED position and zyx Euler angles, smooth in t, with
/// every component of the acceleration and of the angular acceleration non-zero.
fn position(t: f64) -> Vector3 {
    Vector3::new(
        2.0 * t + 0.9 * t * t,
        -t + 0.3 * t * t * t,
        0.2 * (2.0 * t).sin(),
    )
}
fn euler(t: f64) -> (f64, f64, f64) {
    (
        0.15 * (1.3 * t).sin(),
        -0.1 + 0.08 * t * t,
        3.0 + 0.5 * t + 0.4 * t * t,
    )
}
fn attitude(t: f64) -> Matrix3 {
    let (phi, theta, psi) = euler(t);
    rot(phi, theta, psi)
}

/// Fourth-order central first derivative of f at t.
fn d1<T>(f: impl Fn(f64) -> T, t: f64, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
{
    (f(t - 2.0 * h) * (1.0 / 12.0) - f(t - h) * (8.0 / 12.0) + f(t + h) * (8.0 / 12.0)
        - f(t + 2.0 * h) * (1.0 / 12.0))
        * (1.0 / h)
}

/// Fourth-order central second derivative of f at t.
fn d2(f: impl Fn(f64) -> Vector3, t: f64, h: f64) -> Vector3 {
    (-f(t - 2.0 * h) + f(t - h) * 16.0 - f(t) * 30.0 + f(t + h) * 16.0 - f(t + 2.0 * h))
        / (12.0 * h * h)
}

/// The body velocities at t: v = R^T p_dot, omega from [omega]x = R^T R_dot.
fn nu_at(t: f64) -> Vector6 {
    let h = 1e-4;
    let r = attitude(t);
    let v = r.transpose() * d1(position, t, h);
    let s = r.transpose() * d1(attitude, t, h);
    // The skew part (s is skew up to the derivative's error).
    let w = Vector3::new(
        0.5 * (s[(2, 1)] - s[(1, 2)]),
        0.5 * (s[(0, 2)] - s[(2, 0)]),
        0.5 * (s[(1, 0)] - s[(0, 1)]),
    );
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

#[test]
fn accelerometer_while_the_craft_and_its_rotation_accelerate() {
    let r_arm = Vector3::new(1.4, -0.6, -0.9);
    let r_bs = rot(-0.2, 0.1, 0.7);
    let mounting = Mounting {
        position_m: r_arm,
        sensor_to_body: r_bs,
    };
    let world = World::default();
    let g = world.gravity_mps2;
    let mut rng = Rng::new(3);
    let mut imu = Imu::new(ImuParameters::default(), &world, 0.01, &mut rng);
    let mut worst: f64 = 0.0;
    for t in [0.3, 1.1, 2.0] {
        let r = attitude(t);
        let (phi, theta, psi) = euler(t);
        let eta = eta_of(position(t), phi, theta, psi);
        let nu = nu_at(t);
        let nu_dot = d1(nu_at, t, 1e-3);
        let env = EnvironmentSample::default();
        let input = SensorInput {
            eta: &eta,
            nu: &nu,
            nu_dot: &nu_dot,
            rotation: &r,
            environment: &env,
        };
        let Reading::Imu {
            specific_force_mps2: f,
            angular_rate_rad_s: w,
            ..
        } = imu.measure(
            &input,
            &mounting,
            &world,
            &Vector3::zeros(),
            &Vector3::zeros(),
            1.0,
            &mut rng,
        )
        else {
            panic!("not an IMU reading")
        };
        // The sensor point's NED acceleration from its NED position alone; what an
        // accelerometer feels is that minus gravity (down, +g in NED), in its own axes.
        let point = |t: f64| position(t) + attitude(t) * r_arm;
        let a_ned = d2(point, t, 1e-3);
        let f_ref = r_bs.transpose() * (r.transpose() * (a_ned - Vector3::new(0.0, 0.0, g)));
        let w_ref = r_bs.transpose() * nu.fixed_rows::<3>(3).into_owned();
        let err = (f - f_ref).norm();
        worst = worst.max(err);
        let v_dot = nu_dot.fixed_rows::<3>(0).into_owned();
        let w_dot = nu_dot.fixed_rows::<3>(3).into_owned();
        println!(
            "t {t}: f {f:?}, reference {f_ref:?}, error {err:.3e} m/s^2; |v_dot| {:.3}, \
             |omega_dot x r| {:.3} m/s^2",
            v_dot.norm(),
            w_dot.cross(&r_arm).norm()
        );
        assert!(
            err < 1e-6,
            "t {t} s: specific force {f:?} m/s^2, expected {f_ref:?} (error {err:.3e})"
        );
        assert!((w - w_ref).norm() < 1e-12, "rate {w:?} vs {w_ref:?}");
        // The craft really accelerates, and so does its rotation, well beyond the bound.
        assert!(v_dot.norm() > 0.5 && w_dot.cross(&r_arm).norm() > 0.3);
    }
    println!("accelerometer: worst error {worst:.3e} m/s^2");
}
