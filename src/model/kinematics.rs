//! Kinematics, eq. (1) of physics.md: eta_dot = J(eta) nu, rotations, skew matrices,
//! unit quaternions for craft that pitch far, and the NED/FRD <-> ENU/FLU flips.
//!

use super::{Matrix3, Matrix6, Vector3, Vector6};

/// S(a): the skew-symmetric matrix with S(a) b = a x b.
#[inline]
pub fn skew(a: &Vector3) -> Matrix3 {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// H(r): the system transformation matrix [[I, S(r)^T], [0, I]]. For r = r_g,
/// M_CO = H^T M_CG H (Fossen 2021, eq. 3.53).
pub fn h_matrix(r: &Vector3) -> Matrix6 {
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&skew(r).transpose());
    h
}

/// R = Rz(psi) Ry(theta) Rx(phi): BODY -> NED rotation (zyx Euler angles, rad).
#[inline]
pub fn rotation_zyx(phi: f64, theta: f64, psi: f64) -> Matrix3 {
    rotation_from(phi.sin_cos(), theta.sin_cos(), psi.sin_cos())
}

/// T(Theta): Euler-angle rates from BODY angular velocity, singular at theta = +-90 deg.
#[inline]
pub fn t_zyx(phi: f64, theta: f64) -> Matrix3 {
    t_from(phi.sin_cos(), theta.sin_cos())
}

/// R(Theta) and T(Theta) from one evaluation of the sines and cosines.
#[inline]
pub fn rotation_and_t_zyx(phi: f64, theta: f64, psi: f64) -> (Matrix3, Matrix3) {
    let (phi, theta) = (phi.sin_cos(), theta.sin_cos());
    (rotation_from(phi, theta, psi.sin_cos()), t_from(phi, theta))
}

/// (sin, cos) of the three zyx Euler angles, evaluated once and shared by R(Theta),
/// T(Theta) and anything else that reads the same attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerTrig {
    /// The angles [phi, theta, psi] (rad) these values belong to.
    pub angles: [f64; 3],
    pub phi: (f64, f64),
    pub theta: (f64, f64),
    pub psi: (f64, f64),
}

impl EulerTrig {
    #[inline]
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        Self {
            angles: [phi, theta, psi],
            phi: phi.sin_cos(),
            theta: theta.sin_cos(),
            psi: psi.sin_cos(),
        }
    }

    /// True if `phi, theta, psi` are these angles to the bit (so the sines and cosines
    /// can be reused as they are).
    #[inline]
    pub fn is_for(&self, phi: f64, theta: f64, psi: f64) -> bool {
        let [a, b, c] = self.angles;
        a.to_bits() == phi.to_bits()
            && b.to_bits() == theta.to_bits()
            && c.to_bits() == psi.to_bits()
    }

    /// R(Theta), the same values as `rotation_zyx`.
    #[inline]
    pub fn rotation(&self) -> Matrix3 {
        rotation_from(self.phi, self.theta, self.psi)
    }

    /// T(Theta), the same values as `t_zyx`.
    #[inline]
    pub fn t(&self) -> Matrix3 {
        t_from(self.phi, self.theta)
    }
}

/// R from (sin, cos) of phi, theta, psi.
#[inline]
fn rotation_from(
    (sphi, cphi): (f64, f64),
    (sth, cth): (f64, f64),
    (spsi, cpsi): (f64, f64),
) -> Matrix3 {
    Matrix3::new(
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    )
}

/// T from (sin, cos) of phi and theta.
#[inline]
fn t_from((sphi, cphi): (f64, f64), (sth, cth): (f64, f64)) -> Matrix3 {
    let tth = sth / cth;
    Matrix3::new(
        1.0,
        sphi * tth,
        cphi * tth,
        0.0,
        cphi,
        -sphi,
        0.0,
        sphi / cth,
        cphi / cth,
    )
}

/// J(eta) = blockdiag(R, T), eq. (1).
pub fn j_matrix(eta: &Vector6) -> Matrix6 {
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&rotation_zyx(eta[3], eta[4], eta[5]));
    j.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&t_zyx(eta[3], eta[4]));
    j
}

/// eta_dot = J(eta) nu without forming J.
#[inline]
pub fn eta_dot(eta: &Vector6, nu: &Vector6) -> Vector6 {
    let r = rotation_zyx(eta[3], eta[4], eta[5]);
    let t = t_zyx(eta[3], eta[4]);
    let p = r * nu.fixed_rows::<3>(0);
    let a = t * nu.fixed_rows::<3>(3);
    Vector6::new(p.x, p.y, p.z, a.x, a.y, a.z)
}

