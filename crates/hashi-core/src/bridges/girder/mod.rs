//! A parametric steel plate-girder bridge with a concrete deck: [`GirderBridge`] →
//! [`GirderBridgeModel`] (a [`Model`] and where things are in it).
//!
//! # Geometry and axes
//!
//! x runs along the bridge from the first bearing line (x = 0) to the last (x = sum of spans);
//! y is transverse to the left, with the deck centred on y = 0 (edges at ± width / 2); z is up,
//! with the deck's mid-surface at z = 0. Girders G1, G2, … are numbered in the order of their y
//! positions, which must increase (G1 is the rightmost girder looking along +x).
//!
//! # Fidelity "plane" (the source's "3-D plane" model, Kim 2003 section 5.x)
//!
//! - Deck: flat shell quadrilaterals ([`crate::fem::shell`]) on its mid-surface, meshed on a
//!   structured grid whose lines include the bearing lines, mid-spans, cross-beam positions, the
//!   ends of the thickened zones (x) and the deck edges, girder lines, rail lines and carriageway
//!   edges (y); each interval is divided into equal elements no longer than the mesh sizes.
//! - Girders: 3-D beams along the girder lines, joined to the deck nodes by rigid end offsets
//!   down to the steel section's centroid (the top of the top flange touches the deck's soffit
//!   at z = −t/2, t the nominal deck thickness; no haunch). Composite action is therefore full.
//! - Cross beams: beams along y between the outer girders, offset down to their own centroid.
//! - Rails / parapets: beams along x on their deck line offset up to their centroid, or mass only.
//! - Bearings: a node at the bottom of each girder's bottom flange over each bearing line, the
//!   leader of a rigid link that carries the girder's deck node (the girder section is rigid
//!   between its bottom flange and the deck). A pin fixes its ux, uy, uz; a roller fixes uy, uz;
//!   an elastomeric bearing is a six-direction [`SpringLink`] (global axes) to a fixed ground
//!   node at the same point (the source's double node, eq. 2.1-2.3).
//! - Brackets and stringers (both fidelities): beams along y from the outer girder's deck line to
//!   the bracket's tip at each of its stations, and along x on the stringer's deck line, on rigid
//!   offsets down to their centroids (composite with the deck).
//! - End blocks ([`EndBlocks`]): eccentric concrete rectangles along y on the deck nodes of the
//!   encased cross beam's station.
//!
//! # Fidelity "full" (the source's "full 3-D" model)
//!
//! The same deck grid (plus the top flanges' edge lines), with the girders' webs and flanges,
//! the cross beams' webs, rectangular parapets and end blocks as shells and the cross-beam
//! flanges and web stiffeners as beams; see the `full` module documentation (in `full.rs`).
//! Bearings sit under the bottom flange's web node. Output points with a height resolve to the
//! nearest node on the vertical line through their deck node (girder web and flanges, parapet
//! wall) when the height lies within that line; otherwise, as in the plane fidelity, to a node
//! rigidly linked to the deck node.
//!
//! # Mass
//!
//! Deck shells carry ρ_c t; the pavement (over the carriageway) and any additional mass per
//! area are added to the shells' density (ρ' = ρ_c + m_added / t), which also scales their small
//! rotary inertia ρ' t³ / 12. Girders and cross beams carry ρ_s A plus any additional mass per
//! length, and the rotary inertia ρ_s (I_y + I_z) about their centroid. Thickening at the ends
//! keeps the deck's mid-surface at z = 0 (the girder offsets use the nominal thickness). Both
//! fidelities carry the same total mass: shells standing for plates (webs, parapets, blocks)
//! have their density scaled to the real plate's height; stiffeners are lumped at the girders'
//! deck nodes in the plane fidelity.

use std::collections::BTreeMap;

mod full;

use super::{GeneratorError, invalid};
use crate::fem::{
    BeamSection, DofSet, MassKind, Model, NodeId, PointMass, RigidLink, ShellMaterial, ShellNodes, ShellSection,
    SpringAxes, SpringLink,
};

/// An isotropic linear elastic material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (dimensionless, 0 ≤ ν < 0.5); G = E / (2 (1 + ν)).
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
}

impl Material {
    /// Shear modulus G = E / (2 (1 + ν)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    fn validate(&self, field: &str) -> Result<(), GeneratorError> {
        positive(&format!("{field}.youngs_modulus"), self.youngs_modulus)?;
        non_negative(&format!("{field}.density"), self.density)?;
        if !(self.poisson_ratio.is_finite() && (0.0..0.5).contains(&self.poisson_ratio)) {
            return Err(invalid(
                format!("{field}.poisson_ratio"),
                format!("must be in [0, 0.5), got {}", self.poisson_ratio),
            ));
        }
        Ok(())
    }
}

/// A doubly or singly symmetric welded I-section by its plates (all m). Distances are measured
/// down from the top of the top flange.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateGirderSection {
    /// Clear web height between the flanges (m).
    pub web_height: f64,
    /// Web thickness (m).
    pub web_thickness: f64,
    /// Top flange width (m).
    pub top_flange_width: f64,
    /// Top flange thickness (m).
    pub top_flange_thickness: f64,
    /// Bottom flange width (m).
    pub bottom_flange_width: f64,
    /// Bottom flange thickness (m).
    pub bottom_flange_thickness: f64,
}

impl PlateGirderSection {
    /// Overall depth: top flange + web + bottom flange (m).
    pub fn depth(&self) -> f64 {
        self.top_flange_thickness + self.web_height + self.bottom_flange_thickness
    }

    /// (area m², depth of its centroid below the top of the top flange m) of each plate: top
    /// flange, web, bottom flange.
    fn plates(&self) -> [(f64, f64); 3] {
        let top = self.top_flange_thickness;
        [
            (self.top_flange_width * top, top / 2.0),
            (self.web_height * self.web_thickness, top + self.web_height / 2.0),
            (
                self.bottom_flange_width * self.bottom_flange_thickness,
                top + self.web_height + self.bottom_flange_thickness / 2.0,
            ),
        ]
    }

    /// Cross-section area A (m²).
    pub fn area(&self) -> f64 {
        self.plates().iter().map(|(area, _)| area).sum()
    }

    /// Depth of the centroid below the top of the top flange (m).
    pub fn centroid_depth(&self) -> f64 {
        self.plates().iter().map(|(area, depth)| area * depth).sum::<f64>() / self.area()
    }

    /// Second moment of area about the horizontal axis through the centroid (m⁴): vertical bending.
    pub fn second_moment_vertical(&self) -> f64 {
        let centroid = self.centroid_depth();
        let own = [
            self.top_flange_width * self.top_flange_thickness.powi(3),
            self.web_thickness * self.web_height.powi(3),
            self.bottom_flange_width * self.bottom_flange_thickness.powi(3),
        ];
        self.plates().iter().zip(own).map(|((area, depth), own)| own / 12.0 + area * (depth - centroid).powi(2)).sum()
    }

    /// Second moment of area about the vertical axis of symmetry (m⁴): lateral bending.
    pub fn second_moment_lateral(&self) -> f64 {
        (self.top_flange_thickness * self.top_flange_width.powi(3)
            + self.web_height * self.web_thickness.powi(3)
            + self.bottom_flange_thickness * self.bottom_flange_width.powi(3))
            / 12.0
    }

