//! The scenario's `ros:` section (node name, namespace,
//! frames, domain, discovery range, publish rate) and ROS command-line arguments.

use serde::Deserialize;

use super::ConfigError;

/// The scenario's `ros:` section. Defaults are what a ROS 2 user expects.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RosConfig {
    /// Node name (`-r __node:=` overrides).
    pub node_name: String,
    /// Namespace of every relative name (`-r __ns:=` overrides); "" or "/" is the root.
    pub namespace: String,
    /// `enu_flu` (REP 103, default) or `ned_frd` (frame ids get `_ned` / `_frd`).
    pub frames: FrameConvention,
    /// Prefix of this vessel's frame ids so that several vessels share one tf tree;
    /// `null` (default) means the namespace without its leading slash plus `/`.
    pub frame_prefix: Option<String>,
    /// The shared world frame (not prefixed).
    pub world_frame: String,
    /// The vessel's body frame (prefixed).
    pub body_frame: String,
    /// DDS domain; `ROS_DOMAIN_ID` overrides, default 0.
    pub domain_id: Option<u16>,
    /// `localhost` (default) or `subnet`; `ROS_AUTOMATIC_DISCOVERY_RANGE` and
    /// `ROS_LOCALHOST_ONLY` override.
    pub discovery_range: DiscoveryRange,
    /// Rate of the state topics, Hz; must divide the simulation rate.
    pub publish_rate_hz: f64,
    /// No command for this long (simulation time) zeroes thrust and tau.
    pub command_timeout_s: f64,
    /// How service requests are framed: `auto` (from `RMW_IMPLEMENTATION`: Cyclone if it
    /// names cyclonedds, else Fast DDS), `fastdds` (ros2-client "Enhanced"), `cyclonedds`.
    pub service_mapping: ServiceMappingChoice,
    /// Publish /tf and /tf_static.
    pub publish_tf: bool,
    /// Rate of the rviz2 markers (`markers/*`), Hz of simulation time, at most 10 per
    /// wall second; 0 turns them off. Must not exceed `publish_rate_hz`.
    pub markers_rate_hz: f64,
}

impl Default for RosConfig {
    fn default() -> Self {
        Self {
            node_name: "vessel_sim".into(),
            namespace: String::new(),
            frames: FrameConvention::EnuFlu,
            frame_prefix: None,
            world_frame: "world".into(),
            body_frame: "base_link".into(),
            domain_id: None,
            discovery_range: DiscoveryRange::Localhost,
            publish_rate_hz: 50.0,
            command_timeout_s: 1.0,
            service_mapping: ServiceMappingChoice::Auto,
            publish_tf: true,
            markers_rate_hz: 5.0,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FrameConvention {
    #[default]
    EnuFlu,
    NedFrd,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DiscoveryRange {
    #[default]
    Localhost,
    Subnet,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ServiceMappingChoice {
    #[default]
    Auto,
    Fastdds,
    Cyclonedds,
}

impl RosConfig {
    /// Semantic checks; `origin`/`text` locate the line (key paths start at `ros.`).
    pub fn validate(&self, origin: &str, text: &str) -> Result<(), ConfigError> {
        let err = |k: &str, m: String| ConfigError::at(origin, text, &format!("ros.{k}"), m);
        if !valid_base_name(&self.node_name) {
            return Err(err(
                "node_name",
                format!(
                    "'{}' is not a ROS 2 name (letters, digits, '_'; not starting with a digit)",
                    self.node_name
                ),
            ));
        }
        if !valid_namespace(&self.namespace) {
            return Err(err(
                "namespace",
                format!(
                    "'{}' is not a ROS 2 namespace (e.g. /otter or /fleet/otter)",
                    self.namespace
                ),
            ));
        }
        if !(self.publish_rate_hz.is_finite() && self.publish_rate_hz > 0.0) {
            return Err(err(
                "publish_rate_hz",
                format!("must be > 0 Hz, got {}", self.publish_rate_hz),
            ));
        }
        if !(self.markers_rate_hz.is_finite()
            && self.markers_rate_hz >= 0.0
            && self.markers_rate_hz <= self.publish_rate_hz)
        {
            return Err(err(
                "markers_rate_hz",
                format!(
                    "expected 0 (off) up to publish_rate_hz = {} Hz, got {}",
                    self.publish_rate_hz, self.markers_rate_hz
                ),
            ));
        }
        if !(self.command_timeout_s.is_finite() && self.command_timeout_s > 0.0) {
            return Err(err(
                "command_timeout_s",
                format!("must be > 0 s, got {}", self.command_timeout_s),
            ));
        }
        for (k, v) in [
            ("world_frame", &self.world_frame),
            ("body_frame", &self.body_frame),
        ] {
            if v.is_empty() || v.contains(char::is_whitespace) {
                return Err(err(
                    k,
                    format!("'{v}' must be a non-empty frame id without spaces"),
                ));
            }
        }
        if self.domain_id.is_some_and(|d| d > 232) {
            return Err(err(
                "domain_id",
                "must be 0..=232 (the RTPS port mapping)".into(),
            ));
        }
        Ok(())
    }
}

/// A ROS 2 base name: [A-Za-z_][A-Za-z0-9_]*, no "__".
pub fn valid_base_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !s.starts_with(|c: char| c.is_ascii_digit())
        && !s.contains("__")
}

/// "" or "/" or "/a/b" (tokens are base names).
pub fn valid_namespace(s: &str) -> bool {
    let t = s.strip_prefix('/').unwrap_or(s);
    t.is_empty() || t.split('/').all(valid_base_name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_errors_name_the_key() {
        let text = "ros:\n  namespace: /otter\n  publish_rate_hz: -5\n";
        let v: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
        let cfg: RosConfig = serde_yaml::from_value(v["ros"].clone()).unwrap();
        assert_eq!(cfg.node_name, "vessel_sim");
        assert_eq!(cfg.frames, FrameConvention::EnuFlu);
        let e = cfg.validate("s.yaml", text).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert_eq!(e.key_path, "ros.publish_rate_hz");
        assert!(serde_yaml::from_str::<RosConfig>("frames: nwu\n").is_err());
        assert!(serde_yaml::from_str::<RosConfig>("nodename: x\n").is_err());
    }

    #[test]
    fn ros_names() {
        assert!(valid_namespace("/a/b_1") && valid_namespace("") && valid_namespace("/"));
        assert!(!valid_namespace("/a//b") && !valid_namespace("/1a") && !valid_namespace("/a b"));
        assert!(valid_base_name("otter_1") && !valid_base_name("a__b") && !valid_base_name("a-b"));
    }
}
