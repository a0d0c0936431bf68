//! Sensors over ROS 2: the samples of `model::sensors` as standard messages, delayed by
//! each sensor's latency on the simulation clock, and the mountings on /tf_static.
//!
//! Topics (relative to the node's namespace; `<base>` is `sensors/<name>` unless the
//! sensor's `topic` says otherwise), frame `<prefix><name>` (`_frd` with `ned_frd`):
//! - imu: `<base>/imu` sensor_msgs/msg/Imu (REP 145: specific force, +g up at rest;
//!   orientation of the sensor frame in the world frame from an AHRS, else
//!   `orientation_covariance[0] = -1`);
//! - gnss: `<base>/fix` sensor_msgs/msg/NavSatFix (WGS-84, ENU diagonal covariance
//!   `COVARIANCE_TYPE_DIAGONAL_KNOWN`; `STATUS_NO_FIX` and NaN position under water),
//!   `<base>/vel` geometry_msgs/msg/TwistWithCovarianceStamped (velocity over ground in the
//!   world frame), with two antennas `<base>/heading` sensor_msgs/msg/Imu (orientation only:
//!   the baseline's yaw; roll and pitch variance 1e6 rad^2, rates and acceleration unknown);
//! - magnetometer: `<base>/magnetic_field` sensor_msgs/msg/MagneticField (tesla);
//! - pressure: `<base>/pressure` sensor_msgs/msg/FluidPressure (Pa);
//! - dvl: `<base>/twist` geometry_msgs/msg/TwistWithCovarianceStamped (sensor frame);
//! - wind_sensor: `<base>/wind` geometry_msgs/msg/Vector3Stamped (sensor frame).
//!
//! Each message is stamped with the time it measures and published `latency_s` later on
//! the simulation clock (in lockstep too), so a run is deterministic. Covariances are the
//! configured noise's per-sample variance (white + bias sigma + turn-on + quantisation).

use std::collections::VecDeque;

use nalgebra::{Rotation3, UnitQuaternion};
use ros2_client::{Message, Publisher};
use serde::{Deserialize, Serialize};

use super::frames::{q_enu_from_ned, q_frd_from_flu, to_msg_q, Frames};
use super::messages::{
    Covariance, Header, Quaternion, RosMsg, Time, Transform, TransformStamped, Twist,
    TwistWithCovariance, Vector3, Vector3Stamped,
};
use crate::config::ros::FrameConvention;
use crate::model::sensors::suite::SensorParameters;
use crate::model::sensors::{GnssReading, Mounting, Reading, Sample, SensorSuite};

macro_rules! sensor_msg {
    ($pkg:literal, $ty:ident) => {
        impl Message for $ty {}
        impl RosMsg for $ty {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = stringify!($ty);
        }
    };
}

/// sensor_msgs/msg/Imu.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    pub header: Header,
    pub orientation: Quaternion,
    pub orientation_covariance: [f64; 9],
    pub angular_velocity: Vector3,
    pub angular_velocity_covariance: [f64; 9],
    pub linear_acceleration: Vector3,
    pub linear_acceleration_covariance: [f64; 9],
}
sensor_msg!("sensor_msgs", Imu);

/// sensor_msgs/msg/NavSatStatus.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NavSatStatus {
    pub status: i8,
    pub service: u16,
}
sensor_msg!("sensor_msgs", NavSatStatus);

pub const STATUS_NO_FIX: i8 = -1;
pub const STATUS_FIX: i8 = 0;
pub const SERVICE_GPS: u16 = 1;
pub const COVARIANCE_TYPE_DIAGONAL_KNOWN: u8 = 2;

/// sensor_msgs/msg/NavSatFix.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NavSatFix {
    pub header: Header,
    pub status: NavSatStatus,
    pub latitude: f64,
    pub longitude: f64,
    pub altitude: f64,
    pub position_covariance: [f64; 9],
    pub position_covariance_type: u8,
}
sensor_msg!("sensor_msgs", NavSatFix);

