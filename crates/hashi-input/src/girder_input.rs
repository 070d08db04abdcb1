//! `[bridge.girder_bridge]` of a model file: a steel plate-girder bridge with a concrete deck
//! (see `hashi_core::bridges::GirderBridge` for the model it generates).
//!
//! ```toml
//! [bridge.girder_bridge]
//! spans_m = [40.4]
//! fidelity = "plane"                      # or "full" (webs, flanges, cross-beam webs, parapets as shells)
//! mass = "consistent"                     # or "lumped"
//! carriageway_y_m = [-4.0, 4.0]           # optional; the whole deck if absent
//! bearings = [{ kind = "pin" }, { kind = "roller" }]
//! # elastomeric: { kind = "elastomeric", translational_n_per_m = [kx, ky, kz],
//! #                rotational_nm_per_rad = [krx, kry, krz] }   (per bearing, global axes)
//! steel = { youngs_modulus_pa = 2.06e11, poisson_ratio = 0.3, density_kg_per_m3 = 7850.0 }
//! concrete = { youngs_modulus_pa = 2.94e10, poisson_ratio = 0.2, density_kg_per_m3 = 2500.0 }
//! mesh = { element_length_m = 2.0, element_width_m = 0.7, web_elements = 4 }   # web_elements: full only
//!
//! [bridge.girder_bridge.deck]
//! width_m = 8.6
//! thickness_m = 0.2
//! end_thickening = { thickness_m = 0.3, length_m = 2.0 }            # optional
//! pavement = { thickness_m = 0.075, density_kg_per_m3 = 2300.0 }     # optional, mass only
//! additional_mass_kg_per_m2 = 0.0
//!
//! [bridge.girder_bridge.girders]
//! positions_y_m = [-2.65, 0.0, 2.65]
//! additional_mass_kg_per_m = 0.0
//! stiffeners = { width_m = 0.18, thickness_m = 0.016 }    # optional: pairs at bearings and cross beams
//! sections = [{ web_height_m = 2.0, web_thickness_m = 0.011, top_flange_width_m = 0.4,
//!               top_flange_thickness_m = 0.022, bottom_flange_width_m = 0.5,
//!               bottom_flange_thickness_m = 0.03 }]       # one, or one per span
//!
//! [[bridge.girder_bridge.cross_beams]]
//! positions_x_m = [0.0, 20.2, 40.4]
//! top_below_deck_m = 0.3
//! section = { web_height_m = 1.0, ... }
//!
//! [[bridge.girder_bridge.rails]]
//! y_m = 4.1
//! rectangle = { width_m = 0.3, height_m = 0.9 }   # or mass_only_kg_per_m = 50.0,
//!                                                 # or beam = { ...section..., centroid_height_m }
//!
//! [[bridge.girder_bridge.brackets]]              # optional: beams under the cantilevers
//! positions_x_m = [0.0, 20.2, 40.4]              # stations (usually the cross beams')
//! tips_y_m = [-4.3, 4.3]                          # beyond the outer girders, on the deck
//! top_below_deck_m = 0.0
//! section = { web_height_m = 0.5, ... }
//!
//! [[bridge.girder_bridge.stringers]]             # optional: eccentric beams along x
//! y_m = 0.0
//! top_below_deck_m = 0.0
//! section = { web_height_m = 0.4, ... }
//!
//! [bridge.girder_bridge.end_blocks]              # optional: RC blocks round cross beams
//! kind = "wg"          # "wo" (none), "wr" (ends and piers), "wg" (ends, between the girders),
//!                      # "wb" (ends, up to the brackets' tips)
//! thickness_m = 0.5
//!
//! [[bridge.girder_bridge.output_points]]
//! name = "V2"
//! x_m = 26.5
//! y_m = 0.0
//! height_m = 0.0      # above the deck's mid-surface (negative below)
//! ```

use hashi_core::bridges::{
    Bearing, Brackets, CrossBeams, Deck, EndBlockKind, EndBlocks, EndThickening, Fidelity, GirderBridge,
    GirderBridgeModel, Girders, Material, MeshDensity, OutputPoint, Pavement, PlateGirderSection, Rail, RailSection,
    Stiffeners, Stringer,
};
use hashi_core::fem::{BeamSection, MassKind};
use serde::Deserialize;

