//! The craft as a URDF for `robot_description` (std_msgs/msg/String, transient local, as
//! robot_state_publisher offers it), generated from the vessel file, so that rviz2's
//! RobotModel display shows the vessel with no file of its own.
//!
//! Links are named as the node's /tf and /tf_static frames (`<prefix>base_link`,
//! `<prefix>thruster_<name>`, `<prefix>fin_<name>`, the sensors' frames, the body's
//! companion frame), and each joint's origin is the transform the node publishes for that
//! frame at rest: fixed joints for what /tf_static carries, a revolute (or continuous)
//! joint about body z for an azimuth thruster and about the fin's turn axis for a fin,
//! whose angles come on /tf. The node publishes every frame itself: a robot_state_publisher
//! is neither needed nor wanted (it would publish the same frames a second time).
//!
//! The hull is drawn from the vessel file's main dimensions, first found of: the
//! `froude_krylov_pontoons` boxes (one box each, twice their draft high, centred on the
//! waterline), the cross-flow strip's length, beam and draft (a cylinder along x for a
//! craft with underwater restoring, else a box 2 T high), the wind section's length overall
//! (a box L x L/4 x L/8), else a sphere of the displaced volume m / rho. Thrusters, fins
//! and sensors get small shapes scaled to the hull length (for display only).

use std::fmt::Write as _;

use ros2_client::Message;
use serde::{Deserialize, Serialize};

use super::frames::Frames;
use super::host::{FinInfo, ThrusterInfo};
use super::messages::{Quaternion, RosMsg, TransformStamped, Vector3};
use super::plan::FrameIds;
use crate::config::ros::FrameConvention;
use crate::config::vessel::VesselConfig;
use crate::model::Vector3 as V3;

/// std_msgs/msg/String.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StringMsg {
    pub data: String,
}
impl Message for StringMsg {}
impl RosMsg for StringMsg {
    const PACKAGE: &'static str = "std_msgs";
    const NAME: &'static str = "String";
}

/// A hull shape in BODY (FRD) about its centre; sizes in metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Extent along body x, y, z.
    Box([f64; 3]),
    /// Axis along body x.
    Cylinder {
        radius_m: f64,
        length_m: f64,
    },
    Sphere {
        radius_m: f64,
    },
}

/// One piece of the hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullPart {
    pub shape: Shape,
    /// Centre in BODY (FRD) from CO, m.
    pub centre_frd_m: V3,
}

/// The hull from the vessel file's main dimensions (see the module doc for the order).
pub fn hull(v: &VesselConfig) -> Vec<HullPart> {
    let centre = |x: f64, y: f64| V3::new(x, y, 0.0);
    if let Some(pontoons) = v.waves.as_ref().and_then(|w| w.pontoons.as_ref()) {
        if !pontoons.is_empty() {
            return pontoons
                .iter()
                .map(|p| HullPart {
                    shape: Shape::Box([p.length_m, p.beam_m, 2.0 * p.draft_m]),
                    centre_frd_m: centre(p.x_m, p.y_m),
                })
                .collect();
        }
    }
    if let Some(cf) = &v.damping.cross_flow {
        let beam = cf.beam_m.unwrap_or(cf.draft_m);
        let shape = if v.restoring.underwater.is_some() {
            Shape::Cylinder {
                radius_m: 0.5 * beam,
                length_m: cf.length_m,
            }
        } else {
            Shape::Box([cf.length_m, beam, 2.0 * cf.draft_m])
        };
        return vec![HullPart {
            shape,
            centre_frd_m: centre(0.0, 0.0),
        }];
    }
    if let Some(w) = &v.wind {
        let l = w.length_overall_m;
        return vec![HullPart {
            shape: Shape::Box([l, l / 4.0, l / 8.0]),
            centre_frd_m: centre(0.0, 0.0),
        }];
    }
    // A floating body displaces its own mass of water.
    let volume = v.rigid_body.mass_kg / v.water_density_kg_m3;
    vec![HullPart {
        shape: Shape::Sphere {
            radius_m: (3.0 * volume / (4.0 * std::f64::consts::PI)).cbrt(),
        },
        centre_frd_m: centre(0.0, 0.0),
    }]
}

/// The hull's length overall (x extent), m: the scale of the small parts.
pub fn hull_length_m(parts: &[HullPart]) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in parts {
        let half = match p.shape {
            Shape::Box(s) => 0.5 * s[0],
            Shape::Cylinder { length_m, .. } => 0.5 * length_m,
            Shape::Sphere { radius_m } => radius_m,
        };
        lo = lo.min(p.centre_frd_m[0] - half);
        hi = hi.max(p.centre_frd_m[0] + half);
    }
    if hi > lo {
        hi - lo
    } else {
        1.0
    }
}