/// sensor_msgs/msg/MagneticField.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MagneticField {
    pub header: Header,
    pub magnetic_field: Vector3,
    pub magnetic_field_covariance: [f64; 9],
}
sensor_msg!("sensor_msgs", MagneticField);

/// sensor_msgs/msg/FluidPressure.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FluidPressure {
    pub header: Header,
    pub fluid_pressure: f64,
    pub variance: f64,
}
sensor_msg!("sensor_msgs", FluidPressure);

/// geometry_msgs/msg/TwistWithCovarianceStamped.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovarianceStamped {
    pub header: Header,
    pub twist: TwistWithCovariance,
}
sensor_msg!("geometry_msgs", TwistWithCovarianceStamped);

/// One sensor's publishers (a GNSS has up to three).
#[allow(clippy::large_enum_variant)]
pub enum Endpoint {
    Imu(Publisher<Imu>),
    Gnss {
        fix: Publisher<NavSatFix>,
        vel: Publisher<TwistWithCovarianceStamped>,
        heading: Option<Publisher<Imu>>,
    },
    Magnetometer(Publisher<MagneticField>),
    Pressure(Publisher<FluidPressure>),
    Dvl(Publisher<TwistWithCovarianceStamped>),
    Wind(Publisher<Vector3Stamped>),
}

/// The topic names (relative) a sensor publishes on, from its base topic.
pub fn topics(parameters: &SensorParameters, base: &str) -> Vec<String> {
    let t = |s: &str| format!("{base}/{s}");
    match parameters {
        SensorParameters::Imu(_) => vec![t("imu")],
        SensorParameters::Gnss(g) if g.dual_antenna.is_some() => {
            vec![t("fix"), t("vel"), t("heading")]
        }
        SensorParameters::Gnss(_) => vec![t("fix"), t("vel")],
        SensorParameters::Magnetometer(_) => vec![t("magnetic_field")],
        SensorParameters::Pressure(_) => vec![t("pressure")],
        SensorParameters::Dvl(_) => vec![t("twist")],
        SensorParameters::WindSensor(_) => vec![t("wind")],
    }
}

/// What the publisher thread needs to know of one sensor.
pub struct SensorInfo {
    pub frame_id: String,
    pub mounting: Mounting,
    /// Per-axis variances (see `Sensor::variances`).
    pub variances: [f64; 4],
    pub endpoint: Endpoint,
}

/// A sample on its way: the sensor's index and the stamp of its measurement.
#[derive(Clone, Copy, Debug)]
pub struct Pending {
    pub index: usize,
    pub stamp: Time,
    pub sample: Sample,
}

/// The samples taken but not yet delivered, in order of delivery.
pub struct DelayLine {
    /// (delivery tick, sample).
    queue: VecDeque<(u64, Pending)>,
    /// Per sensor: latency in loop ticks.
    latency_ticks: Vec<u64>,
}

impl DelayLine {
    pub fn new(suite: Option<&SensorSuite>, substeps: u32) -> Self {
        let latency_ticks = suite
            .map(|s| {
                s.sensors()
                    .iter()
                    .map(|x| x.spec.latency_steps / substeps.max(1) as u64)
                    .collect()
            })
            .unwrap_or_default();
        Self {
            queue: VecDeque::with_capacity(64),
            latency_ticks,
        }
    }

    /// Queue the samples the suite took in the tick that ended at `tick` (stamped `stamp`),
    /// then hand back those due at `tick`.
    pub fn advance(&mut self, suite: Option<&SensorSuite>, tick: u64, stamp: Time) -> Vec<Pending> {
        if let Some(suite) = suite {
            for (index, s) in suite.sensors().iter().enumerate() {
                if let Some(sample) = s.fresh() {
                    let due = tick + self.latency_ticks.get(index).copied().unwrap_or(0);
                    // Latencies differ per sensor: keep the queue ordered by delivery.
                    let at = self
                        .queue
                        .iter()
                        .position(|(d, _)| *d > due)
                        .unwrap_or(self.queue.len());
                    self.queue.insert(
                        at,
                        (
                            due,
                            Pending {
                                index,
                                stamp,
                                sample: *sample,
                            },
                        ),
                    );
                }
            }
        }
        let mut out = Vec::new();
        while self.queue.front().is_some_and(|(d, _)| *d <= tick) {
            if let Some((_, p)) = self.queue.pop_front() {
                out.push(p);
            }
        }
        out
    }
}