use crate::error::InputError;
use crate::model_file::{Context, MassInput, SectionInput, SupportInput};

/// A girder bridge as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GirderBridgeInput {
    /// Span lengths (m).
    pub spans_m: Vec<f64>,
    /// Fidelity.
    #[serde(default)]
    pub fidelity: FidelityInput,
    /// Mass discretisation.
    #[serde(default)]
    pub mass: MassInput,
    /// Carriageway [y_min, y_max] (m).
    pub carriageway_y_m: Option<[f64; 2]>,
    /// One bearing kind per bearing line (pin, roller or elastomeric; `fixed` is refused).
    pub bearings: Vec<SupportInput>,
    /// Girder steel.
    pub steel: MaterialInput,
    /// Deck concrete.
    pub concrete: MaterialInput,
    /// Mesh density.
    pub mesh: MeshInput,
    /// Deck.
    pub deck: DeckInput,
    /// Main girders.
    pub girders: GirdersInput,
    /// Cross-beam groups.
    #[serde(default)]
    pub cross_beams: Vec<CrossBeamsInput>,
    /// Rails and parapets.
    #[serde(default)]
    pub rails: Vec<RailInput>,
    /// Bracket groups under the cantilevers.
    #[serde(default)]
    pub brackets: Vec<BracketsInput>,
    /// Longitudinal stringers.
    #[serde(default)]
    pub stringers: Vec<StringerInput>,
    /// RC blocks round the end (and pier) cross beams; none if absent.
    pub end_blocks: Option<EndBlocksInput>,
    /// Named output points.
    #[serde(default)]
    pub output_points: Vec<OutputPointInput>,
}

/// Fidelity as written.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FidelityInput {
    /// Deck shells, eccentric beams.
    #[default]
    Plane,
    /// Shells for the deck, webs, flanges, cross-beam webs, parapets and blocks.
    Full,
}

/// A bracket group as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BracketsInput {
    /// Stations x (m).
    pub positions_x_m: Vec<f64>,
    /// Tip y of each bracket (m), beyond an outer girder.
    pub tips_y_m: Vec<f64>,
    /// Section.
    pub section: PlateSectionInput,
    /// Deck soffit to the top of the bracket (m).
    #[serde(default)]
    pub top_below_deck_m: f64,
    /// Added mass per length (kg/m).
    #[serde(default)]
    pub additional_mass_kg_per_m: f64,
}

/// A stringer as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StringerInput {
    /// y (m).
    pub y_m: f64,
    /// Section.
    pub section: PlateSectionInput,
    /// Deck soffit to the top of the stringer (m).
    #[serde(default)]
    pub top_below_deck_m: f64,
    /// Added mass per length (kg/m).
    #[serde(default)]
    pub additional_mass_kg_per_m: f64,
}

/// Which cross beams RC blocks encase, by the source's names (with descriptive aliases).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndBlockKindInput {
    /// No blocks.
    #[serde(alias = "none")]
    Wo,
    /// End and pier cross beams, between the girders.
    #[serde(alias = "ends_and_piers")]
    Wr,
    /// End cross beams, between the girders.
    #[serde(alias = "between_girders")]
    Wg,
    /// End cross beams and brackets, up to the brackets' tips.
    #[serde(alias = "up_to_brackets")]
    Wb,
}

/// End blocks as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndBlocksInput {
    /// Which cross beams.
    pub kind: EndBlockKindInput,
    /// Thickness along the bridge (m); needed unless `kind = "wo"`, refused with it.
    pub thickness_m: Option<f64>,
}

/// A material as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialInput {
    /// E (Pa).
    pub youngs_modulus_pa: f64,
    /// ν.
    pub poisson_ratio: f64,
    /// ρ (kg/m³).
    pub density_kg_per_m3: f64,
}

/// Mesh density as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshInput {
    /// Largest element length along x (m).
    pub element_length_m: f64,
    /// Largest element width along y (m).
    pub element_width_m: f64,
    /// Full fidelity: elements over the girder web's depth (at least).
    #[serde(default = "default_web_elements")]
    pub web_elements: usize,
}

