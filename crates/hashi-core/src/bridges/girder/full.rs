//! Full fidelity (the source's "full 3-D" model): girder webs and flanges, cross-beam webs,
//! rectangular parapets and end blocks as flat shells.
//!
//! # Girders
//!
//! Each girder is a web in the x-z plane at its y and two flanges in horizontal planes, all
//! flat shells on the deck's x stations:
//!
//! - the web spans between the flanges' mid-planes (depths below the deck's soffit tf/2 and
//!   tf + hw + bf/2), on node rows at fractions η of that span common to the whole bridge: at
//!   least [`super::MeshDensity::web_elements`] equal rows, plus the rows of the cross-beam
//!   flanges (and, for blocks up to the brackets, of the brackets' soffits) computed on the
//!   first span's section; rows closer than a quarter of an element are merged. Its density is
//!   scaled so that its mass per length is ρ_s t_w h_w plus the girder's added mass (the web
//!   panel modelled is (tf + bf)/2 taller than the clear web, whose stiffness it therefore
//!   slightly overstates);
//! - the top flange is two shells across, on its mid-plane, each of its three nodes (edges and
//!   web) the follower of a rigid link from the deck node above (the flange's edges are deck
//!   grid lines in this fidelity). This is the real eccentricity (t/2 + tf/2) with full
//!   composite action over the flange's width (shear studs), not a flange merged into the deck;
//! - the bottom flange is two shells across on its mid-plane, free of the deck.
//!
//! A station on a bearing line takes the section of the span on its left; where sections
//! change, the elements next to it are planar trapezoids. All sections must share the top
//! flange width (the deck lines of its edges).
//!
//! # Cross beams
//!
//! The web is shells in the y-z plane at the cross beam's station, between the first and last
//! girder webs (sharing their nodes), from the web row nearest its top to the row nearest its
//! bottom; its density is scaled to ρ_s t_w h_w plus its added mass per length. The flanges are
//! beams along y on the web's top and bottom node rows (plate sections b × t, no offset). Cross
//! beams do not touch the deck: they hang from the girder webs.
//!
//! # Rails, blocks, bearings
//!
//! A rectangular parapet is a vertical wall of shells (its width as thickness) from the deck's
//! mid-surface to its top, at least two rows, density scaled to ρ_c b h; other rails are as in
//! the plane fidelity. End blocks are concrete walls (see [`super::EndBlocks`]) on the deck
//! nodes, girder-web nodes and cross-beam web nodes of their station. A bearing sits under the
//! bottom flange's web node (its leader through a rigid link of length bf/2). Stiffeners are not
//! modelled (their mass may be given as the girders' added mass).

use std::collections::BTreeMap;

use super::{EndBlockKind, Mesh, PlateGirderSection, nearest};
use crate::fem::{BeamSection, NodeId, RigidLink, ShellMaterial, ShellNodes, ShellSection};

/// Depths below the deck's soffit (m) of the top and bottom flanges' mid-planes.
fn web_ends(section: &PlateGirderSection) -> (f64, f64) {
    (
        section.top_flange_thickness / 2.0,
        section.top_flange_thickness + section.web_height + section.bottom_flange_thickness / 2.0,
    )
}

/// Node-row fractions η of the web (0 at the top flange, 1 at the bottom flange): 0, 1 and the
/// `breaks`, merged within a quarter element, each interval divided into parts no larger than
/// 1 / `elements`.
fn web_levels(mut breaks: Vec<f64>, elements: usize) -> Vec<f64> {
    let size = 1.0 / elements as f64;
    let tolerance = 0.25 * size;
    breaks.sort_by(f64::total_cmp);
    let mut kept = vec![0.0, 1.0];
    for value in breaks {
        if kept.iter().all(|k: &f64| (value - k).abs() > tolerance) {
            kept.push(value);
        }
    }
    kept.sort_by(f64::total_cmp);
    let mut levels = vec![0.0];
    for pair in kept.windows(2) {
        let length = pair[1] - pair[0];
        let parts = ((length / size) - 1e-9).ceil().max(1.0) as usize;
        for part in 1..=parts {
            levels.push(pair[0] + length * part as f64 / parts as f64);
        }
    }
    levels
}