    /// Saint-Venant torsion constant of the open thin-walled section, J = Σ b t³ / 3 (m⁴).
    pub fn torsion_constant(&self) -> f64 {
        (self.top_flange_width * self.top_flange_thickness.powi(3)
            + self.web_height * self.web_thickness.powi(3)
            + self.bottom_flange_width * self.bottom_flange_thickness.powi(3))
            / 3.0
    }

    /// The beam section in `material` with `additional_mass` (kg/m) on top of ρ A; rotary
    /// inertia ρ (I_y + I_z) about the centroid.
    pub fn beam_section(&self, material: &Material, additional_mass: f64) -> BeamSection {
        BeamSection {
            youngs_modulus: material.youngs_modulus,
            shear_modulus: material.shear_modulus(),
            area: self.area(),
            second_moment_y: self.second_moment_vertical(),
            second_moment_z: self.second_moment_lateral(),
            torsion_constant: self.torsion_constant(),
            mass_per_length: material.density * self.area() + additional_mass,
            rotary_inertia_per_length: material.density
                * (self.second_moment_vertical() + self.second_moment_lateral()),
        }
    }

    fn validate(&self, field: &str) -> Result<(), GeneratorError> {
        for (name, value) in [
            ("web_height", self.web_height),
            ("web_thickness", self.web_thickness),
            ("top_flange_width", self.top_flange_width),
            ("top_flange_thickness", self.top_flange_thickness),
            ("bottom_flange_width", self.bottom_flange_width),
            ("bottom_flange_thickness", self.bottom_flange_thickness),
        ] {
            positive(&format!("{field}.{name}"), value)?;
        }
        if self.web_thickness > self.top_flange_width.min(self.bottom_flange_width) {
            return Err(invalid(format!("{field}.web_thickness"), "the web is wider than a flange"));
        }
        Ok(())
    }
}

/// Thicker deck near both ends of the bridge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndThickening {
    /// Deck thickness in the thickened zones (m).
    pub thickness: f64,
    /// Length of each zone from the bridge end inwards (m).
    pub length: f64,
}

/// Asphalt pavement, carried as mass over the carriageway.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pavement {
    /// Thickness (m).
    pub thickness: f64,
    /// Density (kg/m³).
    pub density: f64,
}

/// The concrete deck slab.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deck {
    /// Overall width (m), centred on y = 0; the cantilevers are what lies beyond the outer girders.
    pub width: f64,
    /// Nominal thickness t (m).
    pub thickness: f64,
    /// Optional thickening at both ends.
    pub end_thickening: Option<EndThickening>,
    /// Optional asphalt pavement (mass only) over the carriageway.
    pub pavement: Option<Pavement>,
    /// Further non-structural mass per area over the whole deck (kg/m²), e.g. waterproofing.
    pub additional_mass_per_area: f64,
}

/// The main girders.
#[derive(Clone, Debug, PartialEq)]
pub struct Girders {
    /// Transverse positions y (m) of the girder webs, increasing; G1 is the first.
    pub positions_y: Vec<f64>,
    /// One section for all spans, or one per span.
    pub sections: Vec<PlateGirderSection>,
    /// Mass per length added to each girder (kg/m): intermediate stiffeners, bracing, bolts.
    pub additional_mass_per_length: f64,
    /// Vertical web stiffeners at every bearing line and cross-beam station, if any.
    pub stiffeners: Option<Stiffeners>,
}

/// A pair of vertical stiffener plates, one on each side of a girder's web, over the clear web
/// height (bearing stiffeners and cross-beam connection plates).
///
/// Full fidelity: a beam along the web's node column from the top to the bottom flange, with
/// the pair's section (area 2 b t; out-of-plane second moment t (2 b + t_w)³ / 12 about the
/// web's mid-plane; in-plane 2 b t³ / 12; J = 2 b t³ / 3), its mass scaled to the clear web
/// height; it keeps the web from racking at supports and cross beams. Plane fidelity: the
/// girder is a beam whose section does not distort, so only the mass counts, lumped at the
/// girder's deck node of the station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stiffeners {
    /// Width of each plate, out from the web (m).
    pub width: f64,
    /// Thickness of each plate (m).
    pub thickness: f64,
}

impl Stiffeners {
    /// Mass (kg) of one pair over the clear web height `web_height` (m) in steel of `density` (kg/m³).
    pub fn mass(&self, web_height: f64, density: f64) -> f64 {
        2.0 * self.width * self.thickness * web_height * density
    }
}

/// A group of cross beams with one section, spanning from the first to the last girder.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossBeams {
    /// Positions x (m) along the bridge, 0 ≤ x ≤ length (end cross beams at 0 and length).
    pub positions_x: Vec<f64>,
    /// Section by plates (steel).
    pub section: PlateGirderSection,
    /// Distance from the deck's soffit down to the top of the cross beam's top flange (m, ≥ 0).
    pub top_below_deck: f64,
    /// Mass per length added to each cross beam (kg/m).
    pub additional_mass_per_length: f64,
}

/// Section of a rail or parapet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RailSection {
    /// A solid rectangle of the deck's concrete standing on the deck's top surface.
    Rectangle {
        /// Width across the bridge (m).
        width: f64,
        /// Height above the deck's top surface (m).
        height: f64,
    },
    /// Any beam section, with its centroid `centroid_height` (m) above the deck's mid-surface.
    Beam {
        /// Section and material.
        section: BeamSection,
        /// Height of the centroid above the deck's mid-surface (m).
        centroid_height: f64,
    },
    /// No stiffness: a mass per length (kg/m) lumped at the deck nodes of the rail's line.
    MassOnly {
        /// Mass per length (kg/m).
        mass_per_length: f64,
    },
}

/// A guard rail or parapet along the whole bridge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rail {
    /// Transverse position y (m), on the deck.
    pub y: f64,
    /// Section.
    pub section: RailSection,
}

/// The bearing under every girder of one bearing line. It sits under the girder's bottom flange.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bearing {
    /// Fixed ux, uy, uz; rotations free.
    Pin,
    /// Fixed uy, uz; free to slide along the bridge and to rotate.
    Roller,
    /// Six springs in global axes to the ground.
    Elastomeric {
        /// (kx, ky, kz) in N/m, (krx, kry, krz) in N m/rad; kz must be positive.
        stiffness: [f64; 6],
    },
}

/// Model fidelity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Fidelity {
    /// Deck shells with girders, cross beams and rails as eccentric beams (the source's "3-D plane").
    #[default]
    Plane,
    /// Deck, girder webs and flanges, cross-beam webs, rectangular parapets and end blocks as
    /// shells; cross-beam flanges, brackets and stringers as beams (the source's "full 3-D").
    Full,
}

/// Element sizes of the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshDensity {
    /// Largest element length along x (m).
    pub element_length: f64,
    /// Largest element width along y (m).
    pub element_width: f64,
    /// Full fidelity: the girder web is divided into at least this many elements over its
    /// depth (more where the levels of cross-beam flanges or bracket soffits add node rows).
    /// Ignored by the plane fidelity. [`MeshDensity::DEFAULT_WEB_ELEMENTS`] is a sensible value.
    pub web_elements: usize,
}

impl MeshDensity {
    /// Default number of web elements over the depth (4: the first bending and torsion modes of
    /// a plate girder need no more; local web-panel modes need more).
    pub const DEFAULT_WEB_ELEMENTS: usize = 4;
}

