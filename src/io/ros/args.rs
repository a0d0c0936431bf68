//! ROS 2 command-line arguments after `--ros-args`, as rcl reads them:
//! `-r/--remap [node:]from:=to` (incl. `__ns`, `__node`/`__name`), `-p/--param name:=value`,
//! `--params-file FILE`, `--log-level [name:=]LEVEL` (debug, info, warn, error, fatal, unset,
//! any case), `--enclave/-e X` (accepted, unused),
//! `--` or a new `--ros-args` ends/continues the block.

use std::path::{Path, PathBuf};

use ros2_client::ParameterValue;

/// What the ROS arguments asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RosArgs {
    pub namespace: Option<String>,
    pub node_name: Option<String>,
    /// Topic/service remaps, `from` as written (relative or absolute).
    pub remaps: Vec<(String, String)>,
    /// Parameter overrides in command-line order (`--params-file` entries expanded in place
    /// once the node name is known, see `resolve_params`).
    pub params: Vec<ParamSource>,
    /// `--log-level LEVEL`: the default level, lowercase (one of `LOG_LEVELS`).
    pub log_level: Option<String>,
    /// `--log-level name:=LEVEL`: one logger's level (name as rcl writes it, `a.b`), in order.
    pub logger_levels: Vec<(String, String)>,
}

/// The severities rcl reads after `--log-level` (any case; `unset`: the default).
pub const LOG_LEVELS: &[&str] = &["debug", "info", "warn", "error", "fatal", "unset"];