fn default_web_elements() -> usize {
    MeshDensity::DEFAULT_WEB_ELEMENTS
}

/// The deck as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeckInput {
    /// Width (m).
    pub width_m: f64,
    /// Nominal thickness (m).
    pub thickness_m: f64,
    /// Thickening at the ends.
    pub end_thickening: Option<EndThickeningInput>,
    /// Pavement.
    pub pavement: Option<PavementInput>,
    /// Added mass per area (kg/m²).
    #[serde(default)]
    pub additional_mass_kg_per_m2: f64,
}

/// End thickening as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndThickeningInput {
    /// Thickness (m).
    pub thickness_m: f64,
    /// Length from each end (m).
    pub length_m: f64,
}

/// Pavement as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PavementInput {
    /// Thickness (m).
    pub thickness_m: f64,
    /// Density (kg/m³).
    pub density_kg_per_m3: f64,
}

/// Girders as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GirdersInput {
    /// y of each girder (m), increasing.
    pub positions_y_m: Vec<f64>,
    /// One section, or one per span.
    pub sections: Vec<PlateSectionInput>,
    /// Added mass per length (kg/m).
    #[serde(default)]
    pub additional_mass_kg_per_m: f64,
    /// Web stiffener pairs at bearing lines and cross beams.
    pub stiffeners: Option<StiffenersInput>,
}

/// A stiffener pair as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffenersInput {
    /// Width of each plate out from the web (m).
    pub width_m: f64,
    /// Thickness of each plate (m).
    pub thickness_m: f64,
}

/// A plate I-section as written (m).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlateSectionInput {
    /// Web height (m).
    pub web_height_m: f64,
    /// Web thickness (m).
    pub web_thickness_m: f64,
    /// Top flange width (m).
    pub top_flange_width_m: f64,
    /// Top flange thickness (m).
    pub top_flange_thickness_m: f64,
    /// Bottom flange width (m).
    pub bottom_flange_width_m: f64,
    /// Bottom flange thickness (m).
    pub bottom_flange_thickness_m: f64,
}

impl From<PlateSectionInput> for PlateGirderSection {
    fn from(input: PlateSectionInput) -> Self {
        PlateGirderSection {
            web_height: input.web_height_m,
            web_thickness: input.web_thickness_m,
            top_flange_width: input.top_flange_width_m,
            top_flange_thickness: input.top_flange_thickness_m,
            bottom_flange_width: input.bottom_flange_width_m,
            bottom_flange_thickness: input.bottom_flange_thickness_m,
        }
    }
}

/// A cross-beam group as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossBeamsInput {
    /// x of each cross beam (m).
    pub positions_x_m: Vec<f64>,
    /// Section.
    pub section: PlateSectionInput,
    /// Deck soffit to the top of the cross beam (m).
    #[serde(default)]
    pub top_below_deck_m: f64,
    /// Added mass per length (kg/m).
    #[serde(default)]
    pub additional_mass_kg_per_m: f64,
}

/// A rail as written: exactly one of `rectangle`, `beam`, `mass_only_kg_per_m`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailInput {
    /// y (m).
    pub y_m: f64,
    /// A concrete rectangle on the deck.
    pub rectangle: Option<RectangleInput>,
    /// A general beam section.
    pub beam: Option<RailBeamInput>,
    /// Mass only (kg/m).
    pub mass_only_kg_per_m: Option<f64>,
}

/// A rectangular parapet as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectangleInput {
    /// Width (m).
    pub width_m: f64,
    /// Height above the deck's top (m).
    pub height_m: f64,
}

/// A rail beam as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailBeamInput {
    /// Section.
    pub section: SectionInput,
    /// Centroid above the deck's mid-surface (m).
    pub centroid_height_m: f64,
}

/// An output point as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputPointInput {
    /// Name.
    pub name: String,
    /// x (m).
    pub x_m: f64,
    /// y (m).
    pub y_m: f64,
    /// Height above the deck's mid-surface (m).
    #[serde(default)]
    pub height_m: f64,
}

fn material(input: &MaterialInput) -> Material {
    Material {
        youngs_modulus: input.youngs_modulus_pa,
        poisson_ratio: input.poisson_ratio,
        density: input.density_kg_per_m3,
    }
}