/// Brackets under a cantilever deck: steel beams from the outer girder on their side to a tip,
/// at each of the given stations, joined to the deck nodes by rigid offsets down to their
/// centroid (both fidelities).
#[derive(Clone, Debug, PartialEq)]
pub struct Brackets {
    /// Stations x (m), 0 ≤ x ≤ length; usually the cross-beam stations.
    pub positions_x: Vec<f64>,
    /// Tip positions y (m), each beyond an outer girder (y < y of G1 or y > y of the last
    /// girder) and on the deck; one bracket per tip and station, from the nearest outer girder.
    pub tips_y: Vec<f64>,
    /// Section by plates (steel), uniform over the bracket's length.
    pub section: PlateGirderSection,
    /// Distance from the deck's soffit down to the top of the bracket's top flange (m, ≥ 0).
    pub top_below_deck: f64,
    /// Mass per length added to each bracket (kg/m).
    pub additional_mass_per_length: f64,
}

/// A longitudinal stringer under the deck along the whole bridge: a steel beam at `y`, joined
/// to the deck nodes of its line by rigid offsets down to its centroid (both fidelities).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stringer {
    /// Transverse position y (m), on the deck and clear of the girders' top flanges.
    pub y: f64,
    /// Section by plates (steel).
    pub section: PlateGirderSection,
    /// Distance from the deck's soffit down to the top of the stringer's top flange (m, ≥ 0).
    pub top_below_deck: f64,
    /// Mass per length added (kg/m).
    pub additional_mass_per_length: f64,
}

/// Where reinforced-concrete blocks encase cross beams (Kim 2003 sections 5.x and 6.x).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EndBlockKind {
    /// No blocks (the source's WO).
    #[default]
    None,
    /// The end cross beams and the cross beams over the piers, between the outer girders (the
    /// source's WR, chapter 5).
    EndsAndPiers,
    /// The end cross beams, between the outer girders (the source's WG, chapter 6).
    BetweenGirders,
    /// The end cross beams between the outer girders, and the end brackets up to their tips
    /// (the source's WB, chapter 6); needs brackets at both ends.
    UpToBrackets,
}

/// Reinforced-concrete blocks encasing cross beams at bearing lines, joined to the deck.
///
/// Each block is a concrete wall in the cross beam's plane (x = the cross beam's station), of
/// thickness `thickness` along x, from the deck's soffit down to the bottom of the cross beam
/// (between the girders) or of the bracket (under a cantilever). Its mass is that of the
/// concrete, ρ_c (thickness × height − area of the encased steel section) per length. Plane
/// fidelity: an eccentric rectangular concrete beam (thickness × height) along y on the deck
/// nodes; full fidelity: concrete shells of that thickness from the deck's mid-surface down to
/// the web node row nearest the block's bottom, on the nodes of the girder webs, the cross-beam
/// web and the deck (so the block is joined to all three).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndBlocks {
    /// Which cross beams are encased.
    pub kind: EndBlockKind,
    /// Thickness along the bridge (m), e.g. 0.5.
    pub thickness: f64,
}

/// A named output point: the deck node nearest to (x, y), or a node `height` above it (m, up
/// positive, negative below the deck's mid-surface) rigidly linked to that deck node.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputPoint {
    /// Name (unique).
    pub name: String,
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Height above the deck's mid-surface (m).
    pub height: f64,
}

/// A girder bridge by its parameters. [`GirderBridge::build`] validates them and meshes it.
#[derive(Clone, Debug, PartialEq)]
pub struct GirderBridge {
    /// Span lengths (m), from x = 0.
    pub spans: Vec<f64>,
    /// Girder steel.
    pub steel: Material,
    /// Deck concrete.
    pub concrete: Material,
    /// Deck slab.
    pub deck: Deck,
    /// Main girders.
    pub girders: Girders,
    /// Cross beams, by groups of one section.
    pub cross_beams: Vec<CrossBeams>,
    /// Guard rails and parapets.
    pub rails: Vec<Rail>,
    /// Brackets under the cantilevers, by groups of one section.
    pub brackets: Vec<Brackets>,
    /// Longitudinal stringers under the deck.
    pub stringers: Vec<Stringer>,
    /// Reinforced-concrete blocks round the end (and pier) cross beams.
    pub end_blocks: EndBlocks,
    /// One bearing kind per bearing line (spans + 1 entries), applied under every girder.
    pub bearings: Vec<Bearing>,
    /// Transverse range [y_min, y_max] (m) of the carriageway (paved, trafficked); the whole deck
    /// if `None`.
    pub carriageway: Option<[f64; 2]>,
    /// Mesh density.
    pub mesh: MeshDensity,
    /// Mass discretisation of all elements.
    pub mass: MassKind,
    /// Fidelity.
    pub fidelity: Fidelity,
    /// Extra named output points.
    pub output_points: Vec<OutputPoint>,
}

/// A generated girder bridge: the model and where things are in it.
///
/// Automatic output point names (1-based numbers): `G{k}-mid` (deck node over girder k at
/// mid-span 1), `G{k}-span{s}-mid`, `deck-span{s}-mid` (deck node nearest y = 0 at mid-span s),
/// `deck-support{n}` (nearest y = 0 over bearing line n), `G{k}-bearing{n}` (the bottom-flange
/// bearing node), plus the names of [`GirderBridge::output_points`].
#[derive(Clone, Debug)]
pub struct GirderBridgeModel {
    /// The finite-element model.
    pub model: Model,
    /// The fidelity it was built with.
    pub fidelity: Fidelity,
    /// Grid lines of the deck mesh along x (m), increasing.
    pub x_stations: Vec<f64>,
    /// Grid lines of the deck mesh along y (m), increasing.
    pub y_stations: Vec<f64>,
    /// Deck nodes, `deck_nodes[i][j]` at (x_stations[i], y_stations[j], 0).
    pub deck_nodes: Vec<Vec<NodeId>>,
    /// Indices into `model.shells` of the deck elements.
    pub deck_shells: Vec<usize>,
    /// Deck extent along x, [0, length] (m).
    pub deck_x_range: [f64; 2],
    /// Deck extent along y, [−width/2, width/2] (m).
    pub deck_y_range: [f64; 2],
    /// Carriageway [y_min, y_max] (m).
    pub carriageway: [f64; 2],
    /// x (m) of each bearing line.
    pub support_positions: Vec<f64>,
    /// y (m) of each girder.
    pub girder_positions: Vec<f64>,
    /// Deck nodes on each girder line, `girder_nodes[k][i]` at x_stations[i].
    pub girder_nodes: Vec<Vec<NodeId>>,
    /// Bearing nodes (bottom of the bottom flange), `bearing_nodes[n][k]` for line n, girder k.
    pub bearing_nodes: Vec<Vec<NodeId>>,
    /// Named output points.
    pub output_points: BTreeMap<String, NodeId>,
}

impl GirderBridgeModel {
    /// The node list of each deck element, in the order of [`Self::deck_shells`] (counter-clockwise
    /// seen from above).
    pub fn deck_element_nodes(&self) -> Vec<Vec<NodeId>> {
        self.deck_shells.iter().map(|&index| self.model.shells[index].nodes.as_slice().to_vec()).collect()
    }

    /// The node of a named output point.
    pub fn output_point(&self, name: &str) -> Option<NodeId> {
        self.output_points.get(name).copied()
    }

