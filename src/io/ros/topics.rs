//! Names (namespace, `~`, remaps) and QoS of every endpoint.

use ros2_client::{
    qos::{Durability, History, Reliability, WhenFull},
    Name, Node, Publisher, QosProfile,
};
use serde::Serialize;

use super::messages::RosMsg;

/// rclcpp's default: reliable, volatile, keep-last 10. `wait` is what a publisher does
/// when the reliable send window is full: the real-time loop must not block (`None`:
/// fail and count), the other modes may (lossless bags).
pub fn ros_default(wait: Option<std::time::Duration>) -> QosProfile {
    let when_full = match wait {
        Some(d) => WhenFull::Wait(d),
        None => WhenFull::Fail,
    };
    QosProfile::publisher_default()
        .reliability(Reliability::Reliable { when_full })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

/// /tf_static as tf2_ros::StaticTransformBroadcaster offers it: transient local, keep-last 1,
/// so a late tf listener (or `ros2 bag record`) still gets the static frames.
pub fn tf_static() -> QosProfile {
    ros_default(Some(std::time::Duration::from_millis(100)))
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 })
}

/// Resolves relative and private names against the node and applies remaps.
#[derive(Clone, Debug)]
pub struct Names {
    /// "/" or "/a/b".
    pub namespace: String,
    pub node_name: String,
    /// (from, to), both resolved to absolute names.
    remaps: Vec<(String, String)>,
}

impl Names {
    pub fn new(namespace: &str, node_name: &str, remaps: &[(String, String)]) -> Self {
        let ns = if namespace.is_empty() || namespace == "/" {
            "/".to_string()
        } else if namespace.starts_with('/') {
            namespace.trim_end_matches('/').to_string()
        } else {
            format!("/{}", namespace.trim_end_matches('/'))
        };
        let mut n = Self {
            namespace: ns,
            node_name: node_name.to_string(),
            remaps: Vec::new(),
        };
        n.remaps = remaps
            .iter()
            .map(|(f, t)| (n.expand(f), n.expand(t)))
            .collect();
        n
    }

    pub fn fully_qualified(&self) -> String {
        self.expand("~")
    }

    fn expand(&self, name: &str) -> String {
        let base = if self.namespace == "/" {
            String::new()
        } else {
            self.namespace.clone()
        };
        if name == "~" {
            format!("{base}/{}", self.node_name)
        } else if let Some(rest) = name.strip_prefix("~/") {
            format!("{base}/{}/{rest}", self.node_name)
        } else if name.starts_with('/') {
            name.to_string()
        } else {
            format!("{base}/{name}")
        }
    }

    /// The absolute name of `name` after remapping.
    pub fn resolve(&self, name: &str) -> String {
        let full = self.expand(name);
        self.remaps
            .iter()
            .find(|(f, _)| *f == full)
            .map(|(_, t)| t.clone())
            .unwrap_or(full)
    }
}

pub fn topic_name(s: &str) -> Result<Name, String> {
    Name::parse(s).map_err(|e| format!("bad topic name {s}: {e:?}"))
}

/// A publisher on `name` (resolved in `names`' namespace and remaps); its full name goes
/// into `published`, for the exit linger's check for remote readers.
pub fn publisher<M: RosMsg + Serialize>(
    node: &mut Node,
    names: &Names,
    name: &str,
    qos: &QosProfile,
    published: &mut Vec<String>,
) -> Result<Publisher<M>, String> {
    let full = names.resolve(name);
    let t = node
        .create_topic(&topic_name(&full)?, M::type_name(), qos)
        .map_err(|e| format!("topic {name}: {e:?}"))?;
    let p = node
        .create_publisher(&t, None)
        .map_err(|e| format!("publisher {name}: {e:?}"))?;
    published.push(full);
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_relative_private_and_remapped_names() {
        let n = Names::new("/boat", "sim", &[("cmd_wrench".into(), "/ctl/w".into())]);
        assert_eq!(n.resolve("odom"), "/boat/odom");
        assert_eq!(n.resolve("/clock"), "/clock");
        assert_eq!(n.resolve("~/reset"), "/boat/sim/reset");
        assert_eq!(n.resolve("cmd_wrench"), "/ctl/w");
        let root = Names::new("", "sim", &[]);
        assert_eq!(root.resolve("odom"), "/odom");
        assert_eq!(root.fully_qualified(), "/sim");
    }
}
