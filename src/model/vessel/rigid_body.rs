//! Rigid-body mass and Coriolis-centripetal matrices, eqs. (3), (5), (7), (8).

use crate::model::kinematics::{h_matrix, skew};
use crate::model::{Matrix3, Matrix6, Vector3, Vector6};

/// Which rigid-body Coriolis matrix to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CoriolisForm {
    /// Eq. (8), independent of the linear velocity: needed for the relative-velocity
    /// form of Theorem 2 (an irrotational current then leaves the rigid body alone).
    #[default]
    LinearVelocityIndependent,
    /// Eq. (7): Theorem 1 applied to M_RB.
    Lagrangian,
    /// C_RB = 0: a linear model for low speed (station keeping), where the Coriolis and
    /// centripetal forces, products of velocities, are second order (Fossen 2021, Section 7.3).
    Neglected,
}

/// Where the inertia dyadic of a vessel file is taken about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InertiaAbout {
    /// About the centre of gravity.
    Cg,
    /// About the body origin CO.
    Co,
}

/// Mass, CG and inertia of the whole craft, with M_RB precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    pub mass_kg: f64,
    /// CG in BODY relative to CO, m.
    pub r_g_m: Vector3,
    /// Inertia about CG, kg m^2.
    pub inertia_cg: Matrix3,
    /// Inertia about CO, I_b = I_g - m S(r_g)^2, kg m^2.
    pub inertia_co: Matrix3,
    pub m_rb: Matrix6,
    pub coriolis_form: CoriolisForm,
}

impl RigidBody {
    pub fn new(
        mass_kg: f64,
        r_g_m: Vector3,
        inertia: Matrix3,
        about: InertiaAbout,
        coriolis_form: CoriolisForm,
    ) -> Self {
        let s = skew(&r_g_m);
        let (inertia_cg, inertia_co) = match about {
            InertiaAbout::Cg => (inertia, inertia - mass_kg * s * s),
            InertiaAbout::Co => (inertia + mass_kg * s * s, inertia),
        };
        // (3): M_RB = [[m I, -m S(r_g)], [m S(r_g), I_b]].
        let mut m_rb = Matrix6::zeros();
        m_rb.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * mass_kg));
        m_rb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mass_kg * s));
        m_rb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(mass_kg * s));
        m_rb.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia_co);
        Self {
            mass_kg,
            r_g_m,
            inertia_cg,
            inertia_co,
            m_rb,
            coriolis_form,
        }
    }

    /// C_RB(nu) in the configured form, as a matrix (for inspection and tests).
    ///
    /// The linear-velocity-independent form is built as H(r_g)^T C_RB^CG H(r_g) with
    /// C_RB^CG = blockdiag(m S(nu2), -S(I_g nu2)) (Fossen 2021, eq. 3.63). Its lower-right
    /// block differs from (8)'s -S(I_b nu2) but C_RB(nu) x is the same for any x whose
    /// angular part is nu2, which is all the dynamics ever uses.
    pub fn c_rb(&self, nu: &Vector6) -> Matrix6 {
        match self.coriolis_form {
            CoriolisForm::Neglected => Matrix6::zeros(),
            CoriolisForm::Lagrangian => m2c(&self.m_rb, nu),
            CoriolisForm::LinearVelocityIndependent => {
                let w = nu.fixed_rows::<3>(3).into_owned();
                let mut c_cg = Matrix6::zeros();
                c_cg.fixed_view_mut::<3, 3>(0, 0)
                    .copy_from(&(self.mass_kg * skew(&w)));
                c_cg.fixed_view_mut::<3, 3>(3, 3)
                    .copy_from(&(-skew(&(self.inertia_cg * w))));
                let h = h_matrix(&self.r_g_m);
                h.transpose() * c_cg * h
            }
        }
    }

    /// C_RB(nu) nu without forming the matrix.
    #[inline]
    pub fn coriolis_force(&self, nu: &Vector6) -> Vector6 {
        match self.coriolis_form {
            CoriolisForm::Neglected => Vector6::zeros(),
            CoriolisForm::Lagrangian => m2c_times(&self.m_rb, nu),
            CoriolisForm::LinearVelocityIndependent => {
                let v = nu.fixed_rows::<3>(0).into_owned();
                let w = nu.fixed_rows::<3>(3).into_owned();
                let m = self.mass_kg;
                // (8) times nu: [m w x v - m w x (r_g x w); m r_g x (w x v) + w x (I_b w)].
                let f = m * (w.cross(&v) - w.cross(&self.r_g_m.cross(&w)));
                let t = m * self.r_g_m.cross(&w.cross(&v)) + w.cross(&(self.inertia_co * w));
                Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
            }
        }
    }
}

/// Theorem 1 (5): the skew-symmetric C(nu) of a mass matrix M (symmetrised first).
pub fn m2c(m: &Matrix6, nu: &Vector6) -> Matrix6 {
    let ms = 0.5 * (m + m.transpose());
    let (p1, p2) = momenta(&ms, nu);
    let s1 = skew(&p1);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s1));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-s1));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&p2)));
    c
}

/// C(nu) nu of Theorem 1 for a symmetric M: [nu2 x p1; nu1 x p1 + nu2 x p2].
#[inline]
pub fn m2c_times(m_sym: &Matrix6, nu: &Vector6) -> Vector6 {
    let (p1, p2) = momenta(m_sym, nu);
    let v = nu.fixed_rows::<3>(0).into_owned();
    let w = nu.fixed_rows::<3>(3).into_owned();
    let f = w.cross(&p1);
    let t = v.cross(&p1) + w.cross(&p2);
    Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
}

/// p1 = M11 nu1 + M12 nu2, p2 = M21 nu1 + M22 nu2 (the momenta dT/dnu).
#[inline]
fn momenta(m: &Matrix6, nu: &Vector6) -> (Vector3, Vector3) {
    let p = m * nu;
    (
        p.fixed_rows::<3>(0).into_owned(),
        p.fixed_rows::<3>(3).into_owned(),
    )
}