/// A flat plate of a plate section as a beam (along its length, orientation z up): width b
/// horizontal, thickness t vertical.
fn flange_beam(material: &super::Material, width: f64, thickness: f64) -> BeamSection {
    let area = width * thickness;
    let (long, short) = if width > thickness { (width, thickness) } else { (thickness, width) };
    let ratio = short / long;
    let torsion = long * short.powi(3) * (1.0 / 3.0 - 0.21 * ratio * (1.0 - ratio.powi(4) / 12.0));
    let second_moment_y = width * thickness.powi(3) / 12.0;
    let second_moment_z = thickness * width.powi(3) / 12.0;
    BeamSection {
        youngs_modulus: material.youngs_modulus,
        shear_modulus: material.shear_modulus(),
        area,
        second_moment_y,
        second_moment_z,
        torsion_constant: torsion,
        mass_per_length: material.density * area,
        rotary_inertia_per_length: material.density * (second_moment_y + second_moment_z),
    }
}

/// The girder webs' node rows and the nodes of the cross-section planes at the stations.
pub(super) struct WebFrame {
    /// Row fractions η (0 top flange, 1 bottom flange).
    levels: Vec<f64>,
    /// z (m) of row r at station i, `z[i][r]`.
    z: Vec<Vec<f64>>,
    /// Nodes of the cross-section planes by (station i, deck line j, row r), below the deck.
    nodes: BTreeMap<(usize, usize, usize), NodeId>,
    /// Web nodes `columns[k][i][r]` of girder k at station i, row r (row 0 = top flange mid-plane).
    columns: Vec<Vec<Vec<NodeId>>>,
}

impl WebFrame {
    pub(super) fn new(mesh: &Mesh<'_>) -> WebFrame {
        let bridge = mesh.bridge;
        let (top, bottom) = web_ends(&bridge.girder_section(0));
        let eta = |depth: f64| ((depth - top) / (bottom - top)).clamp(0.0, 1.0);
        let mut breaks = Vec::new();
        for group in &bridge.cross_beams {
            let web_top = group.top_below_deck + group.section.top_flange_thickness;
            breaks.push(eta(web_top));
            breaks.push(eta(web_top + group.section.web_height));
        }
        if bridge.end_blocks.kind == EndBlockKind::UpToBrackets {
            for group in &bridge.brackets {
                breaks.push(eta(group.top_below_deck + group.section.depth()));
            }
        }
        let levels = web_levels(breaks, bridge.mesh.web_elements);
        let half_deck = bridge.deck.thickness / 2.0;
        let z = mesh
            .x_stations
            .iter()
            .map(|x| {
                let (top, bottom) = web_ends(&bridge.girder_section(bridge.span_at(*x)));
                levels.iter().map(|eta| -(half_deck + top + eta * (bottom - top))).collect()
            })
            .collect();
        WebFrame { levels, z, nodes: BTreeMap::new(), columns: Vec::new() }
    }

    /// The row nearest to depth `depth` (m below the soffit) on the first span's section.
    fn row_at_depth(&self, mesh: &Mesh<'_>, depth: f64) -> usize {
        let (top, bottom) = web_ends(&mesh.bridge.girder_section(0));
        nearest(&self.levels, ((depth - top) / (bottom - top)).clamp(0.0, 1.0))
    }

    fn last_row(&self) -> usize {
        self.levels.len() - 1
    }

    /// The node of the cross-section plane at station i, deck line j, row r (created if new).
    fn node_at(&mut self, mesh: &mut Mesh<'_>, i: usize, j: usize, r: usize) -> NodeId {
        if let Some(node) = self.nodes.get(&(i, j, r)) {
            return *node;
        }
        let node = mesh.model.add_node([mesh.x_stations[i], mesh.y_stations[j], self.z[i][r]]);
        self.nodes.insert((i, j, r), node);
        node
    }

    fn record_vertical(mesh: &mut Mesh<'_>, i: usize, j: usize, points: impl IntoIterator<Item = (f64, NodeId)>) {
        let deck = mesh.deck_nodes[i][j];
        let line = mesh.vertical_lines.entry((i, j)).or_insert_with(|| vec![(0.0, deck)]);
        line.extend(points);
    }

    fn steel_section(mesh: &Mesh<'_>, thickness: f64, density: f64) -> ShellSection {
        let steel = mesh.bridge.steel;
        ShellSection {
            thickness,
            density,
            material: ShellMaterial::Isotropic {
                youngs_modulus: steel.youngs_modulus,
                poisson_ratio: steel.poisson_ratio,
            },
            prestress: None,
        }
    }

