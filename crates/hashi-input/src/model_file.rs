//! The bridge model file (TOML): a bridge generator, the modes to compute and the damping.
//! The generators are `[bridge.continuous_beam]` (below), `[bridge.girder_bridge]` (see
//! [`crate::girder_input`]) and `[bridge.mesh]`, a bridge from a Gmsh mesh (see [`crate::gmsh`]).
//!
//! ```toml
//! title = "Simply supported girder"
//!
//! [bridge.continuous_beam]
//! spans_m = [40.4]
//! elements_per_span = 40
//! mass = "consistent"                 # or "lumped"
//! supports = [{ kind = "pin" }, { kind = "roller" }]
//! # elastomeric: { kind = "elastomeric", translational_n_per_m = [kx, ky, kz],
//! #                rotational_nm_per_rad = [krx, kry, krz] }
//!
//! [bridge.continuous_beam.section]
//! youngs_modulus_pa = 2.06e11
//! shear_modulus_pa = 7.92e10
//! area_m2 = 0.142
//! second_moment_vertical_m4 = 0.212   # I_y: bending in the vertical plane
//! second_moment_lateral_m4 = 2.0      # I_z: bending in the horizontal plane
//! torsion_constant_m4 = 0.0548
//! mass_per_length_kg_per_m = 7550.0
//! rotary_inertia_kg_m2_per_m = 52500.0  # mass moment of inertia about the axis, per length
//!
//! [modes]
//! count = 10            # or up_to_hz = 30.0
//! method = "automatic"  # "dense" or "lanczos"
//!
//! [damping]
//! rayleigh = { modes = [1, 2], ratios = [0.0253, 0.0253] }   # or uniform = 0.02
//! ```

use std::path::Path;

use hashi_core::bridges::{BeamBridge, BeamSupport, ContinuousBeam, GirderBridgeModel};
use hashi_core::eigen::{EigenMethod, ModeSelection};
use hashi_core::fem::{BeamSection, DofMap, MassKind, Model, NodeId};
use hashi_core::interaction::{BeamDeck, Deck, GridDeck, MeshDeck, MeshDeckError};
use hashi_core::modal::ModalDamping;
use serde::Deserialize;

use crate::error::InputError;
use crate::locate::locate;

/// A model file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Free text shown in outputs.
    #[serde(default)]
    pub title: String,
    /// The bridge.
    pub bridge: BridgeInput,
    /// Modes to compute.
    #[serde(default)]
    pub modes: ModesInput,
    /// Damping of the modes.
    pub damping: Option<DampingInput>,
    /// Static load cases (`hashi static`, see [`crate::static_loads`]); other commands ignore them.
    #[serde(default)]
    pub load_cases: Vec<crate::static_loads::LoadCaseInput>,
    /// Factored combinations of the load cases (`hashi static`).
    #[serde(default)]
    pub combinations: Vec<crate::static_loads::CombinationInput>,
}

/// The bridge: one generator (`continuous_beam`, `girder_bridge` or `mesh`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BridgeInput {
    /// A continuous beam along x.
    #[serde(default)]
    pub continuous_beam: Option<ContinuousBeamInput>,
    /// A steel plate-girder bridge with a concrete deck (see [`crate::girder_input`]).
    #[serde(default)]
    pub girder_bridge: Option<crate::girder_input::GirderBridgeInput>,
    /// A bridge from a Gmsh mesh (see [`crate::gmsh`]).
    #[serde(default)]
    pub mesh: Option<crate::gmsh::MeshBridgeInput>,
}

/// A continuous beam as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContinuousBeamInput {
    /// Span lengths (m).
    pub spans_m: Vec<f64>,
    /// Elements per span.
    pub elements_per_span: usize,
    /// Mass discretisation.
    #[serde(default)]
    pub mass: MassInput,
    /// Supports from x = 0: abutment, piers, abutment.
    pub supports: Vec<SupportInput>,
    /// Section and material.
    pub section: SectionInput,
}

/// Mass discretisation as written.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MassInput {
    /// Consistent.
    #[default]
    Consistent,
    /// Lumped.
    Lumped,
}

