//! The columns of a batch run's table: their names and one step's values, in the order
//! every table format writes them (see `crate::io::batch` for what each column means).

use crate::model::sensors::suite::SensorParameters;
use crate::model::sensors::{Reading, Sensor, SensorSuite};
use crate::model::simulator::{Simulator, State, StepOutput};

const LOADS: [&str; 6] = ["wind", "waves", "drift", "current", "thrust", "environment"];
const DOF: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];

/// The column suffixes of one sensor (after `<name>_`).
fn sensor_suffixes(p: &SensorParameters) -> &'static [&'static str] {
    match p {
        SensorParameters::Imu(i) if i.orientation.is_some() => {
            &["fx", "fy", "fz", "wx", "wy", "wz", "roll", "pitch", "yaw"]
        }
        SensorParameters::Imu(_) => &["fx", "fy", "fz", "wx", "wy", "wz"],
        SensorParameters::Gnss(g) if g.dual_antenna.is_some() => &[
            "fix", "lat", "lon", "height", "vel_N", "vel_E", "vel_D", "heading",
        ],
        SensorParameters::Gnss(_) => &["fix", "lat", "lon", "height", "vel_N", "vel_E", "vel_D"],
        SensorParameters::Magnetometer(_) => &["mx", "my", "mz"],
        SensorParameters::Pressure(_) => &["pressure"],
        SensorParameters::Dvl(_) | SensorParameters::WindSensor(_) => &["vx", "vy", "vz"],
    }
}

/// The column names for this simulator's thrusters and fins and these sensors.
pub fn names(sim: &Simulator, sensors: &SensorSuite) -> Vec<String> {
    let mut cols: Vec<String> = [
        "t", "N", "E", "D", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for t in sim.thrusters() {
        for suffix in ["speed", "angle", "thrust"] {
            cols.push(format!("{}_{suffix}", t.name));
        }
    }
    for f in sim.fins() {
        cols.push(format!("{}_deflection", f.name));
    }
    for l in LOADS {
        for d in DOF {
            cols.push(format!("{l}_{d}"));
        }
    }
    for c in [
        "current_vel_N",
        "current_vel_E",
        "current_vel_D",
        "wind_vel_N",
        "wind_vel_E",
        "wind_vel_D",
        "wave_elevation",
    ] {
        cols.push(c.to_string());
    }
    for s in sensors.sensors() {
        cols.push(format!("{}_stamp", s.name()));
        cols.push(format!("{}_valid", s.name()));
        for suffix in sensor_suffixes(&s.spec.parameters) {
            cols.push(format!("{}_{suffix}", s.name()));
        }
    }
    cols
}

/// Appends one step's values to `row`, in the order of `names` (flags as 0 or 1).
pub fn push_row(row: &mut Vec<f64>, s: &State, o: &StepOutput, sensors: &SensorSuite) {
    row.push(s.time_s);
    row.extend(s.eta.iter().chain(s.nu.iter()));
    for t in &s.thrusters {
        row.extend([t.speed, t.angle_rad, t.thrust_n]);
    }
    row.extend(&s.fin_angles_rad);
    let l = &o.loads;
    for load in [
        &l.wind,
        &l.waves,
        &l.drift,
        &l.current,
        &l.thrust,
        &l.environment,
    ] {
        row.extend(load.iter());
    }
    let e = &o.environment;
    row.extend(e.current_ned_mps.iter().chain(e.wind_ned_mps.iter()));
    row.push(e.wave_elevation_m);
    for sensor in sensors.sensors() {
        push_sensor(row, sensor);
    }
}

/// `_stamp, _valid` and the held values of one sensor (NaN before its first sample).
fn push_sensor(row: &mut Vec<f64>, sensor: &Sensor) {
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let Some(sample) = sensor.latest() else {
        row.extend([f64::NAN, 0.0]);
        let n = sensor_suffixes(&sensor.spec.parameters).len();
        row.extend(std::iter::repeat_n(f64::NAN, n));
        return;
    };
    row.extend([sample.stamp_s, flag(sensor.valid())]);
    let v3 = |row: &mut Vec<f64>, v: &crate::model::Vector3| row.extend([v.x, v.y, v.z]);
    match &sample.reading {
        Reading::Imu {
            specific_force_mps2,
            angular_rate_rad_s,
            orientation,
        } => {
            v3(row, specific_force_mps2);
            v3(row, angular_rate_rad_s);
            if let Some(r) = orientation {
                // zyx angles of R (sensor -> NED).
                let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
                let roll = r[(2, 1)].atan2(r[(2, 2)]);
                let yaw = r[(1, 0)].atan2(r[(0, 0)]);
                row.extend([roll, pitch, yaw]);
            }
        }
        Reading::Gnss(g) => {
            let fix = g.fix && sensor.valid();
            row.extend([flag(fix), g.latitude_deg, g.longitude_deg, g.height_m]);
            v3(row, &g.velocity_ned_mps);
            if let Some(h) = g.heading_rad {
                row.push(h);
            }
        }
        Reading::Magnetometer { field_t } => v3(row, field_t),
        Reading::Pressure { pressure_pa } => row.push(*pressure_pa),
        Reading::Dvl { velocity_mps } | Reading::Wind { velocity_mps } => v3(row, velocity_mps),
    }
}
