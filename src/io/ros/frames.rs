//! Frame conventions at the ROS boundary: the model is NED/FRD; ROS (REP 103/105)
//! expects ENU world and FLU body unless the scenario asks for NED/FRD.
//!
//! (x, y, z)_ENU = (E, N, -D); (x, y, z)_FLU = (x, -y, -z)_FRD, and the same flips for
//! velocities, forces and moments (physics.md section 1).

use nalgebra::{Quaternion as NQuaternion, UnitQuaternion, Vector3 as NVector3};

use super::messages::{Quaternion, Vector3};
use crate::config::ros::FrameConvention;
use crate::model::{Vector3 as V3, Vector6};

/// Converts model quantities (NED/FRD) into the published convention and back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frames {
    pub convention: FrameConvention,
}

/// q(ENU <- NED): a rotation of pi about (1, 1, 0)/sqrt(2); swaps x and y, flips z.
pub fn q_enu_from_ned() -> UnitQuaternion<f64> {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    UnitQuaternion::new_unchecked(NQuaternion::new(0.0, h, h, 0.0))
}

/// q(FRD <- FLU): a rotation of pi about x.
pub fn q_frd_from_flu() -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(NQuaternion::new(0.0, 1.0, 0.0, 0.0))
}

pub fn to_msg_q(q: &UnitQuaternion<f64>) -> Quaternion {
    let q = q.quaternion();
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

impl Frames {
    pub fn new(convention: FrameConvention) -> Self {
        Self { convention }
    }

    fn enu(&self) -> bool {
        self.convention == FrameConvention::EnuFlu
    }

    /// A world-frame vector (position, velocity) given in NED.
    pub fn world_vec(&self, ned: &V3) -> Vector3 {
        if self.enu() {
            Vector3::new(ned[1], ned[0], -ned[2])
        } else {
            Vector3::new(ned[0], ned[1], ned[2])
        }
    }

    /// A body-frame vector given in FRD.
    pub fn body_vec(&self, frd: &V3) -> Vector3 {
        if self.enu() {
            Vector3::new(frd[0], -frd[1], -frd[2])
        } else {
            Vector3::new(frd[0], frd[1], frd[2])
        }
    }

    /// A body-frame vector received in the published convention, back to FRD.
    pub fn body_vec_in(&self, v: &Vector3) -> V3 {
        if self.enu() {
            V3::new(v.x, -v.y, -v.z)
        } else {
            V3::new(v.x, v.y, v.z)
        }
    }

    /// Linear and angular parts of a body 6-vector (nu, nu_dot, tau), FRD in.
    pub fn body_pair(&self, six: &Vector6) -> (Vector3, Vector3) {
        (
            self.body_vec(&six.fixed_rows::<3>(0).into_owned()),
            self.body_vec(&six.fixed_rows::<3>(3).into_owned()),
        )
    }

    /// A body wrench received as (force, torque) in the published convention, as tau FRD.
    pub fn tau_in(&self, force: &Vector3, torque: &Vector3) -> Vector6 {
        let f = self.body_vec_in(force);
        let m = self.body_vec_in(torque);
        Vector6::new(f[0], f[1], f[2], m[0], m[1], m[2])
    }

    /// An azimuth angle about body z: FLU's z is up, so the angle's sign flips.
    pub fn azimuth_in(&self, angle_rad: f64) -> f64 {
        if self.enu() {
            -angle_rad
        } else {
            angle_rad
        }
    }

    /// Body attitude in the world frame, from q(NED <- FRD) given as [w, x, y, z].
    pub fn attitude(&self, q_ned_frd_wxyz: &[f64; 4]) -> Quaternion {
        let [w, x, y, z] = *q_ned_frd_wxyz;
        let q_nb = UnitQuaternion::from_quaternion(NQuaternion::new(w, x, y, z));
        if self.enu() {
            to_msg_q(&(q_enu_from_ned() * q_nb * q_frd_from_flu()))
        } else {
            to_msg_q(&q_nb)
        }
    }

    /// eta (NED position, zyx Euler angles of FRD in NED) from a pose in the world frame:
    /// the inverse of `world_vec` and `attitude`.
    pub fn eta_in(&self, position: &Vector3, orientation: &Quaternion) -> Vector6 {
        let q = UnitQuaternion::from_quaternion(NQuaternion::new(
            orientation.w,
            orientation.x,
            orientation.y,
            orientation.z,
        ));
        let (ned, q_nb) = if self.enu() {
            (
                V3::new(position.y, position.x, -position.z),
                q_enu_from_ned().inverse() * q * q_frd_from_flu().inverse(),
            )
        } else {
            (V3::new(position.x, position.y, position.z), q)
        };
        let (phi, theta, psi) = q_nb.euler_angles();
        Vector6::new(ned[0], ned[1], ned[2], phi, theta, psi)
    }

    /// Thruster pose in the body frame, from its FRD position and its azimuth (rad about
    /// FRD z; 0 for a fixed thruster pointing along its direction).
    pub fn thruster_rotation(&self, direction_frd: &V3) -> Quaternion {
        // Rotation taking body x to the thrust direction, then into the convention.
        let d = NVector3::new(direction_frd[0], direction_frd[1], direction_frd[2]);
        let q_frd = UnitQuaternion::rotation_between(&NVector3::x(), &d).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&NVector3::z_axis(), std::f64::consts::PI)
        });
        if self.enu() {
            // q(FLU <- thruster) = q(FLU <- FRD) q(FRD <- thruster) q(FRD <- FLU)^-1... the
            // thruster frame keeps the body's handedness: conjugate by the flip.
            to_msg_q(&(q_frd_from_flu().inverse() * q_frd * q_frd_from_flu()))
        } else {
            to_msg_q(&q_frd)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rot(q: &Quaternion, v: [f64; 3]) -> [f64; 3] {
        let u = UnitQuaternion::from_quaternion(NQuaternion::new(q.w, q.x, q.y, q.z));
        let r = u * NVector3::new(v[0], v[1], v[2]);
        [r.x, r.y, r.z]
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn heading_east_in_ned_points_along_enu_x() {
        // psi = 90 deg in NED: the bow points East. In ENU the body x axis maps to +x (East),
        // body y (FLU left) to +y (North), body z (up) to +z.
        let f = Frames::new(FrameConvention::EnuFlu);
        let h = std::f64::consts::FRAC_PI_4;
        let q = f.attitude(&[h.cos(), 0.0, 0.0, h.sin()]);
        assert!(close(rot(&q, [1.0, 0.0, 0.0]), [1.0, 0.0, 0.0]));
        assert!(close(rot(&q, [0.0, 1.0, 0.0]), [0.0, 1.0, 0.0]));
        assert!(close(rot(&q, [0.0, 0.0, 1.0]), [0.0, 0.0, 1.0]));
        // Heading North (psi = 0): bow along ENU +y, FLU left along -x (West).
        let q = f.attitude(&[1.0, 0.0, 0.0, 0.0]);
        assert!(close(rot(&q, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]));
        assert!(close(rot(&q, [0.0, 1.0, 0.0]), [-1.0, 0.0, 0.0]));
    }

    #[test]
    fn a_published_pose_reads_back_as_its_eta() {
        // eta -> (position, attitude) as published -> eta_in: the same eta, both conventions.
        let eta = crate::model::Vector6::new(12.0, -7.0, 0.4, 0.05, -0.1, 2.2);
        let q = crate::model::kinematics::quaternion_from_euler(eta[3], eta[4], eta[5]);
        for convention in [FrameConvention::EnuFlu, FrameConvention::NedFrd] {
            let f = Frames::new(convention);
            let pos = f.world_vec(&V3::new(eta[0], eta[1], eta[2]));
            let back = f.eta_in(&pos, &f.attitude(&q));
            assert!((back - eta).abs().max() < 1e-12, "{convention:?}: {back:?}");
        }
    }

    #[test]
    fn vectors_flip_as_rep103_says() {
        let f = Frames::new(FrameConvention::EnuFlu);
        let w = f.world_vec(&V3::new(1.0, 2.0, 3.0));
        assert_eq!((w.x, w.y, w.z), (2.0, 1.0, -3.0));
        let b = f.body_vec(&V3::new(1.0, 2.0, 3.0));
        assert_eq!((b.x, b.y, b.z), (1.0, -2.0, -3.0));
        let back = f.body_vec_in(&b);
        assert_eq!(back, V3::new(1.0, 2.0, 3.0));
        let n = Frames::new(FrameConvention::NedFrd);
        let w = n.world_vec(&V3::new(1.0, 2.0, 3.0));
        assert_eq!((w.x, w.y, w.z), (1.0, 2.0, 3.0));
    }
}
