//! What `vessel-sim check` prints and `run` shows at start: the scenario as it will run
//! (vessel, simulation, environment, commands and their limits, the node, each craft's
//! frames and topics, sensors, every `-p` override and where it came from), numbers and
//! names as the YAML file writes them; and at `run`, what to type next.

use ros2_client::ParameterValue;

use super::args::{resolve_params, ParamSource};
use super::plan::{FrameIds, NodeSettings, Plan};
use super::topics::Names;
use super::vessel::VesselPlan;
use crate::config::environment::EnvironmentConfig;
use crate::config::fleet::FleetScenario;
use crate::config::ros::FrameConvention;
use crate::config::scenario::{Mode as ScenarioMode, Scenario, SimulationConfig};
use crate::config::text::{count, flow_list, number, numbers, rounded};
use crate::model::thrusters::Orientation;

/// The ROS 2 distribution the node speaks, fixed when it was built (features `jazzy`,
/// the default, and `humble`).
pub const ROS_DISTRIBUTION: &str = if cfg!(feature = "humble") {
    "Humble"
} else {
    "Jazzy (peers on Iron, Jazzy and Kilted)"
};

/// One parameter given at start-up: its name, value and where it came from (`-p` or the
/// `--params-file` that holds it).
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    pub name: String,
    pub value: ParameterValue,
    pub source: String,
}

/// The start-up parameters for the node `fully_qualified`, in the order they apply (a
/// later one wins), each with its source.
pub fn overrides(
    params: &[ParamSource],
    fully_qualified: &str,
    node_name: &str,
) -> Result<Vec<Override>, String> {
    let mut out = Vec::new();
    for p in params {
        let source = match p {
            ParamSource::Value(..) => "-p".to_string(),
            ParamSource::File(path) => format!("--params-file {}", path.display()),
        };
        for (name, value) in resolve_params(std::slice::from_ref(p), fully_qualified, node_name)? {
            out.push(Override {
                name,
                value,
                source: source.clone(),
            });
        }
    }
    Ok(out)
}

/// A parameter value as YAML writes it.
pub fn param_yaml(v: &ParameterValue) -> String {
    fn text(s: &str) -> String {
        // Plain when it reads back as the same text, else single-quoted.
        match serde_yaml::from_str::<serde_yaml::Value>(s) {
            Ok(serde_yaml::Value::String(back)) if back == s && !s.contains([',', '[', ']']) => {
                s.to_string()
            }
            _ => format!("'{}'", s.replace('\'', "''")),
        }
    }
    match v {
        ParameterValue::NotSet => "~".into(),
        ParameterValue::Boolean(b) => b.to_string(),
        ParameterValue::Integer(i) => i.to_string(),
        ParameterValue::Double(x) => number(*x),
        ParameterValue::String(s) => text(s),
        ParameterValue::ByteArray(b) => flow_list(&b.iter().map(u8::to_string).collect::<Vec<_>>()),
        ParameterValue::BooleanArray(b) => {
            flow_list(&b.iter().map(bool::to_string).collect::<Vec<_>>())
        }
        ParameterValue::IntegerArray(i) => {
            flow_list(&i.iter().map(i64::to_string).collect::<Vec<_>>())
        }
        ParameterValue::DoubleArray(x) => numbers(x),
        ParameterValue::StringArray(s) => flow_list(&s.iter().map(|s| text(s)).collect::<Vec<_>>()),
    }
}

/// The environment in force at start: the scenario's with the `environment.*` overrides.
fn environment_at_start(env: &EnvironmentConfig, overrides: &[Override]) -> EnvironmentConfig {
    let mut env = env.clone();
    for o in overrides
        .iter()
        .filter(|o| o.name.starts_with("environment."))
    {
        if let Some(v) = super::sim_host::from_ros(&o.value) {
            // Already validated (and refused if bad) by the host.
            let _ = env.set_parameter(&o.name, v);
        }
    }
    env
}

