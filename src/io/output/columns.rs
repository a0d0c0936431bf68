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

/// The named groups a column list may give besides names and globs: `eta` (N, E, D, phi,
/// theta, psi), `nu` (u, v, w, p, q, r) and `actuators` (every thruster's speed, angle and
/// thrust and every fin's deflection: the columns between `r` and the loads).
fn groups(names: &[String]) -> [(&'static str, Vec<usize>); 3] {
    let at = |n: &str| names.iter().position(|c| c == n);
    let range = |a: &str, b: &str| match (at(a), at(b)) {
        (Some(i), Some(j)) if i <= j => (i..=j).collect(),
        _ => Vec::new(),
    };
    let actuators = match (at("r"), at("wind_X")) {
        (Some(i), Some(j)) => (i + 1..j).collect(),
        _ => Vec::new(),
    };
    [
        ("eta", range("N", "psi")),
        ("nu", range("u", "r")),
        ("actuators", actuators),
    ]
}

/// `pattern` matches all of `name`: `*` any run of characters, `?` any one.
fn glob_match(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // Iterative matching with one backtrack point (the last `*`).
    let (mut i, mut j, mut star, mut mark) = (0, 0, None, 0);
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some(i);
            mark = j;
            i += 1;
        } else if let Some(s) = star {
            i = s + 1;
            mark += 1;
            j = mark;
        } else {
            return false;
        }
    }
    p[i..].iter().all(|&c| c == '*')
}

/// Edit distance (insertions, deletions, substitutions) of `a` and `b`, case-insensitive.
fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (
        a.to_lowercase().chars().collect(),
        b.to_lowercase().chars().collect(),
    );
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The column indices a `--columns` list (or a sweep's `columns:`) keeps of the table
/// `names`, in the table's order, `t` always first. The list is comma-separated names,
/// globs (`*_thrust`, `wind_*`, `imu_?`) and the groups `eta`, `nu`, `actuators`; `time`
/// is `t`. An unknown name, or a glob that matches nothing, is refused with the columns
/// there are (and the nearest name, if one is close).
pub fn select(names: &[String], list: &str) -> Result<Vec<usize>, String> {
    let groups = groups(names);
    let mut keep = vec![false; names.len()];
    if let Some(t) = names.iter().position(|c| c == "t") {
        keep[t] = true;
    }
    let items: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if items.is_empty() {
        return Err(format!(
            "expected column names or globs, comma-separated; the columns are {}",
            names.join(", ")
        ));
    }
    for item in items {
        let item = if item == "time" { "t" } else { item };
        let mut hit = false;
        if let Some((_, members)) = groups.iter().find(|(g, m)| *g == item && !m.is_empty()) {
            members.iter().for_each(|&i| keep[i] = true);
            hit = true;
        } else if item.contains(['*', '?']) {
            for (i, n) in names.iter().enumerate() {
                if glob_match(item, n) {
                    keep[i] = true;
                    hit = true;
                }
            }
        } else if let Some(i) = names.iter().position(|n| n == item) {
            keep[i] = true;
            hit = true;
        }
        if !hit {
            let what = if item.contains(['*', '?']) {
                format!("`{item}` matches no column")
            } else {
                format!("no column `{item}`")
            };
            // The nearest name or group to the item (its wildcards dropped).
            let bare: String = item.chars().filter(|c| !matches!(c, '*' | '?')).collect();
            let nearest = groups
                .iter()
                .filter(|(_, m)| !m.is_empty())
                .map(|(g, _)| *g)
                .chain(names.iter().map(String::as_str))
                .map(|n| (distance(&bare, n), n))
                .min();
            let hint = match nearest {
                Some((d, n)) if d <= 2.max(bare.chars().count() / 3) => {
                    format!(" (did you mean `{n}`?)")
                }
                _ => String::new(),
            };
            let listed: Vec<String> = groups
                .iter()
                .filter(|(_, m)| !m.is_empty())
                .map(|(g, m)| {
                    let cols: Vec<&str> = m.iter().map(|&i| names[i].as_str()).collect();
                    format!("{g} = {}", cols.join(" "))
                })
                .collect();
            return Err(format!(
                "{what}{hint}; the columns are {} (groups: {})",
                names.join(", "),
                listed.join("; ")
            ));
        }
    }
    Ok((0..names.len()).filter(|&i| keep[i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Vec<String> {
        "t,N,E,D,phi,theta,psi,u,v,w,p,q,r,port_speed,port_angle,port_thrust,wind_X,wind_Y,waves_X,wind_vel_N,imu_fx"
            .split(',')
            .map(str::to_string)
            .collect()
    }

    fn picked(list: &str) -> Result<Vec<String>, String> {
        let names = table();
        select(&names, list).map(|ix| ix.into_iter().map(|i| names[i].clone()).collect())
    }

    #[test]
    fn names_globs_and_groups_in_the_table_order_t_first() {
        assert_eq!(picked("u,N").unwrap(), ["t", "N", "u"]);
        assert_eq!(picked("*_thrust").unwrap(), ["t", "port_thrust"]);
        assert_eq!(
            picked("wind_*").unwrap(),
            ["t", "wind_X", "wind_Y", "wind_vel_N"]
        );
        assert_eq!(picked("wind_?").unwrap(), ["t", "wind_X", "wind_Y"]);
        assert_eq!(
            picked("time, eta").unwrap(),
            ["t", "N", "E", "D", "phi", "theta", "psi"]
        );
        assert_eq!(
            picked("actuators,r").unwrap(),
            ["t", "r", "port_speed", "port_angle", "port_thrust"]
        );
        assert_eq!(picked("t,t,t").unwrap(), ["t"]);
        assert_eq!(picked("*").unwrap(), table());
    }

    #[test]
    fn unknown_names_and_empty_globs_are_refused_with_the_list() {
        let e = picked("thetta").unwrap_err();
        assert!(
            e.starts_with("no column `thetta` (did you mean `theta`?); the columns are t, N, E,"),
            "{e}"
        );
        assert!(e.contains("eta = N E D phi theta psi"), "{e}");
        let e = picked("eta_*").unwrap_err();
        assert!(
            e.starts_with("`eta_*` matches no column (did you mean `eta`?)"),
            "{e}"
        );
        let e = picked("u,zzzzzzzz").unwrap_err();
        assert!(e.starts_with("no column `zzzzzzzz`; the columns"), "{e}");
        assert!(picked(" , ").is_err());
    }

    #[test]
    fn globs() {
        assert!(glob_match("*_thrust", "port_thrust"));
        assert!(!glob_match("*_thrust", "port_thrust_x"));
        assert!(glob_match("a*b*c", "aXXbYc"));
        assert!(!glob_match("a*b*c", "aXXbY"));
        assert!(glob_match("**", ""));
        assert!(!glob_match("?", ""));
    }
}