/// A `--log-level` severity, lowercase, or the reason it is none.
fn log_level(text: &str, whole: &str) -> Result<String, String> {
    let lower = text.to_ascii_lowercase();
    if LOG_LEVELS.contains(&lower.as_str()) {
        Ok(lower)
    } else {
        Err(format!(
            "--ros-args --log-level '{whole}': unknown level '{text}'; expected debug, info, warn, error or fatal (any case), or name:=level for one logger"
        ))
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ParamSource {
    Value(String, ParameterValue),
    File(PathBuf),
}

/// Parse everything after the program's own arguments. Arguments outside a `--ros-args`
/// block are returned as `rest` for the caller.
pub fn parse(args: &[String]) -> Result<(RosArgs, Vec<String>), String> {
    let mut out = RosArgs::default();
    let mut rest = Vec::new();
    let mut i = 0;
    let mut in_ros = false;
    let take = |i: &mut usize, flag: &str| -> Result<String, String> {
        *i += 1;
        args.get(*i)
            .cloned()
            .ok_or_else(|| format!("--ros-args: {flag} needs a value"))
    };
    while i < args.len() {
        let a = args[i].as_str();
        if !in_ros {
            if a == "--ros-args" {
                in_ros = true;
            } else {
                rest.push(a.to_string());
            }
            i += 1;
            continue;
        }
        match a {
            "--ros-args" => {}
            "--" => in_ros = false,
            "-r" | "--remap" => {
                let v = take(&mut i, a)?;
                let (from, to) = split_assign(&v)
                    .ok_or_else(|| format!("--ros-args -r '{v}': expected from:=to"))?;
                // `node:from:=to` applies to one node only; we are the only node here.
                let from = match from.rsplit_once(':') {
                    Some((_node, f)) => f.to_string(),
                    None => from.to_string(),
                };
                match from.as_str() {
                    "__ns" => {
                        if !crate::config::ros::valid_namespace(to) || !to.starts_with('/') {
                            return Err(format!("--ros-args -r __ns:={to}: expected an absolute namespace like /otter"));
                        }
                        out.namespace = Some(to.to_string());
                    }
                    "__node" | "__name" => {
                        if !crate::config::ros::valid_base_name(to) {
                            return Err(format!(
                                "--ros-args -r {from}:={to}: not a valid node name"
                            ));
                        }
                        out.node_name = Some(to.to_string());
                    }
                    _ => {
                        if from.is_empty() || to.is_empty() {
                            return Err(format!("--ros-args -r '{v}': empty name"));
                        }
                        out.remaps.push((from, to.to_string()));
                    }
                }
            }
            "-p" | "--param" => {
                let v = take(&mut i, a)?;
                let (name, value) = split_assign(&v)
                    .ok_or_else(|| format!("--ros-args -p '{v}': expected name:=value"))?;
                if name.is_empty() {
                    return Err(format!("--ros-args -p '{v}': empty parameter name"));
                }
                let value =
                    yaml_to_param(value).map_err(|e| format!("--ros-args -p {name}: {e}"))?;
                out.params.push(ParamSource::Value(name.to_string(), value));
            }
            "--params-file" => {
                let v = take(&mut i, a)?;
                out.params.push(ParamSource::File(PathBuf::from(v)));
            }
            "--log-level" => {
                let v = take(&mut i, a)?;
                match split_assign(&v) {
                    Some((name, level)) if !name.is_empty() => {
                        let level = log_level(level, &v)?;
                        out.logger_levels.push((name.to_string(), level));
                    }
                    Some(_) => {
                        return Err(format!("--ros-args --log-level '{v}': empty logger name"))
                    }
                    None => out.log_level = Some(log_level(&v, &v)?),
                }
            }
            "-e" | "--enclave" => {
                take(&mut i, a)?;
            }
            "--disable-rosout-logs"
            | "--disable-stdout-logs"
            | "--enable-rosout-logs"
            | "--enable-stdout-logs" => {}
            other => return Err(format!("--ros-args: unknown argument '{other}'")),
        }
        i += 1;
    }
    Ok((out, rest))
}

fn split_assign(s: &str) -> Option<(&str, &str)> {
    s.split_once(":=")
}

/// A parameter value as rcl reads it: YAML scalars (true, 3, 2.5, text) and flow lists.
pub fn yaml_to_param(text: &str) -> Result<ParameterValue, String> {
    let v: serde_yaml::Value =
        serde_yaml::from_str(text).map_err(|e| format!("'{text}' is not a YAML value: {e}"))?;
    value_to_param(&v).ok_or_else(|| {
        format!("'{text}': expected a bool, number, string or a list of one of them")
    })
}

pub fn value_to_param(v: &serde_yaml::Value) -> Option<ParameterValue> {
    use serde_yaml::Value as Y;
    Some(match v {
        Y::Bool(b) => ParameterValue::Boolean(*b),
        Y::Number(n) if n.is_i64() => ParameterValue::Integer(n.as_i64()?),
        Y::Number(n) => ParameterValue::Double(n.as_f64()?),
        Y::String(s) => ParameterValue::String(s.clone()),
        Y::Null => ParameterValue::String(String::new()),
        Y::Sequence(items) => {
            if items.iter().all(|i| i.is_bool()) {
                ParameterValue::BooleanArray(items.iter().filter_map(Y::as_bool).collect())
            } else if items.iter().all(|i| i.is_i64()) {
                ParameterValue::IntegerArray(items.iter().filter_map(Y::as_i64).collect())
            } else if items.iter().all(|i| i.is_number()) {
                ParameterValue::DoubleArray(items.iter().filter_map(Y::as_f64).collect())
            } else if items.iter().all(|i| i.is_string()) {
                ParameterValue::StringArray(
                    items
                        .iter()
                        .filter_map(|i| i.as_str().map(String::from))
                        .collect(),
                )
            } else {
                return None;
            }
        }
        _ => return None,
    })
}

/// Expand the parameter sources for the node `fully_qualified` (e.g. `/otter/vessel_sim`):
/// a params file's `/**`, `<fqn>` or `<node name>` sections' `ros__parameters`, nested keys
/// joined with dots (ROS 2's rule). Later sources win.
pub fn resolve_params(
    sources: &[ParamSource],
    fully_qualified: &str,
    node_name: &str,
) -> Result<Vec<(String, ParameterValue)>, String> {
    let mut out = Vec::new();
    for s in sources {
        match s {
            ParamSource::Value(n, v) => out.push((n.clone(), v.clone())),
            ParamSource::File(path) => {
                out.extend(read_params_file(path, fully_qualified, node_name)?)
            }
        }
    }
    Ok(out)
}

fn read_params_file(
    path: &Path,
    fqn: &str,
    node_name: &str,
) -> Result<Vec<(String, ParameterValue)>, String> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("--params-file {shown}: {e}"))?;
    let doc: serde_yaml::Value =
        serde_yaml::from_str(&text).map_err(|e| format!("{shown}: {e}"))?;
    let map = doc
        .as_mapping()
        .ok_or_else(|| format!("{shown}: expected a mapping of node names to `ros__parameters`"))?;
    let mut out = Vec::new();
    for (k, v) in map {
        let key = k.as_str().unwrap_or_default();
        let applies =
            key == "/**" || key == fqn || key == node_name || key == fqn.trim_start_matches('/');
        if !applies {
            continue;
        }
        let Some(params) = v.get("ros__parameters") else {
            return Err(format!(
                "{shown}: {key}: expected a `ros__parameters:` mapping"
            ));
        };
        flatten("", params, &mut out).map_err(|e| format!("{shown}: {key}.ros__parameters.{e}"))?;
    }
    Ok(out)
}

