//! rosbag2 MCAP files of what the node publishes: profile "ros2", one schema per message
//! type ("ros2msg": the `.msg` text with its dependencies, as `ros2 bag record` stores
//! it), one channel per topic (message encoding "cdr", the offered QoS in the channel's
//! metadata), each message serialised by the CDR adapter the node's publishers use
//! (RustDDS's, little endian, after the 4-byte encapsulation header), logged at its stamp;
//! and the "rosbag2" metadata record (the bag's metadata.yaml as `serialized_metadata`).

use std::collections::BTreeMap;
use std::io::Write;

use ros2_client::dds::rustdds::{
    no_key::SerializerAdapter, CDRSerializerAdapter, RepresentationIdentifier,
};
use serde::Serialize;

use super::mcap::McapWriter;

/// The `.msg` fields of every type the node records, by `package/Name`: ROS 2 Jazzy's
/// definitions without comments or default values (constants kept), as rosbag2 and
/// rosbags print them. `definition` adds the dependencies.
const MSG: &[(&str, &str)] = &[
    ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec"),
    ("std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id"),
    ("std_msgs/String", "string data"),
    ("std_msgs/Float64", "float64 data"),
    ("std_msgs/MultiArrayDimension", "string label\nuint32 size\nuint32 stride"),
    (
        "std_msgs/MultiArrayLayout",
        "std_msgs/MultiArrayDimension[] dim\nuint32 data_offset",
    ),
    (
        "std_msgs/Float64MultiArray",
        "std_msgs/MultiArrayLayout layout\nfloat64[] data",
    ),
    ("rosgraph_msgs/Clock", "builtin_interfaces/Time clock"),
    ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z"),
    ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z"),
    ("geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w"),
    ("geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation"),
    ("geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular"),
    ("geometry_msgs/Accel", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular"),
    ("geometry_msgs/Wrench", "geometry_msgs/Vector3 force\ngeometry_msgs/Vector3 torque"),
    (
        "geometry_msgs/Transform",
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation",
    ),
    (
        "geometry_msgs/TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform",
    ),
    ("geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance"),
    ("geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance"),
    ("geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose"),
    ("geometry_msgs/TwistStamped", "std_msgs/Header header\ngeometry_msgs/Twist twist"),
    ("geometry_msgs/AccelStamped", "std_msgs/Header header\ngeometry_msgs/Accel accel"),
    ("geometry_msgs/WrenchStamped", "std_msgs/Header header\ngeometry_msgs/Wrench wrench"),
    ("geometry_msgs/Vector3Stamped", "std_msgs/Header header\ngeometry_msgs/Vector3 vector"),
    ("geometry_msgs/PointStamped", "std_msgs/Header header\ngeometry_msgs/Point point"),
    (
        "geometry_msgs/TwistWithCovarianceStamped",
        "std_msgs/Header header\ngeometry_msgs/TwistWithCovariance twist",
    ),
    (
        "nav_msgs/Odometry",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist",
    ),
    ("tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms"),
    (
        "sensor_msgs/Imu",
        "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance",
    ),
    (
        "sensor_msgs/NavSatStatus",
        "int8 STATUS_UNKNOWN=-2\nint8 STATUS_NO_FIX=-1\nint8 STATUS_FIX=0\nint8 STATUS_SBAS_FIX=1\nint8 STATUS_GBAS_FIX=2\nuint16 SERVICE_UNKNOWN=0\nuint16 SERVICE_GPS=1\nuint16 SERVICE_GLONASS=2\nuint16 SERVICE_COMPASS=4\nuint16 SERVICE_GALILEO=8\nint8 status\nuint16 service",
    ),
    (
        "sensor_msgs/NavSatFix",
        "uint8 COVARIANCE_TYPE_UNKNOWN=0\nuint8 COVARIANCE_TYPE_APPROXIMATED=1\nuint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2\nuint8 COVARIANCE_TYPE_KNOWN=3\nstd_msgs/Header header\nsensor_msgs/NavSatStatus status\nfloat64 latitude\nfloat64 longitude\nfloat64 altitude\nfloat64[9] position_covariance\nuint8 position_covariance_type",
    ),
    (
        "sensor_msgs/MagneticField",
        "std_msgs/Header header\ngeometry_msgs/Vector3 magnetic_field\nfloat64[9] magnetic_field_covariance",
    ),
    ("sensor_msgs/FluidPressure", "std_msgs/Header header\nfloat64 fluid_pressure\nfloat64 variance"),
];

const RULE: &str =
    "================================================================================";

/// The "ros2msg" schema text of `type_name` (`package/msg/Name`): its fields, then each
/// type it uses (depth first, once each) after a rule and `MSG: package/Name`.
pub fn definition(type_name: &str) -> Option<String> {
    fn fields(short: &str) -> Option<&'static str> {
        MSG.iter().find(|(n, _)| *n == short).map(|(_, f)| *f)
    }
    fn visit(short: &str, seen: &mut Vec<String>, out: &mut String) -> Option<()> {
        for line in fields(short)?.lines() {
            let ty = line.split_whitespace().next()?;
            let ty = ty.split('[').next()?;
            if ty.contains('/') && !seen.iter().any(|s| s == ty) {
                seen.push(ty.to_string());
                out.push_str(&format!("{RULE}\nMSG: {ty}\n{}\n", fields(ty)?));
                visit(ty, seen, out)?;
            }
        }
        Some(())
    }
    let short = type_name.replacen("/msg/", "/", 1);
    let mut out = format!("{}\n", fields(&short)?);
    visit(&short, &mut vec![short.clone()], &mut out)?;
    Some(out)
}

