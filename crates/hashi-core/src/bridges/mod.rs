//! Parametric bridge generators: a few parameters in, a [`Model`] out.
//!
//! [`ContinuousBeam`]: a straight continuous beam along global x, starting at x = 0, with one
//! support line at each abutment and pier. Support kinds (global DOFs restrained):
//!
//! | kind | ux | uy | uz | rx | ry | rz |
//! |---|---|---|---|---|---|---|
//! | pin | fixed | fixed | fixed | fixed | free | free |
//! | roller | free | fixed | fixed | fixed | free | free |
//! | fixed | fixed | fixed | fixed | fixed | fixed | fixed |
//! | elastomeric | six springs to a fixed ground node (the source's double node) |
//!
//! [`Grillage`]: a flat grid of beams in the x-y plane (longitudinal girders, transverse beams,
//! optional diagonals), simply supported along its two ends; used for benchmarks and as a
//! grillage-analogy deck model.
//!
//! [`GirderBridge`] (in `girder/`): steel plate girders under a concrete deck of flat shells,
//! with cross beams, rails and bearings per girder; see its module documentation.
//!
//! Pins and rollers restrain the twist rx: a bearing line of a real bridge has two or more
//! bearings across its width, which a single beam line represents as a torsional restraint.

mod girder;

pub use girder::{
    Bearing, Brackets, CrossBeams, Deck, EndBlockKind, EndBlocks, EndThickening, Fidelity, GirderBridge,
    GirderBridgeModel, Girders, Material, MeshDensity, OutputPoint, Pavement, PlateGirderSection, Rail, RailSection,
    Stiffeners, Stringer,
};

use crate::fem::{BeamSection, DofSet, MassKind, Model, NodeId, SpringAxes, SpringLink};

/// Support of a bearing line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BeamSupport {
    /// Fixed translations and twist; bending rotations free.
    Pin,
    /// As a pin but free to slide along the bridge (ux).
    Roller,
    /// All six DOFs fixed.
    Fixed,
    /// Six springs (N/m, N m/rad; global axes) to a fixed ground node at the same point.
    Elastomeric {
        /// (kx, ky, kz, krx, kry, krz).
        stiffness: [f64; 6],
    },
}

/// Why a generator's parameters are invalid; `field` names the parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct GeneratorError {
    /// The parameter at fault (e.g. `spans[1]`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> GeneratorError {
    GeneratorError { field: field.into(), message: message.into() }
}

/// A continuous beam bridge.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuousBeam {
    /// Span lengths (m), from x = 0 in the direction of +x.
    pub spans: Vec<f64>,
    /// Section and material (uniform along the bridge).
    pub section: BeamSection,
    /// Beam elements per span.
    pub elements_per_span: usize,
    /// One support per bearing line: abutment, piers, abutment (spans + 1 entries).
    pub supports: Vec<BeamSupport>,
    /// Mass discretisation.
    pub mass: MassKind,
}

/// A generated beam bridge: the model and where things are in it.
#[derive(Clone, Debug)]
pub struct BeamBridge {
    /// The finite-element model.
    pub model: Model,
    /// Nodes along the beam axis, in order of x.
    pub axis_nodes: Vec<NodeId>,
    /// The axis node at each bearing line.
    pub support_nodes: Vec<NodeId>,
    /// x (m) of each bearing line.
    pub support_positions: Vec<f64>,
}