/// A support as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SupportInput {
    /// Pin (no keys but `kind`).
    Pin(NoKeys),
    /// Roller (no keys but `kind`).
    Roller(NoKeys),
    /// Fixed (no keys but `kind`).
    Fixed(NoKeys),
    /// Elastomeric bearing.
    Elastomeric {
        /// kx, ky, kz (N/m).
        translational_n_per_m: [f64; 3],
        /// krx, kry, krz (N m/rad).
        #[serde(default)]
        rotational_nm_per_rad: [f64; 3],
    },
}

/// The body of a variant that has no keys but its `kind` (`{ kind = "pin" }`,
/// `solver = { kind = "woodbury" }`): any other key is refused with the valid list, as
/// `deny_unknown_fields` refuses unknown keys everywhere else. (Serde ignores extra keys on the
/// unit variants of internally tagged enums; a newtype variant around this type does not.)
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoKeys;

impl<'de> Deserialize<'de> for NoKeys {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct NoKeysVisitor;
        impl<'de> serde::de::Visitor<'de> for NoKeysVisitor {
            type Value = NoKeys;
            fn expecting(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                formatter.write_str("a table with no key but `kind`")
            }
            fn visit_unit<E: serde::de::Error>(self) -> Result<NoKeys, E> {
                Ok(NoKeys)
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<NoKeys, A::Error> {
                match map.next_key::<String>()? {
                    Some(key) => Err(serde::de::Error::unknown_field(&key, &["kind"])),
                    None => Ok(NoKeys),
                }
            }
        }
        deserializer.deserialize_map(NoKeysVisitor)
    }
}

/// A beam section as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionInput {
    /// E (Pa).
    pub youngs_modulus_pa: f64,
    /// G (Pa).
    pub shear_modulus_pa: f64,
    /// A (m²).
    pub area_m2: f64,
    /// I_y (m⁴), vertical bending.
    pub second_moment_vertical_m4: f64,
    /// I_z (m⁴), lateral bending.
    pub second_moment_lateral_m4: f64,
    /// J (m⁴).
    pub torsion_constant_m4: f64,
    /// Mass per length (kg/m).
    pub mass_per_length_kg_per_m: f64,
    /// Rotary inertia per length about the axis (kg m²/m).
    pub rotary_inertia_kg_m2_per_m: f64,
}

/// Modes to compute, as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModesInput {
    /// The lowest `count` modes.
    pub count: Option<usize>,
    /// All modes below this frequency (Hz).
    pub up_to_hz: Option<f64>,
    /// `automatic`, `dense` or `lanczos`.
    #[serde(default)]
    pub method: MethodInput,
}

/// Eigen method as written.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MethodInput {
    /// Dense for small models, Lanczos for large ones.
    #[default]
    Automatic,
    /// Dense.
    Dense,
    /// Lanczos.
    Lanczos,
}

impl From<MethodInput> for EigenMethod {
    fn from(method: MethodInput) -> Self {
        match method {
            MethodInput::Automatic => EigenMethod::Automatic,
            MethodInput::Dense => EigenMethod::Dense,
            MethodInput::Lanczos => EigenMethod::Lanczos,
        }
    }
}

/// Damping as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingInput {
    /// Rayleigh damping from two modes.
    pub rayleigh: Option<RayleighInput>,
    /// The same ratio for all modes.
    pub uniform: Option<f64>,
}

/// Rayleigh damping as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RayleighInput {
    /// The two reference modes (1-based).
    #[serde(default = "default_rayleigh_modes")]
    pub modes: [usize; 2],
    /// Their ratios; one value means h₂ = h₁ (the source's default).
    pub ratios: Vec<f64>,
}

fn default_rayleigh_modes() -> [usize; 2] {
    [1, 2]
}

/// A generated bridge of either kind.
#[derive(Clone, Debug)]
pub enum GeneratedBridge {
    /// From `[bridge.continuous_beam]`.
    Beam(Box<BeamBridge>),
    /// From `[bridge.girder_bridge]`.
    Girder(Box<GirderBridgeModel>),
    /// From `[bridge.mesh]`.
    Mesh(Box<crate::gmsh::MeshBridge>),
}

