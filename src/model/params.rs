//! Parameters of the vehicle, grouped as the paper groups them, with sourced defaults.
//!
//! Everything is SI: lengths in m, masses in kg, angles in rad, frequencies in Hz.
//! The defaults are the table of docs/model.md §9 (paper Tables 1 to 3).

use serde::{Deserialize, Serialize};
use std::path::Path;

use super::error::ParamError;

/// Every parameter of the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Four-bar linkage and wing geometry.
    pub geometry: Geometry,
    /// Link masses.
    pub masses: Masses,
    /// Flight condition and atmosphere.
    pub flight: Flight,
    /// DeLaurier strip-model constants and the wing section.
    pub aero: Aero,
    /// Tension springs (one per wing, the same on both sides).
    pub spring: Spring,
    /// Torsion springs at the rocker pivots (one per wing).
    pub torsion: Torsion,
    /// Crank drive.
    pub drive: Drive,
}

/// Four-bar linkage and wing geometry (paper Table 1, Fig. 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Geometry {
    /// Crank length l1 [m]. Table 1: 0.006.
    pub crank_length: f64,
    /// Coupler length l2 [m]. Table 1 prints "0.0" (lost digit): 0.020.
    pub coupler_length: f64,
    /// Rocker length l3 [m], from the pivot C to the joint B. Table 1: 0.015.
    pub rocker_length: f64,
    /// Wing semi-span l4 [m]. Table 1 prints 0.33 (0.233 is the other reading).
    pub wing_length: f64,
    /// Lateral offset dx of the right rocker pivot C_R = (dx, dy) [m]. Text prints 0.15 m,
    /// which cannot close the loop: read as 0.015.
    pub pivot_x: f64,
    /// Vertical offset dy of the rocker pivots [m]. Text prints 0.1 m: read as 0.010.
    pub pivot_y: f64,
    /// How the wing is fixed to its rocker.
    pub mount: WingMount,
}

/// How the wing is fixed to its rocker: psi_R = t3 + delta, psi_L = t5 - delta.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WingMount {
    /// delta = -(t3_min + t3_max)/2: each wing swings symmetrically about the horizontal.
    Centred,
    /// An explicit mount angle delta [rad].
    Angle(f64),
}

/// Link masses (paper Table 1; coupler, rocker and wing are per side).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Masses {
    /// Crank mass m1 [kg]. Table 1: 0.5e-3.
    pub crank: f64,
    /// Coupler mass m2, each side [kg]. Table 1: 0.5e-3.
    pub coupler: f64,
    /// Rocker mass m3, each side [kg]. Table 1: 0.5e-3.
    pub rocker: f64,
    /// Wing mass m4, each side [kg]. Table 1: 5e-3.
    pub wing: f64,
}

/// Flight condition and atmosphere (paper Table 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Flight {
    /// Flight speed U [m/s]. Table 2: 5.
    pub speed: f64,
    /// Air density rho [kg/m^3]; 0 is a vacuum (no aerodynamic loads). Table 2 prints "1.5": 1.225.
    pub air_density: f64,
    /// Pitch of the flapping axis to the stream, theta_a [rad]. Table 2: 4 deg.
    pub axis_angle: f64,
    /// Gravitational acceleration g [m/s^2].
    pub gravity: f64,
    /// Kinematic viscosity of air nu [m^2/s], for the skin-friction Reynolds number.
    pub kinematic_viscosity: f64,
}

/// DeLaurier strip-model constants and the wing section (paper section 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Aero {
    /// Wing chord c [m], constant along the span. Not in the paper: fitted (docs/model.md §9)
    /// so that the constant-speed mean lift is 0.4568 N.
    pub chord: f64,
    /// Feathering twist rate beta0 [rad/m]: theta_d = -beta0 y cos(t1). Table 2 prints
    /// "5.4934" deg/m (16 deg/ft): 52.4934 deg/m.
    pub twist_rate: f64,
    /// Number of strips per wing N. Ours: 20.
    pub strips: u32,
    /// Leading-edge suction efficiency eta_s. Not in the paper: fitted (docs/model.md §9) so that
    /// the mean thrust is 0.0675 N.
    pub suction_efficiency: f64,
    /// Zero-lift angle of the section alpha0 [rad] (camber). Flat wing: 0.
    pub zero_lift_angle: f64,
    /// Mean pitch of the chord to the flapping axis theta_w [rad]. Rigid span: 0.
    pub mean_pitch: f64,
    /// Post-stall cross-flow drag coefficient Cdcf. DeLaurier: 1.98.
    pub cross_flow_drag: f64,
    /// Lower stall limit of the leading-edge angle of attack [rad]. DeLaurier: -13 deg.
    pub stall_angle_min: f64,
    /// Upper stall limit of the leading-edge angle of attack [rad]. DeLaurier: +13 deg.
    pub stall_angle_max: f64,
    /// Factor on the apparent-mass force in separated flow. DeLaurier: 0.5.
    pub separated_apparent_mass: f64,
    /// Skin-friction drag coefficient Cdf; `None` computes 0.89/(log10 Re)^2.58, Re = U c/nu.
    pub friction_coefficient: Option<f64>,
    /// Projection of the strip forces onto the flap moment.
    pub moment_projection: MomentProjection,
}

