//! Control surfaces (fins: rudders, stern planes, hydroplanes), as Fossen's REMUS 100 model
//! (Handbook 2021 Section 8.4.2; PVS `remus100.py`) writes them:
//! lift L = 1/2 rho U^2 A C_L_delta delta along the fin's lift direction, and the induced
//! drag 1/2 rho U^2 A C_L_delta delta^2 against BODY x, with U the relative flow speed in
//! the plane the fin turns in (u_r, v_r for a rudder whose span is vertical; u_r, w_r for
//! a horizontal plane). The moment about CO is r x F. Deflections follow their command by a
//! first-order lag (time constant T) and are held within +-max.
//!
//! Not modelled (nor in PVS): stall, the flow the body's rotation adds at the fin
//! (omega x r), the hull's wake and the propeller's slipstream over the fin.

use super::{Vector3, Vector6};

/// One fin, as its vessel file describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Fin {
    pub name: String,
    /// Centre of pressure in BODY relative to CO, m.
    pub position_m: Vector3,
    /// Unit vector along the fin's span (the axis it turns about): [0, 0, 1] for a rudder.
    pub span_axis: Vector3,
    /// Unit direction of the lift for a positive deflection, normal to the span axis.
    pub lift_direction: Vector3,
    /// 1/2 rho A C_L_delta: N per (m/s)^2 per rad.
    pub lift_coefficient: f64,
    /// Deflection limit, rad (|delta| <= max, command and state).
    pub max_angle_rad: f64,
    /// First-order time constant of the deflection, s (0: it follows its command at once).
    pub time_constant_s: f64,
    /// With the induced drag 1/2 rho U^2 A C_L_delta delta^2 (PVS's remus100 has it, its
    /// torpedo's fins do not).
    pub induced_drag: bool,
}

impl Fin {
    /// The deflection command after saturation; a non-finite command holds `angle_rad`.
    #[inline]
    pub fn angle_command(&self, command_rad: f64, angle_rad: f64) -> f64 {
        if command_rad.is_finite() {
            command_rad.clamp(-self.max_angle_rad, self.max_angle_rad)
        } else {
            angle_rad
        }
    }

    /// The generalized force [F; r x F] at CO of a deflection `angle_rad` in the relative
    /// flow `nu_r` (BODY; only its linear part is used).
    #[inline]
    pub fn generalized_force(&self, angle_rad: f64, nu_r: &Vector6) -> Vector6 {
        let v = Vector3::new(nu_r[0], nu_r[1], nu_r[2]);
        let along_span = v.dot(&self.span_axis);
        let u2 = (v.norm_squared() - along_span * along_span).max(0.0);
        let q = self.lift_coefficient * u2;
        let drag = if self.induced_drag {
            q * angle_rad * angle_rad
        } else {
            0.0
        };
        let f = self.lift_direction * (q * angle_rad) - Vector3::x() * drag;
        let m = self.position_m.cross(&f);
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }
}
