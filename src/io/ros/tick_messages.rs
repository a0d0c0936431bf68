//! The messages of one tick, built from the step's state and output: what the node
//! publishes on its state topics and on /tf_static, with no DDS in sight, so that a
//! recorder writes exactly the node's topics, types, frames and stamps.
//!
//! Topic names are relative to the node's namespace, as the node declares them (`odom`,
//! `wrench/wind`, `/clock`); `topics::Names::resolve` gives the absolute name after
//! remaps.
//!
//! ```text
//! let builder = TickMessages::new(frames, plan.frames.clone(), thrusters, fins, true, mounts);
//! for m in builder.state(stamp, sim.state(), sim.last_output(), sampled_at).iter() {
//!     write(names.resolve(m.topic), m.type_name, &m.message); // m.message: impl Serialize
//! }
//! ```

use serde::Serialize;

use super::frames::{q_enu_from_ned, q_frd_from_flu, to_msg_q, Frames};
use super::host::{FinInfo, ThrusterInfo};
use super::messages::*;
use super::plan::FrameIds;
use crate::config::ros::FrameConvention;
use crate::model::sensors::Mounting;
use crate::model::simulator::{State, StepOutput};
use crate::model::Vector3 as V3;

/// The loads published on `wrench/<name>`, in publication order.
pub const WRENCH_TOPICS: [&str; 6] = [
    "wrench/wind",
    "wrench/waves",
    "wrench/drift",
    "wrench/current",
    "wrench/thrust",
    "wrench/environment",
];

/// Relative topic names of the state messages.
pub const CLOCK: &str = "/clock";
pub const ODOM: &str = "odom";
pub const POSE: &str = "pose";
pub const TWIST: &str = "twist";
pub const ACCEL: &str = "accel";
pub const WIND: &str = "environment/wind";
pub const CURRENT: &str = "environment/current";
pub const WAVE_ELEVATION: &str = "environment/wave_elevation";
pub const TF: &str = "/tf";
pub const TF_STATIC: &str = "/tf_static";

/// The state messages of one tick, one field per topic.
#[derive(Clone, Debug, PartialEq)]
pub struct StateMessages {
    pub clock: Clock,
    pub odom: Odometry,
    pub pose: PoseStamped,
    pub twist: TwistStamped,
    pub accel: AccelStamped,
    /// In `WRENCH_TOPICS` order.
    pub wrenches: [WrenchStamped; 6],
    pub wind: Vector3Stamped,
    pub current: Vector3Stamped,
    pub wave_elevation: PointStamped,
    /// None when the scenario publishes no tf (`ros.publish_tf: false`).
    pub tf: Option<TFMessage>,
}

/// One message of a tick, borrowed from `StateMessages`, with its topic and ROS type.
#[derive(Clone, Copy, Debug)]
pub struct TopicMessage<'a> {
    /// Relative to the node's namespace (see the module's doc).
    pub topic: &'static str,
    /// `package/msg/Name`, as ros2 bag and MCAP write it.
    pub type_name: &'static str,
    pub message: AnyMessage<'a>,
}

