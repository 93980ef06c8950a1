//! One fiber (the `fiber` kind, the paper's Figure 9a): a straight fiber of
//! length `L` at angle `angle_deg` to the x axis (90: vertical), clamped at
//! its base; its top end moved sideways by `(gamma L, 0)` with its height
//! and rotation held (a clamped-guided beam that must also stretch).
//!
//! ```toml
//! kind = "fiber"
//! length_um = 4.0          # default 4 um
//! angle_deg = 90.0         # default vertical; other angles: the inclined variant
//! n_el = 32                # elements along the fiber
//! [strain]                 # gamma = sideways top displacement / L
//! max = 0.5
//! first = 0.001
//! steps = 30
//! ```
//!
//! Per step it measures the top-end reaction `(F_x, F_y)` in pN, the strain
//! energy `U` in pN um, and its stretching, bending and shear shares.
//!
//! Small-strain closed form for the vertical fiber (sideways top motion
//! `delta = gamma L`): the clamped-guided beam bends with
//! `F_x = 12 EI delta / L^3` and `U_bend = 6 EI delta^2 / L^3`; its
//! cubic deflection `w(y) = delta (3 y^2/L^2 - 2 y^3/L^3)` is longer than
//! the held height `L` by `int w'^2 / 2 = 0.6 delta^2 / L`, so it stretches
//! with `U_stretch = EA L (0.6 delta^2 / L^2)^2 / 2 = 0.18 EA delta^4 / L^3`.
//! Stretching overtakes bending at `delta^2 = (6 / 0.18) EI / EA`, that is
//! for a circular section `delta_knee = sqrt(25 / 3) r = 2.89 r`: the knee
//! strain is `2.89 r / L` (the estimate neglects the stiffening of the
//! bending by the tension, which at the knee is already large: the exact
//! curve is the extensible, shearable elastica, tested by shooting).

use serde::{Deserialize, Serialize};

use super::{Description, KindSpec, LoadPath, Measure, Meta, Scene};
use crate::error::CoreError;
use crate::frame::Frame;
use crate::loads::{Loads, THETA, UX, UY};
use crate::model::{FieldModel, Fields, FrameModel};
use crate::params::material::Material;
use crate::params::scene::{positive, StrainSpec};
use crate::params::solver::SolverSpec;

/// A single-fiber scene (the `fiber` kind).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FiberSceneSpec {
    /// Scene name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Fiber length `L`, um.
    /// Default: `4.0`.
    #[serde(default = "default_length")]
    pub length_um: f64,
    /// Angle of the fiber to the x axis, degrees in `(0, 180)` (90: vertical).
    /// Default: `90.0`.
    #[serde(default = "default_angle")]
    pub angle_deg: f64,
    /// Elements along the fiber.
    /// Default: `32`.
    #[serde(default = "default_n_el")]
    pub n_el: usize,
    /// Fiber material.
    #[serde(default)]
    pub material: Material,
    /// Sideways top displacement over `L`, 0 to `max`.
    #[serde(default)]
    pub strain: StrainSpec,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
}

fn default_length() -> f64 {
    4.0
}
fn default_angle() -> f64 {
    90.0
}
fn default_n_el() -> usize {
    32
}

impl Default for FiberSceneSpec {
    fn default() -> Self {
        FiberSceneSpec {
            name: None,
            length_um: default_length(),
            angle_deg: default_angle(),
            n_el: default_n_el(),
            material: Material::default(),
            strain: StrainSpec::default(),
            solver: SolverSpec::default(),
        }
    }
}

/// Name of the load quantity of fiber scenes: sideways top displacement / L.
pub const FIBER_STRAIN: &str = "strain";
/// Id set: the clamped base node and the moved top node.
pub const ENDS: &str = "end_nodes";

/// The per-step measures of a fiber scene.
pub const MEASURES: [Measure; 6] = [
    Measure {
        name: "top_force_x_pn",
        unit: "pN",
        doc: "x reaction at the moved top end",
    },
    Measure {
        name: "top_force_y_pn",
        unit: "pN",
        doc: "y reaction at the moved top end",
    },
    Measure {
        name: "energy_pn_um",
        unit: "pN um",
        doc: "strain energy of the fiber",
    },
    Measure {
        name: "stretch_share",
        unit: "",
        doc: "stretching share of the strain energy",
    },
    Measure {
        name: "bend_share",
        unit: "",
        doc: "bending share of the strain energy",
    },
    Measure {
        name: "shear_share",
        unit: "",
        doc: "shear share of the strain energy",
    },
];

