//! Vessel files.
//!
//! A vessel file (YAML) describes one craft: rigid body, added mass, damping, restoring,
//! thrusters, and optionally its wind and wave data (the environment's sections). SI units,
//! degrees only in `*_deg` keys. Example: config/vessels/otter.yaml.
//!
//! ```yaml
//! name: otter
//! attitude: euler                  # euler (surface craft) | quaternion (AUVs)
//! water_density_kg_m3: 1025        # default 1025
//! gravity_mps2: 9.81               # default 9.81
//! rigid_body:
//!   mass_kg: 80.0
//!   cg_m: [0.153125, 0.0, -0.246875]   # CG in BODY from CO
//!   inertia_about: cg              # cg | co
//!   inertia_kg_m2: [[..], [..], [..]]
//!   coriolis: linear_velocity_independent   # (8), default | lagrangian (7) | neglected (C_RB = 0)
//! added_mass:                      # M_A, positive (= -X_udot, ...), about CO
//!   matrix: [[6 x 6]]              # or  diagonal: [6]
//!   neglect_coriolis: [[5, 1]]     # C_A entries [row, col] (1-based) set to 0, with transposes
//!   coriolis: theorem1             # default | neglected: C_A = 0 and no M_A nu_c_dot (linear model)
//! damping:
//!   linear: [[6 x 6]]              # or  linear_diagonal: [6]
//!   quadratic_diagonal: [6]        # load -d_i |nu_r,i| nu_r,i
//!   cross_flow: {length_m, draft_m, beam_m | cd_2d, strips: 20, rule: midpoint | pvs_stations}
//!   linear_speed_fade: {rate_s_per_m: 3.0, dofs: [1, 2]}   # D_ii exp(-k U_r) for these DOFs
//!   hull_lift_drag: {span_m, area_m2, cd_0, oswald_efficiency: 0.7, lift_slope_per_rad}   # wing form
//! restoring:
//!   surface: {matrix: [[6 x 6]]}   # or {waterplane_area_m2, displacement_m3, gm_t_m, gm_l_m, lcf_m}
//!   underwater: {weight_n, buoyancy_n | displaced_volume_m3, cb_m}   # CG from rigid_body
//!   extra_weights: [{mass_kg, position_m}]   # weights outside the hydrostatic balance
//! thrusters:
//!   - name: port
//!     position_m: [-1.0, -0.395, 0.0]
//!     direction: [1, 0, 0]         # or  azimuth: {rate_limit_deg_s, range_deg: [min, max]}
//!     thrust: {k_ahead: 0.01108, k_astern: 0.006445}   # or {speed: [..], thrust_n: [..]}
//!     # or {propeller: {diameter_m, kt_bollard, kt_design, kq_bollard, kq_design, j_design,
//!     #     wake_fraction, thrust_deduction, torque_moment_scale,
//!     #     advance_speed: axial_through_water | speed_over_ground}}
//!     time_constant_s: 0.1
//!     speed_min: -101.7
//!     speed_max: 103.9              # rad/s
//! fins:                            # control surfaces (rudders, stern planes)
//!   - name: rudder
//!     position_m: [-0.8, 0.0, 0.0]   # centre of pressure, BODY
//!     span_axis: [0, 0, 1]           # the axis it turns about, normal to body x
//!     lift_direction: [0, -1, 0]     # lift for a positive deflection, normal to x and the span
//!     area_m2: 0.0133
//!     lift_slope_per_rad: 0.5        # C_L_delta
//!     max_angle_deg: 15
//!     time_constant_s: 0.1
//!     induced_drag: true             # 1/2 rho U^2 A C_L_delta delta^2 against x (default)
//! wind: {...}                      # optional, config::environment::VesselWindConfig
//! waves: {...}                     # optional, config::rao_files::VesselWaveConfig (RAO files)
//! current_load: {...}              # optional, config::environment::VesselCurrentLoadConfig
//! sensors: [...]                   # optional, config::sensors (IMU, GNSS, compass, ...)
//! ```
//! Checked on loading: positive mass, symmetric positive definite inertia, symmetric
//! M_A (to 1e-6 of its largest entry), M = M_RB + M_A positive definite, a dissipative
//! linear damping matrix, non-negative quadratic coefficients, symmetric G, sizes of
//! every matrix, unique thruster names, one direction or azimuth and one thrust curve
//! per thruster, speed_min <= 0 <= speed_max.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::environment::{VesselCurrentLoadConfig, VesselWindConfig};
use super::error::{join_path, parse_value, parse_yaml};
use super::limits::{self as lim, Range};
use super::rao_files::VesselWaveConfig;
use super::text::numbers;
use super::ConfigError;
use crate::model::fins::Fin;
use crate::model::thrusters::{AdvanceSpeed, Orientation, Propeller, ThrustCurve, Thruster};
use crate::model::vessel::{
    hoerner_cd_2d, AttitudeRepresentation, CoriolisForm, CrossFlowDrag, Damping, ExtraWeights,
    HullLiftDrag, InertiaAbout, LinearSpeedFade, Restoring, RigidBody, StripRule, Vessel,
};
use crate::model::{Matrix3, Matrix6, Vector3, Vector6};

/// The vessel catalogue, embedded so the binary runs from anywhere.
pub const CATALOGUE: &[(&str, &str)] = &[
    ("otter", include_str!("../../config/vessels/otter.yaml")),
    (
        "otter_consistent",
        include_str!("../../config/vessels/otter_consistent.yaml"),
    ),
    ("supply", include_str!("../../config/vessels/supply.yaml")),
    (
        "remus100",
        include_str!("../../config/vessels/remus100.yaml"),
    ),
    (
        "remus100_consistent",
        include_str!("../../config/vessels/remus100_consistent.yaml"),
    ),
    ("torpedo", include_str!("../../config/vessels/torpedo.yaml")),
    ("semisub", include_str!("../../config/vessels/semisub.yaml")),
    ("wamv", include_str!("../../config/vessels/wamv.yaml")),
];

/// The folder the catalogue was embedded from (base for relative paths in it).
pub const CATALOGUE_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/config/vessels");

