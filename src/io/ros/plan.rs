//! What the node is to be, decided before anything is on the network: its pacing mode,
//! settings, DDS domain and discovery range, names, frame ids and service framing
//! (`vessel-sim check` prints it).

use std::time::Duration;

use ros2_client::ServiceMapping;

use super::args::RosArgs;
use super::topics::Names;
use crate::config::ros::{
    DiscoveryRange, FrameConvention, PublishRate, RosConfig, ServiceMappingChoice,
};
use crate::config::scenario::StartTimeoutAction;

/// How the loop paces ticks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Ticks at wall-clock rate times the factor (1 = real time).
    Paced {
        factor: f64,
    },
    AsFastAsPossible,
    /// Starts paused; `~/step` advances, `~/pause false` resumes in real time.
    Paused,
    /// Publish tick k, wait (up to `timeout`) for a command stamped >= tick k, integrate.
    /// Tick 0 is offered until every controller answered it, for up to `start_timeout`
    /// (wall time); then `start_action`.
    Lockstep {
        timeout: Duration,
        start_timeout: Duration,
        start_action: StartTimeoutAction,
    },
}

impl Mode {
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Paced { factor } if *factor == 1.0 => "realtime",
            Mode::Paced { .. } => "faster_than_realtime",
            Mode::AsFastAsPossible => "as_fast_as_possible",
            Mode::Paused => "paused",
            Mode::Lockstep { .. } => "lockstep",
        }
    }
}

/// Everything the node needs besides the simulation itself.
#[derive(Clone, Debug)]
pub struct NodeSettings {
    pub ros: RosConfig,
    pub args: RosArgs,
    pub mode: Mode,
    pub rate_hz: f64,
    pub duration_s: Option<f64>,
    /// SCHED_FIFO priority of the tick thread, if asked for.
    pub realtime_priority: Option<u8>,
}

/// The resolved network and naming decisions, printed by `check`.
#[derive(Clone, Debug)]
pub struct Plan {
    pub domain_id: u16,
    pub localhost_only: bool,
    pub names: Names,
    pub frames: FrameIds,
    pub mapping: ServiceMapping,
    pub publish_every: u64,
    /// The state topics' rate (`publish_every` ticks), set or chosen.
    pub publish_rate: PublishRate,
}

#[derive(Clone, Debug)]
pub struct FrameIds {
    pub world: String,
    pub body: String,
    /// The other convention's frames, published on /tf_static.
    pub world_companion: String,
    pub body_companion: String,
    pub prefix: String,
}

impl FrameIds {
    /// The frame ids in the scenario's convention, body frames prefixed by `prefix`
    /// (the world frame is shared).
    pub fn new(ros: &RosConfig, prefix: String) -> Self {
        let (w, b) = (&ros.world_frame, format!("{prefix}{}", ros.body_frame));
        match ros.frames {
            FrameConvention::EnuFlu => FrameIds {
                world: w.clone(),
                body: b.clone(),
                world_companion: format!("{w}_ned"),
                body_companion: format!("{b}_frd"),
                prefix,
            },
            FrameConvention::NedFrd => FrameIds {
                world: format!("{w}_ned"),
                body: format!("{b}_frd"),
                world_companion: w.clone(),
                body_companion: b.clone(),
                prefix,
            },
        }
    }

    /// `otter/` for the namespace `/otter`, nothing for the root namespace.
    pub fn namespace_prefix(namespace: &str) -> String {
        let t = namespace.trim_matches('/');
        if t.is_empty() {
            String::new()
        } else {
            format!("{t}/")
        }
    }
}

fn env(name: &str) -> Option<String> {
    std::env::var(name).ok().filter(|v| !v.trim().is_empty())
}

impl Plan {
    pub fn new(s: &NodeSettings) -> Result<Self, String> {
        let domain_id = match env("ROS_DOMAIN_ID") {
            Some(v) => v
                .trim()
                .parse::<u16>()
                .ok()
                .filter(|d| *d <= 232)
                .ok_or_else(|| format!("ROS_DOMAIN_ID='{v}': expected 0..=232"))?,
            None => s.ros.domain_id.unwrap_or(0),
        };
        // ROS_AUTOMATIC_DISCOVERY_RANGE (Iron+) wins over ROS_LOCALHOST_ONLY (Humble).
        let localhost_only = match env("ROS_AUTOMATIC_DISCOVERY_RANGE").map(|v| v.to_uppercase()) {
            Some(v) if v == "LOCALHOST" || v == "OFF" => true,
            Some(v) if v == "SUBNET" || v == "SYSTEM_DEFAULT" => false,
            Some(v) => {
                return Err(format!(
                    "ROS_AUTOMATIC_DISCOVERY_RANGE='{v}': expected SUBNET, LOCALHOST, OFF or SYSTEM_DEFAULT"
                ))
            }
            None => match env("ROS_LOCALHOST_ONLY").as_deref() {
                Some("1") => true,
                Some("0") => false,
                Some(v) => return Err(format!("ROS_LOCALHOST_ONLY='{v}': expected 0 or 1")),
                None => s.ros.discovery_range == DiscoveryRange::Localhost,
            },
        };
        let ns = s
            .args
            .namespace
            .clone()
            .unwrap_or_else(|| s.ros.namespace.clone());
        let node = s
            .args
            .node_name
            .clone()
            .unwrap_or_else(|| s.ros.node_name.clone());
        let names = Names::new(&ns, &node, &s.args.remaps);
        let prefix = s
            .ros
            .frame_prefix
            .clone()
            .unwrap_or_else(|| FrameIds::namespace_prefix(&names.namespace));
        let frames = FrameIds::new(&s.ros, prefix);
        let mapping = match s.ros.service_mapping {
            ServiceMappingChoice::Fastdds => ServiceMapping::Enhanced,
            ServiceMappingChoice::Cyclonedds => ServiceMapping::Cyclone,
            ServiceMappingChoice::Auto => match env("RMW_IMPLEMENTATION") {
                Some(r) if r.contains("cyclonedds") => ServiceMapping::Cyclone,
                _ => ServiceMapping::Enhanced,
            },
        };
        let publish_rate = PublishRate::new(s.rate_hz, s.ros.publish_rate_hz)
            .map_err(|m| format!("ros.publish_rate_hz: {m}"))?;
        Ok(Self {
            domain_id,
            localhost_only,
            names,
            frames,
            mapping,
            publish_every: publish_rate.every,
            publish_rate,
        })
    }

    pub fn describe(&self) -> String {
        format!(
            "node {} on DDS domain {} ({}), frames {} -> {}, services framed for {}, state published every {} tick(s)",
            self.names.fully_qualified(),
            self.domain_id,
            if self.localhost_only { "discovery on localhost only" } else { "discovery on the subnet" },
            self.frames.world,
            self.frames.body,
            match self.mapping {
                ServiceMapping::Cyclone => "Cyclone DDS (rmw_cyclonedds_cpp)",
                _ => "Fast DDS (rmw_fastrtps_cpp)",
            },
            self.publish_every
        )
    }
}