impl GeneratedBridge {
    /// The finite-element model.
    pub fn model(&self) -> &Model {
        match self {
            GeneratedBridge::Beam(bridge) => &bridge.model,
            GeneratedBridge::Girder(bridge) => &bridge.model,
            GeneratedBridge::Mesh(bridge) => &bridge.model,
        }
    }

    /// x (m) of each bearing line.
    pub fn support_positions(&self) -> &[f64] {
        match self {
            GeneratedBridge::Beam(bridge) => &bridge.support_positions,
            GeneratedBridge::Girder(bridge) => &bridge.support_positions,
            GeneratedBridge::Mesh(bridge) => &bridge.support_positions,
        }
    }

    /// The x range (m) of the deck tyres run on.
    pub fn deck_x_range(&self) -> (f64, f64) {
        match self {
            GeneratedBridge::Beam(bridge) => {
                (bridge.support_positions[0], *bridge.support_positions.last().unwrap_or(&0.0))
            }
            GeneratedBridge::Girder(bridge) => (bridge.deck_x_range[0], bridge.deck_x_range[1]),
            GeneratedBridge::Mesh(bridge) => (bridge.deck_x_range[0], bridge.deck_x_range[1]),
        }
    }

    /// The deck's nodes: the axis nodes of a beam bridge, the deck grid of a girder bridge, the
    /// nodes of a mesh's deck shells (all nodes of a mesh without a deck group); sorted, distinct.
    pub fn deck_nodes(&self) -> Vec<NodeId> {
        let mut nodes: Vec<NodeId> = match self {
            GeneratedBridge::Beam(bridge) => bridge.axis_nodes.clone(),
            GeneratedBridge::Girder(bridge) => bridge.deck_nodes.iter().flatten().copied().collect(),
            GeneratedBridge::Mesh(bridge) if bridge.deck_shells.is_empty() => {
                (0..bridge.model.node_count()).map(NodeId).collect()
            }
            GeneratedBridge::Mesh(bridge) => bridge
                .deck_shells
                .iter()
                .flat_map(|shell| bridge.model.shells[*shell].nodes.as_slice().to_vec())
                .collect(),
        };
        nodes.sort_by_key(|node| node.0);
        nodes.dedup();
        nodes
    }

    /// Indices into the model's shells of the deck elements tyres run on (girder bridges, and
    /// mesh bridges with a deck group); `None` for a beam bridge.
    pub fn deck_shells(&self) -> Option<&[usize]> {
        match self {
            GeneratedBridge::Beam(_) => None,
            GeneratedBridge::Girder(bridge) => Some(&bridge.deck_shells),
            GeneratedBridge::Mesh(bridge) => (!bridge.deck_shells.is_empty()).then_some(bridge.deck_shells.as_slice()),
        }
    }

    /// The deck tyres run on, seen through `shapes` (mass-normalised mode shapes, equations ×
    /// modes, in the numbering of `dofs`); a matrix with no columns gives a deck for its
    /// distribution and nodal weights alone (static loads). A girder bridge's deck is limited to
    /// its carriageway, a mesh's to its `carriageway` if it has one.
    pub fn deck(&self, dofs: &DofMap, shapes: faer::MatRef<'_, f64>) -> Result<Box<dyn Deck>, DeckError> {
        let model = self.model();
        Ok(match self {
            GeneratedBridge::Beam(beam) => {
                let positions: Vec<f64> = beam.axis_nodes.iter().map(|n| model.position(*n)[0]).collect();
                Box::new(BeamDeck::new(&beam.axis_nodes, &positions, dofs, shapes))
            }
            GeneratedBridge::Girder(girder) => Box::new(
                GridDeck::new(&girder.x_stations, &girder.y_stations, &girder.deck_nodes, dofs, shapes)
                    .with_carriageway(girder.carriageway[0], girder.carriageway[1]),
            ),
            GeneratedBridge::Mesh(mesh) => {
                if mesh.deck_shells.is_empty() {
                    return Err(DeckError::NoDeckGroup);
                }
                let deck = MeshDeck::new(model, &mesh.deck_shells, dofs, shapes)?;
                match mesh.carriageway {
                    Some([lower, upper]) => Box::new(deck.with_carriageway(lower, upper)),
                    None => Box::new(deck),
                }
            }
        })
    }

