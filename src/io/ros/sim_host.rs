//! `SimHost` over the library's `Scenario` and `Simulator`: stepping with the scenario's
//! commands and timeline underneath the ROS commands, reset, thruster list, and the
//! environment as ROS parameters.
//!
//! Parameters are the leaves of the scenario's `environment:` mapping, by dotted name
//! (`environment.wind.speed_mps`). Setting one edits that YAML tree, re-parses and
//! re-validates it exactly like the file (`Scenario::build_environment`), and swaps the
//! new environment into the simulator; a rejected value leaves everything as it was.

use ros2_client::ParameterValue;
use serde_yaml::Value;

use super::host::{SimHost, ThrusterInfo};
use crate::config::environment::EnvironmentConfig;
use crate::config::error::parse_value;
use crate::config::scenario::Scenario;
use crate::io::timeline::Timeline;
use crate::model::simulator::{Commands, SimError, Simulator, State, StepOutput};
use crate::model::thrusters::Orientation;
use crate::model::Vector3;

pub struct ScenarioHost {
    scenario: Scenario,
    sim: Simulator,
    timeline: Timeline,
    /// The scenario's held commands as its timeline changes them.
    scenario_commands: Commands,
    /// What is handed to the simulator (scenario underneath, ROS on top); no allocation per tick.
    effective: Commands,
    /// The `environment:` mapping as YAML, the source of the environment parameters.
    environment: Value,
    /// Simulation time of the last reset: the timeline runs from there.
    timeline_origin_s: f64,
    substeps: u32,
}

impl ScenarioHost {
    pub fn new(scenario: Scenario) -> Result<Self, crate::config::ConfigError> {
        let sim = scenario.build_simulator()?;
        let timeline = Timeline::new(&scenario);
        let scenario_commands = scenario.initial_commands();
        let doc: Value = serde_yaml::from_str(&scenario.text).unwrap_or(Value::Null);
        let environment = match doc.get("environment") {
            Some(v) if !v.is_null() => v.clone(),
            _ => Value::Mapping(Default::default()),
        };
        Ok(Self {
            effective: scenario_commands.clone(),
            substeps: scenario.substeps().max(1),
            scenario,
            sim,
            timeline,
            scenario_commands,
            environment,
            timeline_origin_s: 0.0,
        })
    }

    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
}

/// The leaves of a YAML mapping by dotted name (sequences are leaves: ROS arrays).
pub fn leaves(prefix: &str, v: &Value, out: &mut Vec<(String, ParameterValue)>) {
    match v {
        Value::Mapping(m) => {
            for (k, child) in m {
                if let Some(k) = k.as_str() {
                    leaves(&format!("{prefix}.{k}"), child, out);
                }
            }
        }
        other => {
            if let Some(p) = super::args::value_to_param(other) {
                out.push((prefix.to_string(), p));
            }
        }
    }
}

pub fn param_to_yaml(p: &ParameterValue) -> Option<Value> {
    Some(match p {
        ParameterValue::Boolean(b) => Value::Bool(*b),
        ParameterValue::Integer(i) => Value::Number((*i).into()),
        ParameterValue::Double(d) => Value::Number((*d).into()),
        ParameterValue::String(s) => Value::String(s.clone()),
        ParameterValue::BooleanArray(v) => {
            Value::Sequence(v.iter().map(|b| Value::Bool(*b)).collect())
        }
        ParameterValue::IntegerArray(v) => {
            Value::Sequence(v.iter().map(|i| Value::Number((*i).into())).collect())
        }
        ParameterValue::DoubleArray(v) => {
            Value::Sequence(v.iter().map(|d| Value::Number((*d).into())).collect())
        }
        ParameterValue::StringArray(v) => {
            Value::Sequence(v.iter().map(|s| Value::String(s.clone())).collect())
        }
        _ => return None,
    })
}

/// Set `path` (dotted, without the root) in a YAML tree, creating mappings on the way.
pub fn set_path(root: &mut Value, path: &str, value: Value) -> Result<(), String> {
    let mut node = root;
    let parts: Vec<&str> = path.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        if part.is_empty() {
            return Err(format!("'{path}': empty name part"));
        }
        if node.is_null() {
            *node = Value::Mapping(Default::default());
        }
        let Value::Mapping(m) = node else {
            return Err(format!(
                "'{}' is a value, not a section",
                parts[..i].join(".")
            ));
        };
        let key = Value::String(part.to_string());
        if i + 1 == parts.len() {
            m.insert(key, value);
            return Ok(());
        }
        node = m.entry(key).or_insert(Value::Null);
    }
    unreachable!()
}

impl SimHost for ScenarioHost {
    fn step_s(&self) -> f64 {
        self.sim.step_s() * self.substeps as f64
    }