/// The YAML text of a catalogue vessel.
pub fn catalogue(name: &str) -> Option<&'static str> {
    CATALOGUE.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

fn default_rho() -> f64 {
    1025.0
}
fn default_g() -> f64 {
    9.81
}

/// A vessel file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselConfig {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    #[serde(default)]
    pub sources: Vec<String>,
    #[serde(default)]
    pub attitude: AttitudeKind,
    #[serde(default = "default_rho")]
    pub water_density_kg_m3: f64,
    #[serde(default = "default_g")]
    pub gravity_mps2: f64,
    pub rigid_body: RigidBodyConfig,
    pub added_mass: AddedMassConfig,
    #[serde(default)]
    pub damping: DampingConfig,
    pub restoring: RestoringConfig,
    #[serde(default)]
    pub thrusters: Vec<ThrusterConfig>,
    #[serde(default)]
    pub fins: Vec<FinConfig>,
    #[serde(default)]
    pub wind: Option<VesselWindConfig>,
    #[serde(default)]
    pub waves: Option<VesselWaveConfig>,
    /// Zero-speed current coefficients (39)-(41) for DP-type models: the current then acts
    /// as this load instead of through the relative velocity nu_r.
    #[serde(default)]
    pub current_load: Option<VesselCurrentLoadConfig>,
    /// The craft's sensors (config::sensors::SensorConfig items), validated with the
    /// scenario that runs it (rates against its loop rate, its additions and overrides).
    #[serde(default)]
    pub sensors: Vec<serde_yaml::Value>,
    /// The largest direct tau (ROS `cmd_wrench`, the scenario's `tau`) per component, BODY
    /// at CO; a component not given is the vessel's own scale (`default_tau_max`).
    #[serde(default)]
    pub tau_max: Option<TauMaxConfig>,
    /// Radius of a sphere about CO holding the whole hull, m, for the closest point of
    /// approach between craft in a fleet (absent: derived from the main dimensions,
    /// config::fleet::bounding_radius_m).
    #[serde(default)]
    pub bounding_radius_m: Option<f64>,
}

