//! Fiber material and the beam section it gives.
//!
//! Units: with lengths in um and forces in pN, 1 Pa = 1 N/m^2 = 1 pN/um^2, so a
//! modulus in Pa is already in pN/um^2 and needs no conversion.
//!
//! Circular section of radius `r`: `A = pi r^2`, `I = pi r^4 / 4`,
//! `G = E / (2 (1 + nu))`, shear correction `k_s = 6 (1 + nu) / (7 + 6 nu)`
//! (Cowper 1966, solid circle).

use serde::{Deserialize, Serialize};

use crate::error::CoreError;

/// Which local beam theory the corotational element uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BeamTheory {
    /// Shear-flexible Timoshenko beam (exact two-node interpolation).
    #[default]
    Timoshenko,
    /// Euler-Bernoulli beam (the shear-rigid limit `phi -> 0`).
    EulerBernoulli,
}

/// Linear elastic isotropic fiber material with a circular section. In a
/// scene file every key is optional (a partial `[material]` table takes
/// the defaults for the rest); the JSON network format asks for all of
/// them ([`deserialize_strict`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Young's modulus `E`, Pa (= pN/um^2).
    /// Default: `2.0e8`.
    pub young_modulus_pa: f64,
    /// Poisson ratio `nu`, in (-1, 0.5).
    /// Default: `0.3`.
    pub poisson_ratio: f64,
    /// Fiber radius `r_f`, um.
    /// Default: `0.125`.
    pub radius_um: f64,
    /// Local beam theory.
    /// Default: `"timoshenko"`.
    #[serde(default)]
    pub beam: BeamTheory,
}

impl Default for Material {
    /// Collagen defaults (`docs/model.md`): `E = 200 MPa`, `nu = 0.3`, `r_f = 0.125 um`.
    fn default() -> Self {
        Material {
            young_modulus_pa: 2.0e8,
            poisson_ratio: 0.3,
            radius_um: 0.125,
            beam: BeamTheory::Timoshenko,
        }
    }
}

/// The material of the JSON network format: every key but `beam` required.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StrictMaterial {
    young_modulus_pa: f64,
    poisson_ratio: f64,
    radius_um: f64,
    #[serde(default)]
    beam: BeamTheory,
}

/// Deserialize a [`Material`] that names every property (serde's
/// `deserialize_with` for the JSON network format).
pub fn deserialize_strict<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Material, D::Error> {
    let m = StrictMaterial::deserialize(d)?;
    Ok(Material {
        young_modulus_pa: m.young_modulus_pa,
        poisson_ratio: m.poisson_ratio,
        radius_um: m.radius_um,
        beam: m.beam,
    })
}

/// Section stiffnesses of a beam, in pN and pN um^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Axial stiffness `E A`, pN.
    pub ea: f64,
    /// Bending stiffness `E I`, pN um^2.
    pub ei: f64,
    /// Shear stiffness `k_s G A`, pN; `f64::INFINITY` for Euler-Bernoulli.
    pub ksga: f64,
}

impl Section {
    /// `12 E I / (k_s G A)` in um^2: the shear parameter of an element of length
    /// `l` is `phi = shear_length_sq() / l^2` (zero for Euler-Bernoulli).
    pub fn shear_length_sq(&self) -> f64 {
        if self.ksga.is_finite() {
            12.0 * self.ei / self.ksga
        } else {
            0.0
        }
    }
}

/// The smallest fiber modulus accepted, Pa.
pub const MIN_MODULUS_PA: f64 = 1e-3;
/// The largest fiber modulus accepted, Pa.
pub const MAX_MODULUS_PA: f64 = 1e15;
/// The largest fiber radius accepted, um.
pub const MAX_RADIUS_UM: f64 = 1e3;

impl Material {
    /// Check every field; `path` prefixes the field names in errors.
    pub fn validate(&self, path: &str) -> Result<(), CoreError> {
        let e = self.young_modulus_pa;
        if !(e.is_finite() && (MIN_MODULUS_PA..=MAX_MODULUS_PA).contains(&e)) {
            return Err(CoreError::invalid(
                format!("{path}.young_modulus_pa"),
                format!(
                    "must lie in [{MIN_MODULUS_PA:e}, {MAX_MODULUS_PA:e}] Pa (collagen fibers are about 1e8-1e9, \
                     the stiffest solids 1e12; outside, the stiffnesses leave the range the solver's tolerances are set for), got {e}"
                ),
            ));
        }
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(CoreError::invalid(
                format!("{path}.poisson_ratio"),
                format!("must lie in (-1, 0.5), got {nu}"),
            ));
        }
        let r = self.radius_um;
        if !(r.is_finite() && r > 0.0 && r <= MAX_RADIUS_UM) {
            return Err(CoreError::invalid(
                format!("{path}.radius_um"),
                format!(
                    "must lie in (0, {MAX_RADIUS_UM}] um (collagen fibers are 0.05-0.5 um; far thicker sections leave the range the solver's tolerances are set for), got {}",
                    crate::error::num(r)
                ),
            ));
        }
        Ok(())
    }

    /// Shear modulus `G = E / (2 (1 + nu))`, Pa.
    pub fn shear_modulus_pa(&self) -> f64 {
        self.young_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Shear correction factor of a solid circle, `6 (1 + nu) / (7 + 6 nu)`.
    pub fn shear_correction(&self) -> f64 {
        6.0 * (1.0 + self.poisson_ratio) / (7.0 + 6.0 * self.poisson_ratio)
    }

    /// The section stiffnesses of this material.
    pub fn section(&self) -> Section {
        let r = self.radius_um;
        let area = std::f64::consts::PI * r * r;
        let inertia = std::f64::consts::PI * r.powi(4) / 4.0;
        let ksga = match self.beam {
            BeamTheory::Timoshenko => self.shear_correction() * self.shear_modulus_pa() * area,
            BeamTheory::EulerBernoulli => f64::INFINITY,
        };
        Section {
            ea: self.young_modulus_pa * area,
            ei: self.young_modulus_pa * inertia,
            ksga,
        }
    }
}