fn diag3(v: [f64; 3]) -> [f64; 9] {
    [v[0], 0.0, 0.0, 0.0, v[1], 0.0, 0.0, 0.0, v[2]]
}

/// The sensor frame's rotation in the published body frame, from R_bs (sensor -> FRD).
fn mounting_rotation(frames: &Frames, m: &Mounting) -> Quaternion {
    let q =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m.sensor_to_body));
    if frames.convention == FrameConvention::EnuFlu {
        // Sensor axes keep the body's handedness: FLU versions of both.
        to_msg_q(&(q_frd_from_flu().inverse() * q * q_frd_from_flu()))
    } else {
        to_msg_q(&q)
    }
}

/// The frame id of sensor `name`.
pub fn frame_id(prefix: &str, name: &str, convention: FrameConvention) -> String {
    match convention {
        FrameConvention::EnuFlu => format!("{prefix}{name}"),
        FrameConvention::NedFrd => format!("{prefix}{name}_frd"),
    }
}

/// body -> sensor transforms for /tf_static.
pub fn static_transforms(
    sensors: &[SensorInfo],
    frames: &Frames,
    body_frame: &str,
    stamp: Time,
) -> Vec<TransformStamped> {
    mount_transforms(
        sensors.iter().map(|s| (s.frame_id.as_str(), &s.mounting)),
        frames,
        body_frame,
        stamp,
    )
}

/// body -> sensor transforms from each sensor's (frame id, mounting).
pub fn mount_transforms<'a>(
    mounts: impl Iterator<Item = (&'a str, &'a Mounting)>,
    frames: &Frames,
    body_frame: &str,
    stamp: Time,
) -> Vec<TransformStamped> {
    mounts
        .map(|(frame_id, mounting)| TransformStamped {
            header: Header {
                stamp,
                frame_id: body_frame.to_string(),
            },
            child_frame_id: frame_id.to_string(),
            transform: Transform {
                translation: frames.body_vec(&mounting.position_m),
                rotation: mounting_rotation(frames, mounting),
            },
        })
        .collect()
}

/// One message of a delivered sample.
#[derive(Clone, Debug, PartialEq)]
pub enum SensorMessage {
    Imu(Imu),
    NavSatFix(NavSatFix),
    TwistWithCovarianceStamped(TwistWithCovarianceStamped),
    MagneticField(MagneticField),
    FluidPressure(FluidPressure),
    Vector3Stamped(Vector3Stamped),
}

impl SensorMessage {
    /// `package/msg/Name`, as ros2 bag and MCAP write it.
    pub fn type_name(&self) -> &'static str {
        match self {
            SensorMessage::Imu(_) => "sensor_msgs/msg/Imu",
            SensorMessage::NavSatFix(_) => "sensor_msgs/msg/NavSatFix",
            SensorMessage::TwistWithCovarianceStamped(_) => {
                "geometry_msgs/msg/TwistWithCovarianceStamped"
            }
            SensorMessage::MagneticField(_) => "sensor_msgs/msg/MagneticField",
            SensorMessage::FluidPressure(_) => "sensor_msgs/msg/FluidPressure",
            SensorMessage::Vector3Stamped(_) => "geometry_msgs/msg/Vector3Stamped",
        }
    }
}

impl Serialize for SensorMessage {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            SensorMessage::Imu(m) => m.serialize(s),
            SensorMessage::NavSatFix(m) => m.serialize(s),
            SensorMessage::TwistWithCovarianceStamped(m) => m.serialize(s),
            SensorMessage::MagneticField(m) => m.serialize(s),
            SensorMessage::FluidPressure(m) => m.serialize(s),
            SensorMessage::Vector3Stamped(m) => m.serialize(s),
        }
    }
}