/// Unit quaternion [w, x, y, z] (BODY -> NED) of zyx Euler angles.
pub fn quaternion_from_euler(phi: f64, theta: f64, psi: f64) -> [f64; 4] {
    let (s1, c1) = (0.5 * phi).sin_cos();
    let (s2, c2) = (0.5 * theta).sin_cos();
    let (s3, c3) = (0.5 * psi).sin_cos();
    [
        c1 * c2 * c3 + s1 * s2 * s3,
        s1 * c2 * c3 - c1 * s2 * s3,
        c1 * s2 * c3 + s1 * c2 * s3,
        c1 * c2 * s3 - s1 * s2 * c3,
    ]
}

/// The rotation matrix (BODY -> NED) of a unit quaternion [w, x, y, z].
#[inline]
pub fn rotation_from_quaternion(q: &[f64; 4]) -> Matrix3 {
    let [w, x, y, z] = *q;
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// zyx Euler angles [phi, theta, psi] of a unit quaternion; theta is clamped to +-90 deg.
pub fn euler_from_quaternion(q: &[f64; 4]) -> [f64; 3] {
    let [w, x, y, z] = *q;
    let phi = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let theta = (2.0 * (w * y - x * z)).clamp(-1.0, 1.0).asin();
    let psi = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    [phi, theta, psi]
}

/// q_dot = 1/2 q (x) [0, omega], omega the BODY angular velocity (Fossen 2021, eq. 2.85).
#[inline]
pub fn quaternion_dot(q: &[f64; 4], omega: &Vector3) -> [f64; 4] {
    let [w, x, y, z] = *q;
    let (p, qq, r) = (omega.x, omega.y, omega.z);
    [
        0.5 * (-x * p - y * qq - z * r),
        0.5 * (w * p - z * qq + y * r),
        0.5 * (z * p + w * qq - x * r),
        0.5 * (-y * p + x * qq + w * r),
    ]
}

/// NED (N, E, D) -> ENU (x, y, z) = (E, N, -D), REP 103.
#[inline]
pub fn ned_to_enu(v: &Vector3) -> Vector3 {
    Vector3::new(v.y, v.x, -v.z)
}

/// ENU -> NED, the inverse of `ned_to_enu` (the same swap).
#[inline]
pub fn enu_to_ned(v: &Vector3) -> Vector3 {
    Vector3::new(v.y, v.x, -v.z)
}

/// BODY FRD -> FLU: (x, -y, -z). Its own inverse; applies to velocities, forces, moments.
#[inline]
pub fn frd_to_flu(v: &Vector3) -> Vector3 {
    Vector3::new(v.x, -v.y, -v.z)
}

/// Wrap an angle to (-pi, pi].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut x = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if x <= -std::f64::consts::PI {
        x += two_pi;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_and_euler_agree() {
        let (phi, theta, psi) = (0.3, -0.7, 2.5);
        let q = quaternion_from_euler(phi, theta, psi);
        let r1 = rotation_zyx(phi, theta, psi);
        let (r3, t3) = rotation_and_t_zyx(phi, theta, psi);
        assert_eq!(r1, r3);
        assert_eq!(t_zyx(phi, theta), t3);
        let trig = EulerTrig::new(phi, theta, psi);
        assert_eq!(trig.rotation(), r1);
        assert_eq!(trig.t(), t3);
        assert!(trig.is_for(phi, theta, psi) && !trig.is_for(phi, theta, -psi));
        assert!(!EulerTrig::new(0.0, 0.0, 0.0).is_for(-0.0, 0.0, 0.0));
        let r2 = rotation_from_quaternion(&q);
        assert!((r1 - r2).abs().max() < 1e-14);
        let e = euler_from_quaternion(&q);
        assert!((e[0] - phi).abs() < 1e-12 && (e[1] - theta).abs() < 1e-12);
        assert!((e[2] - psi).abs() < 1e-12);
        // R is orthonormal with det +1.
        assert!((r1 * r1.transpose() - Matrix3::identity()).abs().max() < 1e-14);
        assert!((r1.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn skew_is_cross_product_and_frames_flip() {
        let a = Vector3::new(1.0, -2.0, 0.5);
        let b = Vector3::new(0.3, 0.7, -1.1);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
        let v = Vector3::new(1.0, 2.0, 3.0);
        assert_eq!(ned_to_enu(&v), Vector3::new(2.0, 1.0, -3.0));
        assert_eq!(enu_to_ned(&ned_to_enu(&v)), v);
        assert_eq!(frd_to_flu(&frd_to_flu(&v)), v);
        assert!((wrap_pi(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }
}