    /// Checks that a wheel path at `y` (m) lies on the carriageway; `field` names it in the error.
    pub fn check_wheel_path(&self, field: &str, y: f64) -> Result<(), GeneratorError> {
        let [low, high] = self.carriageway;
        if y.is_finite() && y >= low && y <= high {
            Ok(())
        } else {
            Err(invalid(field, format!("wheel path at y = {y} m is off the carriageway [{low}, {high}] m")))
        }
    }
}

fn positive(field: &str, value: f64) -> Result<(), GeneratorError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be positive, got {value}")))
    }
}

fn non_negative(field: &str, value: f64) -> Result<(), GeneratorError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be zero or positive, got {value}")))
    }
}

/// Sorted breakpoints merged within `tolerance`, each interval divided into equal parts no
/// longer than `size`.
fn stations(mut breakpoints: Vec<f64>, size: f64, tolerance: f64) -> Vec<f64> {
    breakpoints.sort_by(f64::total_cmp);
    let mut merged: Vec<f64> = Vec::new();
    for point in breakpoints {
        match merged.last() {
            Some(last) if point - last <= tolerance => {}
            _ => merged.push(point),
        }
    }
    let mut result = vec![merged[0]];
    for pair in merged.windows(2) {
        let length = pair[1] - pair[0];
        let parts = ((length / size) - 1e-9).ceil().max(1.0) as usize;
        for part in 1..parts {
            result.push(pair[0] + length * part as f64 / parts as f64);
        }
        result.push(pair[1]);
    }
    result
}

/// Index of the station nearest to `value`.
fn nearest(stations: &[f64], value: f64) -> usize {
    let mut best = 0;
    for (index, station) in stations.iter().enumerate() {
        if (station - value).abs() < (stations[best] - value).abs() {
            best = index;
        }
    }
    best
}

impl GirderBridge {
    /// Total length (m).
    pub fn length(&self) -> f64 {
        self.spans.iter().sum()
    }

    /// The girder section of span `span` (0-based).
    pub fn girder_section(&self, span: usize) -> PlateGirderSection {
        self.girders.sections[if self.girders.sections.len() == 1 { 0 } else { span }]
    }

    /// Checks the parameters; the error names the field (e.g. `girders.positions_y[1]`).
    pub fn validate(&self) -> Result<(), GeneratorError> {
        if self.spans.is_empty() {
            return Err(invalid("spans", "at least one span is needed"));
        }
        for (index, span) in self.spans.iter().enumerate() {
            positive(&format!("spans[{index}]"), *span)?;
        }
        let length = self.length();
        self.steel.validate("steel")?;
        self.concrete.validate("concrete")?;
        positive("deck.width", self.deck.width)?;
        positive("deck.thickness", self.deck.thickness)?;
        non_negative("deck.additional_mass_per_area", self.deck.additional_mass_per_area)?;
        if let Some(thickening) = self.deck.end_thickening {
            positive("deck.end_thickening.thickness", thickening.thickness)?;
            positive("deck.end_thickening.length", thickening.length)?;
            if 2.0 * thickening.length > length {
                return Err(invalid(
                    "deck.end_thickening.length",
                    format!("the two thickened zones ({} m each) overlap on a {length} m bridge", thickening.length),
                ));
            }
        }
        if let Some(pavement) = self.deck.pavement {
            non_negative("deck.pavement.thickness", pavement.thickness)?;
            non_negative("deck.pavement.density", pavement.density)?;
        }
        let half_width = self.deck.width / 2.0;
        let girders = &self.girders;
        if girders.positions_y.len() < 2 {
            return Err(invalid("girders.positions_y", "at least two girders are needed"));
        }
        if girders.sections.len() != 1 && girders.sections.len() != self.spans.len() {
            return Err(invalid(
                "girders.sections",
                format!(
                    "give one section for all spans or one per span ({}), got {}",
                    self.spans.len(),
                    girders.sections.len()
                ),
            ));
        }
        for (index, section) in girders.sections.iter().enumerate() {
            section.validate(&format!("girders.sections[{index}]"))?;
        }
        non_negative("girders.additional_mass_per_length", girders.additional_mass_per_length)?;
        if let Some(stiffeners) = girders.stiffeners {
            positive("girders.stiffeners.width", stiffeners.width)?;
            positive("girders.stiffeners.thickness", stiffeners.thickness)?;
        }
        let flange_half_width =
            girders.sections.iter().map(|s| s.top_flange_width.max(s.bottom_flange_width) / 2.0).fold(0.0, f64::max);
        for (index, y) in girders.positions_y.iter().enumerate() {
            let field = format!("girders.positions_y[{index}]");
            if !y.is_finite() {
                return Err(invalid(field, "must be finite"));
            }
            if y.abs() + flange_half_width > half_width {
                return Err(invalid(
                    field,
                    format!(
                        "girder G{} at y = {y} m (flange half-width {flange_half_width} m) lies outside the deck (edges at ±{half_width} m)",
                        index + 1
                    ),
                ));
            }
            if index > 0 {
                let previous = girders.positions_y[index - 1];
                if *y - previous < 2.0 * flange_half_width {
                    return Err(invalid(
                        field,
                        format!(
                            "girder G{} at y = {y} m overlaps G{} at y = {previous} m (positions must increase by at least the flange width {} m)",
                            index + 1,
                            index,
                            2.0 * flange_half_width
                        ),
                    ));
                }
            }
        }
        for (group, beams) in self.cross_beams.iter().enumerate() {
            let base = format!("cross_beams[{group}]");
            beams.section.validate(&format!("{base}.section"))?;
            non_negative(&format!("{base}.top_below_deck"), beams.top_below_deck)?;
            non_negative(&format!("{base}.additional_mass_per_length"), beams.additional_mass_per_length)?;
            for (index, x) in beams.positions_x.iter().enumerate() {
                if !(x.is_finite() && *x >= 0.0 && *x <= length) {
                    return Err(invalid(
                        format!("{base}.positions_x[{index}]"),
                        format!("must lie on the bridge, 0 to {length} m, got {x}"),
                    ));
                }
            }
        }
        for (index, rail) in self.rails.iter().enumerate() {
            let base = format!("rails[{index}]");
            if !(rail.y.is_finite() && rail.y.abs() <= half_width) {
                return Err(invalid(
                    format!("{base}.y"),
                    format!("must lie on the deck (±{half_width} m), got {}", rail.y),
                ));
            }
            match rail.section {
                RailSection::Rectangle { width, height } => {
                    positive(&format!("{base}.width"), width)?;
                    positive(&format!("{base}.height"), height)?;
                }
                RailSection::Beam { section, centroid_height } => {
                    section
                        .validate(crate::fem::Entity::Beam(0))
                        .map_err(|error| invalid(format!("{base}.section"), error.to_string()))?;
                    if !centroid_height.is_finite() {
                        return Err(invalid(format!("{base}.centroid_height"), "must be finite"));
                    }
                }
                RailSection::MassOnly { mass_per_length } => {
                    non_negative(&format!("{base}.mass_per_length"), mass_per_length)?;
                }
            }
        }
        if self.bearings.len() != self.spans.len() + 1 {
            return Err(invalid(
                "bearings",
                format!(
                    "{} spans need {} bearing lines (abutments and piers), got {}",
                    self.spans.len(),
                    self.spans.len() + 1,
                    self.bearings.len()
                ),
            ));
        }
        let mut restrains = [false; 2];
        for (index, bearing) in self.bearings.iter().enumerate() {
            match bearing {
                Bearing::Pin => restrains = [true, true],
                Bearing::Roller => restrains[1] = true,
                Bearing::Elastomeric { stiffness } => {
                    let field = format!("bearings[{index}].stiffness");
                    if stiffness.iter().any(|k| !(k.is_finite() && *k >= 0.0)) {
                        return Err(invalid(field, "spring stiffnesses must be finite and non-negative"));
                    }
                    if stiffness[2] <= 0.0 {
                        return Err(invalid(
                            field,
                            "an elastomeric bearing needs a positive vertical stiffness kz (a bearing with no stiffness carries nothing)",
                        ));
                    }
                    restrains[0] |= stiffness[0] > 0.0;
                    restrains[1] |= stiffness[1] > 0.0;
                }
            }
        }
        if !restrains[0] {
            return Err(invalid("bearings", "no bearing restrains the bridge along x (all rollers or kx = 0)"));
        }
        if !restrains[1] {
            return Err(invalid("bearings", "no bearing restrains the bridge across (all ky = 0)"));
        }
        let carriageway = self.carriageway.unwrap_or([-half_width, half_width]);
        if !(carriageway[0].is_finite()
            && carriageway[1].is_finite()
            && carriageway[0] < carriageway[1]
            && carriageway[0] >= -half_width
            && carriageway[1] <= half_width)
        {
            return Err(invalid(
                "carriageway",
                format!(
                    "must be an increasing range within the deck (±{half_width} m), got [{}, {}]",
                    carriageway[0], carriageway[1]
                ),
            ));
        }
        self.validate_members(length, half_width)?;
        positive("mesh.element_length", self.mesh.element_length)?;
        positive("mesh.element_width", self.mesh.element_width)?;
        if !(1..=64).contains(&self.mesh.web_elements) {
            return Err(invalid(
                "mesh.web_elements",
                format!("must be 1 to 64 elements over the web's depth, got {}", self.mesh.web_elements),
            ));
        }
        let cells = (length / self.mesh.element_length) * (self.deck.width / self.mesh.element_width);
        if cells > 2.0e6 {
            return Err(invalid("mesh", format!("about {cells:.0} deck elements: the mesh is too fine")));
        }
        for (index, point) in self.output_points.iter().enumerate() {
            let base = format!("output_points[{index}]");
            if point.name.is_empty() {
                return Err(invalid(format!("{base}.name"), "must not be empty"));
            }
            if !(point.x.is_finite() && point.x >= 0.0 && point.x <= length) {
                return Err(invalid(
                    format!("{base}.x"),
                    format!("must lie on the deck, 0 to {length} m, got {}", point.x),
                ));
            }
            if !(point.y.is_finite() && point.y.abs() <= half_width) {
                return Err(invalid(
                    format!("{base}.y"),
                    format!("must lie on the deck (±{half_width} m), got {}", point.y),
                ));
            }
            if !point.height.is_finite() {
                return Err(invalid(format!("{base}.height"), "must be finite"));
            }
        }
        Ok(())
    }