impl ContinuousBeam {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), GeneratorError> {
        if self.spans.is_empty() {
            return Err(invalid("spans", "at least one span is needed"));
        }
        for (index, span) in self.spans.iter().enumerate() {
            if !(span.is_finite() && *span > 0.0) {
                return Err(invalid(format!("spans[{index}]"), format!("span length must be positive, got {span}")));
            }
        }
        if self.elements_per_span == 0 {
            return Err(invalid("elements_per_span", "must be at least 1"));
        }
        if self.supports.len() != self.spans.len() + 1 {
            return Err(invalid(
                "supports",
                format!(
                    "{} spans need {} supports (abutments and piers), got {}",
                    self.spans.len(),
                    self.spans.len() + 1,
                    self.supports.len()
                ),
            ));
        }
        for (index, support) in self.supports.iter().enumerate() {
            if let BeamSupport::Elastomeric { stiffness } = support
                && stiffness.iter().any(|k| !(k.is_finite() && *k >= 0.0))
            {
                return Err(invalid(
                    format!("supports[{index}].stiffness"),
                    "spring stiffnesses must be finite and non-negative",
                ));
            }
        }
        self.section.validate(crate::fem::Entity::Beam(0)).map_err(|error| invalid("section", error.to_string()))?;
        Ok(())
    }

    /// Builds the model.
    pub fn build(&self) -> Result<BeamBridge, GeneratorError> {
        self.validate()?;
        let mut model = Model::new();
        let mut axis_nodes = Vec::new();
        let mut support_nodes = Vec::new();
        let mut support_positions = Vec::new();
        let mut x = 0.0;
        axis_nodes.push(model.add_node([0.0, 0.0, 0.0]));
        support_nodes.push(axis_nodes[0]);
        support_positions.push(0.0);
        for span in &self.spans {
            let step = span / self.elements_per_span as f64;
            for element in 1..=self.elements_per_span {
                let position = if element == self.elements_per_span { x + span } else { x + step * element as f64 };
                let node = model.add_node([position, 0.0, 0.0]);
                let previous = axis_nodes[axis_nodes.len() - 1];
                model.add_beam([previous, node], self.section, [0.0, 0.0, 1.0], self.mass);
                axis_nodes.push(node);
            }
            x += span;
            support_nodes.push(axis_nodes[axis_nodes.len() - 1]);
            support_positions.push(x);
        }
        for (support, node) in self.supports.iter().zip(&support_nodes) {
            let translations_and_twist = DofSet([true, true, true, true, false, false]);
            match support {
                BeamSupport::Pin => {
                    model.add_support(*node, translations_and_twist);
                }
                BeamSupport::Roller => {
                    model.add_support(*node, DofSet([false, true, true, true, false, false]));
                }
                BeamSupport::Fixed => {
                    model.add_support(*node, DofSet::ALL);
                }
                BeamSupport::Elastomeric { stiffness } => {
                    let ground = model.add_node(model.position(*node));
                    model.add_support(ground, DofSet::ALL);
                    model.springs.push(SpringLink {
                        nodes: [ground, *node],
                        stiffness: *stiffness,
                        axes: SpringAxes::Global,
                    });
                }
            }
        }
        Ok(BeamBridge { model, axis_nodes, support_nodes, support_positions })
    }
}

/// A flat grillage in the x-y plane, simply supported at x = 0 and x = `length`.
///
/// Nodes form a grid of `longitudinal_divisions + 1` by `transverse_divisions + 1`; beams join
/// neighbours along x (`longitudinal`), along y (`transverse`) and, if given, one diagonal per
/// cell (`diagonal`). Supports: every node on x = 0 has uz fixed, every node on x = `length` has
/// uz fixed; the corner node (0, 0) also fixes ux and uy, and the corner (0, width) fixes ux, so
/// no rigid-body motion remains.
#[derive(Clone, Debug, PartialEq)]
pub struct Grillage {
    /// Length along x (m).
    pub length: f64,
    /// Width along y (m).
    pub width: f64,
    /// Cells along x.
    pub longitudinal_divisions: usize,
    /// Cells along y.
    pub transverse_divisions: usize,
    /// Section of the beams along x.
    pub longitudinal: BeamSection,
    /// Section of the beams along y.
    pub transverse: BeamSection,
    /// Section of the cell diagonals, if any.
    pub diagonal: Option<BeamSection>,
    /// Mass discretisation.
    pub mass: MassKind,
}

impl Grillage {
    /// Builds the model; the error names the field.
    pub fn build(&self) -> Result<Model, GeneratorError> {
        for (field, value) in [("length", self.length), ("width", self.width)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(field, format!("must be positive, got {value}")));
            }
        }
        if self.longitudinal_divisions == 0 || self.transverse_divisions == 0 {
            return Err(invalid("divisions", "at least one cell in each direction"));
        }
        let (nx, ny) = (self.longitudinal_divisions + 1, self.transverse_divisions + 1);
        let mut model = Model::new();
        for i in 0..nx {
            for j in 0..ny {
                let x = self.length * i as f64 / self.longitudinal_divisions as f64;
                let y = self.width * j as f64 / self.transverse_divisions as f64;
                model.add_node([x, y, 0.0]);
            }
        }
        let node = |i: usize, j: usize| NodeId(i * ny + j);
        let up = [0.0, 0.0, 1.0];
        for i in 0..nx {
            for j in 0..ny {
                if i + 1 < nx {
                    model.add_beam([node(i, j), node(i + 1, j)], self.longitudinal, up, self.mass);
                }
                if j + 1 < ny {
                    model.add_beam([node(i, j), node(i, j + 1)], self.transverse, up, self.mass);
                }
                if let Some(diagonal) = self.diagonal
                    && i + 1 < nx
                    && j + 1 < ny
                {
                    model.add_beam([node(i, j), node(i + 1, j + 1)], diagonal, up, self.mass);
                }
            }
        }
        for j in 0..ny {
            for i in [0, nx - 1] {
                let mut fixed = DofSet::of(&[crate::fem::Dof::TranslationZ]);
                if i == 0 && j == 0 {
                    fixed = DofSet([true, true, true, false, false, false]);
                } else if i == 0 && j == ny - 1 {
                    fixed = DofSet([true, false, true, false, false, false]);
                }
                model.add_support(node(i, j), fixed);
            }
        }
        Ok(model)
    }
}