/// One of the message types a tick carries; serialises as the message itself.
#[derive(Clone, Copy, Debug)]
pub enum AnyMessage<'a> {
    Clock(&'a Clock),
    Odometry(&'a Odometry),
    PoseStamped(&'a PoseStamped),
    TwistStamped(&'a TwistStamped),
    AccelStamped(&'a AccelStamped),
    WrenchStamped(&'a WrenchStamped),
    Vector3Stamped(&'a Vector3Stamped),
    PointStamped(&'a PointStamped),
    TFMessage(&'a TFMessage),
}

impl Serialize for AnyMessage<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            AnyMessage::Clock(m) => m.serialize(s),
            AnyMessage::Odometry(m) => m.serialize(s),
            AnyMessage::PoseStamped(m) => m.serialize(s),
            AnyMessage::TwistStamped(m) => m.serialize(s),
            AnyMessage::AccelStamped(m) => m.serialize(s),
            AnyMessage::WrenchStamped(m) => m.serialize(s),
            AnyMessage::Vector3Stamped(m) => m.serialize(s),
            AnyMessage::PointStamped(m) => m.serialize(s),
            AnyMessage::TFMessage(m) => m.serialize(s),
        }
    }
}

/// `package/msg/Name` of a message type.
pub fn ros_type_name<M: RosMsg>() -> &'static str {
    // The set is closed (the types of this module): match instead of allocating.
    match (M::PACKAGE, M::NAME) {
        ("rosgraph_msgs", "Clock") => "rosgraph_msgs/msg/Clock",
        ("nav_msgs", "Odometry") => "nav_msgs/msg/Odometry",
        ("geometry_msgs", "PoseStamped") => "geometry_msgs/msg/PoseStamped",
        ("geometry_msgs", "TwistStamped") => "geometry_msgs/msg/TwistStamped",
        ("geometry_msgs", "AccelStamped") => "geometry_msgs/msg/AccelStamped",
        ("geometry_msgs", "WrenchStamped") => "geometry_msgs/msg/WrenchStamped",
        ("geometry_msgs", "Vector3Stamped") => "geometry_msgs/msg/Vector3Stamped",
        ("geometry_msgs", "PointStamped") => "geometry_msgs/msg/PointStamped",
        ("tf2_msgs", "TFMessage") => "tf2_msgs/msg/TFMessage",
        _ => "unknown",
    }
}

impl StateMessages {
    /// Every message of the tick with its topic, in the order the node publishes them.
    pub fn iter(&self) -> impl Iterator<Item = TopicMessage<'_>> {
        fn m<'a, M: RosMsg>(topic: &'static str, message: AnyMessage<'a>) -> TopicMessage<'a> {
            TopicMessage {
                topic,
                type_name: ros_type_name::<M>(),
                message,
            }
        }
        let head = [
            m::<Clock>(CLOCK, AnyMessage::Clock(&self.clock)),
            m::<Odometry>(ODOM, AnyMessage::Odometry(&self.odom)),
            m::<PoseStamped>(POSE, AnyMessage::PoseStamped(&self.pose)),
            m::<TwistStamped>(TWIST, AnyMessage::TwistStamped(&self.twist)),
            m::<AccelStamped>(ACCEL, AnyMessage::AccelStamped(&self.accel)),
        ];
        let wrenches = WRENCH_TOPICS
            .iter()
            .zip(&self.wrenches)
            .map(|(t, w)| m::<WrenchStamped>(t, AnyMessage::WrenchStamped(w)));
        let tail = [
            m::<Vector3Stamped>(WIND, AnyMessage::Vector3Stamped(&self.wind)),
            m::<Vector3Stamped>(CURRENT, AnyMessage::Vector3Stamped(&self.current)),
            m::<PointStamped>(
                WAVE_ELEVATION,
                AnyMessage::PointStamped(&self.wave_elevation),
            ),
        ];
        let tf = self
            .tf
            .iter()
            .map(|t| m::<TFMessage>(TF, AnyMessage::TFMessage(t)));
        head.into_iter().chain(wrenches).chain(tail).chain(tf)
    }
}

/// Builds a vessel's tick messages: its frames, actuators and sensor mountings, fixed for
/// the run.
#[derive(Clone, Debug)]
pub struct TickMessages {
    pub frames: Frames,
    pub ids: FrameIds,
    pub thrusters: Vec<ThrusterInfo>,
    pub fins: Vec<FinInfo>,
    /// Whether /tf and /tf_static are published (`ros.publish_tf`).
    pub publish_tf: bool,
    /// Each sensor's frame id and mounting, in the suite's order.
    pub sensor_mounts: Vec<(String, Mounting)>,
}

impl TickMessages {
    pub fn new(
        frames: Frames,
        ids: FrameIds,
        thrusters: Vec<ThrusterInfo>,
        fins: Vec<FinInfo>,
        publish_tf: bool,
        sensor_mounts: Vec<(String, Mounting)>,
    ) -> Self {
        Self {
            frames,
            ids,
            thrusters,
            fins,
            publish_tf,
            sensor_mounts,
        }
    }

    fn enu(&self) -> bool {
        self.frames.convention == FrameConvention::EnuFlu
    }

    /// The frame suffix of thrusters and fins in the published body convention.
    fn suffix(&self) -> &'static str {
        if self.enu() {
            ""
        } else {
            "_frd"
        }
    }

    /// /tf_static at `stamp`: world -> the other convention's world, body -> the other
    /// body, body -> each fixed thruster and each sensor. None without tf.
    pub fn static_tf(&self, stamp: Time) -> Option<TFMessage> {
        if !self.publish_tf {
            return None;
        }
        let mut transforms = vec![self.static_world_transform(stamp)];
        transforms.extend(self.static_body_transforms(stamp));
        Some(TFMessage { transforms })
    }

    /// world -> world_ned (or back): the same half-turn about (1,1,0)/sqrt2 both ways.
    /// Shared by every craft of a world.
    pub fn static_world_transform(&self, stamp: Time) -> TransformStamped {
        TransformStamped {
            header: Header {
                stamp,
                frame_id: self.ids.world.clone(),
            },
            child_frame_id: self.ids.world_companion.clone(),
            transform: Transform {
                translation: Vector3::default(),
                rotation: to_msg_q(&q_enu_from_ned()),
            },
        }
    }

    /// This craft's static frames: body -> the other body, each fixed thruster, each
    /// sensor.
    pub fn static_body_transforms(&self, stamp: Time) -> Vec<TransformStamped> {
        let f = &self.ids;
        let header = |frame: &str| Header {
            stamp,
            frame_id: frame.to_string(),
        };
        let mut transforms = vec![TransformStamped {
            header: header(&f.body),
            child_frame_id: f.body_companion.clone(),
            transform: Transform {
                translation: Vector3::default(),
                rotation: to_msg_q(&q_frd_from_flu()),
            },
        }];
        // Azimuth thrusters turn: their frames go on /tf with each state instead.
        for t in self.thrusters.iter().filter(|t| !t.azimuth) {
            transforms.push(TransformStamped {
                header: header(&f.body),
                child_frame_id: format!("{}thruster_{}{}", f.prefix, t.name, self.suffix()),
                transform: Transform {
                    translation: self.frames.body_vec(&t.position_frd_m),
                    rotation: self.frames.thruster_rotation(&t.direction_frd),
                },
            });
        }
        transforms.extend(super::sensors::mount_transforms(
            self.sensor_mounts.iter().map(|(id, m)| (id.as_str(), m)),
            &self.frames,
            &f.body,
            stamp,
        ));
        transforms
    }

    /// The state messages of the tick stamped `stamp`: the state `s` reached, the step's
    /// loads and environment `out`, and where (north, east, m) the step's environment
    /// sample was read (`sampled_at`).
    pub fn state(
        &self,
        stamp: Time,
        s: &State,
        out: &StepOutput,
        sampled_at: [f64; 2],
    ) -> StateMessages {
        let f = &self.ids;
        let fr = &self.frames;
        let world_h = Header {
            stamp,
            frame_id: f.world.clone(),
        };
        let body_h = Header {
            stamp,
            frame_id: f.body.clone(),
        };
        let pos = fr.world_vec(&V3::new(s.eta[0], s.eta[1], s.eta[2]));
        let pose = Pose {
            position: Point {
                x: pos.x,
                y: pos.y,
                z: pos.z,
            },
            orientation: fr.attitude(&s.attitude_wxyz),
        };
        let (lin, ang) = fr.body_pair(&s.nu);
        let twist = Twist {
            linear: lin,
            angular: ang,
        };
        let (alin, aang) = fr.body_pair(&s.nu_dot);
        let l = &out.loads;
        let wrench = |six| {
            let (force, torque) = fr.body_pair(six);
            WrenchStamped {
                header: body_h.clone(),
                wrench: Wrench { force, torque },
            }
        };
        let wrenches = [
            wrench(&l.wind),
            wrench(&l.waves),
            wrench(&l.drift),
            wrench(&l.current),
            wrench(&l.thrust),
            wrench(&l.environment),
        ];
        let e = &out.environment;
        // The sea surface where the step's environment sample read it (the craft's
        // position at the step's start, like the wind, current and wrenches): x, y there,
        // z the elevation (up in ENU; NED's z points down, so there it is -elevation).
        let at = fr.world_vec(&V3::new(sampled_at[0], sampled_at[1], 0.0));
        let z = if self.enu() {
            e.wave_elevation_m
        } else {
            -e.wave_elevation_m
        };
        let tf = self.publish_tf.then(|| {
            let mut transforms = vec![TransformStamped {
                header: world_h.clone(),
                child_frame_id: f.body.clone(),
                transform: Transform {
                    translation: pos,
                    rotation: pose.orientation,
                },
            }];
            let enu = self.enu();
            for (t, st) in self
                .thrusters
                .iter()
                .zip(&s.thrusters)
                .filter(|(t, _)| t.azimuth)
            {
                // The azimuth angle turns about body z (FRD down; FLU up: the sign flips).
                let a = if enu { -st.angle_rad } else { st.angle_rad };
                transforms.push(TransformStamped {
                    header: body_h.clone(),
                    child_frame_id: format!("{}thruster_{}{}", f.prefix, t.name, self.suffix()),
                    transform: Transform {
                        translation: fr.body_vec(&t.position_frd_m),
                        rotation: Quaternion {
                            x: 0.0,
                            y: 0.0,
                            z: (a / 2.0).sin(),
                            w: (a / 2.0).cos(),
                        },
                    },
                });
            }
            // Fins turn about their axis by the deflection; the axis is a body vector, so
            // in FLU it is written in FLU (the same rotation, seen from the other body frame).
            for (fin, &a) in self.fins.iter().zip(&s.fin_angles_rad) {
                let axis = fr.body_vec(&fin.turn_axis_frd);
                let (sin, cos) = (a / 2.0).sin_cos();
                transforms.push(TransformStamped {
                    header: body_h.clone(),
                    child_frame_id: format!("{}fin_{}{}", f.prefix, fin.name, self.suffix()),
                    transform: Transform {
                        translation: fr.body_vec(&fin.position_frd_m),
                        rotation: Quaternion {
                            x: axis.x * sin,
                            y: axis.y * sin,
                            z: axis.z * sin,
                            w: cos,
                        },
                    },
                });
            }
            TFMessage { transforms }
        });
        StateMessages {
            clock: Clock { clock: stamp },
            odom: Odometry {
                header: world_h.clone(),
                child_frame_id: f.body.clone(),
                pose: PoseWithCovariance {
                    pose,
                    covariance: Covariance::default(),
                },
                twist: TwistWithCovariance {
                    twist,
                    covariance: Covariance::default(),
                },
            },
            pose: PoseStamped {
                header: world_h.clone(),
                pose,
            },
            twist: TwistStamped {
                header: body_h.clone(),
                twist,
            },
            accel: AccelStamped {
                header: body_h.clone(),
                accel: Accel {
                    linear: alin,
                    angular: aang,
                },
            },
            wrenches,
            wind: Vector3Stamped {
                header: world_h.clone(),
                vector: fr.world_vec(&e.wind_ned_mps),
            },
            current: Vector3Stamped {
                header: world_h.clone(),
                vector: fr.world_vec(&e.current_ned_mps),
            },
            wave_elevation: PointStamped {
                header: world_h,
                point: Point {
                    x: at.x,
                    y: at.y,
                    z,
                },
            },
            tf,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Vector6;

    fn ids() -> FrameIds {
        FrameIds {
            world: "world".into(),
            body: "otter/base_link".into(),
            world_companion: "world_ned".into(),
            body_companion: "otter/base_link_frd".into(),
            prefix: "otter/".into(),
        }
    }

    #[test]
    fn state_messages_carry_enu_pose_and_every_topic_once() {
        let b = TickMessages::new(
            Frames::new(FrameConvention::EnuFlu),
            ids(),
            Vec::new(),
            Vec::new(),
            true,
            Vec::new(),
        );
        // 3 m north, 4 m east, 1 m down: ENU (4, 3, -1).
        let s = State::new(Vector6::new(3.0, 4.0, 1.0, 0.0, 0.0, 0.0), Vector6::zeros());
        let out = StepOutput::default();
        let stamp = Time::from_nanos(1_500_000_000);
        let m = b.state(stamp, &s, &out, [3.0, 4.0]);
        let p = m.pose.pose.position;
        assert_eq!((p.x, p.y, p.z), (4.0, 3.0, -1.0));
        assert_eq!(m.odom.header.frame_id, "world");
        assert_eq!(m.odom.child_frame_id, "otter/base_link");
        let topics: Vec<_> = m.iter().map(|t| (t.topic, t.type_name)).collect();
        assert_eq!(topics.len(), 15);
        assert_eq!(topics[0], ("/clock", "rosgraph_msgs/msg/Clock"));
        assert_eq!(topics[14], ("/tf", "tf2_msgs/msg/TFMessage"));
        assert!(topics.iter().all(|(_, t)| *t != "unknown"));
    }
}