    /// Validates the parameters and builds the model.
    pub fn build(&self) -> Result<GirderBridgeModel, GeneratorError> {
        self.validate()?;
        let length = self.length();
        let half_width = self.deck.width / 2.0;
        let thickness = self.deck.thickness;
        let carriageway = self.carriageway.unwrap_or([-half_width, half_width]);

        let mut support_positions = vec![0.0];
        let mut mid_spans = Vec::new();
        for span in &self.spans {
            let start = support_positions[support_positions.len() - 1];
            mid_spans.push(start + span / 2.0);
            support_positions.push(start + span);
        }
        let mut x_breaks = support_positions.clone();
        x_breaks.extend(&mid_spans);
        for group in &self.cross_beams {
            x_breaks.extend(&group.positions_x);
        }
        for group in &self.brackets {
            x_breaks.extend(&group.positions_x);
        }
        if let Some(thickening) = self.deck.end_thickening {
            x_breaks.push(thickening.length);
            x_breaks.push(length - thickening.length);
        }
        let x_stations = stations(x_breaks, self.mesh.element_length, 1e-6 * length);
        let mut y_breaks = vec![-half_width, half_width, carriageway[0], carriageway[1]];
        y_breaks.extend(&self.girders.positions_y);
        y_breaks.extend(self.rails.iter().map(|rail| rail.y));
        y_breaks.extend(self.stringers.iter().map(|stringer| stringer.y));
        for group in &self.brackets {
            y_breaks.extend(&group.tips_y);
        }
        if self.fidelity == Fidelity::Full {
            // The top flange's edges are deck lines: the flange is tied to the deck over its width.
            let half_flange = self.girders.sections[0].top_flange_width / 2.0;
            for y in &self.girders.positions_y {
                y_breaks.push(y - half_flange);
                y_breaks.push(y + half_flange);
            }
        }
        let y_stations = stations(y_breaks, self.mesh.element_width, 1e-6 * self.deck.width);
        let (nx, ny) = (x_stations.len(), y_stations.len());

        let mut model = Model::new();
        let deck_nodes: Vec<Vec<NodeId>> =
            x_stations.iter().map(|x| y_stations.iter().map(|y| model.add_node([*x, *y, 0.0])).collect()).collect();

        // Deck shells.
        let material = ShellMaterial::Isotropic {
            youngs_modulus: self.concrete.youngs_modulus,
            poisson_ratio: self.concrete.poisson_ratio,
        };
        let pavement_mass = self.deck.pavement.map_or(0.0, |p| p.thickness * p.density);
        let mut deck_shells = Vec::with_capacity((nx - 1) * (ny - 1));
        for i in 0..nx - 1 {
            let x_centre = 0.5 * (x_stations[i] + x_stations[i + 1]);
            let cell_thickness = match self.deck.end_thickening {
                Some(t) if x_centre < t.length || x_centre > length - t.length => t.thickness,
                _ => thickness,
            };
            for j in 0..ny - 1 {
                let y_centre = 0.5 * (y_stations[j] + y_stations[j + 1]);
                let paved = y_centre >= carriageway[0] && y_centre <= carriageway[1];
                let added = self.deck.additional_mass_per_area + if paved { pavement_mass } else { 0.0 };
                let section = ShellSection {
                    thickness: cell_thickness,
                    density: self.concrete.density + added / cell_thickness,
                    material,
                    prestress: None,
                };
                let nodes = [deck_nodes[i][j], deck_nodes[i + 1][j], deck_nodes[i + 1][j + 1], deck_nodes[i][j + 1]];
                deck_shells.push(model.add_shell(ShellNodes::Quad(nodes), section, self.mass));
            }
        }

        let girder_lines: Vec<usize> = self.girders.positions_y.iter().map(|y| nearest(&y_stations, *y)).collect();
        let girder_nodes: Vec<Vec<NodeId>> =
            girder_lines.iter().map(|&line| (0..nx).map(|i| deck_nodes[i][line]).collect()).collect();
        let mut mesh = Mesh {
            bridge: self,
            model,
            x_stations,
            y_stations,
            deck_nodes,
            girder_lines,
            support_positions,
            vertical_lines: BTreeMap::new(),
        };

        // Girders, cross beams and rectangular rails by fidelity; the bearings' leaders.
        let bearing_leaders = match self.fidelity {
            Fidelity::Plane => {
                mesh.plane_girders();
                mesh.plane_stiffeners();
                mesh.plane_cross_beams();
                mesh.rails(false);
                mesh.plane_end_blocks();
                mesh.plane_bearing_leaders()
            }
            Fidelity::Full => {
                let mut frame = full::WebFrame::new(&mesh);
                frame.girders(&mut mesh);
                frame.cross_beams(&mut mesh);
                frame.rails(&mut mesh);
                mesh.rails(true);
                frame.end_blocks(&mut mesh);
                frame.bearing_leaders(&mut mesh)
            }
        };
        mesh.brackets();
        mesh.stringers();

        // Bearings: a node under the bottom flange leading a rigid link to the girder.
        let mut bearing_nodes = Vec::new();
        for (bearing, leaders) in self.bearings.iter().zip(bearing_leaders) {
            let mut nodes = Vec::new();
            for (position, follower) in leaders {
                let bottom = mesh.model.add_node(position);
                mesh.model.rigid_links.push(RigidLink { leader: bottom, follower });
                add_bearing(&mut mesh.model, bottom, bearing);
                nodes.push(bottom);
            }
            bearing_nodes.push(nodes);
        }

        // Output points.
        let Mesh {
            mut model, x_stations, y_stations, deck_nodes, girder_lines, support_positions, vertical_lines, ..
        } = mesh;
        let mut output_points = BTreeMap::new();
        let centre = nearest(&y_stations, 0.0);
        for (span, mid) in mid_spans.iter().enumerate() {
            let i = nearest(&x_stations, *mid);
            for (k, &j) in girder_lines.iter().enumerate() {
                if span == 0 {
                    output_points.insert(format!("G{}-mid", k + 1), deck_nodes[i][j]);
                }
                output_points.insert(format!("G{}-span{}-mid", k + 1, span + 1), deck_nodes[i][j]);
            }
            output_points.insert(format!("deck-span{}-mid", span + 1), deck_nodes[i][centre]);
        }
        for (line, x) in support_positions.iter().enumerate() {
            output_points.insert(format!("deck-support{}", line + 1), deck_nodes[nearest(&x_stations, *x)][centre]);
            for (k, node) in bearing_nodes[line].iter().enumerate() {
                output_points.insert(format!("G{}-bearing{}", k + 1, line + 1), *node);
            }
        }
        for (index, point) in self.output_points.iter().enumerate() {
            let (i, j) = (nearest(&x_stations, point.x), nearest(&y_stations, point.y));
            let deck = deck_nodes[i][j];
            let node = if point.height == 0.0 {
                deck
            } else if let Some(node) = vertical_lines.get(&(i, j)).and_then(|line| nearest_on_line(line, point.height))
            {
                node
            } else {
                let [x, y, _] = model.position(deck);
                let node = model.add_node([x, y, point.height]);
                model.rigid_links.push(RigidLink { leader: deck, follower: node });
                node
            };
            if output_points.insert(point.name.clone(), node).is_some() {
                return Err(invalid(
                    format!("output_points[{index}].name"),
                    format!("the name `{}` is already used", point.name),
                ));
            }
        }

        Ok(GirderBridgeModel {
            model,
            fidelity: self.fidelity,
            x_stations,
            y_stations,
            deck_nodes,
            deck_shells,
            deck_x_range: [0.0, length],
            deck_y_range: [-half_width, half_width],
            carriageway,
            support_positions,
            girder_positions: self.girders.positions_y.clone(),
            girder_nodes,
            bearing_nodes,
            output_points,
        })
    }

