//! One vessel's kinetics, eq. (32) of physics.md:
//! M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau.
//! Only the hydrodynamic terms see the current; the rigid body does not.
//!

pub mod clarke83;
pub mod damping;
pub mod restoring;
pub mod rigid_body;

pub use damping::{
    hoerner_cd_2d, CrossFlowDrag, Damping, HullLiftDrag, LinearSpeedFade, StripRule,
};
pub use restoring::{ExtraWeights, Restoring};
pub use rigid_body::{m2c, m2c_times, CoriolisForm, InertiaAbout, RigidBody};

use super::{Matrix3, Matrix6, Vector3, Vector6};

/// How attitude is integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AttitudeRepresentation {
    /// zyx Euler angles (surface craft; singular at pitch +-90 deg).
    #[default]
    Euler,
    /// A unit quaternion, renormalised after each step (vehicles that pitch far).
    Quaternion,
}

/// Why a set of vessel parameters is not a vessel.
#[derive(Clone, Debug, PartialEq)]
pub enum VesselError {
    /// M = M_RB + M_A is not symmetric positive definite.
    MassNotPositiveDefinite,
}

impl std::fmt::Display for VesselError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VesselError::MassNotPositiveDefinite => {
                write!(f, "M = M_RB + M_A is not positive definite")
            }
        }
    }
}

/// A vessel's constant model, with M and M^-1 precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct Vessel {
    pub name: String,
    pub rigid_body: RigidBody,
    /// Added mass M_A (symmetrised), about CO.
    pub m_a: Matrix6,
    /// M = M_RB + M_A.
    pub m: Matrix6,
    pub m_inv: Matrix6,
    pub damping: Damping,
    pub restoring: Restoring,
    pub extra_weights: ExtraWeights,
    pub attitude: AttitudeRepresentation,
    /// Entries of C_A(nu_r) kept (1) or neglected (0), symmetric so that C_A stays
    /// skew-symmetric; None keeps all. Fossen's PVS REMUS neglects the Munk moments
    /// (C_A rows 5-6 against u, v, w) that its fins would otherwise have to balance.
    pub c_a_keep: Option<Matrix6>,
    /// The neglected entries as a list (both (i, j) and (j, i)), for the fast product.
    c_a_neglected: Vec<(usize, usize)>,
    /// A linear model: C_A = 0, and the current's M_A nu_c_dot (-S(nu2) v_c, a product of
    /// velocities like C_A's) left out with it.
    pub c_a_none: bool,
}

impl Vessel {
    pub fn new(
        name: &str,
        rigid_body: RigidBody,
        m_a: Matrix6,
        damping: Damping,
        restoring: Restoring,
        extra_weights: ExtraWeights,
        attitude: AttitudeRepresentation,
    ) -> Result<Self, VesselError> {
        let m_a = 0.5 * (m_a + m_a.transpose());
        let m = rigid_body.m_rb + m_a;
        let chol = nalgebra::Cholesky::new(m).ok_or(VesselError::MassNotPositiveDefinite)?;
        let m_inv = chol.inverse();
        Ok(Self {
            name: name.to_string(),
            rigid_body,
            m_a,
            m,
            m_inv,
            damping,
            restoring,
            extra_weights,
            attitude,
            c_a_keep: None,
            c_a_neglected: Vec::new(),
            c_a_none: false,
        })
    }

    /// Neglect the C_A entries (row, col) listed, and their transposes (0-based).
    pub fn neglect_c_a_terms(&mut self, entries: &[(usize, usize)]) {
        self.c_a_neglected.clear();
        if entries.is_empty() {
            self.c_a_keep = None;
            return;
        }
        let mut keep = Matrix6::repeat(1.0);
        for &(i, j) in entries {
            keep[(i, j)] = 0.0;
            keep[(j, i)] = 0.0;
        }
        for i in 0..6 {
            for j in 0..6 {
                if keep[(i, j)] == 0.0 {
                    self.c_a_neglected.push((i, j));
                }
            }
        }
        self.c_a_keep = Some(keep);
    }

