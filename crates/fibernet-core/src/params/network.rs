//! The JSON network format of `fibernet run --network` (documented in docs/guide.md).
//!
//! ```json
//! {
//!   "description": "free text (optional)",
//!   "nodes": [[x, y], ...],                      // um
//!   "elements": [[i, j], ...],                   // node ids, 0-based
//!   "material": {"young_modulus_pa": 2.0e8, "poisson_ratio": 0.3,
//!                "radius_um": 0.25, "beam": "timoshenko"},
//!   "fixed": [i, ...],                           // ux = uy = theta = 0
//!   "prescribed": [{"node": i, "ux": 0.0, "uy": 0.5, "theta": null}, ...],
//!   "forces": [{"node": i, "fx": 0.0, "fy": -10.0, "moment": 0.0}, ...],
//!   "steps": 50,
//!   "solver": {"method": "newton"}
//! }
//! ```
//!
//! Prescribed values (um, rad) and forces (pN, pN um) are the values at full
//! load; both are reached linearly over the `steps` load steps. A `null` or
//! missing component of `prescribed` is free. Unknown keys are errors.

use serde::{Deserialize, Serialize};

use super::material::Material;
use super::solver::SolverSpec;
use crate::error::CoreError;
use crate::frame::Frame;
use crate::loads::{Loads, THETA, UX, UY};
use crate::model::FrameModel;

/// One entry of `prescribed`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrescribedSpec {
    /// Node id.
    pub node: u32,
    /// Displacement in x at full load, um (`null`: free).
    #[serde(default)]
    pub ux: Option<f64>,
    /// Displacement in y at full load, um (`null`: free).
    #[serde(default)]
    pub uy: Option<f64>,
    /// Rotation at full load, rad (`null`: free).
    #[serde(default)]
    pub theta: Option<f64>,
}

/// One entry of `forces`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceSpec {
    /// Node id.
    pub node: u32,
    /// Force in x at full load, pN.
    #[serde(default)]
    pub fx: f64,
    /// Force in y at full load, pN.
    #[serde(default)]
    pub fy: f64,
    /// Moment at full load, pN um.
    #[serde(default)]
    pub moment: f64,
}

/// A whole network problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkSpec {
    /// Free text describing the problem (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Reference node positions, um.
    pub nodes: Vec<[f64; 2]>,
    /// Elements as node-id pairs.
    pub elements: Vec<[u32; 2]>,
    /// Fiber material (one for all elements), every property given.
    #[serde(deserialize_with = "super::material::deserialize_strict")]
    pub material: Material,
    /// Clamped nodes.
    #[serde(default)]
    pub fixed: Vec<u32>,
    /// Prescribed components.
    #[serde(default)]
    pub prescribed: Vec<PrescribedSpec>,
    /// Nodal loads.
    #[serde(default)]
    pub forces: Vec<ForceSpec>,
    /// Number of load steps (>= 1).
    pub steps: usize,
    /// Solver options.
    #[serde(default)]
    pub solver: SolverSpec,
}

impl NetworkSpec {
    /// Parse from JSON text; serde's messages name missing and unknown
    /// fields, and a value of the wrong type is named by its path
    /// (`elements[3][1]`, from the error's position).
    pub fn from_json(text: &str) -> Result<Self, CoreError> {
        serde_json::from_str(text).map_err(|e| {
            let field = json_path_at(text, e.line(), e.column())
                .filter(|p| !p.is_empty())
                .unwrap_or_else(|| "network file".to_string());
            CoreError::invalid(field, e.to_string())
        })
    }