fn flatten(
    prefix: &str,
    v: &serde_yaml::Value,
    out: &mut Vec<(String, ParameterValue)>,
) -> Result<(), String> {
    match v.as_mapping() {
        Some(m) => {
            for (k, child) in m {
                let k = k
                    .as_str()
                    .ok_or_else(|| format!("{prefix}: keys must be strings"))?;
                let name = if prefix.is_empty() {
                    k.to_string()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&name, child, out)?;
            }
            Ok(())
        }
        None => {
            let p = value_to_param(v).ok_or_else(|| format!("{prefix}: unsupported value"))?;
            out.push((prefix.to_string(), p));
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(v: &[&str]) -> Vec<String> {
        v.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn parses_remaps_params_and_rest() {
        let (a, rest) = parse(&s(&[
            "scenario.yaml",
            "--ros-args",
            "-r",
            "__ns:=/boat1",
            "-r",
            "__node:=sim",
            "-r",
            "cmd_wrench:=/ctrl/wrench",
            "-p",
            "use_sim_time:=true",
            "-p",
            "environment.wind.speed_mps:=7",
            "--",
            "tail",
        ]))
        .unwrap();
        assert_eq!(rest, s(&["scenario.yaml", "tail"]));
        assert_eq!(a.namespace.as_deref(), Some("/boat1"));
        assert_eq!(a.node_name.as_deref(), Some("sim"));
        assert_eq!(
            a.remaps,
            vec![("cmd_wrench".to_string(), "/ctrl/wrench".to_string())]
        );
        assert_eq!(
            a.params,
            vec![
                ParamSource::Value("use_sim_time".into(), ParameterValue::Boolean(true)),
                ParamSource::Value(
                    "environment.wind.speed_mps".into(),
                    ParameterValue::Integer(7)
                ),
            ]
        );
    }

    #[test]
    fn refuses_bad_arguments_with_the_reason() {
        assert!(parse(&s(&["--ros-args", "-r", "__ns:=relative"]))
            .unwrap_err()
            .contains("__ns"));
        assert!(parse(&s(&["--ros-args", "-p", "novalue"]))
            .unwrap_err()
            .contains("name:=value"));
        assert!(parse(&s(&["--ros-args", "--frobnicate"]))
            .unwrap_err()
            .contains("unknown"));
        assert!(parse(&s(&["--ros-args", "-p"]))
            .unwrap_err()
            .contains("needs a value"));
    }

    #[test]
    fn log_levels_as_rcl_reads_them() {
        let (a, _) = parse(&s(&[
            "--ros-args",
            "--log-level",
            "WARN",
            "--log-level",
            "rustdds:=Debug",
        ]))
        .unwrap();
        assert_eq!(a.log_level.as_deref(), Some("warn"));
        assert_eq!(a.logger_levels, vec![("rustdds".into(), "debug".into())]);
        for bad in ["verbose", "x:=loud", ":=info", "warning"] {
            let e = parse(&s(&["--ros-args", "--log-level", bad])).unwrap_err();
            assert!(e.contains(bad), "{e}");
        }
        let e = parse(&s(&["--ros-args", "--log-level", "verbose"])).unwrap_err();
        assert!(e.contains("debug, info, warn, error or fatal"), "{e}");
    }

    #[test]
    fn params_file_sections_and_nesting() {
        let dir = std::env::temp_dir().join(format!("vs-args-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("p.yaml");
        std::fs::write(
            &f,
            "/**:\n  ros__parameters:\n    use_sim_time: true\nother:\n  ros__parameters:\n    x: 1\n/boat/sim:\n  ros__parameters:\n    environment:\n      wind:\n        speed_mps: 4.5\n",
        )
        .unwrap();
        let p = resolve_params(&[ParamSource::File(f)], "/boat/sim", "sim").unwrap();
        assert_eq!(
            p,
            vec![
                ("use_sim_time".into(), ParameterValue::Boolean(true)),
                (
                    "environment.wind.speed_mps".into(),
                    ParameterValue::Double(4.5)
                ),
            ]
        );
    }
}
