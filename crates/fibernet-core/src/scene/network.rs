//! The `network` kind: a frame given node by node in the JSON network format
//! (`fibernet run --network`, [`NetworkSpec`]). Its load path is the load
//! factor itself; it measures nothing beyond the common record.

use super::{Description, KindSpec, LoadPath, Measure, Scene};
use crate::error::CoreError;
use crate::model::{EnergyModel, FieldModel, Fields, FrameModel};
use crate::params::network::NetworkSpec;
use crate::params::solver::SolverSpec;

/// Name of the load quantity of network scenes: the load factor.
pub const LOAD: &str = "load";

/// The load path of network scenes: the load factor itself.
pub const LOAD_PATH: LoadPath = LoadPath {
    name: LOAD,
    unit: "",
    full: 1.0,
};

impl KindSpec for NetworkSpec {
    fn name(&self) -> Option<&str> {
        None
    }
    fn set_name(&mut self, _name: &str) {}
    fn seed(&self) -> Option<u64> {
        None
    }
    fn set_seed(&mut self, _seed: u64) -> Result<(), CoreError> {
        Err(CoreError::invalid(
            "seeds",
            "a network scene has no random network to seed",
        ))
    }
    fn solver(&self) -> &SolverSpec {
        &self.solver
    }
    fn n_steps(&self) -> usize {
        self.steps
    }
    fn load_path(&self) -> LoadPath {
        LOAD_PATH
    }
    fn size_hint(&self) -> f64 {
        self.elements.len() as f64
    }
    fn validate(&self) -> Result<(), CoreError> {
        self.to_model().map(|_| ())
    }
    fn build(&self) -> Result<Box<dyn Scene>, CoreError> {
        Ok(Box::new(NetworkScene::build(self)?))
    }
    fn estimate(&self) -> Option<crate::params::scene::SizeEstimate> {
        None
    }
}

/// A built network scene.
#[derive(Debug, Clone)]
pub struct NetworkScene {
    /// The problem as given.
    pub spec: NetworkSpec,
    /// Its frame model.
    pub model: FrameModel,
}

impl NetworkScene {
    /// Validate the problem and build its model.
    pub fn build(spec: &NetworkSpec) -> Result<Self, CoreError> {
        Ok(NetworkScene {
            model: spec.to_model()?,
            spec: spec.clone(),
        })
    }
}

impl Scene for NetworkScene {
    fn model(&mut self) -> &mut dyn FieldModel {
        &mut self.model
    }
    fn n_steps(&self) -> usize {
        self.spec.steps
    }
    fn load(&self) -> LoadPath {
        LOAD_PATH
    }
    fn measures(&self) -> &'static [Measure] {
        &[]
    }
    fn measure(&self, _fields: &Fields) -> Vec<f64> {
        Vec::new()
    }
    fn warnings(&self, _measured: &[Vec<f64>]) -> Vec<String> {
        Vec::new()
    }
    fn describe(&self) -> Description {
        Description::default()
    }
    fn solver(&self) -> &SolverSpec {
        &self.spec.solver
    }
    fn summary(&self) -> String {
        format!(
            "{} nodes, {} elements, {} free DOFs, {} steps, {:?}",
            self.model.frame.n_nodes(),
            self.model.frame.n_elements(),
            self.model.n_free(),
            self.spec.steps,
            self.spec.solver.method
        )
    }
}
