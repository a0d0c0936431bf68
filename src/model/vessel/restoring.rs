//! Restoring forces g(eta), eqs. (9) and (10), and weights outside the hydrostatic balance.

use crate::model::kinematics::h_matrix;
use crate::model::{Matrix3, Matrix6, Vector3, Vector6};

/// Hydrostatics of one craft (the g(eta) on the left-hand side of eq. (2)).
/// One value per vessel, read every stage: kept inline rather than boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Restoring {
    /// No restoring forces.
    None,
    /// Surface vessel, eq. (9): g = G eta, G symmetric, about CO.
    Surface { g: Matrix6 },
    /// Underwater vehicle, eq. (10): weight W at r_g, buoyancy B at r_b (BODY, m).
    Underwater {
        weight_n: f64,
        buoyancy_n: f64,
        r_g_m: Vector3,
        r_b_m: Vector3,
    },
}

impl Restoring {
    /// G from the waterplane area, metacentric heights and displacement, about the
    /// centre of flotation at x = `lcf_m`, moved to CO by H(r_f)^T G_CF H(r_f):
    /// G33 = rho g A_wp, G44 = rho g V GM_T, G55 = rho g V GM_L + rho g A_wp LCF^2,
    /// G35 = G53 = -rho g A_wp LCF.
    pub fn surface_from_hydrostatics(
        water_density_kg_m3: f64,
        gravity_mps2: f64,
        waterplane_area_m2: f64,
        displacement_m3: f64,
        gm_t_m: f64,
        gm_l_m: f64,
        lcf_m: f64,
    ) -> Self {
        let rg = water_density_kg_m3 * gravity_mps2;
        let g_cf = Matrix6::from_diagonal(&Vector6::new(
            0.0,
            0.0,
            rg * waterplane_area_m2,
            rg * displacement_m3 * gm_t_m,
            rg * displacement_m3 * gm_l_m,
            0.0,
        ));
        let h = h_matrix(&Vector3::new(lcf_m, 0.0, 0.0));
        Restoring::Surface {
            g: h.transpose() * g_cf * h,
        }
    }

    /// g(eta) at `eta` with body->NED rotation `rot` (the same attitude as eta's angles).
    #[inline]
    pub fn load_lhs(&self, eta: &Vector6, rot: &Matrix3) -> Vector6 {
        match self {
            Restoring::None => Vector6::zeros(),
            Restoring::Surface { g } => g * eta,
            Restoring::Underwater {
                weight_n,
                buoyancy_n,
                r_g_m,
                r_b_m,
            } => {
                // k = R^T e3: the down direction in BODY, [-s(theta), c(theta)s(phi), c(theta)c(phi)].
                let k = rot.row(2).transpose();
                let f = (weight_n - buoyancy_n) * k;
                let a = *weight_n * r_g_m - *buoyancy_n * r_b_m;
                let t = a.cross(&k);
                -Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
            }
        }
    }
}

/// Weights carried in BODY that the hydrostatic model does not balance, e.g. a payload
/// added on top of G eta as Fossen's PVS Otter does. Their weights sum into one force
/// W_p (R^T e3) and one moment (sum W_i r_i) x (R^T e3), both on the craft.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExtraWeights {
    pub weight_n: f64,
    /// sum_i W_i r_i, N m (BODY).
    pub first_moment_nm: Vector3,
}

impl ExtraWeights {
    #[inline]
    pub fn load(&self, rot: &Matrix3) -> Vector6 {
        let k = rot.row(2).transpose();
        let f = self.weight_n * k;
        let t = self.first_moment_nm.cross(&k);
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
}
