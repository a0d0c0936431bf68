//! OWNER: ROS node (issue 4): the scenario's `ros:` section (node name, namespace,
//! frames, domain, discovery range, publish rate) and ROS command-line arguments.

use serde::Deserialize;

/// The scenario's `ros:` section. Defaults are what a ROS 2 user expects.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RosConfig {}
