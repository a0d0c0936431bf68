//! `SimHost` over the library's `Simulator`: stepping, reset, thruster list, and the
//! environment as ROS parameters.
//!
//! Parameters are the leaves of the scenario's `environment:` mapping, by dotted name
//! (`environment.wind.speed_mps`). Setting one edits that YAML tree, re-parses and
//! re-validates it exactly like the file (`rebuild`), and swaps the new environment
//! into the simulator; a rejected value leaves everything as it was.

use ros2_client::ParameterValue;
use serde_yaml::Value;

use super::host::{SimHost, ThrusterInfo};
use crate::model::environment::Environment;
use crate::model::simulator::{Commands, SimError, Simulator, State, StepOutput};
use crate::model::thrusters::Orientation;
use crate::model::Vector3;

/// Builds a validated environment from the `environment:` YAML tree, or says why not.
pub type Rebuild = Box<dyn Fn(&Value) -> Result<Environment, String> + Send>;

/// Called before each step with the simulator and the time the step starts (s): the
/// scenario's timeline applies its events here.
pub type BeforeStep = Box<dyn FnMut(&mut Simulator, f64) + Send>;

/// Called after a reset (the timeline rewinds here).
pub type OnReset = Box<dyn FnMut(&mut Simulator) + Send>;

pub struct ScenarioHost {
    sim: Simulator,
    environment: Value,
    rebuild: Rebuild,
    before_step: Option<BeforeStep>,
    on_reset: Option<OnReset>,
}

impl ScenarioHost {
    pub fn new(sim: Simulator, environment: Value, rebuild: Rebuild) -> Self {
        Self {
            sim,
            environment,
            rebuild,
            before_step: None,
            on_reset: None,
        }
    }

    pub fn with_timeline(mut self, before_step: BeforeStep, on_reset: OnReset) -> Self {
        self.before_step = Some(before_step);
        self.on_reset = Some(on_reset);
        self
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
        self.sim.step_s()
    }

    fn step(&mut self, commands: &Commands) -> Result<(), SimError> {
        if let Some(f) = self.before_step.as_mut() {
            let t = self.sim.time_s();
            f(&mut self.sim, t);
        }
        self.sim.step(commands).map(|_| ())
    }

    fn state(&self) -> &State {
        self.sim.state()
    }

    fn output(&self) -> &StepOutput {
        self.sim.last_output()
    }

    fn reset(&mut self) -> Result<(), String> {
        self.sim.reset_state();
        if let Some(f) = self.on_reset.as_mut() {
            f(&mut self.sim);
        }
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
        let env = (self.rebuild)(&tree)?;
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