    /// Checks brackets, stringers, end blocks and the full fidelity's restrictions.
    fn validate_members(&self, length: f64, half_width: f64) -> Result<(), GeneratorError> {
        let positions_y = &self.girders.positions_y;
        let (first, last) = (positions_y[0], positions_y[positions_y.len() - 1]);
        if self.fidelity == Fidelity::Full {
            let width = self.girders.sections[0].top_flange_width;
            for (index, section) in self.girders.sections.iter().enumerate() {
                if section.top_flange_width != width {
                    return Err(invalid(
                        format!("girders.sections[{index}].top_flange_width"),
                        format!(
                            "the full fidelity ties the top flange's edges to deck grid lines, so all sections need the same top flange width ({width} m), got {}",
                            section.top_flange_width
                        ),
                    ));
                }
            }
            let shallowest = self.girders.sections.iter().map(PlateGirderSection::depth).fold(f64::INFINITY, f64::min);
            for (group, beams) in self.cross_beams.iter().enumerate() {
                let bottom = beams.top_below_deck + beams.section.depth();
                if bottom > shallowest {
                    return Err(invalid(
                        format!("cross_beams[{group}].top_below_deck"),
                        format!(
                            "the cross beam reaches {bottom} m below the deck's soffit, deeper than the girders ({shallowest} m): in the full fidelity it hangs from the girder webs"
                        ),
                    ));
                }
            }
        }
        for (group, brackets) in self.brackets.iter().enumerate() {
            let base = format!("brackets[{group}]");
            brackets.section.validate(&format!("{base}.section"))?;
            non_negative(&format!("{base}.top_below_deck"), brackets.top_below_deck)?;
            non_negative(&format!("{base}.additional_mass_per_length"), brackets.additional_mass_per_length)?;
            if brackets.positions_x.is_empty() {
                return Err(invalid(format!("{base}.positions_x"), "give at least one station"));
            }
            for (index, x) in brackets.positions_x.iter().enumerate() {
                if !(x.is_finite() && *x >= 0.0 && *x <= length) {
                    return Err(invalid(
                        format!("{base}.positions_x[{index}]"),
                        format!("must lie on the bridge, 0 to {length} m, got {x}"),
                    ));
                }
            }
            if brackets.tips_y.is_empty() {
                return Err(invalid(format!("{base}.tips_y"), "give at least one tip"));
            }
            for (index, tip) in brackets.tips_y.iter().enumerate() {
                let field = format!("{base}.tips_y[{index}]");
                if !(tip.is_finite() && tip.abs() <= half_width) {
                    return Err(invalid(
                        field,
                        format!("the bracket's tip at y = {tip} m lies outside the deck (edges at ±{half_width} m)"),
                    ));
                }
                if *tip > first && *tip < last || *tip == first || *tip == last {
                    return Err(invalid(
                        field,
                        format!(
                            "the bracket's tip at y = {tip} m is not on a cantilever: it must lie beyond the outer girders (y < {first} m or y > {last} m)"
                        ),
                    ));
                }
            }
        }
        let flange_half_width = self
            .girders
            .sections
            .iter()
            .map(|s| s.top_flange_width.max(s.bottom_flange_width) / 2.0)
            .fold(0.0, f64::max);
        for (index, stringer) in self.stringers.iter().enumerate() {
            let base = format!("stringers[{index}]");
            stringer.section.validate(&format!("{base}.section"))?;
            non_negative(&format!("{base}.top_below_deck"), stringer.top_below_deck)?;
            non_negative(&format!("{base}.additional_mass_per_length"), stringer.additional_mass_per_length)?;
            if !(stringer.y.is_finite() && stringer.y.abs() <= half_width) {
                return Err(invalid(
                    format!("{base}.y"),
                    format!("must lie on the deck (±{half_width} m), got {}", stringer.y),
                ));
            }
            if let Some(girder) = positions_y.iter().position(|y| (y - stringer.y).abs() < flange_half_width) {
                return Err(invalid(
                    format!("{base}.y"),
                    format!(
                        "the stringer at y = {} m lies under the flange of girder G{} (y = {} m)",
                        stringer.y,
                        girder + 1,
                        positions_y[girder]
                    ),
                ));
            }
        }
        let blocks = self.end_blocks;
        if blocks.kind != EndBlockKind::None {
            positive("end_blocks.thickness", blocks.thickness)?;
            let tolerance = 1e-6 * length;
            for x in self.block_stations() {
                if self.cross_beam_at(x, tolerance).is_none() {
                    return Err(invalid(
                        "end_blocks",
                        format!(
                            "the block at x = {x} m needs a cross beam there to encase (none is listed at that station)"
                        ),
                    ));
                }
                if blocks.kind == EndBlockKind::UpToBrackets
                    && self.farthest_brackets_at(x, tolerance).iter().all(Option::is_none)
                {
                    return Err(invalid(
                        "end_blocks.kind",
                        format!("blocks up to the brackets (WB) need brackets at x = {x} m, and there are none there"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The index of the span holding station `x` (m); a station on a bearing line belongs to the
    /// span on its left (the first span for x = 0).
    fn span_at(&self, x: f64) -> usize {
        let mut start = 0.0;
        for (index, span) in self.spans.iter().enumerate() {
            start += span;
            if x <= start + 1e-9 * self.length() {
                return index;
            }
        }
        self.spans.len() - 1
    }

    /// The first cross-beam group with a beam at `x` (m), within `tolerance`.
    fn cross_beam_at(&self, x: f64, tolerance: f64) -> Option<&CrossBeams> {
        self.cross_beams.iter().find(|group| group.positions_x.iter().any(|p| (p - x).abs() <= tolerance))
    }

    /// The bracket reaching farthest on each side (index 0: y below G1, 1: y above the last
    /// girder) at station `x` (m): (tip y, group).
    fn farthest_brackets_at(&self, x: f64, tolerance: f64) -> [Option<(f64, &Brackets)>; 2] {
        let first = self.girders.positions_y[0];
        let mut result: [Option<(f64, &Brackets)>; 2] = [None, None];
        for group in &self.brackets {
            if !group.positions_x.iter().any(|p| (p - x).abs() <= tolerance) {
                continue;
            }
            for &tip in &group.tips_y {
                let side = usize::from(tip > first);
                let farther = match result[side] {
                    None => true,
                    Some((best, _)) => tip.abs() > best.abs(),
                };
                if farther {
                    result[side] = Some((tip, group));
                }
            }
        }
        result
    }

    /// The x stations (m) of the web stiffeners: bearing lines and cross beams, merged within
    /// `tolerance`, increasing.
    fn stiffener_stations(&self, tolerance: f64) -> Vec<f64> {
        let mut stations = vec![0.0];
        let mut start = 0.0;
        for span in &self.spans {
            start += span;
            stations.push(start);
        }
        for group in &self.cross_beams {
            stations.extend(&group.positions_x);
        }
        stations.sort_by(f64::total_cmp);
        stations.dedup_by(|a, b| (*a - *b).abs() <= tolerance);
        stations
    }

    /// The x stations (m) of the encased cross beams.
    fn block_stations(&self) -> Vec<f64> {
        let length = self.length();
        match self.end_blocks.kind {
            EndBlockKind::None => Vec::new(),
            EndBlockKind::BetweenGirders | EndBlockKind::UpToBrackets => vec![0.0, length],
            EndBlockKind::EndsAndPiers => {
                let mut positions = vec![0.0];
                let mut start = 0.0;
                for span in &self.spans {
                    start += span;
                    positions.push(start);
                }
                positions
            }
        }
    }
}

/// Restrains `node` as `bearing` says: a pin fixes ux, uy, uz; a roller uy, uz; an elastomeric
/// bearing is a six-direction spring link to a new fixed ground node at the same point.
fn add_bearing(model: &mut Model, node: NodeId, bearing: &Bearing) {
    match bearing {
        Bearing::Pin => {
            model.add_support(node, DofSet::TRANSLATIONS);
        }
        Bearing::Roller => {
            model.add_support(node, DofSet([false, true, true, false, false, false]));
        }
        Bearing::Elastomeric { stiffness } => {
            let ground = model.add_node(model.position(node));
            model.add_support(ground, DofSet::ALL);
            model.springs.push(SpringLink { nodes: [ground, node], stiffness: *stiffness, axes: SpringAxes::Global });
        }
    }
}

/// The node of `line` ((z m, node) pairs) nearest to `height` (m), if `height` lies within the
/// line's extent widened by half its largest node spacing.
fn nearest_on_line(line: &[(f64, NodeId)], height: f64) -> Option<NodeId> {
    if line.len() < 2 {
        return None;
    }
    let mut sorted = line.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let gap = sorted.windows(2).map(|pair| pair[1].0 - pair[0].0).fold(0.0, f64::max);
    let (low, high) = (sorted[0].0 - gap / 2.0, sorted[sorted.len() - 1].0 + gap / 2.0);
    if !(height >= low && height <= high) {
        return None;
    }
    sorted.iter().min_by(|a, b| (a.0 - height).abs().total_cmp(&(b.0 - height).abs())).map(|(_, node)| *node)
}

/// A solid rectangle `width` (m, horizontal, across the beam) × `height` (m, vertical) of
/// `material`, with `mass_per_length` (kg/m) and the rotary inertia of the solid rectangle.
fn rectangle_section(material: &Material, width: f64, height: f64, mass_per_length: f64) -> BeamSection {
    let (long, short) = if width > height { (width, height) } else { (height, width) };
    let ratio = short / long;
    let torsion = long * short.powi(3) * (1.0 / 3.0 - 0.21 * ratio * (1.0 - ratio.powi(4) / 12.0));
    let area = width * height;
    BeamSection {
        youngs_modulus: material.youngs_modulus,
        shear_modulus: material.shear_modulus(),
        area,
        second_moment_y: width * height.powi(3) / 12.0,
        second_moment_z: height * width.powi(3) / 12.0,
        torsion_constant: torsion,
        mass_per_length,
        rotary_inertia_per_length: mass_per_length * (width * width + height * height) / 12.0,
    }
}

/// The model under construction and its deck grid.
struct Mesh<'a> {
    bridge: &'a GirderBridge,
    model: Model,
    x_stations: Vec<f64>,
    y_stations: Vec<f64>,
    deck_nodes: Vec<Vec<NodeId>>,
    girder_lines: Vec<usize>,
    support_positions: Vec<f64>,
    /// Full fidelity: the nodes on the vertical line through deck node (i, j), as (z m, node),
    /// the deck node included (for output points with a height).
    vertical_lines: BTreeMap<(usize, usize), Vec<(f64, NodeId)>>,
}

impl Mesh<'_> {
    fn add_eccentric_beam(&mut self, nodes: [NodeId; 2], section: BeamSection, offset: [f64; 3]) {
        let index = self.model.add_beam(nodes, section, [0.0, 0.0, 1.0], self.bridge.mass);
        self.model.beams[index].offsets = [offset, offset];
    }

    fn x_tolerance(&self) -> f64 {
        1e-6 * self.bridge.length()
    }

    fn plane_girders(&mut self) {
        let bridge = self.bridge;
        let thickness = bridge.deck.thickness;
        for line in self.girder_lines.clone() {
            for i in 0..self.x_stations.len() - 1 {
                let plates = bridge.girder_section(bridge.span_at(0.5 * (self.x_stations[i] + self.x_stations[i + 1])));
                let section = plates.beam_section(&bridge.steel, bridge.girders.additional_mass_per_length);
                let offset = [0.0, 0.0, -(thickness / 2.0 + plates.centroid_depth())];
                self.add_eccentric_beam([self.deck_nodes[i][line], self.deck_nodes[i + 1][line]], section, offset);
            }
        }
    }

    /// Plane fidelity: the stiffeners' mass at the girders' deck nodes.
    fn plane_stiffeners(&mut self) {
        let bridge = self.bridge;
        let Some(stiffeners) = bridge.girders.stiffeners else {
            return;
        };
        for x in bridge.stiffener_stations(self.x_tolerance()) {
            let i = nearest(&self.x_stations, x);
            let web_height = bridge.girder_section(bridge.span_at(self.x_stations[i])).web_height;
            for &line in &self.girder_lines {
                self.model.point_masses.push(PointMass {
                    node: self.deck_nodes[i][line],
                    mass: stiffeners.mass(web_height, bridge.steel.density),
                    rotary_inertia: [0.0; 3],
                });
            }
        }
    }

    fn plane_cross_beams(&mut self) {
        let bridge = self.bridge;
        let thickness = bridge.deck.thickness;
        let (first, last) = (self.girder_lines[0], self.girder_lines[self.girder_lines.len() - 1]);
        for group in &bridge.cross_beams {
            let section = group.section.beam_section(&bridge.steel, group.additional_mass_per_length);
            let offset = [0.0, 0.0, -(thickness / 2.0 + group.top_below_deck + group.section.centroid_depth())];
            for x in &group.positions_x {
                let i = nearest(&self.x_stations, *x);
                for j in first..last {
                    self.add_eccentric_beam([self.deck_nodes[i][j], self.deck_nodes[i][j + 1]], section, offset);
                }
            }
        }
    }

    /// Rails as beams or masses; rectangles too unless `skip_rectangles` (full fidelity makes
    /// them shells).
    fn rails(&mut self, skip_rectangles: bool) {
        let bridge = self.bridge;
        let thickness = bridge.deck.thickness;
        let nx = self.x_stations.len();
        for rail in &bridge.rails {
            let j = nearest(&self.y_stations, rail.y);
            let beam = match rail.section {
                RailSection::Rectangle { .. } if skip_rectangles => None,
                RailSection::Rectangle { width, height } => Some((
                    rectangle_section(&bridge.concrete, width, height, bridge.concrete.density * width * height),
                    thickness / 2.0 + height / 2.0,
                )),
                RailSection::Beam { section, centroid_height } => Some((section, centroid_height)),
                RailSection::MassOnly { mass_per_length } => {
                    for i in 0..nx {
                        let left = if i > 0 { self.x_stations[i] - self.x_stations[i - 1] } else { 0.0 };
                        let right = if i + 1 < nx { self.x_stations[i + 1] - self.x_stations[i] } else { 0.0 };
                        self.model.point_masses.push(PointMass {
                            node: self.deck_nodes[i][j],
                            mass: mass_per_length * 0.5 * (left + right),
                            rotary_inertia: [0.0; 3],
                        });
                    }
                    None
                }
            };
            if let Some((section, height)) = beam {
                for i in 0..nx - 1 {
                    self.add_eccentric_beam(
                        [self.deck_nodes[i][j], self.deck_nodes[i + 1][j]],
                        section,
                        [0.0, 0.0, height],
                    );
                }
            }
        }
    }

    fn brackets(&mut self) {
        let bridge = self.bridge;
        let thickness = bridge.deck.thickness;
        let (first, last) = (self.girder_lines[0], self.girder_lines[self.girder_lines.len() - 1]);
        for group in &bridge.brackets {
            let section = group.section.beam_section(&bridge.steel, group.additional_mass_per_length);
            let offset = [0.0, 0.0, -(thickness / 2.0 + group.top_below_deck + group.section.centroid_depth())];
            for x in &group.positions_x {
                let i = nearest(&self.x_stations, *x);
                for tip in &group.tips_y {
                    let tip_line = nearest(&self.y_stations, *tip);
                    let range = if tip_line < first { tip_line..first } else { last..tip_line };
                    for j in range {
                        self.add_eccentric_beam([self.deck_nodes[i][j], self.deck_nodes[i][j + 1]], section, offset);
                    }
                }
            }
        }
    }

    fn stringers(&mut self) {
        let bridge = self.bridge;
        let thickness = bridge.deck.thickness;
        for stringer in &bridge.stringers {
            let j = nearest(&self.y_stations, stringer.y);
            let section = stringer.section.beam_section(&bridge.steel, stringer.additional_mass_per_length);
            let offset = [0.0, 0.0, -(thickness / 2.0 + stringer.top_below_deck + stringer.section.centroid_depth())];
            for i in 0..self.x_stations.len() - 1 {
                self.add_eccentric_beam([self.deck_nodes[i][j], self.deck_nodes[i + 1][j]], section, offset);
            }
        }
    }

    /// Plane fidelity: each block is an eccentric concrete rectangle (thickness along x ×
    /// height) along y on the deck nodes, centroid at half its height below the soffit.
    fn plane_end_blocks(&mut self) {
        let bridge = self.bridge;
        let thickness = bridge.deck.thickness;
        let block = bridge.end_blocks;
        let (first, last) = (self.girder_lines[0], self.girder_lines[self.girder_lines.len() - 1]);
        for x in bridge.block_stations() {
            let i = nearest(&self.x_stations, x);
            let mut parts = Vec::new();
            if let Some(group) = bridge.cross_beam_at(x, self.x_tolerance()) {
                parts.push((first, last, group.top_below_deck + group.section.depth(), group.section.area()));
            }
            if block.kind == EndBlockKind::UpToBrackets {
                for (tip, group) in bridge.farthest_brackets_at(x, self.x_tolerance()).into_iter().flatten() {
                    let tip_line = nearest(&self.y_stations, tip);
                    let (from, to) = if tip_line < first { (tip_line, first) } else { (last, tip_line) };
                    parts.push((from, to, group.top_below_deck + group.section.depth(), group.section.area()));
                }
            }
            for (from, to, height, encased) in parts {
                let mass = bridge.concrete.density * (block.thickness * height - encased);
                let section = rectangle_section(&bridge.concrete, block.thickness, height, mass);
                for j in from..to {
                    self.add_eccentric_beam(
                        [self.deck_nodes[i][j], self.deck_nodes[i][j + 1]],
                        section,
                        [0.0, 0.0, -(thickness / 2.0 + height / 2.0)],
                    );
                }
            }
        }
    }

    /// Plane fidelity: per bearing line, per girder, the bearing's position (bottom of the
    /// bottom flange) and the girder's deck node it carries.
    fn plane_bearing_leaders(&self) -> Vec<Vec<([f64; 3], NodeId)>> {
        let bridge = self.bridge;
        self.support_positions
            .iter()
            .enumerate()
            .map(|(line, x)| {
                let i = nearest(&self.x_stations, *x);
                let span = line.min(bridge.spans.len() - 1);
                let depth = bridge.deck.thickness / 2.0 + bridge.girder_section(span).depth();
                self.girder_lines
                    .iter()
                    .zip(&bridge.girders.positions_y)
                    .map(|(&j, y)| ([self.x_stations[i], *y, -depth], self.deck_nodes[i][j]))
                    .collect()
            })
            .collect()
    }
}