    fn concrete_section(mesh: &Mesh<'_>, thickness: f64, density: f64) -> ShellSection {
        let concrete = mesh.bridge.concrete;
        ShellSection {
            thickness,
            density,
            material: ShellMaterial::Isotropic {
                youngs_modulus: concrete.youngs_modulus,
                poisson_ratio: concrete.poisson_ratio,
            },
            prestress: None,
        }
    }

    fn quad(mesh: &mut Mesh<'_>, nodes: [NodeId; 4], section: ShellSection) {
        let mass = mesh.bridge.mass;
        mesh.model.add_shell(ShellNodes::Quad(nodes), section, mass);
    }

    /// Girder webs and flanges as shells, the top flange tied to the deck by rigid links.
    pub(super) fn girders(&mut self, mesh: &mut Mesh<'_>) {
        let bridge = mesh.bridge;
        let nx = mesh.x_stations.len();
        let rows = self.levels.len();
        let half_top = bridge.girders.sections[0].top_flange_width / 2.0;
        for line in mesh.girder_lines.clone() {
            let y = mesh.y_stations[line];
            let edge_lines = [nearest(&mesh.y_stations, y - half_top), nearest(&mesh.y_stations, y + half_top)];
            let mut webs = Vec::with_capacity(nx);
            let mut bottom_edges = Vec::with_capacity(nx);
            let mut top_edges = Vec::with_capacity(nx);
            for i in 0..nx {
                let x = mesh.x_stations[i];
                let section = bridge.girder_section(bridge.span_at(x));
                let web: Vec<NodeId> = (0..rows).map(|r| mesh.model.add_node([x, y, self.z[i][r]])).collect();
                mesh.model.rigid_links.push(RigidLink { leader: mesh.deck_nodes[i][line], follower: web[0] });
                let top_flange = self.z[i][0];
                let tops = edge_lines.map(|j| {
                    let node = mesh.model.add_node([x, mesh.y_stations[j], top_flange]);
                    mesh.model.rigid_links.push(RigidLink { leader: mesh.deck_nodes[i][j], follower: node });
                    node
                });
                let half_bottom = section.bottom_flange_width / 2.0;
                let bottom_flange = self.z[i][rows - 1];
                let bottoms = [-half_bottom, half_bottom].map(|dy| mesh.model.add_node([x, y + dy, bottom_flange]));
                for (r, node) in web.iter().enumerate() {
                    self.nodes.insert((i, line, r), *node);
                }
                for (j, node) in edge_lines.iter().zip(tops) {
                    self.nodes.insert((i, *j, 0), node);
                    Self::record_vertical(mesh, i, *j, [(top_flange, node)]);
                }
                Self::record_vertical(mesh, i, line, (0..rows).map(|r| (self.z[i][r], web[r])));
                webs.push(web);
                top_edges.push(tops);
                bottom_edges.push(bottoms);
            }
            for i in 0..nx - 1 {
                let span = bridge.span_at(0.5 * (mesh.x_stations[i] + mesh.x_stations[i + 1]));
                let section = bridge.girder_section(span);
                let (top, bottom) = web_ends(&section);
                let web_mass = bridge.steel.density * section.web_thickness * section.web_height
                    + bridge.girders.additional_mass_per_length;
                let web_section = Self::steel_section(
                    mesh,
                    section.web_thickness,
                    web_mass / (section.web_thickness * (bottom - top)),
                );
                for r in 0..rows - 1 {
                    let nodes = [webs[i][r], webs[i + 1][r], webs[i + 1][r + 1], webs[i][r + 1]];
                    Self::quad(mesh, nodes, web_section);
                }
                let top = Self::steel_section(mesh, section.top_flange_thickness, bridge.steel.density);
                let bottom = Self::steel_section(mesh, section.bottom_flange_thickness, bridge.steel.density);
                let (centre, next) = (webs[i][0], webs[i + 1][0]);
                Self::quad(mesh, [top_edges[i][0], top_edges[i + 1][0], next, centre], top);
                Self::quad(mesh, [centre, next, top_edges[i + 1][1], top_edges[i][1]], top);
                let (centre, next) = (webs[i][rows - 1], webs[i + 1][rows - 1]);
                Self::quad(mesh, [bottom_edges[i][0], bottom_edges[i + 1][0], next, centre], bottom);
                Self::quad(mesh, [centre, next, bottom_edges[i + 1][1], bottom_edges[i][1]], bottom);
            }
            self.columns.push(webs);
        }
        self.stiffeners(mesh);
    }