    /// Validate everything and build the frame model.
    pub fn to_model(&self) -> Result<FrameModel, CoreError> {
        self.material.validate("material")?;
        self.solver.validate("solver")?;
        let max = crate::params::scene::MAX_STEPS;
        if !(1..=max).contains(&self.steps) {
            return Err(CoreError::invalid(
                "steps",
                format!("must lie in [1, {max}], got {}", self.steps),
            ));
        }
        let n = self.nodes.len();
        let frame = Frame::uniform(
            self.nodes.clone(),
            self.elements.clone(),
            self.material.section(),
        );
        frame.validate()?;
        let check = |field: String, id: u32| -> Result<(), CoreError> {
            if id as usize >= n {
                Err(CoreError::invalid(
                    field,
                    format!("node id must be < {n} (the number of nodes), got {id}"),
                ))
            } else {
                Ok(())
            }
        };
        let mut loads = Loads::default();
        for (k, &i) in self.fixed.iter().enumerate() {
            check(format!("fixed[{k}]"), i)?;
            loads.clamp(i);
        }
        for (k, p) in self.prescribed.iter().enumerate() {
            check(format!("prescribed[{k}].node"), p.node)?;
            for (comp, name, v) in [
                (UX, "ux", p.ux),
                (UY, "uy", p.uy),
                (THETA, "theta", p.theta),
            ] {
                let Some(v) = v else { continue };
                let field = format!("prescribed[{k}].{name}");
                if !v.is_finite() {
                    return Err(CoreError::invalid(
                        field,
                        format!("must be finite, got {v}"),
                    ));
                }
                let dof = 3 * p.node + comp as u32;
                if let Some(old) = loads.prescribed.get(&dof) {
                    if *old != v {
                        return Err(CoreError::invalid(
                            field,
                            format!("node {} {name} is already prescribed to {old} (fixed or an earlier entry), got {v}", p.node),
                        ));
                    }
                }
                loads.prescribe(p.node, comp, v);
            }
        }
        for (k, f) in self.forces.iter().enumerate() {
            check(format!("forces[{k}].node"), f.node)?;
            for (comp, name, v) in [
                (UX, "fx", f.fx),
                (UY, "fy", f.fy),
                (THETA, "moment", f.moment),
            ] {
                let field = format!("forces[{k}].{name}");
                if !v.is_finite() {
                    return Err(CoreError::invalid(
                        field,
                        format!("must be finite, got {v}"),
                    ));
                }
                if v != 0.0 {
                    if loads.prescribed.contains_key(&(3 * f.node + comp as u32)) {
                        return Err(CoreError::invalid(
                            field,
                            format!("node {} {name} acts on a fixed or prescribed DOF", f.node),
                        ));
                    }
                    loads.force(f.node, comp, v);
                }
            }
        }
        FrameModel::new(frame, loads)
    }
}

/// The path (`material.radius_um`, `elements[3][1]`) of the JSON value at
/// 1-based `line` and `column` of `text`, by scanning the containers open
/// there; None past the end or inside no container.
pub fn json_path_at(text: &str, line: usize, column: usize) -> Option<String> {
    enum Open {
        Object(Option<String>),
        Array(usize),
    }
    let mut stack: Vec<Open> = Vec::new();
    let (mut l, mut c) = (1, 0);
    let mut chars = text.chars().peekable();
    let mut key: Option<String> = None;
    while let Some(ch) = chars.next() {
        if ch == '\n' {
            l += 1;
            c = 0;
        } else {
            c += 1;
        }
        if l > line || (l == line && c >= column) {
            break;
        }
        match ch {
            '{' => stack.push(Open::Object(None)),
            '[' => stack.push(Open::Array(0)),
            '}' | ']' => {
                stack.pop();
            }
            ',' => {
                if let Some(Open::Array(i)) = stack.last_mut() {
                    *i += 1;
                }
            }
            ':' => {
                if let Some(Open::Object(k)) = stack.last_mut() {
                    *k = key.take();
                }
            }
            '"' => {
                let mut s = String::new();
                while let Some(x) = chars.next() {
                    c += 1;
                    match x {
                        '\\' => {
                            if let Some(y) = chars.next() {
                                c += 1;
                                s.push(y);
                            }
                        }
                        '"' => break,
                        _ => s.push(x),
                    }
                }
                key = Some(s);
            }
            _ => {}
        }
    }
    if stack.is_empty() {
        return None;
    }
    let mut out = String::new();
    for o in &stack {
        match o {
            Open::Object(Some(k)) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Open::Object(None) => {}
            Open::Array(i) => out.push_str(&format!("[{i}]")),
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::json_path_at;

    /// The path of the value at an error's position, through objects,
    /// arrays, strings with escaped quotes and several lines.
    #[test]
    fn json_paths_at_positions() {
        let text = "{\"a\": {\"b\\\"\": [1, [2, 3]]},\n \"c\": [{\"d\": 5}, {\"e\": 6.5}]}";
        let at = |needle: &str| {
            let k = text.find(needle).unwrap();
            let line = text[..k].matches('\n').count() + 1;
            let col = k - text[..k].rfind('\n').map_or(0, |i| i + 1) + 1;
            json_path_at(text, line, col + needle.len() - 1)
        };
        assert_eq!(at("3").as_deref(), Some("a.b\"[1][1]"));
        assert_eq!(at("5").as_deref(), Some("c[0].d"));
        assert_eq!(at("6.5").as_deref(), Some("c[1].e"));
    }
}