impl FiberSceneSpec {
    /// Check every field.
    pub fn validate(&self) -> Result<(), CoreError> {
        positive("length_um", self.length_um)?;
        if !(self.angle_deg > 0.0 && self.angle_deg < 180.0) {
            return Err(CoreError::invalid(
                "angle_deg",
                format!("must lie in (0, 180), got {}", self.angle_deg),
            ));
        }
        if !(2..=100_000).contains(&self.n_el) {
            return Err(CoreError::invalid(
                "n_el",
                format!("must lie in [2, 100000], got {}", self.n_el),
            ));
        }
        self.material.validate("material")?;
        self.solver.validate("solver")?;
        self.strain.validate("strain", 2.0)
    }

    /// The small-strain knee estimate `sqrt(25/3) r / L` (module docs).
    pub fn knee_estimate(&self) -> f64 {
        (25.0f64 / 3.0).sqrt() * self.material.radius_um / self.length_um
    }
}

impl KindSpec for FiberSceneSpec {
    fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    fn set_name(&mut self, name: &str) {
        self.name = Some(name.to_string());
    }
    fn seed(&self) -> Option<u64> {
        None
    }
    fn set_seed(&mut self, _seed: u64) -> Result<(), CoreError> {
        Err(CoreError::invalid(
            "seeds",
            "a fiber scene has no random network: give no seeds",
        ))
    }
    fn solver(&self) -> &SolverSpec {
        &self.solver
    }
    fn n_steps(&self) -> usize {
        self.strain.n_steps()
    }
    fn load_path(&self) -> LoadPath {
        LoadPath {
            name: FIBER_STRAIN,
            unit: "",
            full: self.strain.max,
        }
    }
    fn size_hint(&self) -> f64 {
        self.n_el as f64
    }
    fn validate(&self) -> Result<(), CoreError> {
        FiberSceneSpec::validate(self)
    }
    fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(FiberScene::build(self)?))
    }
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        None
    }
}

/// A built fiber scene.
#[derive(Debug, Clone)]
pub struct FiberScene {
    /// The scene as given.
    pub spec: FiberSceneSpec,
    /// The frame with its boundary conditions.
    pub model: FrameModel,
    /// The moved top node.
    pub top: u32,
}

impl FiberScene {
    /// Discretise the fiber and set its ends.
    pub fn build(spec: &FiberSceneSpec) -> Result<Self, CoreError> {
        spec.validate()?;
        let n = spec.n_el;
        let (s, c) = spec.angle_deg.to_radians().sin_cos();
        let l = spec.length_um;
        let nodes: Vec<[f64; 2]> = (0..=n)
            .map(|k| {
                let t = l * k as f64 / n as f64;
                [t * c, t * s]
            })
            .collect();
        let elements: Vec<[u32; 2]> = (0..n as u32).map(|e| [e, e + 1]).collect();
        let top = n as u32;
        let mut loads = Loads::default();
        loads.clamp(0);
        loads
            .prescribe(top, UX, spec.strain.max * l)
            .prescribe(top, UY, 0.0)
            .prescribe(top, THETA, 0.0);
        let frame = Frame::uniform(nodes, elements, spec.material.section());
        let model = FrameModel::new(frame, loads)?;
        Ok(FiberScene {
            spec: spec.clone(),
            model,
            top,
        })
    }
}

impl Scene for FiberScene {
    fn model(&mut self) -> &mut dyn FieldModel {
        &mut self.model
    }
    fn n_steps(&self) -> usize {
        self.spec.strain.n_steps()
    }
    fn load_factors(&self) -> Option<Vec<f64>> {
        self.spec.strain.load_factors()
    }
    fn load(&self) -> LoadPath {
        self.spec.load_path()
    }
    fn measures(&self) -> &'static [Measure] {
        &MEASURES
    }
    fn measure(&self, fields: &Fields) -> Vec<f64> {
        let t = 3 * self.top as usize;
        let energy: f64 = fields.energy.iter().sum();
        let (shares, _) = super::network_box::energy_shares(&fields.energy);
        vec![
            fields.reaction[t + UX],
            fields.reaction[t + UY],
            energy,
            shares[0],
            shares[1],
            shares[2],
        ]
    }
    fn warnings(&self, _measured: &[Vec<f64>]) -> Vec<String> {
        Vec::new()
    }
    fn describe(&self) -> Description {
        Description {
            attrs: vec![(
                "knee_estimate".to_string(),
                Meta::F64(self.spec.knee_estimate()),
            )],
            sets: vec![super::random_network::id_set(
                ENDS,
                "clamped base node, moved top node",
                vec![0, self.top],
            )],
        }
    }
    fn solver(&self) -> &SolverSpec {
        &self.spec.solver
    }
    fn summary(&self) -> String {
        format!(
            "one fiber of {} um at {} degrees, {} elements",
            self.spec.length_um, self.spec.angle_deg, self.spec.n_el
        )
    }
}