    /// The deck for static loads and probes: [`GeneratedBridge::deck`] without modes (its
    /// distribution and nodal weights alone), on the model's own DOF map.
    pub fn deck_without_modes(&self) -> Result<Box<dyn Deck>, DeckError> {
        let dofs = DofMap::new(self.model())?;
        let no_modes = faer::Mat::<f64>::zeros(dofs.equation_count(), 0);
        self.deck(&dofs, no_modes.as_ref())
    }

    /// Number of bearings on each bearing line (1 for a beam and for a mesh's support group, one
    /// per girder otherwise).
    pub fn bearings_per_line(&self) -> usize {
        match self {
            GeneratedBridge::Beam(_) | GeneratedBridge::Mesh(_) => 1,
            GeneratedBridge::Girder(bridge) => bridge.girder_positions.len(),
        }
    }
}

/// Why a bridge has no deck for tyres (field `bridge.mesh.deck_group`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DeckError {
    /// A mesh bridge without `deck_group`.
    #[error("a transit needs `deck_group`: the shells tyres run on")]
    NoDeckGroup,
    /// The deck group's shells do not make a deck.
    #[error(transparent)]
    Mesh(#[from] MeshDeckError),
    /// The model has no valid DOF map.
    #[error(transparent)]
    Model(#[from] hashi_core::fem::ModelError),
}

/// A validated model file.
#[derive(Clone, Debug)]
pub struct ValidatedModel {
    /// Title.
    pub title: String,
    /// The generated bridge.
    pub bridge: GeneratedBridge,
    /// Modes to compute (`None` if the file does not say).
    pub selection: Option<ModeSelection>,
    /// Method.
    pub method: EigenMethod,
    /// Damping (`None` if the file does not say).
    pub damping: Option<ModalDamping>,
}

/// A file being validated: its path and text, for locating errors.
pub struct Context<'a> {
    /// The file.
    pub file: &'a Path,
    /// Its text.
    pub source: &'a str,
}

impl Context<'_> {
    /// An error at `field` of the file at `path`, located in its text as it is on disk now (for
    /// errors found after validation, when the text is no longer at hand).
    pub fn error_in_file(path: &Path, field: &str, message: impl Into<String>) -> InputError {
        let source = std::fs::read_to_string(path).unwrap_or_default();
        Context { file: path, source: &source }.error(field, message)
    }

    /// An error at `field`, located in the text.
    pub fn error(&self, field: &str, message: impl Into<String>) -> InputError {
        let position = locate(self.source, field);
        InputError {
            file: self.file.to_path_buf(),
            line: position.map(|p| p.0),
            column: position.map(|p| p.1),
            field: Some(field.to_string()),
            message: message.into(),
        }
    }
}

/// Reads and validates a model file.
pub fn load_model_file(path: &Path) -> Result<ValidatedModel, InputError> {
    let source = crate::error::read_input(path)?;
    parse_model_file(path, &source)
}

/// Parses and validates model-file text; `path` is used in error messages.
pub fn parse_model_file(path: &Path, source: &str) -> Result<ValidatedModel, InputError> {
    let file: ModelFile = crate::error::parse_toml(path, source)?;
    let context = Context { file: path, source };
    let (bridge, selection, damping) =
        validate_model_bridge(&context, &file.bridge, &file.modes, file.damping.as_ref())?;
    Ok(ValidatedModel { title: file.title, bridge, selection, method: file.modes.method.into(), damping })
}

/// The validated bridge part of a file: the generated bridge, the mode selection and damping.
pub(crate) type BridgeParts = (BeamBridge, Option<ModeSelection>, Option<ModalDamping>);