/// The file's name of a generator field (`girders.positions_y[1]` → `girders.positions_y_m[1]`).
fn file_field(field: &str) -> String {
    let mut parts = Vec::new();
    let segments: Vec<&str> = field.split('.').collect();
    for (index, segment) in segments.iter().enumerate() {
        let (name, suffix) = match segment.find('[') {
            Some(open) => (&segment[..open], &segment[open..]),
            None => (*segment, ""),
        };
        let in_rail = segments.first().is_some_and(|first| first.starts_with("rails"));
        let mapped = match name {
            "stiffness" => continue,
            "spans"
            | "positions_y"
            | "positions_x"
            | "width"
            | "thickness"
            | "length"
            | "height"
            | "x"
            | "y"
            | "web_height"
            | "web_thickness"
            | "top_flange_width"
            | "top_flange_thickness"
            | "bottom_flange_width"
            | "bottom_flange_thickness"
            | "element_length"
            | "element_width"
            | "top_below_deck"
            | "tips_y"
            | "centroid_height" => {
                if in_rail && index == 1 && (name == "width" || name == "height") {
                    parts.push("rectangle".to_string());
                }
                format!("{name}_m")
            }
            "youngs_modulus" => "youngs_modulus_pa".to_string(),
            "density" => "density_kg_per_m3".to_string(),
            "additional_mass_per_area" => "additional_mass_kg_per_m2".to_string(),
            "additional_mass_per_length" => "additional_mass_kg_per_m".to_string(),
            "mass_per_length" => "mass_only_kg_per_m".to_string(),
            "carriageway" => "carriageway_y_m".to_string(),
            other => other.to_string(),
        };
        parts.push(format!("{mapped}{suffix}"));
    }
    parts.join(".")
}