    /// C_A(nu_r) by Theorem 1.
    pub fn c_a(&self, nu_r: &Vector6) -> Matrix6 {
        if self.c_a_none {
            return Matrix6::zeros();
        }
        match &self.c_a_keep {
            None => m2c(&self.m_a, nu_r),
            Some(keep) => m2c(&self.m_a, nu_r).component_mul(keep),
        }
    }

    /// C_A(nu_r) nu_r.
    #[inline]
    pub fn c_a_force(&self, nu_r: &Vector6) -> Vector6 {
        if self.c_a_none {
            return Vector6::zeros();
        }
        if self.c_a_keep.is_none() {
            return m2c_times(&self.m_a, nu_r);
        }
        // The full product minus the neglected entries' share.
        let p = self.m_a * nu_r;
        let p1 = p.fixed_rows::<3>(0).into_owned();
        let p2 = p.fixed_rows::<3>(3).into_owned();
        let mut f = m2c_times(&self.m_a, nu_r);
        for &(i, j) in &self.c_a_neglected {
            f[i] -= m2c_entry(&p1, &p2, i, j) * nu_r[j];
        }
        f
    }

    /// The hydrodynamic load at relative velocity nu_r: -C_A(nu_r) nu_r - D(nu_r) nu_r.
    #[inline]
    pub fn hydrodynamic_load(&self, nu_r: &Vector6) -> Vector6 {
        self.damping.load(nu_r) - self.c_a_force(nu_r)
    }

    /// g(eta) including the extra weights (left-hand side sign).
    #[inline]
    pub fn restoring_lhs(&self, eta: &Vector6, rot: &Matrix3) -> Vector6 {
        self.restoring.load_lhs(eta, rot) - self.extra_weights.load(rot)
    }

    /// The attitude and draft at which the restoring model balances, from `eta`: heave,
    /// roll and pitch of a surface vessel (g(eta) of G eta and the extra weights = 0 in Z, K
    /// and M), roll and pitch of an underwater vehicle (weight and buoyancy do not depend on
    /// depth: its depth stays as given), nothing without restoring. North, east and yaw stay
    /// as given. Newton's method on a central-difference Jacobian; `eta` itself when it
    /// already balances (to 1e-12 of the restoring stiffness).
    pub fn equilibrium(&self, eta: &Vector6) -> Result<Vector6, String> {
        let free: &[usize] = match self.restoring {
            Restoring::None => return Ok(*eta),
            Restoring::Surface { .. } => &[2, 3, 4],
            Restoring::Underwater { .. } => &[3, 4],
        };
        let residual = |x: &Vector6| -> Vec<f64> {
            let rot = super::kinematics::rotation_zyx(x[3], x[4], x[5]);
            let g = self.restoring_lhs(x, &rot);
            free.iter().map(|&i| g[i]).collect()
        };
        let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
        let n = free.len();
        let jacobian = |x: &Vector6| {
            let mut j = nalgebra::DMatrix::<f64>::zeros(n, n);
            for (c, &k) in free.iter().enumerate() {
                // 1 mm / 1 mrad: g is linear in heave and smooth (sines, cosines) in angle.
                let d = 1e-3;
                let (mut a, mut b) = (*x, *x);
                a[k] += d;
                b[k] -= d;
                let (ra, rb) = (residual(&a), residual(&b));
                for r in 0..n {
                    j[(r, c)] = (ra[r] - rb[r]) / (2.0 * d);
                }
            }
            j
        };
        // The stiffness scale: the largest diagonal term (N/m or N m/rad) at eta.
        let j0 = jacobian(eta);
        let stiffness = (0..n).map(|i| j0[(i, i)].abs()).fold(0.0, f64::max);
        let tol = 1e-12 * stiffness.max(1.0);
        let mut x = *eta;
        let mut r = residual(&x);
        for _ in 0..50 {
            if norm(&r) <= tol {
                return Ok(x);
            }
            let step = jacobian(&x)
                .lu()
                .solve(&nalgebra::DVector::from_column_slice(&r))
                .ok_or_else(|| {
                    "the restoring model has no single equilibrium here (its Jacobian in heave, roll and pitch is singular)".to_string()
                })?;
            // Damped: halve the step until the imbalance shrinks.
            let mut scale = 1.0;
            loop {
                let mut y = x;
                for (c, &k) in free.iter().enumerate() {
                    y[k] -= scale * step[c];
                }
                let ry = residual(&y);
                if norm(&ry) < norm(&r) || scale < 1e-6 {
                    x = y;
                    r = ry;
                    break;
                }
                scale *= 0.5;
            }
        }
        if norm(&r) <= 1e-9 * stiffness.max(1.0) {
            return Ok(x);
        }
        Err(format!(
            "no equilibrium found: the restoring load is still {:.3e} after 50 Newton steps",
            norm(&r)
        ))
    }