/// Fixed-axis roll, pitch, yaw (URDF's `rpy`: R = Rz(yaw) Ry(pitch) Rx(roll)) of `q`.
pub fn rpy(q: &Quaternion) -> [f64; 3] {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    [roll, pitch, yaw]
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Where the shapes and joints go, in the published body convention.
struct Writer<'a> {
    out: String,
    frames: &'a Frames,
}

impl Writer<'_> {
    fn origin(&mut self, xyz: &Vector3, rpy: [f64; 3]) {
        let _ = writeln!(
            self.out,
            "    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
            xyz.x, xyz.y, xyz.z, rpy[0], rpy[1], rpy[2]
        );
    }

    /// A visual; `along_x` turns a cylinder (URDF: axis z) onto the link's x axis.
    fn visual(&mut self, geometry: &str, at: &Vector3, along_x: bool, material: &str) {
        self.out.push_str("    <visual>\n");
        let rpy = if along_x {
            [0.0, std::f64::consts::FRAC_PI_2, 0.0]
        } else {
            [0.0; 3]
        };
        self.origin(at, rpy);
        let _ = writeln!(
            self.out,
            "    <geometry>{geometry}</geometry>\n    <material name=\"{material}\"/>\n    </visual>"
        );
    }

    fn link_with(&mut self, name: &str, body: impl FnOnce(&mut Self)) {
        let _ = writeln!(self.out, "  <link name=\"{}\">", escape(name));
        body(self);
        self.out.push_str("  </link>\n");
    }

    #[allow(clippy::too_many_arguments)]
    fn joint(
        &mut self,
        kind: &str,
        parent: &str,
        child: &str,
        xyz: &Vector3,
        rotation: &Quaternion,
        axis: Option<Vector3>,
        limit_rad: Option<(f64, f64)>,
    ) {
        let _ = writeln!(
            self.out,
            "  <joint name=\"{}_joint\" type=\"{kind}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>",
            escape(child),
            escape(parent),
            escape(child)
        );
        self.origin(xyz, rpy(rotation));
        if let Some(a) = axis {
            let _ = writeln!(self.out, "    <axis xyz=\"{} {} {}\"/>", a.x, a.y, a.z);
        }
        if let Some((lo, hi)) = limit_rad {
            let _ = writeln!(
                self.out,
                "    <limit lower=\"{lo}\" upper=\"{hi}\" effort=\"0\" velocity=\"0\"/>"
            );
        }
        self.out.push_str("  </joint>\n");
    }
}

fn geometry(shape: &Shape) -> (String, bool) {
    match *shape {
        Shape::Box(s) => (format!("<box size=\"{} {} {}\"/>", s[0], s[1], s[2]), false),
        Shape::Cylinder { radius_m, length_m } => (
            format!("<cylinder radius=\"{radius_m}\" length=\"{length_m}\"/>"),
            true,
        ),
        Shape::Sphere { radius_m } => (format!("<sphere radius=\"{radius_m}\"/>"), false),
    }
}