/// Validates `[bridge]` (either generator), `[modes]` and `[damping]` of a model file.
pub(crate) fn validate_model_bridge(
    context: &Context<'_>,
    bridge: &BridgeInput,
    modes: &ModesInput,
    damping: Option<&DampingInput>,
) -> Result<(GeneratedBridge, Option<ModeSelection>, Option<ModalDamping>), InputError> {
    if let Some(mesh) = &bridge.mesh {
        if bridge.continuous_beam.is_some() || bridge.girder_bridge.is_some() {
            return Err(context.error("bridge", "give one generator: `continuous_beam`, `girder_bridge` or `mesh`"));
        }
        let generated = crate::gmsh::validate_mesh_bridge(context, mesh)?;
        let (selection, damping) = validate_modes_and_damping(context, modes, damping)?;
        return Ok((GeneratedBridge::Mesh(Box::new(generated)), selection, damping));
    }
    match (&bridge.continuous_beam, &bridge.girder_bridge) {
        (Some(_), Some(_)) => {
            Err(context.error("bridge", "give one generator: `continuous_beam` or `girder_bridge`, not both"))
        }
        (None, Some(girder)) => {
            let generated = crate::girder_input::validate_girder_bridge(context, girder)?;
            let (selection, damping) = validate_modes_and_damping(context, modes, damping)?;
            Ok((GeneratedBridge::Girder(Box::new(generated)), selection, damping))
        }
        _ => {
            let (beam, selection, damping) = validate_bridge(context, bridge, modes, damping)?;
            Ok((GeneratedBridge::Beam(Box::new(beam)), selection, damping))
        }
    }
}