/// A config enum's name as the YAML file writes it (`jonswap`, `harris`).
fn yaml_name<T: serde::Serialize>(v: &T) -> String {
    serde_yaml::to_string(v)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// The environment in one line: wind, waves, current and ramp, or `calm`.
pub fn environment(env: &EnvironmentConfig) -> String {
    let mut parts = Vec::new();
    if let Some(w) = &env.wind {
        let mut s = format!(
            "wind {} m/s from {} deg",
            number(w.speed_mps),
            number(w.direction_from_deg)
        );
        if let Some(g) = &w.gusts {
            s.push_str(&format!(", {} gusts", yaml_name(&g.spectrum)));
        }
        if w.direction_wander.is_some() {
            s.push_str(", direction wandering");
        }
        parts.push(s);
    }
    if let Some(w) = &env.waves {
        let mut s = format!("waves {}", yaml_name(&w.spectrum));
        for (name, v, unit) in [
            ("hs", w.hs_m, "m"),
            ("tp", w.tp_s, "s"),
            ("w0", w.w0_rad_s, "rad/s"),
            ("t1", w.t1_s, "s"),
            ("tz", w.tz_s, "s"),
            ("wind at 20 m", w.wind_speed_20m_mps, "m/s"),
            ("wind at 10 m", w.wind_speed_10m_mps, "m/s"),
            ("fetch", w.fetch_m, "m"),
            ("gamma", w.gamma, ""),
        ] {
            if let Some(v) = v {
                let unit = if unit.is_empty() {
                    String::new()
                } else {
                    format!(" {unit}")
                };
                s.push_str(&format!(" {name} {}{unit}", number(v)));
            }
        }
        s.push_str(&format!(
            " from {} deg, {}",
            number(w.direction_from_deg),
            count(w.n_frequencies, "frequency component")
        ));
        if let Some(sp) = &w.spreading {
            s.push_str(&format!(
                ", spread cos-2s (s {}) over {}",
                number(sp.s),
                count(sp.n_directions, "direction")
            ));
        }
        parts.push(s);
    }
    if let Some(c) = &env.current {
        let mut s = format!(
            "current {} m/s to {} deg",
            number(c.speed_mps),
            number(c.direction_to_deg)
        );
        if let Some(a) = c.angle_of_attack_deg {
            s.push_str(&format!(", 3-D at {} deg angle of attack", number(a)));
        }
        let gm = &c.gauss_markov;
        let varying: Vec<&str> = [
            ("speed", gm.speed.is_some()),
            ("direction", gm.direction.is_some()),
            ("angle of attack", gm.angle_of_attack.is_some()),
        ]
        .iter()
        .filter(|(_, on)| *on)
        .map(|(n, _)| *n)
        .collect();
        if !varying.is_empty() {
            s.push_str(&format!(
                ", {} varying (Gauss-Markov)",
                varying.join(" and ")
            ));
        }
        parts.push(s);
    }
    if parts.is_empty() {
        parts.push("calm".into());
    }
    if env.ramp_s > 0.0 {
        parts.push(format!("ramp {} s", number(env.ramp_s)));
    }
    parts.join("; ")
}

fn mode_name(sim: &SimulationConfig) -> String {
    match sim.mode {
        ScenarioMode::Realtime => "realtime".into(),
        ScenarioMode::FasterThanRealtime => {
            format!("faster_than_realtime (x{})", number(sim.real_time_factor))
        }
        ScenarioMode::AsFastAsPossible => "as_fast_as_possible".into(),
        ScenarioMode::Paused => "paused".into(),
        ScenarioMode::Lockstep => format!(
            "lockstep (waits up to {} s for each command)",
            number(sim.lockstep_timeout_s)
        ),
    }
}

fn simulation(sim: &SimulationConfig, events: String) -> String {
    format!(
        "simulation: {} at {} Hz ({}), seed {}, {}, {events}",
        mode_name(sim),
        number(sim.rate_hz),
        count(sim.substeps as usize, "substep"),
        sim.seed,
        match sim.duration_s {
            Some(d) => format!("for {} s", number(d)),
            None => "until stopped".into(),
        },
    )
}

fn vessel(s: &Scenario) -> String {
    let names = s.thruster_names();
    let fins = s.vessel.fin_names();
    format!(
        "{} with {} {}{}",
        s.vessel_name(),
        count(names.len(), "thruster"),
        flow_list(&names),
        if fins.is_empty() {
            String::new()
        } else {
            format!(" and {} {}", count(fins.len(), "fin"), flow_list(&fins))
        }
    )
}

/// Each actuator's held command with the vessel's limit, one line each, and the direct
/// tau; ROS commands are saturated to the same limits.
fn commands(s: &Scenario, indent: &str) -> Vec<String> {
    let c = &s.commands;
    // Limits come from the vessel's data (speeds from a power, say), and commands are often
    // set to them: six digits for both.
    let limit = |x: f64| rounded(x, 6);
    let mut out = vec![format!(
        "{indent}commands: held until the timeline or ROS changes them, within the limits ROS commands are saturated to"
    )];
    for t in &s.vessel.thrusters {
        let speed = c.thruster_speed.get(&t.name).copied().unwrap_or(0.0);
        let mut line = format!(
            "{indent}  thruster {}: {} rad/s (limits [{}, {}] rad/s)",
            t.name,
            limit(speed),
            limit(t.speed_min),
            limit(t.speed_max)
        );
        if let Orientation::Azimuth { range_rad, .. } = t.orientation {
            let angle = c.thruster_angle_deg.get(&t.name).copied().unwrap_or(0.0);
            line.push_str(&format!(", azimuth {} deg", limit(angle)));
            match range_rad {
                Some((lo, hi)) => line.push_str(&format!(
                    " (range [{}, {}] deg)",
                    limit(lo.to_degrees()),
                    limit(hi.to_degrees())
                )),
                None => line.push_str(" (turns freely)"),
            }
        }
        out.push(line);
    }
    for f in &s.vessel.fins {
        let angle = c.fin_angle_deg.get(&f.name).copied().unwrap_or(0.0);
        out.push(format!(
            "{indent}  fin {}: {} deg (limits [-{max}, {max}] deg)",
            f.name,
            limit(angle),
            max = limit(f.max_angle_rad.to_degrees())
        ));
    }
    let m = &s.vessel.tau_max;
    let tau = match &c.tau {
        Some(t) => format!(
            "{{x_n: {}, y_n: {}, z_n: {}, k_nm: {}, m_nm: {}, n_nm: {}}}",
            number(t.x_n),
            number(t.y_n),
            number(t.z_n),
            number(t.k_nm),
            number(t.m_nm),
            number(t.n_nm)
        ),
        None => "none".into(),
    };
    // One number when the three are the same.
    let three = |v: [f64; 3]| {
        if v[0] == v[1] && v[1] == v[2] {
            limit(v[0])
        } else {
            flow_list(&v.map(limit))
        }
    };
    out.push(format!(
        "{indent}  tau: {tau} (limits +-{} N, +-{} N m: the vessel's tau_max)",
        three([m[0], m[1], m[2]]),
        three([m[3], m[4], m[5]])
    ));
    out
}

fn frames(f: &FrameIds, convention: FrameConvention, tf: bool) -> String {
    let (this, other) = match convention {
        FrameConvention::EnuFlu => ("REP 103 ENU/FLU", "NED/FRD"),
        FrameConvention::NedFrd => ("NED/FRD", "ENU/FLU"),
    };
    if tf {
        format!(
            "{} -> {} ({this}; {other} as {} and {} on /tf_static)",
            f.world, f.body, f.world_companion, f.body_companion
        )
    } else {
        format!("{} -> {} ({this}; not published on /tf)", f.world, f.body)
    }
}

/// The topics a controller uses: the state out, the commands in.
fn topics(names: &Names, s: &Scenario) -> String {
    let mut commands = vec![names.resolve("cmd_wrench")];
    if !s.vessel.thrusters.is_empty() {
        commands.push(names.resolve("thrusters/cmd"));
    }
    if !s.vessel.fins.is_empty() {
        commands.push(names.resolve("fins/cmd"));
    }
    format!(
        "state {} (nav_msgs/Odometry), /tf, /clock; commands {}",
        names.resolve("odom"),
        commands.join(", ")
    )
}

fn sensors(s: &Scenario) -> Option<String> {
    let sim = &s.simulation;
    let list: Vec<String> = s
        .sensors
        .specs
        .iter()
        .zip(&s.sensors.topics)
        .map(|(spec, topic)| {
            format!(
                "{} ({}, {} Hz, {topic})",
                spec.name,
                spec.parameters.type_name(),
                number(sim.rate_hz * sim.substeps.max(1) as f64 / spec.steps_per_sample as f64)
            )
        })
        .collect();
    (!list.is_empty()).then(|| format!("sensors: {}", list.join(", ")))
}

fn overrides_line(overrides: &[Override]) -> Option<String> {
    let list: Vec<String> = overrides
        .iter()
        .map(|o| format!("{}: {} ({})", o.name, param_yaml(&o.value), o.source))
        .collect();
    (!list.is_empty()).then(|| format!("overrides: {}", list.join(", ")))
}

/// `check`'s summary of a single-craft scenario.
pub fn single(
    s: &Scenario,
    plan: &Plan,
    settings: &NodeSettings,
    overrides: &[Override],
) -> String {
    let mut lines = vec![
        format!("scenario {}", s.origin),
        format!("  vessel: {}", vessel(s)),
        format!(
            "  {}",
            simulation(&s.simulation, count(s.timeline.len(), "timeline event"))
        ),
        format!(
            "  environment: {}",
            environment(&environment_at_start(&s.environment, overrides))
        ),
    ];
    lines.extend(commands(s, "  "));
    lines.push(format!("  {}", plan.describe()));
    lines.push(format!(
        "  frames: {}",
        frames(&plan.frames, settings.ros.frames, settings.ros.publish_tf)
    ));
    lines.push(format!("  topics: {}", topics(&plan.names, s)));
    lines.extend(sensors(s).map(|l| format!("  {l}")));
    lines.extend(overrides_line(overrides).map(|l| format!("  {l}")));
    lines.join("\n")
}

/// `check`'s summary of a fleet scenario: each craft with its namespace, frames, topics,
/// commands and sensors.
pub fn fleet(
    f: &FleetScenario,
    crafts: &[VesselPlan],
    plan: &Plan,
    settings: &NodeSettings,
    overrides: &[Override],
) -> String {
    let mut lines = vec![
        format!("fleet scenario {}", f.origin),
        format!(
            "  {}",
            simulation(
                &f.simulation,
                count(f.environment_timeline.len(), "environment event")
            )
        ),
        format!(
            "  environment: {}",
            environment(&environment_at_start(&f.environment, overrides))
        ),
        format!("  {}", plan.describe()),
        format!("  vessels: {}", count(f.members.len(), "craft")),
    ];
    for (m, c) in f.members.iter().zip(crafts) {
        lines.push(format!(
            "    {}: {}, namespace {}{}, {}",
            m.name,
            vessel(&m.scenario),
            c.names.namespace,
            if c.lockstep { ", lockstep" } else { "" },
            count(m.scenario.timeline.len(), "timeline event")
        ));
        lines.push(format!(
            "      frames: {}",
            frames(&c.frames, settings.ros.frames, settings.ros.publish_tf)
        ));
        lines.push(format!("      topics: {}", topics(&c.names, &m.scenario)));
        lines.extend(commands(&m.scenario, "      "));
        lines.extend(sensors(&m.scenario).map(|l| format!("      {l}")));
    }
    lines.extend(overrides_line(overrides).map(|l| format!("  {l}")));
    lines.join("\n")
}

/// The rclpy example in examples/ that drives this vessel, if one does.
fn example_for(vessel: &str) -> Option<&'static str> {
    if vessel.starts_with("otter") {
        Some("examples/otter_autopilot/node.py")
    } else if vessel.starts_with("remus") {
        Some("examples/remus_autopilot/node.py")
    } else if vessel.starts_with("supply") {
        Some("examples/supply_dp/node.py")
    } else {
        None
    }
}

