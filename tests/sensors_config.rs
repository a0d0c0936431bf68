//! Bad sensor configuration is refused with the file, line, key and reason; a scenario
//! overrides, adds and removes sensors by name.

use std::path::Path;

use vessel_sim::config::scenario::Scenario;

fn refused(text: &str) -> String {
    match Scenario::from_yaml_str(text, "s.yaml", Path::new(".")) {
        Ok(_) => panic!("accepted a bad sensor:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const HEAD: &str = "simulation: {rate_hz: 20}\nvessel: otter_consistent\nsensors:\n";

#[test]
fn bad_sensors_are_refused_with_file_line_key_and_reason() {
    let cases = [
        (
            "  - name: sonar\n    type: sonar\n    rate_hz: 1\n",
            "s.yaml:5: sensors[0].type: unknown sensor type `sonar`; expected one of imu, gnss, magnetometer, pressure, dvl, wind_sensor",
        ),
        (
            "  - name: imu2\n    type: imu\n    rate_hz: 10\n    gyro:\n      noise_density: -1.0e-4\n",
            "s.yaml:8: sensors[0].gyro.noise_density: expected a finite number >= 0, got -0.0001",
        ),
        (
            "  - name: imu2\n    type: imu\n    rate_hz: 30\n",
            "s.yaml:6: sensors[0].rate_hz: expected a rate that divides simulation.rate_hz = 20 Hz, got 30 Hz",
        ),
        (
            "  - name: imu2\n    type: imu\n    rate_hz: 10\n    latency_s: 0.03\n",
            "s.yaml:7: sensors[0].latency_s: expected a latency >= 0 that is a whole number of loop ticks (1 / 20 s), got 0.03 s",
        ),
        (
            "  - {name: a, type: imu, rate_hz: 10}\n  - name: a\n    type: gnss\n    rate_hz: 5\n",
            "s.yaml:5: sensors[1].name: duplicate sensor name `a`",
        ),
        (
            "  - name: g\n    type: gnss\n    rate_hz: 5\n    gyro: {white_sigma: 1}\n",
            "s.yaml:7: sensors[0].gyro: `gyro` does not apply to a gnss sensor (its keys: horizontal, vertical, velocity, dual_antenna)",
        ),
        (
            // An override of the catalogue IMU: the error is in the scenario, at its key.
            "  - name: imu\n    rate_hz: 3\n",
            "s.yaml:5: sensors[0].rate_hz: expected a rate that divides simulation.rate_hz = 20 Hz, got 3 Hz",
        ),
        (
            "  - {name: d, type: dvl, rate_hz: 5}\n",
            "s.yaml:4: sensors[0].max_range_m: expected a maximum bottom-lock range > min_range_m = 0 m, got NaN",
        ),
    ];
    for (sensors, expected) in cases {
        assert_eq!(refused(&format!("{HEAD}{sensors}")), expected);
    }
    assert_eq!(
        refused("vessel: otter_consistent\ntimeline:\n  - at_s: 5\n    sensor_faults:\n      - {sensor: lidar, fault: outage, duration_s: 1}\n"),
        "s.yaml:5: timeline[0].sensor_faults[0].sensor: no sensor named 'lidar'; the scenario's sensors: [imu, gnss, compass]"
    );
    assert_eq!(
        refused("vessel: otter_consistent\ntimeline:\n  - at_s: 5\n    sensor_faults:\n      - sensor: gnss\n        fault: drift\n        duration_s: 1\n"),
        "s.yaml:6: timeline[0].sensor_faults[0].fault: unknown fault `drift`; expected outage, frozen, bias_step or noise_scale"
    );
    assert_eq!(
        refused("vessel: otter_consistent\norigin: {lat_deg: 95, lon_deg: 0}\n"),
        "s.yaml:2: origin.lat_deg: expected a latitude in [-90, 90] degrees, got 95"
    );
}

#[test]
fn a_scenario_overrides_adds_and_removes_sensors_by_name() {
    let s = Scenario::from_yaml_str(
        &format!(
            "{HEAD}  - {{name: imu, rate_hz: 20, latency_s: 0.1}}\n  - {{name: compass, enabled: false}}\n  - {{name: depth, type: pressure, rate_hz: 2, topic: depth/raw}}\n"
        ),
        "s.yaml",
        Path::new("."),
    )
    .unwrap();
    let names: Vec<&str> = s.sensors.specs.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["imu", "gnss", "depth"]);
    let imu = &s.sensors.specs[0];
    assert_eq!(imu.steps_per_sample, 1);
    assert_eq!(imu.latency_steps, 2);
    // The vessel's other keys are kept (its mounting).
    assert_eq!(imu.mounting.position_m.x, 0.2);
    assert_eq!(
        s.sensors.topics,
        ["sensors/imu", "sensors/gnss", "depth/raw"]
    );
}