    fn step(
        &mut self,
        commands: &Commands,
        speed_set: &[bool],
        angle_set: &[bool],
    ) -> Result<(), SimError> {
        for _ in 0..self.substeps {
            let t = self.sim.time_s() - self.timeline_origin_s;
            if let Err(e) = self.timeline.apply(
                t,
                &mut self.scenario_commands,
                &mut self.sim,
                &self.scenario,
            ) {
                log::error!("timeline: {e}");
            }
            let (sc, eff) = (&self.scenario_commands, &mut self.effective);
            eff.tau_body = sc.tau_body + commands.tau_body;
            for i in 0..eff.thruster_speed.len() {
                eff.thruster_speed[i] = if speed_set[i] {
                    commands.thruster_speed[i]
                } else {
                    sc.thruster_speed[i]
                };
                eff.thruster_angle_rad[i] = if angle_set[i] {
                    commands.thruster_angle_rad[i]
                } else {
                    sc.thruster_angle_rad[i]
                };
            }
            self.sim.step(&self.effective)?;
        }
        Ok(())
    }

    fn state(&self) -> &State {
        self.sim.state()
    }

    fn output(&self) -> &StepOutput {
        self.sim.last_output()
    }

    fn reset(&mut self) -> Result<(), String> {
        // The scenario starts over from its initial state, its commands and its timeline;
        // the clock keeps running (reset_state keeps the time).
        self.sim.reset_state();
        for i in 0..self.sim.thrusters().len() {
            self.sim.set_thruster_failed(i, false);
        }
        let env = self
            .scenario
            .build_environment(&self.scenario.environment)
            .map_err(|e| e.to_string())?;
        self.sim.replace_environment(env);
        self.environment = {
            let doc: Value = serde_yaml::from_str(&self.scenario.text).unwrap_or(Value::Null);
            doc.get("environment")
                .filter(|v| !v.is_null())
                .cloned()
                .unwrap_or(Value::Mapping(Default::default()))
        };
        self.timeline.restart();
        self.scenario_commands = self.scenario.initial_commands();
        self.timeline_origin_s = self.sim.time_s();
        Ok(())
    }

    fn thrusters(&self) -> Vec<ThrusterInfo> {
        self.sim
            .thrusters()
            .iter()
            .map(|t| ThrusterInfo {
                name: t.name.clone(),
                azimuth: matches!(t.orientation, Orientation::Azimuth { .. }),
                position_frd_m: t.position_m,
                direction_frd: match &t.orientation {
                    Orientation::Fixed { direction } => *direction,
                    Orientation::Azimuth { .. } => Vector3::new(1.0, 0.0, 0.0),
                },
            })
            .collect()
    }

    fn parameters(&self) -> Vec<(String, ParameterValue)> {
        let mut out = Vec::new();
        leaves("environment", &self.environment, &mut out);
        out
    }

    fn set_parameter(&mut self, name: &str, value: &ParameterValue) -> Result<(), String> {
        let Some(path) = name.strip_prefix("environment.") else {
            return Err(format!(
                "unknown parameter '{name}': this node's parameters are use_sim_time and environment.* (see `ros2 param list`)"
            ));
        };
        let v =
            param_to_yaml(value).ok_or_else(|| format!("{name}: unsupported parameter type"))?;
        let mut tree = self.environment.clone();
        set_path(&mut tree, path, v)?;
        // Validated exactly as the file's `environment:` section is.
        let origin = format!("<ros parameter {name}>");
        let cfg: EnvironmentConfig =
            parse_value(tree.clone(), &origin, "", "environment").map_err(|e| e.to_string())?;
        let env = self
            .scenario
            .build_environment(&cfg)
            .map_err(|e| e.to_string())?;
        self.environment = tree;
        self.sim.replace_environment(env);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaml_tree_leaves_and_edits() {
        let mut v: Value = serde_yaml::from_str(
            "wind:\n  speed_mps: 5.0\n  direction_from_deg: 90\ncurrent: {speed_mps: 0.3}\n",
        )
        .unwrap();
        let mut l = Vec::new();
        leaves("environment", &v, &mut l);
        assert_eq!(
            l,
            vec![
                (
                    "environment.wind.speed_mps".into(),
                    ParameterValue::Double(5.0)
                ),
                (
                    "environment.wind.direction_from_deg".into(),
                    ParameterValue::Integer(90)
                ),
                (
                    "environment.current.speed_mps".into(),
                    ParameterValue::Double(0.3)
                ),
            ]
        );
        set_path(&mut v, "wind.speed_mps", Value::Number(7.into())).unwrap();
        set_path(&mut v, "waves.hs_m", Value::Number(1.into())).unwrap();
        assert_eq!(v["wind"]["speed_mps"].as_i64(), Some(7));
        assert_eq!(v["waves"]["hs_m"].as_i64(), Some(1));
        assert!(set_path(&mut v, "wind.speed_mps.x", Value::Null).is_err());
    }
}