/// `tau_max:` of a vessel file: |tau_i| <= the value, N and N m.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TauMaxConfig {
    pub x_n: Option<f64>,
    pub y_n: Option<f64>,
    pub z_n: Option<f64>,
    pub k_nm: Option<f64>,
    pub m_nm: Option<f64>,
    pub n_nm: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeKind {
    #[default]
    Euler,
    Quaternion,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InertiaAboutKind {
    Cg,
    Co,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CoriolisKind {
    #[default]
    LinearVelocityIndependent,
    Lagrangian,
    /// C_RB = 0 (a linear low-speed model).
    Neglected,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RigidBodyConfig {
    pub mass_kg: f64,
    pub cg_m: [f64; 3],
    pub inertia_about: InertiaAboutKind,
    pub inertia_kg_m2: Vec<Vec<f64>>,
    #[serde(default)]
    pub coriolis: CoriolisKind,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AddedMassConfig {
    #[serde(default)]
    pub matrix: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    pub diagonal: Option<[f64; 6]>,
    /// C_A entries [row, col] (1-based, as in Fossen's books) to neglect, with their
    /// transposes: e.g. the Munk moments [[5, 1], [5, 3], [6, 1], [6, 2]].
    #[serde(default)]
    pub neglect_coriolis: Vec<[usize; 2]>,
    /// `neglected`: C_A = 0 and no M_A nu_c_dot, a linear model (default `theorem1`).
    #[serde(default)]
    pub coriolis: AddedMassCoriolisKind,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AddedMassCoriolisKind {
    #[default]
    Theorem1,
    Neglected,
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingConfig {
    #[serde(default)]
    pub linear: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    pub linear_diagonal: Option<[f64; 6]>,
    #[serde(default)]
    pub quadratic_diagonal: Option<[f64; 6]>,
    #[serde(default)]
    pub cross_flow: Option<CrossFlowConfig>,
    /// The fade of the linear damping with the relative speed U_r.
    #[serde(default)]
    pub linear_speed_fade: Option<LinearSpeedFadeConfig>,
    /// The hull's lift and drag at an angle of attack (a slender body as a wing).
    #[serde(default)]
    pub hull_lift_drag: Option<HullLiftDragConfig>,
}

/// `damping.linear_speed_fade`: D_ii exp(-k U_r) for the DOFs listed (1-based).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinearSpeedFadeConfig {
    pub rate_s_per_m: f64,
    pub dofs: Vec<usize>,
}

/// `damping.hull_lift_drag`: Beard and McLain's wing form for a slender hull.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HullLiftDragConfig {
    /// Span b (for a hull of revolution its diameter), m.
    pub span_m: f64,
    /// Reference (planform) area S, m^2.
    pub area_m2: f64,
    /// Parasitic drag coefficient at zero angle of attack, on S.
    pub cd_0: f64,
    /// Oswald efficiency e of the induced drag; default 0.7.
    #[serde(default = "default_oswald")]
    pub oswald_efficiency: f64,
    /// C_L_alpha, 1/rad; default pi AR / (1 + sqrt(1 + (AR/2)^2)), AR = b^2/S.
    #[serde(default)]
    pub lift_slope_per_rad: Option<f64>,
    /// Overrides the vessel's water density for this term.
    #[serde(default)]
    pub water_density_kg_m3: Option<f64>,
}

fn default_oswald() -> f64 {
    0.7
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum StripRuleKind {
    #[default]
    Midpoint,
    PvsStations,
}

fn default_strips() -> usize {
    20
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CrossFlowConfig {
    pub length_m: f64,
    pub draft_m: f64,
    /// Section beam for Hoerner's coefficient (give this or `cd_2d`).
    #[serde(default)]
    pub beam_m: Option<f64>,
    #[serde(default)]
    pub cd_2d: Option<f64>,
    #[serde(default = "default_strips")]
    pub strips: usize,
    #[serde(default)]
    pub rule: StripRuleKind,
    /// Overrides the vessel's water density for this term.
    #[serde(default)]
    pub water_density_kg_m3: Option<f64>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RestoringConfig {
    #[serde(default)]
    pub surface: Option<SurfaceRestoringConfig>,
    #[serde(default)]
    pub underwater: Option<UnderwaterRestoringConfig>,
    #[serde(default)]
    pub extra_weights: Vec<WeightConfig>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SurfaceRestoringConfig {
    #[serde(default)]
    pub matrix: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    pub waterplane_area_m2: Option<f64>,
    #[serde(default)]
    pub displacement_m3: Option<f64>,
    #[serde(default)]
    pub gm_t_m: Option<f64>,
    #[serde(default)]
    pub gm_l_m: Option<f64>,
    /// x of the centre of flotation from CO, m.
    #[serde(default)]
    pub lcf_m: f64,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UnderwaterRestoringConfig {
    /// Default: mass * g.
    #[serde(default)]
    pub weight_n: Option<f64>,
    #[serde(default)]
    pub buoyancy_n: Option<f64>,
    #[serde(default)]
    pub displaced_volume_m3: Option<f64>,
    pub cb_m: [f64; 3],
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WeightConfig {
    pub mass_kg: f64,
    pub position_m: [f64; 3],
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ThrusterConfig {
    pub name: String,
    pub position_m: [f64; 3],
    #[serde(default)]
    pub direction: Option<[f64; 3]>,
    #[serde(default)]
    pub azimuth: Option<AzimuthConfig>,
    pub thrust: ThrustConfig,
    #[serde(default)]
    pub time_constant_s: f64,
    pub speed_min: f64,
    pub speed_max: f64,
}

/// `fins[i]`: one control surface (model::fins).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FinConfig {
    pub name: String,
    /// Centre of pressure in BODY, m.
    pub position_m: [f64; 3],
    /// The axis the fin turns about (normalised on loading).
    pub span_axis: [f64; 3],
    /// Lift direction for a positive deflection, normal to the span (normalised).
    pub lift_direction: [f64; 3],
    pub area_m2: f64,
    /// C_L_delta, 1/rad.
    pub lift_slope_per_rad: f64,
    pub max_angle_deg: f64,
    #[serde(default)]
    pub time_constant_s: f64,
    /// The induced drag 1/2 rho U^2 A C_L_delta delta^2 along -x; default true.
    #[serde(default = "default_true")]
    pub induced_drag: bool,
}

fn default_true() -> bool {
    true
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AzimuthConfig {
    pub rate_limit_deg_s: f64,
    #[serde(default)]
    pub range_deg: Option<[f64; 2]>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ThrustConfig {
    #[serde(default)]
    pub k_ahead: Option<f64>,
    #[serde(default)]
    pub k_astern: Option<f64>,
    #[serde(default)]
    pub speed: Option<Vec<f64>>,
    #[serde(default)]
    pub thrust_n: Option<Vec<f64>>,
    #[serde(default)]
    pub propeller: Option<PropellerConfig>,
}

/// `thrust.propeller`: K_T(J), K_Q(J) linear between bollard (J = 0) and design points.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PropellerConfig {
    pub diameter_m: f64,
    pub kt_bollard: f64,
    pub kt_design: f64,
    #[serde(default)]
    pub kq_bollard: f64,
    #[serde(default)]
    pub kq_design: f64,
    pub j_design: f64,
    #[serde(default)]
    pub wake_fraction: f64,
    #[serde(default)]
    pub thrust_deduction: f64,
    /// Moment on the hull about the thrust direction per N m of shaft torque (signed: the
    /// propeller's hand); default 0, the torque not modelled.
    #[serde(default)]
    pub torque_moment_scale: f64,
    #[serde(default)]
    pub advance_speed: AdvanceSpeedKind,
    /// Overrides the vessel's water density for this term.
    #[serde(default)]
    pub water_density_kg_m3: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AdvanceSpeedKind {
    #[default]
    AxialThroughWater,
    SpeedOverGround,
}

/// A vessel file read and validated: its config, the model, and where it came from.
#[derive(Clone, Debug)]
pub struct LoadedVessel {
    pub config: VesselConfig,
    pub vessel: Vessel,
    pub thrusters: Vec<Thruster>,
    pub fins: Vec<Fin>,
    /// |tau_i| <= tau_max_i for a direct tau command, BODY at CO, N and N m.
    pub tau_max: Vector6,
    /// The file name (or `<catalogue otter>`) for errors.
    pub origin: String,
    /// Its YAML text, for error lines.
    pub text: String,
    /// Key path prefix of the vessel inside `text` (`vessel` for an inline mapping).
    pub prefix: String,
    /// Directory relative paths in the file are taken from.
    pub base_dir: PathBuf,
}

impl LoadedVessel {
    pub fn thruster_names(&self) -> Vec<String> {
        self.thrusters.iter().map(|t| t.name.clone()).collect()
    }
    pub fn fin_names(&self) -> Vec<String> {
        self.fins.iter().map(|f| f.name.clone()).collect()
    }
}

impl VesselConfig {
    /// Read a vessel file.
    pub fn from_file(path: &Path) -> Result<LoadedVessel, ConfigError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ConfigError::new(&origin, None, "", format!("cannot read: {e}")))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_yaml_str(&text, &origin, &base)
    }

    /// A catalogue vessel by name (`otter`, `otter_consistent`, `supply`, `remus100`).
    /// Relative paths inside it (e.g. RAO files) are taken from the source tree's
    /// config/vessels folder, as built.
    pub fn from_catalogue(name: &str) -> Option<Result<LoadedVessel, ConfigError>> {
        catalogue(name).map(|text| {
            Self::from_yaml_str(
                text,
                &format!("config/vessels/{name}.yaml (catalogue)"),
                Path::new(CATALOGUE_DIR),
            )
        })
    }

    /// Parse and validate a vessel file's text.
    pub fn from_yaml_str(
        text: &str,
        origin: &str,
        base_dir: &Path,
    ) -> Result<LoadedVessel, ConfigError> {
        let config: VesselConfig = parse_yaml(text, origin)?;
        config.build(origin, text, "", base_dir)
    }

    /// Parse and validate a vessel given as a mapping at `prefix` inside `text`.
    pub fn from_value(
        value: serde_yaml::Value,
        origin: &str,
        text: &str,
        prefix: &str,
        base_dir: &Path,
    ) -> Result<LoadedVessel, ConfigError> {
        let config: VesselConfig = parse_value(value, origin, text, prefix)?;
        config.build(origin, text, prefix, base_dir)
    }

    /// Validate and build the model.
    pub fn build(
        self,
        origin: &str,
        text: &str,
        prefix: &str,
        base_dir: &Path,
    ) -> Result<LoadedVessel, ConfigError> {
        let err =
            |path: &str, msg: String| ConfigError::at(origin, text, &join_path(prefix, path), msg);
        let finite3 = |path: &str, v: [f64; 3]| -> Result<Vector3, ConfigError> {
            if v.iter().all(|x| x.is_finite()) {
                Ok(Vector3::new(v[0], v[1], v[2]))
            } else {
                Err(err(
                    path,
                    format!("expected 3 finite numbers, got {}", numbers(&v)),
                ))
            }
        };
        let within = |path: &str, v: f64, range: &Range| -> Result<f64, ConfigError> {
            range.check(v).map_err(|m| err(path, m))
        };
        // A position on the craft, from CO.
        let offset3 = |path: &str, v: [f64; 3]| -> Result<Vector3, ConfigError> {
            let p = finite3(path, v)?;
            if let Some(x) = p.iter().find(|x| lim::OFFSET_M.check(**x).is_err()) {
                return Err(err(path, lim::OFFSET_M.check(*x).unwrap_err()));
            }
            Ok(p)
        };
        let rho = within(
            "water_density_kg_m3",
            self.water_density_kg_m3,
            &lim::WATER_DENSITY_KG_M3,
        )?;
        let g = within("gravity_mps2", self.gravity_mps2, &lim::GRAVITY_MPS2)?;

        // Rigid body.
        let rb = &self.rigid_body;
        let mass = within("rigid_body.mass_kg", rb.mass_kg, &lim::MASS_KG)?;
        let cg = offset3("rigid_body.cg_m", rb.cg_m)?;
        let inertia: Matrix3 =
            matrix_n::<3>(&rb.inertia_kg_m2).map_err(|m| err("rigid_body.inertia_kg_m2", m))?;
        check_symmetric(&inertia).map_err(|m| err("rigid_body.inertia_kg_m2", m))?;
        if nalgebra::Cholesky::new(inertia).is_none() {
            return Err(err(
                "rigid_body.inertia_kg_m2",
                "expected a symmetric positive definite inertia matrix".into(),
            ));
        }
        let about = match rb.inertia_about {
            InertiaAboutKind::Cg => InertiaAbout::Cg,
            InertiaAboutKind::Co => InertiaAbout::Co,
        };
        let form = match rb.coriolis {
            CoriolisKind::LinearVelocityIndependent => CoriolisForm::LinearVelocityIndependent,
            CoriolisKind::Lagrangian => CoriolisForm::Lagrangian,
            CoriolisKind::Neglected => CoriolisForm::Neglected,
        };
        for i in 0..3 {
            // The radius of gyration sqrt(I_ii / m) is a length of the craft.
            within(
                &format!("rigid_body.inertia_kg_m2[{i}][{i}]"),
                (inertia[(i, i)] / mass).sqrt(),
                &lim::RADIUS_OF_GYRATION_M,
            )
            .map_err(|e| ConfigError {
                message: format!("radius of gyration sqrt(I/m): {}", e.message),
                ..e
            })?;
        }
        let rigid_body = RigidBody::new(mass, cg, inertia, about, form);
        if nalgebra::Cholesky::new(rigid_body.m_rb).is_none() {
            return Err(err(
                "rigid_body",
                "M_RB is not positive definite (with inertia about CO, I_b - m S(r_g)^T S(r_g) must be positive definite)".into(),
            ));
        }

        // Added mass.
        let m_a = match (&self.added_mass.matrix, &self.added_mass.diagonal) {
            (Some(m), None) => {
                let m_a = matrix_n::<6>(m).map_err(|e| err("added_mass.matrix", e))?;
                check_symmetric(&m_a).map_err(|e| err("added_mass.matrix", e))?;
                m_a
            }
            (None, Some(d)) => {
                finite_all(d).map_err(|e| err("added_mass.diagonal", e))?;
                Matrix6::from_diagonal(&Vector6::from_column_slice(d))
            }
            _ => {
                return Err(err(
                    "added_mass",
                    "expected exactly one of `matrix` (6x6) or `diagonal` (6 numbers)".into(),
                ))
            }
        };

        for i in 0..6 {
            let scale = rigid_body.m_rb[(i, i)];
            if m_a[(i, i)].abs() > 100.0 * scale {
                return Err(err(
                    "added_mass",
                    format!(
                        "expected |M_A[{i}][{i}]| <= 100 M_RB[{i}][{i}] = {} (a hull's added mass is of the order of its own mass or inertia), got {}",
                        100.0 * scale,
                        m_a[(i, i)]
                    ),
                ));
            }
        }

        // Damping.
        let d = &self.damping;
        let linear = match (&d.linear, &d.linear_diagonal) {
            (Some(m), None) => matrix_n::<6>(m).map_err(|e| err("damping.linear", e))?,
            (None, Some(v)) => {
                finite_all(v).map_err(|e| err("damping.linear_diagonal", e))?;
                Matrix6::from_diagonal(&Vector6::from_column_slice(v))
            }
            (None, None) => Matrix6::zeros(),
            _ => {
                return Err(err(
                    "damping",
                    "give `linear` (6x6) or `linear_diagonal` (6 numbers), not both".into(),
                ))
            }
        };
        // Dissipation needs x^T D x >= 0: the symmetric part must be positive semidefinite.
        let sym = 0.5 * (linear + linear.transpose());
        let min_eig = sym.symmetric_eigenvalues().min();
        if min_eig < -1e-9 * sym.abs().max() {
            return Err(err(
                "damping.linear",
                format!("expected a dissipative matrix (symmetric part positive semidefinite); smallest eigenvalue {min_eig}"),
            ));
        }
        let quadratic = match d.quadratic_diagonal {
            Some(q) => {
                if q.iter().any(|x| !x.is_finite() || *x < 0.0) {
                    return Err(err(
                        "damping.quadratic_diagonal",
                        format!("expected 6 finite numbers >= 0, got {}", numbers(&q)),
                    ));
                }
                Vector6::from_column_slice(&q)
            }
            None => Vector6::zeros(),
        };
        let cross_flow = match &d.cross_flow {
            None => None,
            Some(cf) => {
                let p = "damping.cross_flow";
                let length = within(&format!("{p}.length_m"), cf.length_m, &lim::LENGTH_M)?;
                let draft = within(&format!("{p}.draft_m"), cf.draft_m, &lim::DRAFT_M)?;
                let cd = match (cf.cd_2d, cf.beam_m) {
                    (Some(cd), None) => within(&format!("{p}.cd_2d"), cd, &lim::DRAG_COEFFICIENT)?,
                    (None, Some(b)) => {
                        hoerner_cd_2d(within(&format!("{p}.beam_m"), b, &lim::BEAM_M)?, draft)
                    }
                    _ => {
                        return Err(err(
                            p,
                            "expected exactly one of `beam_m` (Hoerner's curve) or `cd_2d`".into(),
                        ))
                    }
                };
                if cf.strips == 0 || cf.strips > 1000 {
                    return Err(err(
                        &format!("{p}.strips"),
                        format!("expected 1..=1000, got {}", cf.strips),
                    ));
                }
                let rho_cf = match cf.water_density_kg_m3 {
                    Some(r) => within(
                        &format!("{p}.water_density_kg_m3"),
                        r,
                        &lim::WATER_DENSITY_KG_M3,
                    )?,
                    None => rho,
                };
                let rule = match cf.rule {
                    StripRuleKind::Midpoint => StripRule::Midpoint,
                    StripRuleKind::PvsStations => StripRule::PvsStations,
                };
                Some(CrossFlowDrag::new(
                    length, draft, cd, rho_cf, cf.strips, rule,
                ))
            }
        };
        let linear_fade = match &d.linear_speed_fade {
            None => None,
            Some(f) => {
                let p = "damping.linear_speed_fade";
                let rate = within(
                    &format!("{p}.rate_s_per_m"),
                    f.rate_s_per_m,
                    &lim::SPEED_FADE_RATE_S_PER_M,
                )?;
                let mut dofs = [false; 6];
                if f.dofs.is_empty() {
                    return Err(err(
                        &format!("{p}.dofs"),
                        "expected a list of DOFs 1..=6 (1 surge, 2 sway, ... 6 yaw)".into(),
                    ));
                }
                for (k, &i) in f.dofs.iter().enumerate() {
                    if !(1..=6).contains(&i) {
                        return Err(err(
                            &format!("{p}.dofs[{k}]"),
                            format!("expected a DOF 1..=6 (1 surge, 2 sway, ... 6 yaw), got {i}"),
                        ));
                    }
                    dofs[i - 1] = true;
                }
                Some(LinearSpeedFade {
                    rate_s_per_m: rate,
                    dofs,
                })
            }
        };
        let hull_lift_drag = match &d.hull_lift_drag {
            None => None,
            Some(h) => {
                let p = "damping.hull_lift_drag";
                let span = within(&format!("{p}.span_m"), h.span_m, &lim::BEAM_M)?;
                let area = within(&format!("{p}.area_m2"), h.area_m2, &lim::AREA_M2)?;
                let cd_0 = within(&format!("{p}.cd_0"), h.cd_0, &lim::DRAG_COEFFICIENT)?;
                let e = within(
                    &format!("{p}.oswald_efficiency"),
                    h.oswald_efficiency,
                    &lim::OSWALD_EFFICIENCY,
                )?;
                let slope = match h.lift_slope_per_rad {
                    Some(c) => Some(within(
                        &format!("{p}.lift_slope_per_rad"),
                        c,
                        &lim::LIFT_SLOPE_PER_RAD,
                    )?),
                    None => None,
                };
                let rho_h = match h.water_density_kg_m3 {
                    Some(r) => within(
                        &format!("{p}.water_density_kg_m3"),
                        r,
                        &lim::WATER_DENSITY_KG_M3,
                    )?,
                    None => rho,
                };
                Some(HullLiftDrag::new(rho_h, span, area, cd_0, e, slope))
            }
        };
        let damping = Damping {
            linear,
            quadratic,
            cross_flow,
            linear_fade,
            hull_lift_drag,
        };

        // Restoring.
        let r = &self.restoring;
        let restoring = match (&r.surface, &r.underwater) {
            (Some(s), None) => {
                let p = "restoring.surface";
                match s.matrix.as_ref() {
                    Some(m) => {
                        if s.waterplane_area_m2.is_some()
                            || s.displacement_m3.is_some()
                            || s.gm_t_m.is_some()
                            || s.gm_l_m.is_some()
                        {
                            return Err(err(
                                p,
                                "give either `matrix` or the hydrostatic quantities, not both"
                                    .into(),
                            ));
                        }
                        let gm = matrix_n::<6>(m).map_err(|e| err(&format!("{p}.matrix"), e))?;
                        check_symmetric(&gm).map_err(|e| err(&format!("{p}.matrix"), e))?;
                        Restoring::Surface { g: gm }
                    }
                    None => {
                        let need = |name: &str, v: Option<f64>| {
                            v.ok_or_else(|| {
                                err(p, format!("missing `{name}` (or give `matrix`: 6x6 G)"))
                            })
                        };
                        let awp = within(
                            &format!("{p}.waterplane_area_m2"),
                            need("waterplane_area_m2", s.waterplane_area_m2)?,
                            &lim::AREA_M2,
                        )?;
                        let disp = within(
                            &format!("{p}.displacement_m3"),
                            need("displacement_m3", s.displacement_m3)?,
                            &lim::VOLUME_M3,
                        )?;
                        let gmt = need("gm_t_m", s.gm_t_m)?;
                        let gml = need("gm_l_m", s.gm_l_m)?;
                        for (k, v, range) in [
                            ("gm_t_m", gmt, &lim::METACENTRIC_HEIGHT_M),
                            ("gm_l_m", gml, &lim::METACENTRIC_HEIGHT_M),
                            ("lcf_m", s.lcf_m, &lim::OFFSET_M),
                        ] {
                            within(&format!("{p}.{k}"), v, range)?;
                        }
                        Restoring::surface_from_hydrostatics(rho, g, awp, disp, gmt, gml, s.lcf_m)
                    }
                }
            }
            (None, Some(u)) => {
                let p = "restoring.underwater";
                let weight = match u.weight_n {
                    Some(w) => within(&format!("{p}.weight_n"), w, &lim::FORCE_N)?,
                    None => mass * g,
                };
                let buoyancy = match (u.buoyancy_n, u.displaced_volume_m3) {
                    (Some(b), None) => within(&format!("{p}.buoyancy_n"), b, &lim::FORCE_N)?,
                    (None, Some(v)) => {
                        rho * g * within(&format!("{p}.displaced_volume_m3"), v, &lim::VOLUME_M3)?
                    }
                    (None, None) => weight,
                    _ => {
                        return Err(err(
                            p,
                            "give `buoyancy_n` or `displaced_volume_m3`, not both".into(),
                        ))
                    }
                };
                Restoring::Underwater {
                    weight_n: weight,
                    buoyancy_n: buoyancy,
                    r_g_m: cg,
                    r_b_m: offset3(&format!("{p}.cb_m"), u.cb_m)?,
                }
            }
            (None, None) => Restoring::None,
            _ => {
                return Err(err(
                    "restoring",
                    "expected one of `surface` or `underwater`, not both".into(),
                ))
            }
        };
        let mut extra = ExtraWeights::default();
        for (i, w) in r.extra_weights.iter().enumerate() {
            let p = format!("restoring.extra_weights[{i}]");
            let m = within(&format!("{p}.mass_kg"), w.mass_kg, &lim::MASS_KG)?;
            let pos = offset3(&format!("{p}.position_m"), w.position_m)?;
            extra.weight_n += m * g;
            extra.first_moment_nm += m * g * pos;
        }

        let attitude = match self.attitude {
            AttitudeKind::Euler => AttitudeRepresentation::Euler,
            AttitudeKind::Quaternion => AttitudeRepresentation::Quaternion,
        };
        let mut vessel = Vessel::new(
            &self.name, rigid_body, m_a, damping, restoring, extra, attitude,
        )
        .map_err(|e| {
            err(
                "added_mass",
                format!("{e}: the mass matrix must be symmetric positive definite"),
            )
        })?;
        let mut neglect = Vec::with_capacity(self.added_mass.neglect_coriolis.len());
        for (k, &[i, j]) in self.added_mass.neglect_coriolis.iter().enumerate() {
            if !(1..=6).contains(&i) || !(1..=6).contains(&j) {
                return Err(err(
                    &format!("added_mass.neglect_coriolis[{k}]"),
                    format!("expected [row, col] with 1 <= row, col <= 6, got [{i}, {j}]"),
                ));
            }
            neglect.push((i - 1, j - 1));
        }
        vessel.neglect_c_a_terms(&neglect);
        vessel.c_a_none = self.added_mass.coriolis == AddedMassCoriolisKind::Neglected;

        // Thrusters.
        let mut thrusters = Vec::with_capacity(self.thrusters.len());
        for (i, t) in self.thrusters.iter().enumerate() {
            let p = format!("thrusters[{i}]");
            let before = self.thrusters[..i].iter().map(|o| o.name.as_str());
            check_name("thruster", &t.name, before).map_err(|m| err(&format!("{p}.name"), m))?;
            let position = offset3(&format!("{p}.position_m"), t.position_m)?;
            let orientation = match (&t.direction, &t.azimuth) {
                (Some(dir), None) => {
                    let d = finite3(&format!("{p}.direction"), *dir)?;
                    if d.norm() < 1e-12 {
                        return Err(err(
                            &format!("{p}.direction"),
                            "expected a non-zero vector".into(),
                        ));
                    }
                    Orientation::Fixed {
                        direction: d.normalize(),
                    }
                }
                (None, Some(az)) => {
                    let rate = within(
                        &format!("{p}.azimuth.rate_limit_deg_s"),
                        az.rate_limit_deg_s,
                        &lim::AZIMUTH_RATE_DEG_S,
                    )?;
                    let range = match az.range_deg {
                        Some([lo, hi])
                            if lo < hi
                                && lim::AZIMUTH_RANGE_DEG.check(lo).is_ok()
                                && lim::AZIMUTH_RANGE_DEG.check(hi).is_ok() =>
                        {
                            Some((lo.to_radians(), hi.to_radians()))
                        }
                        Some(v) => {
                            return Err(err(
                                &format!("{p}.azimuth.range_deg"),
                                format!("expected [min, max] with min < max, both in [-720, 720] deg, got {}", numbers(&v)),
                            ))
                        }
                        None => None,
                    };
                    Orientation::Azimuth {
                        rate_limit_rad_s: rate.to_radians(),
                        range_rad: range,
                    }
                }
                _ => {
                    return Err(err(
                        &p,
                        "expected exactly one of `direction` (fixed) or `azimuth`".into(),
                    ))
                }
            };
            let th = &t.thrust;
            let pt = format!("{p}.thrust");
            let curve = match (th.k_ahead, th.k_astern, &th.speed, &th.thrust_n) {
                (None, None, None, None) if th.propeller.is_some() => {
                    let pp = th.propeller.as_ref().expect("checked");
                    ThrustCurve::Propeller(propeller(pp, &format!("{pt}.propeller"), rho, &within)?)
                }
                _ if th.propeller.is_some() => {
                    return Err(err(&pt, "expected `propeller` alone, without `k_ahead`/`k_astern` or a table".into()))
                }
                (Some(ka), Some(kb), None, None) => {
                    for (k, v) in [("k_ahead", ka), ("k_astern", kb)] {
                        if !(v.is_finite() && v >= 0.0) {
                            return Err(err(&format!("{pt}.{k}"), format!("expected a finite number >= 0, got {v}")));
                        }
                    }
                    ThrustCurve::Quadratic { k_ahead: ka, k_astern: kb }
                }
                (None, None, Some(s), Some(f)) => {
                    if s.len() < 2 || s.len() != f.len() {
                        return Err(err(&pt, format!("expected `speed` and `thrust_n` of equal length >= 2, got {} and {}", s.len(), f.len())));
                    }
                    if s.windows(2).any(|w| w[1] <= w[0]) || s.iter().chain(f).any(|x| !x.is_finite()) {
                        return Err(err(&format!("{pt}.speed"), "expected finite, strictly increasing speeds".into()));
                    }
                    for (k, x) in s.iter().enumerate() {
                        within(&format!("{pt}.speed[{k}]"), *x, &lim::SHAFT_SPEED_RAD_S)?;
                    }
                    for (k, x) in f.iter().enumerate() {
                        within(&format!("{pt}.thrust_n[{k}]"), x.abs(), &lim::THRUST_N)?;
                    }
                    ThrustCurve::Table { speed: s.clone(), thrust_n: f.clone() }
                }
                _ => {
                    return Err(err(&pt, "expected `k_ahead` and `k_astern` (f = K n|n|), a table `speed` + `thrust_n`, or `propeller`".into()))
                }
            };
            within(
                &format!("{p}.time_constant_s"),
                t.time_constant_s,
                &lim::TIME_CONSTANT_S,
            )?;
            within(
                &format!("{p}.speed_min"),
                t.speed_min,
                &lim::SHAFT_SPEED_RAD_S,
            )?;
            within(
                &format!("{p}.speed_max"),
                t.speed_max,
                &lim::SHAFT_SPEED_RAD_S,
            )?;
            if let ThrustCurve::Quadratic { k_ahead, k_astern } = &curve {
                let peak =
                    (k_ahead * t.speed_max * t.speed_max).max(k_astern * t.speed_min * t.speed_min);
                within(&format!("{pt}.k_ahead"), peak, &lim::THRUST_N).map_err(|e| {
                    ConfigError {
                        message: format!("thrust at the speed limits K n|n|: {}", e.message),
                        ..e
                    }
                })?;
            }
            if !(t.speed_min.is_finite()
                && t.speed_max.is_finite()
                && t.speed_min <= 0.0
                && t.speed_max >= 0.0
                && t.speed_min < t.speed_max)
            {
                return Err(err(&format!("{p}.speed_max"), format!("expected speed_min <= 0 <= speed_max, speed_min < speed_max, got {} and {}", t.speed_min, t.speed_max)));
            }
            thrusters.push(Thruster {
                name: t.name.clone(),
                position_m: position,
                orientation,
                curve,
                time_constant_s: t.time_constant_s,
                speed_min: t.speed_min,
                speed_max: t.speed_max,
                failed: false,
            });
        }

        // Fins.
        let mut fins = Vec::with_capacity(self.fins.len());
        for (i, f) in self.fins.iter().enumerate() {
            let p = format!("fins[{i}]");
            let before = self.fins[..i].iter().map(|o| o.name.as_str());
            check_name("fin", &f.name, before).map_err(|m| err(&format!("{p}.name"), m))?;
            let unit = |key: &str, v: [f64; 3]| -> Result<Vector3, ConfigError> {
                let d = finite3(&format!("{p}.{key}"), v)?;
                if d.norm() < 1e-12 {
                    return Err(err(
                        &format!("{p}.{key}"),
                        "expected a non-zero vector".into(),
                    ));
                }
                Ok(d.normalize())
            };
            let span = unit("span_axis", f.span_axis)?;
            let lift = unit("lift_direction", f.lift_direction)?;
            // The model (PVS's) takes the flow along body x: the span and the lift are across it.
            for (key, v) in [("span_axis", &span), ("lift_direction", &lift)] {
                if v.x.abs() > 1e-6 {
                    return Err(err(
                        &format!("{p}.{key}"),
                        format!("expected a direction normal to body x (across the flow), got x = {:.4}", v.x),
                    ));
                }
            }
            if span.dot(&lift).abs() > 1e-6 {
                return Err(err(
                    &format!("{p}.lift_direction"),
                    format!(
                        "expected a direction normal to span_axis (the lift is across the span), got cos = {:.4}",
                        span.dot(&lift)
                    ),
                ));
            }
            let area = within(&format!("{p}.area_m2"), f.area_m2, &lim::AREA_M2)?;
            let slope = within(
                &format!("{p}.lift_slope_per_rad"),
                f.lift_slope_per_rad,
                &lim::LIFT_SLOPE_PER_RAD,
            )?;
            if !(f.max_angle_deg.is_finite() && f.max_angle_deg > 0.0 && f.max_angle_deg <= 90.0) {
                return Err(err(
                    &format!("{p}.max_angle_deg"),
                    format!("expected 0 < max_angle_deg <= 90, got {}", f.max_angle_deg),
                ));
            }
            within(
                &format!("{p}.time_constant_s"),
                f.time_constant_s,
                &lim::TIME_CONSTANT_S,
            )?;
            fins.push(Fin {
                name: f.name.clone(),
                position_m: offset3(&format!("{p}.position_m"), f.position_m)?,
                span_axis: span,
                lift_direction: lift,
                lift_coefficient: 0.5 * rho * area * slope,
                max_angle_rad: f.max_angle_deg.to_radians(),
                time_constant_s: f.time_constant_s,
                induced_drag: f.induced_drag,
            });
        }

        let derived = default_tau_max(&vessel, g, &thrusters, &fins);
        let mut tau_max = derived;
        if let Some(t) = &self.tau_max {
            for (i, (key, v)) in [
                ("x_n", t.x_n),
                ("y_n", t.y_n),
                ("z_n", t.z_n),
                ("k_nm", t.k_nm),
                ("m_nm", t.m_nm),
                ("n_nm", t.n_nm),
            ]
            .into_iter()
            .enumerate()
            {
                if let Some(v) = v {
                    let range = if i < 3 {
                        &lim::TAU_MAX_FORCE_N
                    } else {
                        &lim::TAU_MAX_MOMENT_NM
                    };
                    tau_max[i] = within(&format!("tau_max.{key}"), v, range)?;
                }
            }
        }

        Ok(LoadedVessel {
            config: self,
            vessel,
            thrusters,
            fins,
            tau_max,
            origin: origin.to_string(),
            text: text.to_string(),
            prefix: prefix.to_string(),
            base_dir: base_dir.to_path_buf(),
        })
    }
}

/// The default limit of a direct tau: a force F = max(weight, every thruster at full
/// thrust together) on each axis, and F times the craft's length L on each moment axis,
/// L the longest of the uniform rod with the craft's largest moment of inertia
/// (sqrt(12 I / m)) and twice the farthest thruster or fin from CO. No actuator of a real
/// craft exceeds either, and a command at the limit stays far from overflow.
pub fn default_tau_max(vessel: &Vessel, g: f64, thrusters: &[Thruster], fins: &[Fin]) -> Vector6 {
    let m_rb = &vessel.rigid_body.m_rb;
    let mass = m_rb[(0, 0)];
    let full_thrust: f64 = thrusters
        .iter()
        .map(|t| match &t.curve {
            ThrustCurve::Quadratic { k_ahead, k_astern } => {
                (k_ahead * t.speed_max * t.speed_max).max(k_astern * t.speed_min * t.speed_min)
            }
            ThrustCurve::Table { thrust_n, .. } => {
                thrust_n.iter().fold(0.0, |a: f64, f| a.max(f.abs()))
            }
            ThrustCurve::Propeller(_) => t
                .curve
                .thrust_n(t.speed_max)
                .abs()
                .max(t.curve.thrust_n(t.speed_min).abs()),
        })
        .sum();
    let force = (mass * g).max(full_thrust);
    let rod = (3..6).fold(0.0, |a: f64, i| a.max((12.0 * m_rb[(i, i)] / mass).sqrt()));
    let reach = thrusters
        .iter()
        .map(|t| t.position_m.norm())
        .chain(fins.iter().map(|f| f.position_m.norm()))
        .fold(0.0, f64::max);
    let length = rod.max(2.0 * reach);
    let moment = force * length;
    Vector6::new(force, force, force, moment, moment, moment)
}

/// A `thrust.propeller` section at key path `p` checked and built.
fn propeller(
    c: &PropellerConfig,
    p: &str,
    rho: f64,
    within: &dyn Fn(&str, f64, &Range) -> Result<f64, ConfigError>,
) -> Result<Propeller, ConfigError> {
    let key = |k: &str| format!("{p}.{k}");
    let water_density_kg_m3 = match c.water_density_kg_m3 {
        Some(r) => within(&key("water_density_kg_m3"), r, &lim::WATER_DENSITY_KG_M3)?,
        None => rho,
    };
    Ok(Propeller {
        diameter_m: within(&key("diameter_m"), c.diameter_m, &lim::PROPELLER_DIAMETER_M)?,
        water_density_kg_m3,
        kt_bollard: within(&key("kt_bollard"), c.kt_bollard, &lim::THRUST_COEFFICIENT)?,
        kt_design: within(&key("kt_design"), c.kt_design, &lim::THRUST_COEFFICIENT)?,
        kq_bollard: within(&key("kq_bollard"), c.kq_bollard, &lim::TORQUE_COEFFICIENT)?,
        kq_design: within(&key("kq_design"), c.kq_design, &lim::TORQUE_COEFFICIENT)?,
        j_design: within(&key("j_design"), c.j_design, &lim::ADVANCE_RATIO)?,
        wake_fraction: within(&key("wake_fraction"), c.wake_fraction, &lim::WAKE_FRACTION)?,
        thrust_deduction: within(
            &key("thrust_deduction"),
            c.thrust_deduction,
            &lim::THRUST_DEDUCTION,
        )?,
        torque_moment_scale: within(
            &key("torque_moment_scale"),
            c.torque_moment_scale,
            &lim::TORQUE_MOMENT_SCALE,
        )?,
        advance_speed: match c.advance_speed {
            AdvanceSpeedKind::AxialThroughWater => AdvanceSpeed::AxialThroughWater,
            AdvanceSpeedKind::SpeedOverGround => AdvanceSpeed::SpeedOverGround,
        },
        speed_per_rps: 2.0 * std::f64::consts::PI,
    })
}

/// A thruster's or fin's name: non-empty, and not one of the names `before` it (its topics
/// are named after it).
fn check_name<'a>(
    kind: &str,
    name: &str,
    mut before: impl Iterator<Item = &'a str>,
) -> Result<(), String> {
    if name.is_empty() {
        return Err("expected a non-empty name".into());
    }
    if before.any(|o| o == name) {
        return Err(format!("duplicate {kind} name `{name}`"));
    }
    Ok(())
}

/// An N x N matrix from rows, or what was wrong with its shape.
fn matrix_n<const N: usize>(rows: &[Vec<f64>]) -> Result<nalgebra::SMatrix<f64, N, N>, String> {
    if rows.len() != N || rows.iter().any(|r| r.len() != N) {
        let shape: Vec<usize> = rows.iter().map(|r| r.len()).collect();
        return Err(format!(
            "expected a {N}x{N} matrix (a list of {N} rows of {N} numbers), got {} rows of lengths {shape:?}",
            rows.len()
        ));
    }
    let mut m = nalgebra::SMatrix::<f64, N, N>::zeros();
    for (i, r) in rows.iter().enumerate() {
        for (j, &v) in r.iter().enumerate() {
            if !v.is_finite() {
                return Err(format!(
                    "expected finite numbers, got {v} at row {i} column {j}"
                ));
            }
            m[(i, j)] = v;
        }
    }
    Ok(m)
}

fn finite_all(v: &[f64]) -> Result<(), String> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(format!("expected finite numbers, got {}", numbers(v)))
    }
}

/// Symmetric to 1e-6 of the largest entry (hydrodynamic codes print 6-7 digits).
fn check_symmetric<const N: usize>(m: &nalgebra::SMatrix<f64, N, N>) -> Result<(), String> {
    let scale = m.abs().max().max(f64::MIN_POSITIVE);
    for i in 0..N {
        for j in (i + 1)..N {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-6 * scale {
                return Err(format!(
                    "expected a symmetric matrix: element [{i}][{j}] = {} but [{j}][{i}] = {}",
                    m[(i, j)],
                    m[(j, i)]
                ));
            }
        }
    }
    Ok(())
}