/// A message as the node's publishers put it on the wire: CDR encapsulation header
/// (CDR_LE, no options) and the body by RustDDS's CDR adapter.
pub fn cdr<M: Serialize>(message: &M) -> Result<Vec<u8>, String> {
    type A<M> = CDRSerializerAdapter<M>;
    debug_assert!(
        <A<M> as SerializerAdapter<M>>::output_encoding() == RepresentationIdentifier::CDR_LE
    );
    let body =
        <A<M> as SerializerAdapter<M>>::to_bytes(message).map_err(|e| format!("CDR: {e}"))?;
    let mut v = Vec::with_capacity(4 + body.len());
    v.extend_from_slice(&[0x00, 0x01, 0x00, 0x00]);
    v.extend_from_slice(&body);
    Ok(v)
}

/// A topic's offered QoS as the node's writers offer it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Qos {
    /// reliable, volatile, keep-last 10 (`topics::ros_default`).
    Default,
    /// reliable, transient local, keep-last 1 (/tf_static, robot_description).
    Latched,
}

impl Qos {
    /// rosbag2's `offered_qos_profiles` (metadata version 9: names, not numbers).
    fn yaml(self) -> String {
        let (depth, durability) = match self {
            Qos::Default => (10, "volatile"),
            Qos::Latched => (1, "transient_local"),
        };
        let never = "{sec: 9223372036, nsec: 854775807}";
        format!(
            "- history: keep_last\n  depth: {depth}\n  reliability: reliable\n  durability: {durability}\n  deadline: {never}\n  lifespan: {never}\n  liveliness: automatic\n  liveliness_lease_duration: {never}\n  avoid_ros_namespace_conventions: false"
        )
    }
}

struct Topic {
    channel: u16,
    type_name: String,
    qos: Qos,
    count: u64,
}

/// The ROS 2 distribution the bag names: the one the node speaks, fixed by the build.
pub const ROS_DISTRO: &str = ros2_client::COMPILED_ROS_DISTRO.as_str();

/// A rosbag2 MCAP file being written: channels open on a topic's first message.
pub struct BagWriter<W: Write> {
    mcap: McapWriter<W>,
    schemas: BTreeMap<String, u16>,
    topics: BTreeMap<String, Topic>,
    /// The first and last log times, ns.
    times: Option<(u64, u64)>,
    /// For the metadata: the file's name in the bag directory.
    file_name: String,
}

impl<W: Write> BagWriter<W> {
    /// `file_name`: how the metadata names the file (`relative_file_paths`).
    pub fn new(out: W, file_name: &str) -> Result<Self, String> {
        let library = format!("vessel-sim {}", env!("CARGO_PKG_VERSION"));
        Ok(Self {
            mcap: McapWriter::new(out, "ros2", &library).map_err(|e| e.to_string())?,
            schemas: BTreeMap::new(),
            topics: BTreeMap::new(),
            times: None,
            file_name: file_name.to_string(),
        })
    }