/// The URDF of the craft. `sensors` are the body -> sensor transforms the node puts on
/// /tf_static (`sensors::static_transforms`).
pub fn urdf(
    vessel: &VesselConfig,
    frames: &Frames,
    ids: &FrameIds,
    thrusters: &[ThrusterInfo],
    fins: &[FinInfo],
    sensors: &[TransformStamped],
) -> String {
    let enu = frames.convention == FrameConvention::EnuFlu;
    let suffix = if enu { "" } else { "_frd" };
    let parts = hull(vessel);
    let l = hull_length_m(&parts);
    let mut w = Writer {
        out: String::with_capacity(4096),
        frames,
    };
    let _ = writeln!(
        w.out,
        "<?xml version=\"1.0\"?>\n<!-- {} from its vessel file, generated by vessel-sim: link names are the node's /tf and /tf_static frame ids -->\n<robot name=\"{}\">",
        escape(&vessel.name),
        escape(&vessel.name)
    );
    for (name, rgba) in [
        ("hull", "0.85 0.45 0.1 1"),
        ("thruster", "0.2 0.2 0.2 1"),
        ("fin", "0.95 0.8 0.1 1"),
        ("sensor", "0.1 0.4 0.9 1"),
    ] {
        let _ = writeln!(
            w.out,
            "  <material name=\"{name}\"><color rgba=\"{rgba}\"/></material>"
        );
    }
    w.link_with(&ids.body, |w| {
        for p in &parts {
            let (g, along_x) = geometry(&p.shape);
            let at = w.frames.body_vec(&p.centre_frd_m);
            w.visual(&g, &at, along_x, "hull");
        }
    });
    // The other convention's body frame (/tf_static: a half-turn about x).
    w.link_with(&ids.body_companion, |_| {});
    w.joint(
        "fixed",
        &ids.body,
        &ids.body_companion,
        &Vector3::default(),
        &super::frames::to_msg_q(&super::frames::q_frd_from_flu()),
        None,
        None,
    );
    let origin = Vector3::default();
    let prop = format!(
        "<cylinder radius=\"{}\" length=\"{}\"/>",
        0.04 * l,
        0.05 * l
    );
    for t in thrusters {
        let child = format!("{}thruster_{}{}", ids.prefix, t.name, suffix);
        w.link_with(&child, |w| w.visual(&prop, &origin, true, "thruster"));
        let xyz = frames.body_vec(&t.position_frd_m);
        if t.azimuth {
            // The angle comes on /tf about body z (up in FLU: the sign flips there).
            let range = vessel
                .thrusters
                .iter()
                .find(|c| c.name == t.name)
                .and_then(|c| c.azimuth.as_ref())
                .and_then(|a| a.range_deg)
                .map(|[a, b]| {
                    let (a, b) = (a.to_radians(), b.to_radians());
                    if enu {
                        (-b, -a)
                    } else {
                        (a, b)
                    }
                });
            let kind = if range.is_some() {
                "revolute"
            } else {
                "continuous"
            };
            w.joint(
                kind,
                &ids.body,
                &child,
                &xyz,
                &Quaternion::default(),
                Some(Vector3::new(0.0, 0.0, 1.0)),
                range,
            );
        } else {
            w.joint(
                "fixed",
                &ids.body,
                &child,
                &xyz,
                &frames.thruster_rotation(&t.direction_frd),
                None,
                None,
            );
        }
    }
    for f in fins {
        let child = format!("{}fin_{}{}", ids.prefix, f.name, suffix);
        // A plate of aspect ratio 2: chord along x, span along the turn axis, thin along
        // the lift direction (as built for fins whose axes are body axes).
        let area = vessel
            .fins
            .iter()
            .find(|c| c.name == f.name)
            .map(|c| c.area_m2)
            .unwrap_or(0.01 * l * l);
        let (span, chord) = ((2.0 * area).sqrt(), (0.5 * area).sqrt());
        let thick = 0.1 * chord;
        let a = f.turn_axis_frd;
        let lift = a.cross(&V3::x());
        let size: Vec<f64> = (0..3)
            .map(|i| {
                let x = if i == 0 { chord } else { 0.0 };
                x + span * a[i].abs() + thick * lift[i].abs()
            })
            .collect();
        let plate = format!("<box size=\"{} {} {}\"/>", size[0], size[1], size[2]);
        w.link_with(&child, |w| w.visual(&plate, &origin, false, "fin"));
        w.joint(
            "revolute",
            &ids.body,
            &child,
            &frames.body_vec(&f.position_frd_m),
            &Quaternion::default(),
            Some(frames.body_vec(&f.turn_axis_frd)),
            Some((-f.max_angle_rad, f.max_angle_rad)),
        );
    }
    let cube = {
        let s = (0.02 * l).clamp(0.02, 0.5);
        format!("<box size=\"{s} {s} {s}\"/>")
    };
    for s in sensors {
        w.link_with(&s.child_frame_id, |w| {
            w.visual(&cube, &origin, false, "sensor")
        });
        w.joint(
            "fixed",
            &s.header.frame_id,
            &s.child_frame_id,
            &s.transform.translation,
            &s.transform.rotation,
            None,
            None,
        );
    }
    w.out.push_str("</robot>\n");
    w.out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Quaternion as NQ, UnitQuaternion, Vector3 as NV};

    #[test]
    fn rpy_rebuilds_the_rotation_as_urdf_composes_it() {
        let q = UnitQuaternion::from_euler_angles(0.3, -0.7, 2.9);
        let m = Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        };
        let [r, p, y] = rpy(&m);
        // URDF: fixed axes x, y, z in turn, i.e. Rz(yaw) Ry(pitch) Rx(roll).
        let back = UnitQuaternion::from_axis_angle(&NV::z_axis(), y)
            * UnitQuaternion::from_axis_angle(&NV::y_axis(), p)
            * UnitQuaternion::from_axis_angle(&NV::x_axis(), r);
        let u = UnitQuaternion::from_quaternion(NQ::new(m.w, m.x, m.y, m.z));
        assert!(back.angle_to(&u) < 1e-12, "{r} {p} {y}");
    }
}