/// What `run` prints after the summary: the node, its namespace(s), the ROS distribution
/// it speaks, and the next command with ROS and without. `crafts`: each craft's names and
/// scenario; `scenario`: the argument that names the scenario file.
pub fn banner(plan: &Plan, crafts: &[(&Names, &Scenario)], scenario: &str) -> String {
    let namespaces: Vec<&str> = crafts.iter().map(|(n, _)| n.namespace.as_str()).collect();
    let mut lines =
        vec![format!(
        "vessel-sim: node {} ({} {}) starts, speaking ROS 2 {ROS_DISTRIBUTION} on DDS domain {}",
        plan.names.fully_qualified(),
        if namespaces.len() == 1 { "namespace" } else { "namespaces" },
        namespaces.join(", "),
        plan.domain_id
    )];
    if let Some((names, s)) = crafts.first() {
        lines.push(format!(
            "  next, with ROS:    ros2 topic echo {}",
            names.resolve("odom")
        ));
        if let Some(example) = example_for(s.vessel_name()) {
            lines.push(format!(
                "                     python3 {example} --ros-args -r __ns:={} -p use_sim_time:=true",
                names.namespace
            ));
        }
    }
    // batch takes the scenario's duration_s; without one it needs --duration.
    let duration = match crafts.first().and_then(|(_, s)| s.simulation.duration_s) {
        Some(_) => "",
        None => " --duration 60",
    };
    lines.push(format!(
        "  next, without ROS: vessel-sim batch {scenario}{duration} --out run.csv && python3 tools/plot.py run.csv --out plots"
    ));
    lines.join("\n")
}