    /// Stiffener pairs as beams along the web columns at the bearing lines and cross beams.
    fn stiffeners(&mut self, mesh: &mut Mesh<'_>) {
        let bridge = mesh.bridge;
        let Some(stiffeners) = bridge.girders.stiffeners else {
            return;
        };
        let rows = self.levels.len();
        for x in bridge.stiffener_stations(mesh.x_tolerance()) {
            let i = nearest(&mesh.x_stations, x);
            let section = bridge.girder_section(bridge.span_at(mesh.x_stations[i]));
            let (width, thickness) = (stiffeners.width, stiffeners.thickness);
            let modelled = self.z[i][0] - self.z[i][rows - 1];
            let area = 2.0 * width * thickness;
            let out_of_plane = thickness * (2.0 * width + section.web_thickness).powi(3) / 12.0;
            let in_plane = 2.0 * width * thickness.powi(3) / 12.0;
            let mass_per_length = stiffeners.mass(section.web_height, bridge.steel.density) / modelled;
            let beam = BeamSection {
                youngs_modulus: bridge.steel.youngs_modulus,
                shear_modulus: bridge.steel.shear_modulus(),
                area,
                // Orientation global x: local z = global x, local y = −global y; I_y bends in
                // the web's plane, I_z out of it.
                second_moment_y: in_plane,
                second_moment_z: out_of_plane,
                torsion_constant: 2.0 * width * thickness.powi(3) / 3.0,
                mass_per_length,
                rotary_inertia_per_length: mass_per_length / area * (in_plane + out_of_plane),
            };
            for column in &self.columns {
                for r in 0..rows - 1 {
                    mesh.model.add_beam([column[i][r], column[i][r + 1]], beam, [1.0, 0.0, 0.0], bridge.mass);
                }
            }
        }
    }

    /// The rows (top, bottom) of a cross beam's web, at least one row apart.
    fn cross_beam_rows(&self, mesh: &Mesh<'_>, group: &super::CrossBeams) -> (usize, usize) {
        let web_top = group.top_below_deck + group.section.top_flange_thickness;
        let mut top = self.row_at_depth(mesh, web_top);
        let mut bottom = self.row_at_depth(mesh, web_top + group.section.web_height);
        if bottom <= top {
            if top < self.last_row() {
                bottom = top + 1;
            } else {
                top = bottom - 1;
            }
        }
        (top, bottom)
    }

    /// Cross-beam webs as shells between the girder webs, flanges as beams.
    pub(super) fn cross_beams(&mut self, mesh: &mut Mesh<'_>) {
        let bridge = mesh.bridge;
        let (first, last) = (mesh.girder_lines[0], mesh.girder_lines[mesh.girder_lines.len() - 1]);
        for group in &bridge.cross_beams {
            let (top, bottom) = self.cross_beam_rows(mesh, group);
            let plates = group.section;
            let top_flange = flange_beam(&bridge.steel, plates.top_flange_width, plates.top_flange_thickness);
            let bottom_flange = flange_beam(&bridge.steel, plates.bottom_flange_width, plates.bottom_flange_thickness);
            for x in &group.positions_x {
                let i = nearest(&mesh.x_stations, *x);
                let height = self.z[i][top] - self.z[i][bottom];
                let web_mass =
                    bridge.steel.density * plates.web_thickness * plates.web_height + group.additional_mass_per_length;
                let web = Self::steel_section(mesh, plates.web_thickness, web_mass / (plates.web_thickness * height));
                for j in first..last {
                    for r in top..bottom {
                        let nodes = [
                            self.node_at(mesh, i, j, r),
                            self.node_at(mesh, i, j + 1, r),
                            self.node_at(mesh, i, j + 1, r + 1),
                            self.node_at(mesh, i, j, r + 1),
                        ];
                        Self::quad(mesh, nodes, web);
                    }
                    for (r, section) in [(top, top_flange), (bottom, bottom_flange)] {
                        let nodes = [self.node_at(mesh, i, j, r), self.node_at(mesh, i, j + 1, r)];
                        mesh.model.add_beam(nodes, section, [0.0, 0.0, 1.0], bridge.mass);
                    }
                }
            }
        }
    }