/// The messages of one delivered sample of the sensor with `frame_id` and `variances`,
/// in publication order, each with the index of its topic in `topics`.
pub fn messages(
    frame_id: &str,
    variances: [f64; 4],
    p: &Pending,
    frames: &Frames,
    world_frame: &str,
) -> Vec<(usize, SensorMessage)> {
    let header = Header {
        stamp: p.stamp,
        frame_id: frame_id.to_string(),
    };
    let v = variances;
    let enu = frames.convention == FrameConvention::EnuFlu;
    let mut out = Vec::with_capacity(3);
    match &p.sample.reading {
        Reading::Imu {
            specific_force_mps2,
            angular_rate_rad_s,
            orientation,
        } => {
            let (orientation, orientation_covariance) = match orientation {
                Some(r) => {
                    let q =
                        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
                    let q = if enu {
                        q_enu_from_ned() * q * q_frd_from_flu()
                    } else {
                        q
                    };
                    (to_msg_q(&q), diag3([v[2]; 3]))
                }
                None => {
                    let mut c = [0.0; 9];
                    c[0] = -1.0;
                    (Quaternion::default(), c)
                }
            };
            out.push((
                0,
                SensorMessage::Imu(Imu {
                    header,
                    orientation,
                    orientation_covariance,
                    angular_velocity: frames.body_vec(angular_rate_rad_s),
                    angular_velocity_covariance: diag3([v[1]; 3]),
                    linear_acceleration: frames.body_vec(specific_force_mps2),
                    linear_acceleration_covariance: diag3([v[0]; 3]),
                }),
            ));
        }
        Reading::Gnss(g) => {
            let GnssReading {
                fix: has_fix,
                latitude_deg,
                longitude_deg,
                height_m,
                velocity_ned_mps,
                heading_rad,
            } = *g;
            let nan = f64::NAN;
            out.push((
                0,
                SensorMessage::NavSatFix(NavSatFix {
                    header: header.clone(),
                    status: NavSatStatus {
                        status: if has_fix { STATUS_FIX } else { STATUS_NO_FIX },
                        service: SERVICE_GPS,
                    },
                    latitude: if has_fix { latitude_deg } else { nan },
                    longitude: if has_fix { longitude_deg } else { nan },
                    altitude: if has_fix { height_m } else { nan },
                    position_covariance: diag3([v[0], v[0], v[1]]),
                    position_covariance_type: COVARIANCE_TYPE_DIAGONAL_KNOWN,
                }),
            ));
            if has_fix {
                let mut cov = Covariance::default();
                for i in 0..3 {
                    cov.0[i * 7] = v[2];
                }
                out.push((
                    1,
                    SensorMessage::TwistWithCovarianceStamped(TwistWithCovarianceStamped {
                        header: Header {
                            stamp: p.stamp,
                            frame_id: world_frame.to_string(),
                        },
                        twist: TwistWithCovariance {
                            twist: Twist {
                                linear: frames.world_vec(&velocity_ned_mps),
                                angular: Vector3::default(),
                            },
                            covariance: cov,
                        },
                    }),
                ));
                if let Some(psi) = heading_rad {
                    // Yaw about up from East (ENU) or about down from North (NED).
                    let yaw = if enu {
                        std::f64::consts::FRAC_PI_2 - psi
                    } else {
                        psi
                    };
                    let (s, c) = (0.5 * yaw).sin_cos();
                    let mut absent = [0.0; 9];
                    absent[0] = -1.0;
                    out.push((
                        2,
                        SensorMessage::Imu(Imu {
                            header,
                            orientation: Quaternion {
                                x: 0.0,
                                y: 0.0,
                                z: s,
                                w: c,
                            },
                            orientation_covariance: diag3([1e6, 1e6, v[3]]),
                            angular_velocity: Vector3::default(),
                            angular_velocity_covariance: absent,
                            linear_acceleration: Vector3::default(),
                            linear_acceleration_covariance: absent,
                        }),
                    ));
                }
            }
        }
        Reading::Magnetometer { field_t } => out.push((
            0,
            SensorMessage::MagneticField(MagneticField {
                header,
                magnetic_field: frames.body_vec(field_t),
                magnetic_field_covariance: diag3([v[0]; 3]),
            }),
        )),
        Reading::Pressure { pressure_pa } => out.push((
            0,
            SensorMessage::FluidPressure(FluidPressure {
                header,
                fluid_pressure: *pressure_pa,
                variance: v[0],
            }),
        )),
        Reading::Dvl { velocity_mps } => {
            let mut cov = Covariance::default();
            for i in 0..3 {
                cov.0[i * 7] = v[0];
            }
            out.push((
                0,
                SensorMessage::TwistWithCovarianceStamped(TwistWithCovarianceStamped {
                    header,
                    twist: TwistWithCovariance {
                        twist: Twist {
                            linear: frames.body_vec(velocity_mps),
                            angular: Vector3::default(),
                        },
                        covariance: cov,
                    },
                }),
            ))
        }
        Reading::Wind { velocity_mps } => out.push((
            0,
            SensorMessage::Vector3Stamped(Vector3Stamped {
                header,
                vector: frames.body_vec(velocity_mps),
            }),
        )),
    }
    out
}