/// Projection of the strip forces onto the flap axis moment (docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MomentProjection {
    /// y (dN cos(theta - theta_a) + dFx sin(theta - theta_a)): crank power equals strip power.
    Exact,
    /// y (dN cos(theta_a) + dFx sin(theta_a)), as printed in paper eq. 37.
    Paper,
}

/// Tension springs from the crank centre O to Q on each wing's leading edge (paper section 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Spring {
    /// Stiffness ks [N/m]. 0 disables the springs (Table 3 start: 100; default: no spring).
    pub stiffness: f64,
    /// Free length l0 [m]. Table 3 start: 0.04.
    pub free_length: f64,
    /// Attachment distance r = |C Q| along the wing [m]. Table 3 start: 0.04.
    pub attachment: f64,
}

/// Torsion springs at the rocker pivots C_R, C_L: generalised torque -kt (phi - phi0) on each
/// wing's flap angle phi (tip up positive), energy kt (phi - phi0)^2 / 2. Not in the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Torsion {
    /// Stiffness kt [N m/rad], the same on both wings. 0 disables them (default).
    pub stiffness: f64,
    /// Neutral flap angle phi0 of the right wing [rad].
    pub neutral_right: f64,
    /// Neutral flap angle phi0 of the left wing [rad].
    pub neutral_left: f64,
}

impl Default for Torsion {
    fn default() -> Self {
        Self {
            stiffness: 0.0,
            neutral_right: 0.0,
            neutral_left: 0.0,
        }
    }
}

/// Crank drive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Drive {
    /// Flapping (crank) frequency f for the prescribed-speed analysis [Hz]. Table 2: 3.5.
    pub frequency: f64,
    /// Motor rotor and gearbox inertia reflected to the crank J_drive [kg m^2]. Ours: 1e-4.
    /// It adds J_drive * t1dd to the load torque, so it has no effect at constant speed.
    pub inertia: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            crank_length: 0.006,
            coupler_length: 0.020,
            rocker_length: 0.015,
            wing_length: 0.33,
            pivot_x: 0.015,
            pivot_y: 0.010,
            mount: WingMount::Centred,
        }
    }
}

impl Default for Masses {
    fn default() -> Self {
        Self {
            crank: 0.5e-3,
            coupler: 0.5e-3,
            rocker: 0.5e-3,
            wing: 5e-3,
        }
    }
}

impl Default for Flight {
    fn default() -> Self {
        Self {
            speed: 5.0,
            air_density: 1.225,
            axis_angle: 4f64.to_radians(),
            gravity: 9.81,
            kinematic_viscosity: 1.5e-5,
        }
    }
}

impl Default for Aero {
    fn default() -> Self {
        Self {
            chord: 0.16356,
            twist_rate: 52.4934f64.to_radians(),
            strips: 20,
            suction_efficiency: 0.24652,
            zero_lift_angle: 0.0,
            mean_pitch: 0.0,
            cross_flow_drag: 1.98,
            stall_angle_min: -(13f64.to_radians()),
            stall_angle_max: 13f64.to_radians(),
            separated_apparent_mass: 0.5,
            friction_coefficient: None,
            moment_projection: MomentProjection::Exact,
        }
    }
}

impl Default for Spring {
    fn default() -> Self {
        Self {
            stiffness: 0.0,
            free_length: 0.04,
            attachment: 0.04,
        }
    }
}

impl Default for Drive {
    fn default() -> Self {
        Self {
            frequency: 3.5,
            inertia: 1e-4,
        }
    }
}

/// File formats for parameter files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// JSON (`.json`).
    Json,
    /// TOML (`.toml`).
    Toml,
}

impl Format {
    /// The format named by a file's extension.
    pub fn from_path(path: &Path) -> Result<Self, ParamError> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Ok(Format::Json),
            Some("toml") => Ok(Format::Toml),
            other => Err(ParamError::file(
                path,
                format!(
                    "unknown parameter file extension {:?}; expected .json or .toml",
                    other.unwrap_or("")
                ),
            )),
        }
    }
}

impl Params {
    /// Parses and validates a parameter set; missing fields take their defaults.
    pub fn from_str_as(text: &str, format: Format) -> Result<Self, ParamError> {
        let p: Params = match format {
            Format::Json => {
                serde_json::from_str(text).map_err(|e| ParamError::Parse(e.to_string()))?
            }
            Format::Toml => toml::from_str(text).map_err(|e| ParamError::Parse(e.to_string()))?,
        };
        p.validate()?;
        Ok(p)
    }

    /// Serialises the parameter set.
    pub fn to_string_as(&self, format: Format) -> String {
        match format {
            Format::Json => serde_json::to_string_pretty(self).expect("Params serialise to JSON"),
            Format::Toml => toml::to_string_pretty(self).expect("Params serialise to TOML"),
        }
    }

    /// Reads and validates a parameter file (`.json` or `.toml`).
    pub fn load(path: &Path) -> Result<Self, ParamError> {
        let format = Format::from_path(path)?;
        let text =
            std::fs::read_to_string(path).map_err(|e| ParamError::file(path, e.to_string()))?;
        Self::from_str_as(&text, format).map_err(|e| match e {
            ParamError::Parse(m) => ParamError::file(path, m),
            other => other,
        })
    }

    /// Writes the parameter set to a `.json` or `.toml` file.
    pub fn save(&self, path: &Path) -> Result<(), ParamError> {
        let format = Format::from_path(path)?;
        std::fs::write(path, self.to_string_as(format))
            .map_err(|e| ParamError::file(path, e.to_string()))
    }
}