/// Validates `[bridge.girder_bridge]` and builds the model; errors name the file's field.
pub(crate) fn validate_girder_bridge(
    context: &Context<'_>,
    input: &GirderBridgeInput,
) -> Result<GirderBridgeModel, InputError> {
    let base = "bridge.girder_bridge";
    // The deck and the girders carry the traffic: without mass they have no modes to respond with.
    for (material, density) in
        [("steel", input.steel.density_kg_per_m3), ("concrete", input.concrete.density_kg_per_m3)]
    {
        if !(density.is_finite() && density > 0.0) {
            return Err(context.error(
                &format!("{base}.{material}.density_kg_per_m3"),
                format!("must be positive (the {material} carries the traffic), got {density}"),
            ));
        }
    }
    // The shells are counted and their memory estimated before anything is allocated: the deck
    // grid, and in full fidelity each girder's web and flanges (a lower bound of the model).
    let density = &input.mesh;
    if density.element_length_m > 0.0 && density.element_width_m > 0.0 {
        let length: f64 = input.spans_m.iter().map(|span| span.abs()).sum();
        let along = (length / density.element_length_m).ceil();
        let mut across = (input.deck.width_m.abs() / density.element_width_m).ceil()
            + input.girders.positions_y_m.len() as f64 * (density.web_elements as f64 + 4.0);
        // In full fidelity a rectangular parapet is a wall of shells in rows of about the web's
        // element size (a parapet 4e9 m high used to be meshed for minutes before any check).
        if let (FidelityInput::Full, Some(section)) = (input.fidelity, input.girders.sections.first()) {
            let depth = section.top_flange_thickness_m.abs() / 2.0
                + section.web_height_m.abs()
                + section.bottom_flange_thickness_m.abs() / 2.0;
            let row = depth / density.web_elements.max(1) as f64;
            for rail in &input.rails {
                if let Some(rectangle) = &rail.rectangle
                    && row > 0.0
                {
                    across += ((input.deck.thickness_m.abs() / 2.0 + rectangle.height_m.abs()) / row).ceil();
                }
            }
        }
        let shells = along * across;
        let estimate = crate::limits::assembly_bytes(shells, &[(shells, 24)]);
        crate::limits::check_memory(estimate, &format!("about {shells:e} shell elements")).map_err(|message| {
            context.error(&format!("{base}.mesh.element_length_m"), format!("{message}; use larger elements"))
        })?;
    }
    if let Some(EndBlocksInput { kind: EndBlockKindInput::Wo, thickness_m: Some(_) }) = input.end_blocks {
        return Err(context.error(
            &format!("{base}.end_blocks.thickness_m"),
            "kind `wo` has no end blocks, so no thickness: remove `thickness_m` or choose wr, wg or wb",
        ));
    }
    let bearings = input
        .bearings
        .iter()
        .enumerate()
        .map(|(index, bearing)| match bearing {
            SupportInput::Pin(_) => Ok(Bearing::Pin),
            SupportInput::Roller(_) => Ok(Bearing::Roller),
            SupportInput::Fixed(_) => Err(context.error(
                &format!("{base}.bearings[{index}]"),
                "a girder bridge's bearings are `pin`, `roller` or `elastomeric`",
            )),
            SupportInput::Elastomeric { translational_n_per_m: t, rotational_nm_per_rad: r } => {
                Ok(Bearing::Elastomeric { stiffness: [t[0], t[1], t[2], r[0], r[1], r[2]] })
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut rails = Vec::new();
    for (index, rail) in input.rails.iter().enumerate() {
        let section = match (&rail.rectangle, &rail.beam, rail.mass_only_kg_per_m) {
            (Some(rectangle), None, None) => {
                RailSection::Rectangle { width: rectangle.width_m, height: rectangle.height_m }
            }
            (None, Some(beam), None) => {
                let s = &beam.section;
                RailSection::Beam {
                    section: BeamSection {
                        youngs_modulus: s.youngs_modulus_pa,
                        shear_modulus: s.shear_modulus_pa,
                        area: s.area_m2,
                        second_moment_y: s.second_moment_vertical_m4,
                        second_moment_z: s.second_moment_lateral_m4,
                        torsion_constant: s.torsion_constant_m4,
                        mass_per_length: s.mass_per_length_kg_per_m,
                        rotary_inertia_per_length: s.rotary_inertia_kg_m2_per_m,
                    },
                    centroid_height: beam.centroid_height_m,
                }
            }
            (None, None, Some(mass_per_length)) => RailSection::MassOnly { mass_per_length },
            _ => {
                return Err(context.error(
                    &format!("{base}.rails[{index}]"),
                    "give exactly one of `rectangle`, `beam` or `mass_only_kg_per_m`",
                ));
            }
        };
        rails.push(Rail { y: rail.y_m, section });
    }
    let deck = &input.deck;
    let generator = GirderBridge {
        spans: input.spans_m.clone(),
        steel: material(&input.steel),
        concrete: material(&input.concrete),
        deck: Deck {
            width: deck.width_m,
            thickness: deck.thickness_m,
            end_thickening: deck.end_thickening.map(|t| EndThickening { thickness: t.thickness_m, length: t.length_m }),
            pavement: deck.pavement.map(|p| Pavement { thickness: p.thickness_m, density: p.density_kg_per_m3 }),
            additional_mass_per_area: deck.additional_mass_kg_per_m2,
        },
        girders: Girders {
            positions_y: input.girders.positions_y_m.clone(),
            sections: input.girders.sections.iter().map(|s| (*s).into()).collect(),
            additional_mass_per_length: input.girders.additional_mass_kg_per_m,
            stiffeners: input
                .girders
                .stiffeners
                .map(|stiffeners| Stiffeners { width: stiffeners.width_m, thickness: stiffeners.thickness_m }),
        },
        cross_beams: input
            .cross_beams
            .iter()
            .map(|group| CrossBeams {
                positions_x: group.positions_x_m.clone(),
                section: group.section.into(),
                top_below_deck: group.top_below_deck_m,
                additional_mass_per_length: group.additional_mass_kg_per_m,
            })
            .collect(),
        rails,
        bearings,
        carriageway: input.carriageway_y_m,
        brackets: input
            .brackets
            .iter()
            .map(|group| Brackets {
                positions_x: group.positions_x_m.clone(),
                tips_y: group.tips_y_m.clone(),
                section: group.section.into(),
                top_below_deck: group.top_below_deck_m,
                additional_mass_per_length: group.additional_mass_kg_per_m,
            })
            .collect(),
        stringers: input
            .stringers
            .iter()
            .map(|stringer| Stringer {
                y: stringer.y_m,
                section: stringer.section.into(),
                top_below_deck: stringer.top_below_deck_m,
                additional_mass_per_length: stringer.additional_mass_kg_per_m,
            })
            .collect(),
        end_blocks: input.end_blocks.map_or(EndBlocks { kind: EndBlockKind::None, thickness: 0.0 }, |blocks| {
            EndBlocks {
                kind: match blocks.kind {
                    EndBlockKindInput::Wo => EndBlockKind::None,
                    EndBlockKindInput::Wr => EndBlockKind::EndsAndPiers,
                    EndBlockKindInput::Wg => EndBlockKind::BetweenGirders,
                    EndBlockKindInput::Wb => EndBlockKind::UpToBrackets,
                },
                thickness: blocks.thickness_m.unwrap_or(0.0),
            }
        }),
        mesh: MeshDensity {
            element_length: input.mesh.element_length_m,
            element_width: input.mesh.element_width_m,
            web_elements: input.mesh.web_elements,
        },
        mass: match input.mass {
            MassInput::Consistent => MassKind::Consistent,
            MassInput::Lumped => MassKind::Lumped,
        },
        fidelity: match input.fidelity {
            FidelityInput::Plane => Fidelity::Plane,
            FidelityInput::Full => Fidelity::Full,
        },
        output_points: input
            .output_points
            .iter()
            .map(|point| OutputPoint { name: point.name.clone(), x: point.x_m, y: point.y_m, height: point.height_m })
            .collect(),
    };
    generator.build().map_err(|error| context.error(&format!("{base}.{}", file_field(&error.field)), error.message))
}

#[cfg(test)]
mod tests {
    use super::file_field;
    use crate::model_file::parse_model_file;

    /// A small full-fidelity bridge with brackets, a stringer and WB blocks.
    const FULL: &str = r#"
[bridge.girder_bridge]
spans_m = [12.0]
fidelity = "full"
bearings = [{ kind = "pin" }, { kind = "roller" }]
steel = { youngs_modulus_pa = 2.0e11, poisson_ratio = 0.3, density_kg_per_m3 = 7850.0 }
concrete = { youngs_modulus_pa = 3.0e10, poisson_ratio = 0.2, density_kg_per_m3 = 2500.0 }
mesh = { element_length_m = 3.0, element_width_m = 1.0, web_elements = 3 }

[bridge.girder_bridge.deck]
width_m = 8.0
thickness_m = 0.2

[bridge.girder_bridge.girders]
positions_y_m = [-2.0, 2.0]
stiffeners = { width_m = 0.15, thickness_m = 0.012 }
sections = [{ web_height_m = 1.0, web_thickness_m = 0.01, top_flange_width_m = 0.3, top_flange_thickness_m = 0.02, bottom_flange_width_m = 0.3, bottom_flange_thickness_m = 0.02 }]

[[bridge.girder_bridge.cross_beams]]
positions_x_m = [0.0, 6.0, 12.0]
top_below_deck_m = 0.1
section = { web_height_m = 0.5, web_thickness_m = 0.008, top_flange_width_m = 0.2, top_flange_thickness_m = 0.01, bottom_flange_width_m = 0.2, bottom_flange_thickness_m = 0.01 }

[[bridge.girder_bridge.brackets]]
positions_x_m = [0.0, 6.0, 12.0]
tips_y_m = [-3.5, 3.5]
section = { web_height_m = 0.3, web_thickness_m = 0.008, top_flange_width_m = 0.15, top_flange_thickness_m = 0.01, bottom_flange_width_m = 0.15, bottom_flange_thickness_m = 0.01 }

[[bridge.girder_bridge.stringers]]
y_m = 0.0
section = { web_height_m = 0.3, web_thickness_m = 0.008, top_flange_width_m = 0.15, top_flange_thickness_m = 0.01, bottom_flange_width_m = 0.15, bottom_flange_thickness_m = 0.01 }

[bridge.girder_bridge.end_blocks]
kind = "wb"
thickness_m = 0.5

[modes]
count = 4
"#;

    fn error_of(source: &str) -> crate::error::InputError {
        match parse_model_file(std::path::Path::new("bridge.toml"), source) {
            Ok(_) => panic!("the file should be refused"),
            Err(error) => error,
        }
    }

    #[test]
    fn full_fidelity_file_with_brackets_stringer_and_blocks_builds() {
        let model =
            parse_model_file(std::path::Path::new("bridge.toml"), FULL).unwrap_or_else(|error| panic!("{error}"));
        assert!(model.bridge.model().shells.len() > 100);
    }

    /// Each bad value is refused with its field and line: overlapping girders, a bracket tip
    /// outside the deck, WB blocks with no brackets, a non-positive block thickness, zero web
    /// elements, an unknown block kind.
    #[test]
    fn bad_members_are_located() {
        let cases = [
            (
                "positions_y_m = [-2.0, 2.0]",
                "positions_y_m = [-0.1, 0.1]",
                "bridge.girder_bridge.girders.positions_y_m[1]",
            ),
            ("tips_y_m = [-3.5, 3.5]", "tips_y_m = [-3.5, 4.5]", "bridge.girder_bridge.brackets[0].tips_y_m[1]"),
            ("thickness_m = 0.5", "thickness_m = 0.0", "bridge.girder_bridge.end_blocks.thickness_m"),
            ("thickness_m = 0.5", "thickness_m = -0.5", "bridge.girder_bridge.end_blocks.thickness_m"),
            ("web_elements = 3", "web_elements = 0", "bridge.girder_bridge.mesh.web_elements"),
        ];
        for (old, new, field) in cases {
            let error = error_of(&FULL.replacen(old, new, 1));
            assert_eq!(error.field.as_deref(), Some(field), "{error}");
            assert!(error.line.is_some(), "{error}");
        }
        let start = FULL.find("[[bridge.girder_bridge.brackets]]").unwrap_or(0);
        let end = FULL.find("[[bridge.girder_bridge.stringers]]").unwrap_or(0);
        let no_brackets = format!("{}{}", &FULL[..start], &FULL[end..]);
        let error = error_of(&no_brackets);
        assert_eq!(error.field.as_deref(), Some("bridge.girder_bridge.end_blocks.kind"), "{error}");
        assert!(error.line.is_some() && error.message.contains("brackets"), "{error}");
        let error = error_of(&FULL.replacen("kind = \"wb\"", "kind = \"wz\"", 1));
        assert!(error.line.is_some(), "{error}");
        // Issue 15, bullet 5: `wo` (no blocks) takes no thickness; it was ignored.
        let error = error_of(&FULL.replacen("kind = \"wb\"", "kind = \"wo\"", 1));
        assert_eq!(error.field.as_deref(), Some("bridge.girder_bridge.end_blocks.thickness_m"), "{error}");
        assert!(error.line.is_some() && error.message.contains("remove `thickness_m`"), "{error}");
    }

    /// Issue 15, bullet 5: a pin or roller bearing with a key of its own is refused at its
    /// line with the valid key (`kind`), as unknown keys are everywhere else.
    #[test]
    fn keyless_bearings_refuse_extra_keys() {
        let error = error_of(&FULL.replacen(
            r#"{ kind = "roller" }"#,
            r#"{ kind = "roller", translational_n_per_m = [1.0e9, 1.0e9, 1.0e9] }"#,
            1,
        ));
        assert!(error.message.contains("unknown field `translational_n_per_m`, expected `kind`"), "{error}");
        assert_eq!(error.line, Some(5), "{error}");
    }

    #[test]
    fn generator_fields_map_to_file_fields() {
        assert_eq!(file_field("girders.positions_y[1]"), "girders.positions_y_m[1]");
        assert_eq!(file_field("bearings[2].stiffness"), "bearings[2]");
        assert_eq!(file_field("rails[0].width"), "rails[0].rectangle.width_m");
        assert_eq!(file_field("girders.sections[0].web_thickness"), "girders.sections[0].web_thickness_m");
        assert_eq!(file_field("deck.end_thickening.length"), "deck.end_thickening.length_m");
        assert_eq!(file_field("steel.youngs_modulus"), "steel.youngs_modulus_pa");
    }
}