/// Validates `[bridge]`, `[modes]` and `[damping]` (shared by model files and scenarios); the
/// bridge must be a `continuous_beam`.
pub(crate) fn validate_bridge(
    context: &Context<'_>,
    bridge: &BridgeInput,
    modes: &ModesInput,
    damping: Option<&DampingInput>,
) -> Result<BridgeParts, InputError> {
    let Some(beam) = &bridge.continuous_beam else {
        let message = if bridge.girder_bridge.is_some() {
            "`girder_bridge` is not supported here yet (only by `hashi modes`): give `[bridge.continuous_beam]`"
        } else {
            "missing `[bridge.continuous_beam]`"
        };
        return Err(context.error("bridge", message));
    };
    let base = "bridge.continuous_beam";
    let section = &beam.section;
    for (key, value, allow_zero) in [
        ("youngs_modulus_pa", section.youngs_modulus_pa, false),
        ("shear_modulus_pa", section.shear_modulus_pa, false),
        ("area_m2", section.area_m2, false),
        ("second_moment_vertical_m4", section.second_moment_vertical_m4, false),
        ("second_moment_lateral_m4", section.second_moment_lateral_m4, false),
        ("torsion_constant_m4", section.torsion_constant_m4, false),
        // The beam carries the traffic: without mass it has no bending modes to respond with.
        ("mass_per_length_kg_per_m", section.mass_per_length_kg_per_m, false),
        ("rotary_inertia_kg_m2_per_m", section.rotary_inertia_kg_m2_per_m, true),
    ] {
        let valid = value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0));
        if !valid {
            let requirement = if allow_zero { "must be zero or positive" } else { "must be positive" };
            return Err(context.error(&format!("{base}.section.{key}"), format!("{requirement}, got {value}")));
        }
    }
    let supports = beam
        .supports
        .iter()
        .enumerate()
        .map(|(index, support)| match support {
            SupportInput::Pin(_) => Ok(BeamSupport::Pin),
            SupportInput::Roller(_) => Ok(BeamSupport::Roller),
            SupportInput::Fixed(_) => Ok(BeamSupport::Fixed),
            SupportInput::Elastomeric { translational_n_per_m: t, rotational_nm_per_rad: r } => {
                let stiffness = [t[0], t[1], t[2], r[0], r[1], r[2]];
                if stiffness.iter().any(|k| !(k.is_finite() && *k >= 0.0)) {
                    return Err(context.error(
                        &format!("{base}.supports[{index}]"),
                        "spring stiffnesses must be finite and non-negative",
                    ));
                }
                Ok(BeamSupport::Elastomeric { stiffness })
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    // The elements are counted and their memory estimated before anything is allocated.
    let elements = beam.elements_per_span as f64 * beam.spans_m.len() as f64;
    let estimate = crate::limits::assembly_bytes(elements + 1.0, &[(elements, 12)]);
    crate::limits::check_memory(
        estimate,
        &format!("{elements:e} beam elements ({} equations)", 6.0 * (elements + 1.0)),
    )
    .map_err(|message| {
        context.error(&format!("{base}.elements_per_span"), format!("{message}; use fewer elements per span"))
    })?;
    let generator = ContinuousBeam {
        spans: beam.spans_m.clone(),
        section: BeamSection {
            youngs_modulus: section.youngs_modulus_pa,
            shear_modulus: section.shear_modulus_pa,
            area: section.area_m2,
            second_moment_y: section.second_moment_vertical_m4,
            second_moment_z: section.second_moment_lateral_m4,
            torsion_constant: section.torsion_constant_m4,
            mass_per_length: section.mass_per_length_kg_per_m,
            rotary_inertia_per_length: section.rotary_inertia_kg_m2_per_m,
        },
        elements_per_span: beam.elements_per_span,
        supports,
        mass: match beam.mass {
            MassInput::Consistent => MassKind::Consistent,
            MassInput::Lumped => MassKind::Lumped,
        },
    };
    let bridge = generator.build().map_err(|error| {
        let field = error.field.replacen("spans", "spans_m", 1);
        context.error(&format!("{base}.{field}"), error.message)
    })?;
    let (selection, damping) = validate_modes_and_damping(context, modes, damping)?;
    Ok((bridge, selection, damping))
}

/// Validates `[modes]` and `[damping]`.
fn validate_modes_and_damping(
    context: &Context<'_>,
    modes: &ModesInput,
    damping: Option<&DampingInput>,
) -> Result<(Option<ModeSelection>, Option<ModalDamping>), InputError> {
    let selection = match (modes.count, modes.up_to_hz) {
        (Some(_), Some(_)) => return Err(context.error("modes", "give either `count` or `up_to_hz`, not both")),
        (Some(0), None) => return Err(context.error("modes.count", "must be at least 1")),
        (Some(count), None) => Some(ModeSelection::Lowest(count)),
        (None, Some(frequency)) if !(frequency.is_finite() && frequency > 0.0) => {
            return Err(context.error("modes.up_to_hz", format!("must be positive, got {frequency}")));
        }
        (None, Some(frequency)) => Some(ModeSelection::UpToFrequency(frequency)),
        (None, None) => None,
    };
    let damping = match damping {
        None => None,
        Some(DampingInput { rayleigh: Some(_), uniform: Some(_) }) => {
            return Err(context.error("damping", "give either `rayleigh` or `uniform`, not both"));
        }
        Some(DampingInput { rayleigh: Some(rayleigh), .. }) => {
            let ratios = match rayleigh.ratios.as_slice() {
                [h] => [*h, *h],
                [h1, h2] => [*h1, *h2],
                _ => return Err(context.error("damping.rayleigh.ratios", "give one ratio (h2 = h1) or two")),
            };
            if ratios.iter().any(|h| !(h.is_finite() && *h >= 0.0 && *h < 1.0)) {
                return Err(context.error("damping.rayleigh.ratios", "damping ratios must be in [0, 1)"));
            }
            if rayleigh.modes[0] == 0 || rayleigh.modes[1] == 0 || rayleigh.modes[0] == rayleigh.modes[1] {
                return Err(context.error("damping.rayleigh.modes", "two distinct 1-based mode numbers are needed"));
            }
            Some(ModalDamping::Rayleigh { modes: rayleigh.modes, ratios })
        }
        Some(DampingInput { uniform: Some(ratio), .. }) => {
            if !(ratio.is_finite() && *ratio >= 0.0 && *ratio < 1.0) {
                return Err(context.error("damping.uniform", "damping ratio must be in [0, 1)"));
            }
            Some(ModalDamping::Uniform(*ratio))
        }
        Some(_) => return Err(context.error("damping", "give `rayleigh` or `uniform`")),
    };
    Ok((selection, damping))
}