    /// Writes `message` of `type_name` (`package/msg/Name`) on `topic` (absolute) at
    /// `stamp_ns`, already serialised as `cdr` does.
    pub fn write_raw(
        &mut self,
        topic: &str,
        type_name: &str,
        qos: Qos,
        stamp_ns: i64,
        data: &[u8],
    ) -> Result<(), String> {
        let channel = match self.topics.get_mut(topic) {
            Some(t) => {
                if t.type_name != type_name {
                    return Err(format!("topic {topic}: {type_name} after {}", t.type_name));
                }
                t.count += 1;
                t.channel
            }
            None => {
                let schema = match self.schemas.get(type_name) {
                    Some(s) => *s,
                    None => {
                        let text = definition(type_name)
                            .ok_or_else(|| format!("no message definition of {type_name}"))?;
                        let s = self.mcap.add_schema(type_name, "ros2msg", &text);
                        self.schemas.insert(type_name.to_string(), s);
                        s
                    }
                };
                let channel = self.mcap.add_channel(
                    schema,
                    topic,
                    "cdr",
                    vec![("offered_qos_profiles".into(), qos.yaml())],
                );
                self.topics.insert(
                    topic.to_string(),
                    Topic {
                        channel,
                        type_name: type_name.to_string(),
                        qos,
                        count: 1,
                    },
                );
                channel
            }
        };
        let t = stamp_ns.max(0) as u64;
        self.times = Some(match self.times {
            Some((a, b)) => (a.min(t), b.max(t)),
            None => (t, t),
        });
        self.mcap
            .write(channel, t, data)
            .map_err(|e| format!("writing MCAP: {e}"))
    }

    /// Serialises `message` as the node's publishers do and writes it.
    pub fn write<M: Serialize>(
        &mut self,
        topic: &str,
        type_name: &str,
        qos: Qos,
        stamp_ns: i64,
        message: &M,
    ) -> Result<(), String> {
        let data = cdr(message)?;
        self.write_raw(topic, type_name, qos, stamp_ns, &data)
    }

    /// The bag's metadata.yaml content (`rosbag2_bagfile_information`, version 9).
    fn metadata(&self) -> String {
        let (start, end) = self.times.unwrap_or((0, 0));
        let count: u64 = self.topics.values().map(|t| t.count).sum();
        let duration = if count > 0 { end - start } else { 0 };
        let mut topics = String::new();
        for (name, t) in &self.topics {
            let qos: String = t
                .qos
                .yaml()
                .lines()
                .map(|l| format!("\n          {l}"))
                .collect();
            topics.push_str(&format!(
                "\n  - topic_metadata:\n      name: {name}\n      type: {}\n      serialization_format: cdr\n      offered_qos_profiles:{qos}\n      type_description_hash: \"\"\n    message_count: {}",
                t.type_name, t.count
            ));
        }
        format!(
            "version: 9\nstorage_identifier: mcap\nduration:\n  nanoseconds: {duration}\nstarting_time:\n  nanoseconds_since_epoch: {start}\nmessage_count: {count}\ntopics_with_message_count:{topics}\ncompression_format: \"\"\ncompression_mode: \"\"\nrelative_file_paths:\n  - {f}\nfiles:\n  - path: {f}\n    starting_time:\n      nanoseconds_since_epoch: {start}\n    duration:\n      nanoseconds: {duration}\n    message_count: {count}\ncustom_data: ~\nros_distro: {distro}",
            f = self.file_name,
            distro = ROS_DISTRO,
        )
    }

    /// Writes the metadata, index and footer; returns the output.
    pub fn finish(mut self) -> Result<W, String> {
        let metadata = self.metadata();
        // Jazzy's storage plugin writes `serialized_metadata` (whose `ros_distro` its reader,
        // and so `ros2 bag info`, shows), Humble's and Iron's the distribution alone as
        // `ROS_DISTRO`, which Jazzy's reader also reads: both, in the one record.
        self.mcap.add_metadata(
            "rosbag2",
            vec![
                ("serialized_metadata".into(), metadata),
                ("ROS_DISTRO".into(), ROS_DISTRO.to_string()),
            ],
        );
        self.mcap.finish().map_err(|e| format!("writing MCAP: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn definitions_list_each_dependency_once_depth_first() {
        let d = definition("nav_msgs/msg/Odometry").unwrap();
        let heads: Vec<&str> = d.lines().filter_map(|l| l.strip_prefix("MSG: ")).collect();
        assert_eq!(
            heads,
            [
                "std_msgs/Header",
                "builtin_interfaces/Time",
                "geometry_msgs/PoseWithCovariance",
                "geometry_msgs/Pose",
                "geometry_msgs/Point",
                "geometry_msgs/Quaternion",
                "geometry_msgs/TwistWithCovariance",
                "geometry_msgs/Twist",
                "geometry_msgs/Vector3",
            ]
        );
        assert!(definition("nav_msgs/msg/Path").is_none());
    }
}