    /// nu_dot from eq. (32). `nu_c` is the current in BODY [u_c, v_c, w_c, 0, 0, 0] and
    /// `nu_c_dot` its BODY time derivative (-S(nu2) v_c^b for a current constant in NED);
    /// `rot` is R(Theta) of eta's attitude; `tau` all other loads (thrust, wind, waves).
    /// M nu_dot = tau - C_RB(nu) nu - C_A(nu_r) nu_r - D(nu_r) nu_r - g(eta) + M_A nu_c_dot.
    #[inline]
    pub fn acceleration(
        &self,
        eta: &Vector6,
        rot: &Matrix3,
        nu: &Vector6,
        nu_c: &Vector6,
        nu_c_dot: &Vector6,
        tau: &Vector6,
    ) -> Vector6 {
        let nu_r = nu - nu_c;
        let mut rhs = tau - self.rigid_body.coriolis_force(nu) + self.hydrodynamic_load(&nu_r)
            - self.restoring_lhs(eta, rot);
        if !self.c_a_none {
            rhs += self.m_a * nu_c_dot;
        }
        self.m_inv * rhs
    }

    /// nu_r_dot from eq. (38), the relative-velocity form of Theorem 2:
    /// M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau.
    #[inline]
    pub fn relative_acceleration(
        &self,
        eta: &Vector6,
        rot: &Matrix3,
        nu_r: &Vector6,
        tau: &Vector6,
    ) -> Vector6 {
        let rhs = tau - self.rigid_body.coriolis_force(nu_r) + self.hydrodynamic_load(nu_r)
            - self.restoring_lhs(eta, rot);
        self.m_inv * rhs
    }

    /// Kinetic energy 1/2 nu^T M nu, J (with nu the velocity the mass matrix sees).
    pub fn kinetic_energy_j(&self, nu: &Vector6) -> f64 {
        0.5 * nu.dot(&(self.m * nu))
    }
}

/// Entry (i, j) of Theorem 1's C = [[0, -S(p1)], [-S(p1), -S(p2)]].
#[inline]
fn m2c_entry(p1: &Vector3, p2: &Vector3, i: usize, j: usize) -> f64 {
    // -S(a)[r][c]: [[0, a3, -a2], [-a3, 0, a1], [a2, -a1, 0]].
    let neg_skew = |a: &Vector3, r: usize, c: usize| match (r, c) {
        (0, 1) => a.z,
        (0, 2) => -a.y,
        (1, 0) => -a.z,
        (1, 2) => a.x,
        (2, 0) => a.y,
        (2, 1) => -a.x,
        _ => 0.0,
    };
    match (i < 3, j < 3) {
        (true, true) => 0.0,
        (false, false) => neg_skew(p2, i - 3, j - 3),
        _ => neg_skew(p1, i % 3, j % 3),
    }
}

/// The BODY current [v_c^b; 0] and its derivative -S(nu2) v_c^b for a current constant in NED.
#[inline]
pub fn current_in_body(
    rot: &Matrix3,
    current_ned_mps: &Vector3,
    omega: &Vector3,
) -> (Vector6, Vector6) {
    let vc = rot.transpose() * current_ned_mps;
    let vc_dot = -omega.cross(&vc);
    (
        Vector6::new(vc.x, vc.y, vc.z, 0.0, 0.0, 0.0),
        Vector6::new(vc_dot.x, vc_dot.y, vc_dot.z, 0.0, 0.0, 0.0),
    )
}
