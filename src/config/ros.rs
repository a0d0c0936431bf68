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
    /// Rate of the state topics, Hz; must divide the simulation rate. Not set (default):
    /// the largest rate that does, up to `AUTO_PUBLISH_MAX_HZ` (`publish_rate`).
    pub publish_rate_hz: Option<f64>,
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
            publish_rate_hz: None,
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
        if let Some(r) = self
            .publish_rate_hz
            .filter(|r| !(r.is_finite() && *r > 0.0))
        {
            return Err(err("publish_rate_hz", format!("must be > 0 Hz, got {r}")));
        }
        if !(self.markers_rate_hz.is_finite() && self.markers_rate_hz >= 0.0) {
            return Err(err(
                "markers_rate_hz",
                format!("expected 0 (off) or more Hz, got {}", self.markers_rate_hz),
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

/// The highest state rate chosen when `ros.publish_rate_hz` is not set, Hz: what a ROS
/// controller usually runs at, and what the node published before the rate was chosen.
pub const AUTO_PUBLISH_MAX_HZ: f64 = 50.0;

/// The state topics' rate: published every `every` ticks of the simulation rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PublishRate {
    pub hz: f64,
    pub every: u64,
    /// Chosen (no `ros.publish_rate_hz` in the file), not set.
    pub chosen: bool,
}

impl PublishRate {
    /// `publish_rate_hz` if set, when it divides `sim_rate_hz` (whole ticks per
    /// publication); else the largest `sim_rate_hz / n` not above `AUTO_PUBLISH_MAX_HZ`.
    pub fn new(sim_rate_hz: f64, publish_rate_hz: Option<f64>) -> Result<Self, String> {
        let Some(p) = publish_rate_hz else {
            let every = (sim_rate_hz / AUTO_PUBLISH_MAX_HZ - 1e-9).ceil().max(1.0) as u64;
            return Ok(Self {
                hz: sim_rate_hz / every as f64,
                every,
                chosen: true,
            });
        };
        let ratio = sim_rate_hz / p;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) {
            return Err(format!(
                "{p} Hz does not divide simulation.rate_hz = {sim_rate_hz} Hz (the state is published every whole number of ticks): {}",
                Self::suggest(sim_rate_hz, p)
            ));
        }
        Ok(Self {
            hz: p,
            every: ratio.round() as u64,
            chosen: false,
        })
    }

    /// The rates nearest `p` that divide `sim_rate_hz`, and what leaving the key out gives.
    fn suggest(sim_rate_hz: f64, p: f64) -> String {
        let n = sim_rate_hz / p;
        let mut near: Vec<f64> = [n.ceil(), n.floor()]
            .into_iter()
            .filter(|k| *k >= 1.0)
            .map(|k| sim_rate_hz / k)
            .collect();
        near.dedup();
        let auto = Self::new(sim_rate_hz, None)
            .map(|r| r.hz)
            .unwrap_or(sim_rate_hz);
        let list: Vec<String> = near.iter().map(|r| format!("{} Hz", hz(*r))).collect();
        format!(
            "the nearest rates that do are {}; or leave ros.publish_rate_hz out to publish at {} Hz",
            list.join(" and "),
            hz(auto)
        )
    }

    /// `check`'s line on the rate.
    pub fn describe(&self, sim_rate_hz: f64) -> String {
        if self.chosen {
            format!(
                "publish rate: {} Hz, every {} tick(s) of simulation.rate_hz = {} Hz (ros.publish_rate_hz not set: the highest rate up to {} Hz that divides it)",
                hz(self.hz),
                self.every,
                hz(sim_rate_hz),
                AUTO_PUBLISH_MAX_HZ
            )
        } else {
            format!(
                "publish rate: {} Hz (ros.publish_rate_hz), every {} tick(s) of simulation.rate_hz = {} Hz",
                hz(self.hz),
                self.every,
                hz(sim_rate_hz)
            )
        }
    }
}

/// A rate as a person writes it: 33.333, not 33.333333333333336.
fn hz(r: f64) -> String {
    let s = format!("{r:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl RosConfig {
    /// The state rate for `sim_rate_hz` (see `PublishRate::new`), and the markers' rate
    /// within it; errors at `ros.publish_rate_hz` (`ros.markers_rate_hz`) in `text`.
    pub fn publish_rate(
        &self,
        sim_rate_hz: f64,
        origin: &str,
        text: &str,
    ) -> Result<PublishRate, ConfigError> {
        let rate = PublishRate::new(sim_rate_hz, self.publish_rate_hz).map_err(|m| {
            let at = match super::error::locate_line(text, "simulation.rate_hz") {
                Some(l)
                    if text
                        .lines()
                        .nth(l - 1)
                        .is_some_and(|t| t.contains("rate_hz")) =>
                {
                    format!(" (line {l})")
                }
                _ => " (the default)".to_string(),
            };
            let m = m.replacen(" Hz (the state", &format!(" Hz{at} (the state"), 1);
            ConfigError::at(origin, text, "ros.publish_rate_hz", m)
        })?;
        if self.markers_rate_hz > rate.hz {
            return Err(ConfigError::at(
                origin,
                text,
                "ros.markers_rate_hz",
                format!(
                    "expected 0 (off) up to the publish rate, {} Hz, got {}",
                    hz(rate.hz),
                    self.markers_rate_hz
                ),
            ));
        }
        Ok(rate)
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
    fn the_publish_rate_chosen_or_checked() {
        let auto = |r: f64| PublishRate::new(r, None).unwrap();
        for (sim, hz, every) in [
            (20.0, 20.0, 1),
            (30.0, 30.0, 1),
            (40.0, 40.0, 1),
            (50.0, 50.0, 1),
            (60.0, 30.0, 2),
            (100.0, 50.0, 2),
            (120.0, 40.0, 3),
            (1000.0, 50.0, 20),
            (75.0, 37.5, 2),
            (2.5, 2.5, 1),
        ] {
            assert_eq!((auto(sim).hz, auto(sim).every), (hz, every), "{sim} Hz");
            assert!(auto(sim).chosen);
        }
        let set = PublishRate::new(100.0, Some(20.0)).unwrap();
        assert_eq!((set.hz, set.every, set.chosen), (20.0, 5, false));
        let e = PublishRate::new(100.0, Some(30.0)).unwrap_err();
        assert!(e.contains("the nearest rates that do are 25 Hz and 33.333 Hz; or leave ros.publish_rate_hz out to publish at 50 Hz"), "{e}");
        let e = PublishRate::new(20.0, Some(50.0)).unwrap_err();
        assert!(e.contains("the nearest rates that do are 20 Hz;"), "{e}");
        let text = "simulation:\n  rate_hz: 20\nros:\n  publish_rate_hz: 15\n";
        let cfg = RosConfig {
            publish_rate_hz: Some(15.0),
            ..Default::default()
        };
        let e = cfg.publish_rate(20.0, "s.yaml", text).unwrap_err();
        assert_eq!(
            (e.line, e.key_path.as_str()),
            (Some(4), "ros.publish_rate_hz")
        );
        assert!(
            e.message.starts_with(
                "15 Hz does not divide simulation.rate_hz = 20 Hz (line 2) (the state"
            ),
            "{e}"
        );
        let e = cfg
            .publish_rate(20.0, "s.yaml", "ros:\n  publish_rate_hz: 15\n")
            .unwrap_err();
        assert!(e.message.contains("= 20 Hz (the default) ("), "{e}");
    }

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
        assert_eq!(RosConfig::default().publish_rate_hz, None);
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