/// Publish one delivered sample (the messages of `messages`); returns the publications
/// that failed.
pub fn publish(info: &SensorInfo, p: &Pending, frames: &Frames, world_frame: &str) -> u64 {
    let mut fails = 0u64;
    for (topic, m) in messages(&info.frame_id, info.variances, p, frames, world_frame) {
        use SensorMessage as S;
        let failed = match (&info.endpoint, topic, m) {
            (Endpoint::Imu(x), 0, S::Imu(m)) => x.publish(m).is_err(),
            (Endpoint::Gnss { fix, .. }, 0, S::NavSatFix(m)) => fix.publish(m).is_err(),
            (Endpoint::Gnss { vel, .. }, 1, S::TwistWithCovarianceStamped(m)) => {
                vel.publish(m).is_err()
            }
            (
                Endpoint::Gnss {
                    heading: Some(h), ..
                },
                2,
                S::Imu(m),
            ) => h.publish(m).is_err(),
            (Endpoint::Magnetometer(x), 0, S::MagneticField(m)) => x.publish(m).is_err(),
            (Endpoint::Pressure(x), 0, S::FluidPressure(m)) => x.publish(m).is_err(),
            (Endpoint::Dvl(x), 0, S::TwistWithCovarianceStamped(m)) => x.publish(m).is_err(),
            (Endpoint::Wind(x), 0, S::Vector3Stamped(m)) => x.publish(m).is_err(),
            _ => false,
        };
        fails += u64::from(failed);
    }
    fails
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::rotation_zyx;
    use nalgebra::{Quaternion as NQ, Vector3 as NV};

    fn apply(q: &Quaternion, v: NV<f64>) -> NV<f64> {
        UnitQuaternion::from_quaternion(NQ::new(q.w, q.x, q.y, q.z)) * v
    }

    #[test]
    fn mounting_on_tf_maps_sensor_axes_as_the_model_does_in_both_conventions() {
        let m = Mounting {
            position_m: crate::model::Vector3::new(1.0, 2.0, 3.0),
            sensor_to_body: rotation_zyx(0.3, -0.4, 1.1),
        };
        let flip = |v: NV<f64>| NV::new(v.x, -v.y, -v.z);
        for v in [NV::x(), NV::y(), NV::z(), NV::new(0.3, -0.7, 0.2)] {
            let body_frd = m.sensor_to_body * v;
            // FLU: the FLU version of the sensor axes into the FLU body frame.
            let q = mounting_rotation(&Frames::new(FrameConvention::EnuFlu), &m);
            assert!((apply(&q, flip(v)) - flip(body_frd)).norm() < 1e-12);
            // NED/FRD: as the model.
            let q = mounting_rotation(&Frames::new(FrameConvention::NedFrd), &m);
            assert!((apply(&q, v) - body_frd).norm() < 1e-12);
        }
    }
}