    /// Rectangular parapets as vertical walls of shells from the deck's mid-surface to their top.
    pub(super) fn rails(&mut self, mesh: &mut Mesh<'_>) {
        let bridge = mesh.bridge;
        let (top, bottom) = web_ends(&bridge.girder_section(0));
        let row_size = (bottom - top) / bridge.mesh.web_elements as f64;
        let nx = mesh.x_stations.len();
        for rail in &bridge.rails {
            let super::RailSection::Rectangle { width, height } = rail.section else {
                continue;
            };
            let j = nearest(&mesh.y_stations, rail.y);
            let wall = bridge.deck.thickness / 2.0 + height;
            let rows = ((wall / row_size) - 1e-9).ceil().max(2.0) as usize;
            let section = Self::concrete_section(mesh, width, bridge.concrete.density * height / wall);
            let mut columns = Vec::with_capacity(nx);
            for i in 0..nx {
                let deck = mesh.deck_nodes[i][j];
                let [x, y, _] = mesh.model.position(deck);
                let mut column = vec![deck];
                for r in 1..=rows {
                    column.push(mesh.model.add_node([x, y, wall * r as f64 / rows as f64]));
                }
                Self::record_vertical(mesh, i, j, (1..=rows).map(|r| (wall * r as f64 / rows as f64, column[r])));
                columns.push(column);
            }
            for i in 0..nx - 1 {
                for r in 0..rows {
                    let nodes = [columns[i][r], columns[i + 1][r], columns[i + 1][r + 1], columns[i][r + 1]];
                    Self::quad(mesh, nodes, section);
                }
            }
        }
    }

    /// End blocks as concrete walls on the deck, girder-web and cross-beam nodes of their station.
    pub(super) fn end_blocks(&mut self, mesh: &mut Mesh<'_>) {
        let bridge = mesh.bridge;
        let block = bridge.end_blocks;
        let (first, last) = (mesh.girder_lines[0], mesh.girder_lines[mesh.girder_lines.len() - 1]);
        let tolerance = mesh.x_tolerance();
        for x in bridge.block_stations() {
            let i = nearest(&mesh.x_stations, x);
            // (from line, to line, bottom row, real height below the soffit m, encased steel area m²)
            let mut parts = Vec::new();
            if let Some(group) = bridge.cross_beam_at(x, tolerance) {
                let (_, bottom) = self.cross_beam_rows(mesh, group);
                parts.push((first, last, bottom, group.top_below_deck + group.section.depth(), group.section.area()));
            }
            if block.kind == EndBlockKind::UpToBrackets {
                for (tip, group) in bridge.farthest_brackets_at(x, tolerance).into_iter().flatten() {
                    let tip_line = nearest(&mesh.y_stations, tip);
                    let (from, to) = if tip_line < first { (tip_line, first) } else { (last, tip_line) };
                    let depth = group.top_below_deck + group.section.depth();
                    parts.push((from, to, self.row_at_depth(mesh, depth), depth, group.section.area()));
                }
            }
            for (from, to, bottom, height, encased) in parts {
                let modelled = -self.z[i][bottom];
                let density =
                    bridge.concrete.density * (block.thickness * height - encased) / (block.thickness * modelled);
                let section = Self::concrete_section(mesh, block.thickness, density);
                for j in from..to {
                    let column = |frame: &mut WebFrame, mesh: &mut Mesh<'_>, j: usize| {
                        let mut nodes = vec![mesh.deck_nodes[i][j]];
                        for r in 0..=bottom {
                            nodes.push(frame.node_at(mesh, i, j, r));
                        }
                        nodes
                    };
                    let left = column(self, mesh, j);
                    let right = column(self, mesh, j + 1);
                    for r in 0..left.len() - 1 {
                        Self::quad(mesh, [left[r], right[r], right[r + 1], left[r + 1]], section);
                    }
                }
            }
        }
    }

    /// Per bearing line, per girder, the bearing's position (bottom of the bottom flange) and
    /// the bottom flange's web node it carries.
    pub(super) fn bearing_leaders(&self, mesh: &mut Mesh<'_>) -> Vec<Vec<([f64; 3], NodeId)>> {
        let bridge = mesh.bridge;
        let last = self.last_row();
        mesh.support_positions
            .iter()
            .map(|x| {
                let i = nearest(&mesh.x_stations, *x);
                let section = bridge.girder_section(bridge.span_at(mesh.x_stations[i]));
                let z = self.z[i][last] - section.bottom_flange_thickness / 2.0;
                self.columns
                    .iter()
                    .zip(&bridge.girders.positions_y)
                    .map(|(column, y)| ([mesh.x_stations[i], *y, z], column[i][last]))
                    .collect()
            })
            .collect()
    }
}
