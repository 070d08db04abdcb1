//! Gmsh `.msh` 4.1 import (ASCII and binary) and `[bridge.mesh]` of a model file: a bridge
//! whose shells, beams, supports, point masses and named points come from the physical groups of
//! a Gmsh mesh.
//!
//! Reading is a thin adapter around `mshio` (nodes, elements, entities) plus two readers of our
//! own: `$PhysicalNames` (which mshio skips) and the node tags of `$Nodes` (mshio drops them when
//! the tags are dense, and the blocks need not list them in order, so they are never assumed).
//! Accepted elements: 1-node points (Gmsh type 15), 2-node lines (1), 3-node triangles (2) and
//! 4-node quadrilaterals (3); any other type is an error naming the file, the type and the block.
//! Coordinates are taken in metres.
//!
//! ```toml
//! [bridge.mesh]
//! file = "plate.msh"                 # relative to the model file
//! mass = "consistent"                # or "lumped"
//! deck_group = "deck"                # optional: the shells tyres run on (lanes along +x)
//! carriageway_y_m = [-3.0, 3.0]      # optional: the y range tyres may use (m)
//!
//! [[bridge.mesh.shells]]             # every triangle and quadrilateral of the group
//! group = "deck"
//! thickness_m = 0.2
//! material = { youngs_modulus_pa = 3.0e10, poisson_ratio = 0.2, density_kg_per_m3 = 2500.0 }
//! # or orthotropic = { youngs_modulus_1_pa, youngs_modulus_2_pa, poisson_ratio_12,
//! #                    shear_modulus_12_pa, shear_modulus_13_pa, shear_modulus_23_pa,
//! #                    axis_1 = [1.0, 0.0, 0.0], density_kg_per_m3 }
//!
//! [[bridge.mesh.beams]]              # every 2-node line of the group
//! group = "girders"
//! orientation = [0.0, 0.0, 1.0]      # a vector in the local x-z plane (see fem::Beam)
//! section = { youngs_modulus_pa = 2.06e11, shear_modulus_pa = 7.92e10, area_m2 = 0.05,
//!             second_moment_vertical_m4 = 0.01, second_moment_lateral_m4 = 0.002,
//!             torsion_constant_m4 = 1e-4, mass_per_length_kg_per_m = 400.0,
//!             rotary_inertia_kg_m2_per_m = 10.0 }
//!
//! [[bridge.mesh.supports]]           # every node of the group (any dimension)
//! group = "edges"
//! kind = "pin"       # fixed (all six DOFs), pin (ux, uy, uz), roller (uy, uz),
//!                    # dofs (with dofs = ["uz", "rx"]), or spring (ground springs per node:
//!                    # translational_n_per_m = [kx, ky, kz], rotational_nm_per_rad = [..])
//!
//! [[bridge.mesh.point_masses]]       # on every node of the group
//! group = "lamp_posts"
//! mass_kg = 150.0                    # per node
//! rotary_inertia_kg_m2 = [0.0, 0.0, 0.0]
//!
//! [[bridge.mesh.points]]             # a named output point: a group holding one node
//! name = "mid"
//! group = "centre"
//! ```

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use hashi_core::fem::{
    BeamSection, Dof, DofSet, GroundSpring, MassKind, Model, NodeId, PointMass, ShellMaterial, ShellNodes, ShellSection,
};
use mshio::ElementType;
use serde::Deserialize;

use crate::error::InputError;
use crate::girder_input::MaterialInput;
use crate::model_file::{Context, MassInput, SectionInput};

/// Why a `.msh` file could not be read; every variant names the file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GmshError {
    /// The file cannot be read.
    #[error("{file}: cannot read the file: {message}")]
    Read {
        /// The file.
        file: PathBuf,
        /// The system's message.
        message: String,
    },
    /// The file does not start with a `$MeshFormat` header.
    #[error("{file}: not a Gmsh mesh (no `$MeshFormat` header on line 1)")]
    NotGmsh {
        /// The file.
        file: PathBuf,
    },
    /// A format version other than 4.1.
    #[error(
        "{file}:2: MSH format version {version} is not supported; save the mesh as version 4.1 (Gmsh: -format msh41)"
    )]
    Version {
        /// The file.
        file: PathBuf,
        /// The version as written.
        version: String,
    },
    /// A header field other than the version is unsupported.
    #[error("{file}:2: {message}")]
    Header {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// mshio's parser failed.
    #[error("{file}: byte {offset}{}: {message}", line.map(|l| format!(" (line {l})")).unwrap_or_default())]
    Parse {
        /// The file.
        file: PathBuf,
        /// Byte offset of the error.
        offset: usize,
        /// Line, for ASCII files.
        line: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A `$PhysicalNames` line is malformed.
    #[error("{file}:{line}: $PhysicalNames: {message}")]
    PhysicalNames {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The `$Nodes` section is inconsistent with what mshio read.
    #[error("{file}: $Nodes: {message}")]
    Nodes {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An element type Hashi does not take.
    #[error(
        "{file}: $Elements block {block} (entity dimension {entity_dimension}, tag {entity_tag}): element type {element_type} is not supported; use 1-node points, 2-node lines, 3-node triangles or 4-node quadrilaterals"
    )]
    UnsupportedElement {
        /// The file.
        file: PathBuf,
        /// 1-based block number.
        block: usize,
        /// Gmsh's name and number of the type (e.g. `Tet4 (4)`).
        element_type: String,
        /// Dimension of the block's entity.
        entity_dimension: i32,
        /// Tag of the block's entity.
        entity_tag: i32,
    },
    /// An element references a node tag absent from `$Nodes`.
    #[error(
        "{file}: $Elements block {block}: element {element_tag} references node {node_tag}, which $Nodes does not define"
    )]
    MissingNode {
        /// The file.
        file: PathBuf,
        /// 1-based block number.
        block: usize,
        /// The element's tag.
        element_tag: u64,
        /// The missing node tag.
        node_tag: u64,
    },
}

/// Kind of a mesh element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshElementKind {
    /// A 1-node point.
    Point,
    /// A 2-node line.
    Line,
    /// A 3-node triangle.
    Triangle,
    /// A 4-node quadrilateral.
    Quad,
}

/// One element of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshElement {
    /// Its kind.
    pub kind: MeshElementKind,
    /// Its Gmsh tag.
    pub tag: u64,
    /// Its nodes as indices into [`GmshMesh::nodes`], in Gmsh's order.
    pub nodes: Vec<usize>,
    /// Dimension and tag of the geometric entity it belongs to.
    pub entity: (i32, i32),
    /// 1-based number of its `$Elements` block.
    pub block: usize,
}

/// A physical group of `$PhysicalNames`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PhysicalGroup {
    /// Dimension (0 points, 1 curves, 2 surfaces, 3 volumes).
    pub dimension: i32,
    /// Physical tag.
    pub tag: i32,
    /// Name.
    pub name: String,
}

/// A mesh read from a `.msh` 4.1 file.
#[derive(Clone, Debug, PartialEq)]
pub struct GmshMesh {
    /// Node coordinates (m), in the order of the file.
    pub nodes: Vec<[f64; 3]>,
    /// Gmsh tag of each node (sparse tags are kept as they are).
    pub node_tags: Vec<u64>,
    /// Elements in the order of the file.
    pub elements: Vec<MeshElement>,
    /// Named physical groups.
    pub physical_groups: Vec<PhysicalGroup>,
    /// Physical tags of each entity, by (dimension, entity tag).
    pub entity_groups: HashMap<(i32, i32), Vec<i32>>,
}

impl GmshMesh {
    /// The groups named `name` (Gmsh allows one per dimension).
    pub fn groups_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a PhysicalGroup> + 'a {
        self.physical_groups.iter().filter(move |group| group.name == name)
    }

    /// Whether element `element` belongs to group `group`.
    pub fn element_in(&self, element: &MeshElement, group: &PhysicalGroup) -> bool {
        element.entity.0 == group.dimension
            && self.entity_groups.get(&element.entity).is_some_and(|tags| tags.contains(&group.tag))
    }

    /// The elements of every group named `name`.
    pub fn elements_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a MeshElement> + 'a {
        let groups: Vec<&PhysicalGroup> = self.groups_named(name).collect();
        self.elements.iter().filter(move |element| groups.iter().any(|group| self.element_in(element, group)))
    }

    /// The nodes (indices into [`GmshMesh::nodes`], increasing, once each) of the elements of
    /// every group named `name`.
    pub fn nodes_named(&self, name: &str) -> Vec<usize> {
        let mut nodes: Vec<usize> =
            self.elements_named(name).flat_map(|element| element.nodes.iter().copied()).collect();
        nodes.sort_unstable();
        nodes.dedup();
        nodes
    }
}

/// Reads a `.msh` 4.1 file (ASCII or binary).
pub fn read_gmsh(path: &Path) -> Result<GmshMesh, GmshError> {
    let bytes =
        crate::limits::read_bytes_checked(path, crate::limits::MAX_DATA_BYTES).map_err(|error| GmshError::Read {
            file: path.to_path_buf(),
            message: error.message.trim_start_matches("cannot read the file: ").to_string(),
        })?;
    parse_gmsh(path, &bytes)
}

/// The fields of the `$MeshFormat` line.
struct Header {
    binary: bool,
    /// Bytes after the end of the `$MeshFormat` line (where a binary file's endianness word is).
    end_of_line: usize,
}

fn read_header(file: &Path, bytes: &[u8]) -> Result<Header, GmshError> {
    let not_gmsh = || GmshError::NotGmsh { file: file.to_path_buf() };
    let first_end = bytes.iter().position(|b| *b == b'\n').ok_or_else(not_gmsh)?;
    if String::from_utf8_lossy(&bytes[..first_end]).trim() != "$MeshFormat" {
        return Err(not_gmsh());
    }
    let rest = &bytes[first_end + 1..];
    let second_end = rest.iter().position(|b| *b == b'\n').ok_or_else(not_gmsh)?;
    let line = String::from_utf8_lossy(&rest[..second_end]).to_string();
    let fields: Vec<&str> = line.split_whitespace().collect();
    let version = fields.first().copied().unwrap_or("");
    if version != "4.1" {
        return Err(GmshError::Version { file: file.to_path_buf(), version: version.to_string() });
    }
    let header_error = |message: String| GmshError::Header { file: file.to_path_buf(), message };
    let binary = match fields.get(1).copied() {
        Some("0") => false,
        Some("1") => true,
        other => {
            return Err(header_error(format!("file type `{}`: expected 0 (ASCII) or 1 (binary)", other.unwrap_or(""))));
        }
    };
    if fields.get(2).copied() != Some("8") {
        return Err(header_error(format!(
            "data size `{}`: only 8-byte size_t is supported",
            fields.get(2).copied().unwrap_or("")
        )));
    }
    Ok(Header { binary, end_of_line: first_end + 1 + second_end + 1 })
}

/// 1-based line of byte `offset`.
fn line_of(bytes: &[u8], offset: usize) -> usize {
    bytes[..offset.min(bytes.len())].iter().filter(|b| **b == b'\n').count() + 1
}

/// Byte offset just after the line `tag` (a section start at the beginning of a line).
fn section_start(bytes: &[u8], tag: &[u8]) -> Option<usize> {
    let mut start = 0;
    while start + tag.len() <= bytes.len() {
        let at_line_start = start == 0 || bytes[start - 1] == b'\n';
        if at_line_start && bytes[start..].starts_with(tag) {
            let rest = &bytes[start + tag.len()..];
            let end = rest.iter().position(|b| *b == b'\n')?;
            if rest[..end].iter().all(|b| b.is_ascii_whitespace()) {
                return Some(start + tag.len() + end + 1);
            }
        }
        start += 1;
    }
    None
}

/// Our own `$PhysicalNames` reader (mshio skips the section). The section is ASCII in binary
/// files too.
fn read_physical_names(file: &Path, bytes: &[u8]) -> Result<Vec<PhysicalGroup>, GmshError> {
    let Some(start) = section_start(bytes, b"$PhysicalNames") else {
        return Ok(Vec::new());
    };
    let first_line = line_of(bytes, start);
    let text_end = bytes[start..]
        .windows(b"$EndPhysicalNames".len())
        .position(|w| w == b"$EndPhysicalNames")
        .map(|p| start + p)
        .ok_or_else(|| GmshError::PhysicalNames {
            file: file.to_path_buf(),
            line: first_line,
            message: "no `$EndPhysicalNames`".into(),
        })?;
    let text = String::from_utf8_lossy(&bytes[start..text_end]);
    let mut lines = text.lines().enumerate().map(|(index, line)| (first_line + index, line));
    let error = |line: usize, message: String| GmshError::PhysicalNames { file: file.to_path_buf(), line, message };
    let (count_line, count_text) = lines.next().ok_or_else(|| error(first_line, "missing the count".into()))?;
    let count: usize =
        count_text.trim().parse().map_err(|_| error(count_line, format!("`{}` is not a count", count_text.trim())))?;
    // The count is the file's word: a name takes a line, so no more than the file has lines
    // are reserved (a count of 2^63 used to abort on the allocation).
    let mut groups = Vec::with_capacity(count.min(bytes.len() / 2));
    for _ in 0..count {
        let (line, content) =
            lines.next().ok_or_else(|| error(count_line, format!("{count} names announced, fewer given")))?;
        let content = content.trim();
        let mut parts = content.splitn(3, char::is_whitespace);
        let dimension = parts.next().and_then(|p| p.parse::<i32>().ok());
        let tag = parts.next().and_then(|p| p.parse::<i32>().ok());
        let name = parts.next().map(str::trim);
        match (dimension, tag, name) {
            (Some(dimension), Some(tag), Some(name))
                if name.len() >= 2 && name.starts_with('"') && name.ends_with('"') =>
            {
                groups.push(PhysicalGroup { dimension, tag, name: name[1..name.len() - 1].to_string() });
            }
            _ => return Err(error(line, format!("expected `dimension tag \"name\"`, got `{content}`"))),
        }
    }
    Ok(groups)
}

/// Reads numbers from a section, as ASCII tokens or binary little/big-endian words.
struct NumberReader<'a> {
    bytes: &'a [u8],
    position: usize,
    binary: bool,
    little_endian: bool,
}

impl NumberReader<'_> {
    fn token(&mut self) -> Option<&str> {
        while self.position < self.bytes.len() && self.bytes[self.position].is_ascii_whitespace() {
            self.position += 1;
        }
        let start = self.position;
        while self.position < self.bytes.len() && !self.bytes[self.position].is_ascii_whitespace() {
            self.position += 1;
        }
        std::str::from_utf8(&self.bytes[start..self.position]).ok().filter(|t| !t.is_empty())
    }

    fn word<const N: usize>(&mut self) -> Option<[u8; N]> {
        let slice = self.bytes.get(self.position..self.position + N)?;
        self.position += N;
        let mut word = [0u8; N];
        word.copy_from_slice(slice);
        Some(word)
    }

    fn size(&mut self) -> Option<u64> {
        if self.binary {
            let word = self.word::<8>()?;
            Some(if self.little_endian { u64::from_le_bytes(word) } else { u64::from_be_bytes(word) })
        } else {
            self.token()?.parse().ok()
        }
    }

    fn int(&mut self) -> Option<i32> {
        if self.binary {
            let word = self.word::<4>()?;
            Some(if self.little_endian { i32::from_le_bytes(word) } else { i32::from_be_bytes(word) })
        } else {
            self.token()?.parse().ok()
        }
    }

    fn skip_floats(&mut self, count: usize) -> Option<()> {
        if self.binary {
            self.position = self.position.checked_add(8 * count).filter(|p| *p <= self.bytes.len())?;
        } else {
            for _ in 0..count {
                self.token()?;
            }
        }
        Some(())
    }
}

/// Refuses a `$Nodes` or `$Elements` header (blocks, count, smallest tag, largest tag) with no
/// entries or a smallest tag above the largest: mshio computes `largest - smallest` and
/// `count - 1` unchecked (a panic in a debug build, a wrapped number otherwise).
fn check_section_counts(file: &Path, bytes: &[u8], binary: bool, little_endian: bool) -> Result<(), GmshError> {
    // Every header of each kind: a file may repeat a section, and mshio reads them all.
    let headers = [(&b"$Nodes"[..], "nodes"), (&b"$Elements"[..], "elements")].into_iter().flat_map(|(tag, what)| {
        let mut starts = Vec::new();
        let mut from = 0;
        // Anywhere, not only at a line's start: mshio reads `$EndNodes$Elements` as two tags.
        while let Some(at) = bytes.get(from..).and_then(|rest| rest.windows(tag.len()).position(|w| w == tag)) {
            let after = from + at + tag.len();
            let end = bytes[after..].iter().position(|b| *b == b'\n').map_or(bytes.len(), |end| after + end);
            if bytes[after..end].iter().all(|b| b.is_ascii_whitespace()) {
                starts.push((tag, what, (end + 1).min(bytes.len())));
            }
            from = after;
        }
        starts
    });
    'sections: for (tag, what, start) in headers {
        let mut reader = NumberReader { bytes, position: start, binary, little_endian };
        let mut header = [0u64; 4];
        for value in &mut header {
            // As mshio reads an ASCII number: its leading digits (`1e` is 1). A header without
            // them is left to mshio's located message; the next section is still checked (a
            // `$Nodes` without numbers once let an empty `$Elements` through to mshio).
            let read = if binary { reader.size() } else { leading_digits(&mut reader) };
            let Some(read) = read else { continue 'sections };
            *value = read;
        }
        let [_, count, smallest, largest] = header;
        let message = if count == 0 {
            format!("the {} section has no {what}", String::from_utf8_lossy(tag))
        } else if smallest > largest {
            format!(
                "the {} section's smallest tag {smallest} is above its largest {largest}",
                String::from_utf8_lossy(tag)
            )
        } else {
            continue;
        };
        return Err(if what == "nodes" {
            GmshError::Nodes { file: file.to_path_buf(), message }
        } else {
            GmshError::Parse {
                file: file.to_path_buf(),
                offset: start,
                line: (!binary).then(|| line_of(bytes, start)),
                message,
            }
        });
    }
    Ok(())
}

/// The leading digits of the next ASCII token as a number (`1e` and `8\u{e7}` are 1 and 8),
/// as mshio reads it; the reader moves past the token.
fn leading_digits(reader: &mut NumberReader<'_>) -> Option<u64> {
    let bytes = reader.bytes;
    while reader.position < bytes.len() && bytes[reader.position].is_ascii_whitespace() {
        reader.position += 1;
    }
    let start = reader.position;
    while reader.position < bytes.len() && bytes[reader.position].is_ascii_digit() {
        reader.position += 1;
    }
    let number = std::str::from_utf8(&bytes[start..reader.position]).ok()?.parse().ok();
    while reader.position < bytes.len() && !bytes[reader.position].is_ascii_whitespace() {
        reader.position += 1;
    }
    number
}

/// The node tags of each `$Nodes` block, read by us: mshio keeps them only when they are sparse.
fn read_node_tags(file: &Path, bytes: &[u8], binary: bool, little_endian: bool) -> Result<Vec<Vec<u64>>, GmshError> {
    let error = |message: &str| GmshError::Nodes { file: file.to_path_buf(), message: message.to_string() };
    let start = section_start(bytes, b"$Nodes").ok_or_else(|| error("no $Nodes section"))?;
    let mut reader = NumberReader { bytes, position: start, binary, little_endian };
    let truncated = || error("truncated or malformed");
    let blocks = reader.size().ok_or_else(truncated)?;
    for _ in 0..3 {
        reader.size().ok_or_else(truncated)?;
    }
    let mut tags = Vec::new();
    for _ in 0..blocks {
        let (_dimension, _entity) = (reader.int().ok_or_else(truncated)?, reader.int().ok_or_else(truncated)?);
        let parametric = reader.int().ok_or_else(truncated)?;
        if parametric != 0 {
            return Err(error("parametric nodes are not supported"));
        }
        let count = reader.size().ok_or_else(truncated)?;
        let count = usize::try_from(count).map_err(|_| truncated())?;
        if count > bytes.len() {
            return Err(truncated());
        }
        let block: Vec<u64> = (0..count).map(|_| reader.size()).collect::<Option<_>>().ok_or_else(truncated)?;
        reader.skip_floats(3 * count).ok_or_else(truncated)?;
        tags.push(block);
    }
    Ok(tags)
}

fn element_kind(element_type: ElementType) -> Option<MeshElementKind> {
    match element_type {
        ElementType::Pnt => Some(MeshElementKind::Point),
        ElementType::Lin2 => Some(MeshElementKind::Line),
        ElementType::Tri3 => Some(MeshElementKind::Triangle),
        ElementType::Qua4 => Some(MeshElementKind::Quad),
        _ => None,
    }
}

/// Parses the bytes of a `.msh` 4.1 file; `path` names it in errors.
pub fn parse_gmsh(path: &Path, bytes: &[u8]) -> Result<GmshMesh, GmshError> {
    let file = path.to_path_buf();
    let header = read_header(path, bytes)?;
    let physical_groups = read_physical_names(path, bytes)?;
    // A binary file writes the int 1 after the header line, in its own byte order.
    let little_endian = !header.binary || bytes.get(header.end_of_line..header.end_of_line + 4) == Some(&[1, 0, 0, 0]);
    check_section_counts(path, bytes, header.binary, little_endian)?;
    let parsed = mshio::parse_msh_bytes(bytes).map_err(|error| {
        let backtrace = error.filtered_backtrace();
        let offset = backtrace.first().map_or(0, |(rest, _)| bytes.len() - rest.len());
        let message = match backtrace.first() {
            Some((_, kind)) => {
                let mut text = kind.to_string();
                for (_, outer) in backtrace.iter().skip(1) {
                    text.push_str(&format!(" in {}", outer.context().map(str::to_string).unwrap_or(outer.to_string())));
                }
                text
            }
            None => "unknown parse error".to_string(),
        };
        GmshError::Parse { file: file.clone(), offset, line: (!header.binary).then(|| line_of(bytes, offset)), message }
    })?;
    let tag_blocks = read_node_tags(path, bytes, header.binary, little_endian)?;
    let mut nodes = Vec::new();
    let mut node_tags = Vec::new();
    if let Some(section) = &parsed.data.nodes {
        if section.node_blocks.len() != tag_blocks.len() {
            return Err(GmshError::Nodes { file, message: "block count differs between readers".into() });
        }
        for (block, tags) in section.node_blocks.iter().zip(&tag_blocks) {
            if block.nodes.len() != tags.len() {
                return Err(GmshError::Nodes { file, message: "node count differs between readers".into() });
            }
            for (node, tag) in block.nodes.iter().zip(tags) {
                nodes.push([node.x, node.y, node.z]);
                node_tags.push(*tag);
            }
        }
    }
    let mut index_of_tag: HashMap<u64, usize> = HashMap::with_capacity(node_tags.len());
    for (index, tag) in node_tags.iter().enumerate() {
        if index_of_tag.insert(*tag, index).is_some() {
            return Err(GmshError::Nodes { file, message: format!("node tag {tag} is defined twice") });
        }
    }
    let mut entity_groups = HashMap::new();
    if let Some(entities) = &parsed.data.entities {
        for point in &entities.points {
            entity_groups.insert((0, point.tag), point.physical_tags.clone());
        }
        for curve in &entities.curves {
            entity_groups.insert((1, curve.tag), curve.physical_tags.clone());
        }
        for surface in &entities.surfaces {
            entity_groups.insert((2, surface.tag), surface.physical_tags.clone());
        }
        for volume in &entities.volumes {
            entity_groups.insert((3, volume.tag), volume.physical_tags.clone());
        }
    }
    let mut elements = Vec::new();
    if let Some(section) = &parsed.data.elements {
        for (block_index, block) in section.element_blocks.iter().enumerate() {
            let block_number = block_index + 1;
            let kind = element_kind(block.element_type).ok_or_else(|| GmshError::UnsupportedElement {
                file: file.clone(),
                block: block_number,
                element_type: format!("{:?} ({})", block.element_type, block.element_type as i32),
                entity_dimension: block.entity_dim,
                entity_tag: block.entity_tag,
            })?;
            for element in &block.elements {
                let element_nodes = element
                    .nodes
                    .iter()
                    .map(|tag| {
                        index_of_tag.get(tag).copied().ok_or_else(|| GmshError::MissingNode {
                            file: file.clone(),
                            block: block_number,
                            element_tag: element.element_tag,
                            node_tag: *tag,
                        })
                    })
                    .collect::<Result<Vec<usize>, _>>()?;
                elements.push(MeshElement {
                    kind,
                    tag: element.element_tag,
                    nodes: element_nodes,
                    entity: (block.entity_dim, block.entity_tag),
                    block: block_number,
                });
            }
        }
    }
    Ok(GmshMesh { nodes, node_tags, elements, physical_groups, entity_groups })
}

/// `[bridge.mesh]` as written (see the module documentation).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshBridgeInput {
    /// The `.msh` 4.1 file, relative to the model file.
    pub file: PathBuf,
    /// Mass discretisation of shells and beams.
    #[serde(default)]
    pub mass: MassInput,
    /// The shell group tyres run on (lanes along +x).
    pub deck_group: Option<String>,
    /// The y range (m) tyres may use; the deck's whole width if absent.
    pub carriageway_y_m: Option<[f64; 2]>,
    /// Shell groups.
    #[serde(default)]
    pub shells: Vec<MeshShellInput>,
    /// Beam groups.
    #[serde(default)]
    pub beams: Vec<MeshBeamInput>,
    /// Support groups.
    #[serde(default)]
    pub supports: Vec<MeshSupportInput>,
    /// Point-mass groups.
    #[serde(default)]
    pub point_masses: Vec<MeshPointMassInput>,
    /// Named output points.
    #[serde(default)]
    pub points: Vec<MeshPointInput>,
}

/// A shell group as written: `material` or `orthotropic`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshShellInput {
    /// Physical group name (surfaces).
    pub group: String,
    /// Thickness (m).
    pub thickness_m: f64,
    /// An isotropic material.
    pub material: Option<MaterialInput>,
    /// An orthotropic material.
    pub orthotropic: Option<OrthotropicInput>,
}

/// An orthotropic shell material as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrthotropicInput {
    /// E₁ (Pa).
    pub youngs_modulus_1_pa: f64,
    /// E₂ (Pa).
    pub youngs_modulus_2_pa: f64,
    /// ν₁₂.
    pub poisson_ratio_12: f64,
    /// G₁₂ (Pa).
    pub shear_modulus_12_pa: f64,
    /// G₁₃ (Pa).
    pub shear_modulus_13_pa: f64,
    /// G₂₃ (Pa).
    pub shear_modulus_23_pa: f64,
    /// Direction of material axis 1 (global axes).
    pub axis_1: [f64; 3],
    /// ρ (kg/m³).
    pub density_kg_per_m3: f64,
}

/// A beam group as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshBeamInput {
    /// Physical group name (curves).
    pub group: String,
    /// A vector (global axes) in the local x-z plane of every beam of the group.
    pub orientation: [f64; 3],
    /// Section.
    pub section: SectionInput,
}

/// A support group as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSupportInput {
    /// Physical group name (any dimension: all its nodes).
    pub group: String,
    /// `fixed`, `pin`, `roller`, `dofs` or `spring`.
    pub kind: String,
    /// For `dofs`: the fixed DOFs (`ux`, `uy`, `uz`, `rx`, `ry`, `rz`).
    pub dofs: Option<Vec<String>>,
    /// For `spring`: kx, ky, kz (N/m) per node.
    pub translational_n_per_m: Option<[f64; 3]>,
    /// For `spring`: krx, kry, krz (N m/rad) per node.
    pub rotational_nm_per_rad: Option<[f64; 3]>,
}

/// A point-mass group as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshPointMassInput {
    /// Physical group name (any dimension: all its nodes).
    pub group: String,
    /// Mass per node (kg).
    pub mass_kg: f64,
    /// Rotary inertias per node about global x, y, z (kg m²).
    #[serde(default)]
    pub rotary_inertia_kg_m2: [f64; 3],
}

/// A named output point as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshPointInput {
    /// The name.
    pub name: String,
    /// A physical group holding exactly one node.
    pub group: String,
}

/// A bridge built from a Gmsh mesh.
#[derive(Clone, Debug)]
pub struct MeshBridge {
    /// The finite-element model (nodes are the mesh nodes used by shells and beams, in file order).
    pub model: Model,
    /// The mesh file.
    pub mesh_file: PathBuf,
    /// Gmsh tag of each model node.
    pub node_tags: Vec<u64>,
    /// Names of the element groups: the shell groups, then the beam groups, as in the file.
    pub group_names: Vec<String>,
    /// Per model shell: index into `group_names`.
    pub shell_groups: Vec<usize>,
    /// Per model beam: index into `group_names`.
    pub beam_groups: Vec<usize>,
    /// Indices into `model.shells` of the deck (the `deck_group`'s shells); empty without one.
    pub deck_shells: Vec<usize>,
    /// x range (m) of the deck (of all nodes without a deck group).
    pub deck_x_range: [f64; 2],
    /// y range (m) of the deck (of all nodes without a deck group).
    pub deck_y_range: [f64; 2],
    /// The carriageway [y_min, y_max] (m), if given.
    pub carriageway: Option<[f64; 2]>,
    /// Nodes of each support group, in the file's order.
    pub support_nodes: Vec<Vec<NodeId>>,
    /// Mean x (m) of each support group's nodes.
    pub support_positions: Vec<f64>,
    /// Named output points.
    pub output_points: BTreeMap<String, NodeId>,
}

impl MeshBridge {
    /// The node of a named output point.
    pub fn output_point(&self, name: &str) -> Option<NodeId> {
        self.output_points.get(name).copied()
    }
}

fn check_positive(context: &Context<'_>, field: &str, value: f64, allow_zero: bool) -> Result<(), InputError> {
    if value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0)) {
        Ok(())
    } else {
        let requirement = if allow_zero { "must be zero or positive" } else { "must be positive" };
        Err(context.error(field, format!("{requirement}, got {value}")))
    }
}

/// Validates `[bridge.mesh]`: reads the mesh and builds the model; errors name the model file's
/// field and, for mesh problems, the mesh file's location.
pub(crate) fn validate_mesh_bridge(context: &Context<'_>, input: &MeshBridgeInput) -> Result<MeshBridge, InputError> {
    let base = "bridge.mesh";
    let mesh_file = context.file.parent().unwrap_or(Path::new("")).join(&input.file);
    let mesh = read_gmsh(&mesh_file).map_err(|error| context.error(&format!("{base}.file"), error.to_string()))?;
    let limit = crate::limits::MAX_COORDINATE_M;
    if let Some((index, position)) =
        mesh.nodes.iter().enumerate().find(|(_, position)| position.iter().any(|c| !c.is_finite() || c.abs() > limit))
    {
        return Err(context.error(
            &format!("{base}.file"),
            format!(
                "{}: node {} is at {position:?} m: coordinates must be finite and within ±{limit:e} m",
                mesh_file.display(),
                mesh.node_tags.get(index).copied().unwrap_or(index as u64)
            ),
        ));
    }
    // Elements are counted and their memory estimated before the model is assembled.
    let (mut quads, mut triangles, mut beams) = (0.0, 0.0, 0.0);
    for element in &mesh.elements {
        match element.kind {
            MeshElementKind::Quad => quads += 1.0,
            MeshElementKind::Triangle => triangles += 1.0,
            MeshElementKind::Line => beams += 1.0,
            MeshElementKind::Point => {}
        }
    }
    let estimate = crate::limits::assembly_bytes(mesh.nodes.len() as f64, &[(quads, 24), (triangles, 18), (beams, 12)]);
    crate::limits::check_memory(estimate, &format!("the mesh's {} elements", mesh.elements.len()))
        .map_err(|message| context.error(&format!("{base}.file"), format!("{}: {message}", mesh_file.display())))?;
    let require_group = |field: &str, name: &str| -> Result<(), InputError> {
        if mesh.groups_named(name).next().is_some() {
            return Ok(());
        }
        let mut names: Vec<&str> = mesh.physical_groups.iter().map(|g| g.name.as_str()).collect();
        names.dedup();
        let list = if names.is_empty() { "none".to_string() } else { names.join(", ") };
        Err(context
            .error(field, format!("no physical group `{name}` in {}; its groups are: {list}", mesh_file.display())))
    };
    let mass = match input.mass {
        MassInput::Consistent => MassKind::Consistent,
        MassInput::Lumped => MassKind::Lumped,
    };
    let mut model = Model::new();
    let mut model_node: HashMap<usize, NodeId> = HashMap::new();
    let mut node_tags = Vec::new();
    let mut used_elements: HashMap<(usize, u64), String> = HashMap::new();
    // Element groups are claimed once: an element in two mapped groups would be counted twice.
    let mut claim = |field: &str, group: &str, element: &MeshElement| -> Result<(), InputError> {
        if let Some(previous) = used_elements.insert((element.block, element.tag), group.to_string()) {
            return Err(context.error(
                field,
                format!("element {} is in both `{previous}` and `{group}`; give each element one section", element.tag),
            ));
        }
        Ok(())
    };
    // Nodes in file order: first collect the used mesh nodes, then create them sorted.
    let mut shell_elements: Vec<(usize, ShellSection, &MeshElement)> = Vec::new();
    let mut beam_elements: Vec<(usize, BeamSection, [f64; 3], &MeshElement)> = Vec::new();
    let mut group_names = Vec::new();
    for (index, shells) in input.shells.iter().enumerate() {
        let field = |name: &str| format!("{base}.shells[{index}].{name}");
        require_group(&field("group"), &shells.group)?;
        check_positive(context, &field("thickness_m"), shells.thickness_m, false)?;
        let (material, density) = match (&shells.material, &shells.orthotropic) {
            (Some(m), None) => {
                check_positive(context, &field("material.youngs_modulus_pa"), m.youngs_modulus_pa, false)?;
                check_positive(context, &field("material.density_kg_per_m3"), m.density_kg_per_m3, true)?;
                if !(m.poisson_ratio.is_finite() && m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
                    return Err(context.error(&field("material.poisson_ratio"), "must be in (-1, 0.5)"));
                }
                (
                    ShellMaterial::Isotropic { youngs_modulus: m.youngs_modulus_pa, poisson_ratio: m.poisson_ratio },
                    m.density_kg_per_m3,
                )
            }
            (None, Some(o)) => {
                check_positive(context, &field("orthotropic.density_kg_per_m3"), o.density_kg_per_m3, true)?;
                (
                    ShellMaterial::Orthotropic {
                        youngs_modulus_1: o.youngs_modulus_1_pa,
                        youngs_modulus_2: o.youngs_modulus_2_pa,
                        poisson_ratio_12: o.poisson_ratio_12,
                        shear_modulus_12: o.shear_modulus_12_pa,
                        shear_modulus_13: o.shear_modulus_13_pa,
                        shear_modulus_23: o.shear_modulus_23_pa,
                        axis_1: o.axis_1,
                    },
                    o.density_kg_per_m3,
                )
            }
            _ => return Err(context.error(&field("group"), "give exactly one of `material` or `orthotropic`")),
        };
        if input.deck_group.as_deref() == Some(shells.group.as_str()) && density <= 0.0 {
            let key = if shells.material.is_some() { "material" } else { "orthotropic" };
            return Err(context.error(
                &field(&format!("{key}.density_kg_per_m3")),
                "must be positive for the deck group's shells (they carry the traffic)",
            ));
        }
        let section = ShellSection { thickness: shells.thickness_m, density, material, prestress: None };
        let group_index = group_names.len();
        group_names.push(shells.group.clone());
        let mut count = 0;
        for element in mesh.elements_named(&shells.group) {
            match element.kind {
                MeshElementKind::Triangle | MeshElementKind::Quad => {
                    claim(&field("group"), &shells.group, element)?;
                    shell_elements.push((group_index, section, element));
                    count += 1;
                }
                MeshElementKind::Point => {}
                MeshElementKind::Line => {
                    return Err(context.error(
                        &field("group"),
                        format!(
                            "group `{}` holds line elements; shells take triangles and quadrilaterals",
                            shells.group
                        ),
                    ));
                }
            }
        }
        if count == 0 {
            return Err(
                context.error(&field("group"), format!("group `{}` holds no triangle or quadrilateral", shells.group))
            );
        }
    }
    for (index, beams) in input.beams.iter().enumerate() {
        let field = |name: &str| format!("{base}.beams[{index}].{name}");
        require_group(&field("group"), &beams.group)?;
        let s = &beams.section;
        for (key, value, allow_zero) in [
            ("youngs_modulus_pa", s.youngs_modulus_pa, false),
            ("shear_modulus_pa", s.shear_modulus_pa, false),
            ("area_m2", s.area_m2, false),
            ("second_moment_vertical_m4", s.second_moment_vertical_m4, false),
            ("second_moment_lateral_m4", s.second_moment_lateral_m4, false),
            ("torsion_constant_m4", s.torsion_constant_m4, false),
            ("mass_per_length_kg_per_m", s.mass_per_length_kg_per_m, true),
            ("rotary_inertia_kg_m2_per_m", s.rotary_inertia_kg_m2_per_m, true),
        ] {
            check_positive(context, &field(&format!("section.{key}")), value, allow_zero)?;
        }
        let section = BeamSection {
            youngs_modulus: s.youngs_modulus_pa,
            shear_modulus: s.shear_modulus_pa,
            area: s.area_m2,
            second_moment_y: s.second_moment_vertical_m4,
            second_moment_z: s.second_moment_lateral_m4,
            torsion_constant: s.torsion_constant_m4,
            mass_per_length: s.mass_per_length_kg_per_m,
            rotary_inertia_per_length: s.rotary_inertia_kg_m2_per_m,
        };
        let group_index = group_names.len();
        group_names.push(beams.group.clone());
        let mut count = 0;
        for element in mesh.elements_named(&beams.group) {
            match element.kind {
                MeshElementKind::Line => {
                    claim(&field("group"), &beams.group, element)?;
                    beam_elements.push((group_index, section, beams.orientation, element));
                    count += 1;
                }
                MeshElementKind::Point => {}
                _ => {
                    return Err(context.error(
                        &field("group"),
                        format!("group `{}` holds surface elements; beams take 2-node lines", beams.group),
                    ));
                }
            }
        }
        if count == 0 {
            return Err(context.error(&field("group"), format!("group `{}` holds no 2-node line", beams.group)));
        }
    }
    let mut used: Vec<usize> = shell_elements
        .iter()
        .flat_map(|(_, _, e)| e.nodes.iter().copied())
        .chain(beam_elements.iter().flat_map(|(_, _, _, e)| e.nodes.iter().copied()))
        .collect();
    used.sort_unstable();
    used.dedup();
    for node in used {
        model_node.insert(node, model.add_node(mesh.nodes[node]));
        node_tags.push(mesh.node_tags[node]);
    }
    let id = |node: &usize| model_node[node];
    let mut shell_groups = Vec::new();
    let mut deck_shells = Vec::new();
    for (group_index, section, element) in &shell_elements {
        let nodes = match element.kind {
            MeshElementKind::Quad => ShellNodes::Quad([
                id(&element.nodes[0]),
                id(&element.nodes[1]),
                id(&element.nodes[2]),
                id(&element.nodes[3]),
            ]),
            _ => ShellNodes::Triangle([id(&element.nodes[0]), id(&element.nodes[1]), id(&element.nodes[2])]),
        };
        let shell = model.add_shell(nodes, *section, mass);
        shell_groups.push(*group_index);
        if input.deck_group.as_deref() == Some(group_names[*group_index].as_str()) {
            deck_shells.push(shell);
        }
    }
    let mut beam_groups = Vec::new();
    for (group_index, section, orientation, element) in &beam_elements {
        model.add_beam([id(&element.nodes[0]), id(&element.nodes[1])], *section, *orientation, mass);
        beam_groups.push(*group_index);
    }
    if let Some(deck) = &input.deck_group
        && !input.shells.iter().any(|s| &s.group == deck)
    {
        return Err(context.error(
            &format!("{base}.deck_group"),
            format!("`{deck}` is not one of the [[bridge.mesh.shells]] groups"),
        ));
    }
    // Node groups: every node must belong to a shell or a beam.
    let node_group = |field: &str, name: &str| -> Result<Vec<NodeId>, InputError> {
        require_group(field, name)?;
        let nodes = mesh.nodes_named(name);
        if nodes.is_empty() {
            return Err(context.error(field, format!("group `{name}` holds no node")));
        }
        nodes
            .iter()
            .map(|node| {
                model_node.get(node).copied().ok_or_else(|| {
                    context.error(
                        field,
                        format!("node {} of group `{name}` belongs to no shell or beam", mesh.node_tags[*node]),
                    )
                })
            })
            .collect()
    };
    let mut support_nodes = Vec::new();
    let mut support_positions = Vec::new();
    let mut fixed_dofs: BTreeMap<NodeId, DofSet> = BTreeMap::new();
    for (index, support) in input.supports.iter().enumerate() {
        let field = |name: &str| format!("{base}.supports[{index}].{name}");
        let nodes = node_group(&field("group"), &support.group)?;
        let extras = [
            support.dofs.is_some(),
            support.translational_n_per_m.is_some() || support.rotational_nm_per_rad.is_some(),
        ];
        let fixed = match support.kind.as_str() {
            "fixed" => Some(DofSet::ALL),
            "pin" => Some(DofSet::TRANSLATIONS),
            "roller" => Some(DofSet::of(&[Dof::TranslationY, Dof::TranslationZ])),
            "dofs" => {
                let names =
                    support.dofs.as_ref().ok_or_else(|| context.error(&field("kind"), "`dofs` needs `dofs = [..]`"))?;
                let mut dofs = Vec::new();
                for name in names {
                    let dof = Dof::ALL.into_iter().find(|d| d.short_name() == name).ok_or_else(|| {
                        context.error(&field("dofs"), format!("`{name}`: use ux, uy, uz, rx, ry or rz"))
                    })?;
                    dofs.push(dof);
                }
                Some(DofSet::of(&dofs))
            }
            "spring" => None,
            other => {
                return Err(context.error(&field("kind"), format!("`{other}`: use fixed, pin, roller, dofs or spring")));
            }
        };
        if (extras[0] && support.kind != "dofs") || (extras[1] && support.kind != "spring") {
            return Err(context.error(&field("kind"), "`dofs` belongs to kind `dofs`, stiffnesses to kind `spring`"));
        }
        match fixed {
            Some(set) => {
                // A node in several support groups (a corner) gets the union of their DOFs.
                for node in &nodes {
                    let entry = fixed_dofs.entry(*node).or_insert(DofSet::NONE);
                    for dof in set.iter() {
                        entry.0[dof.index()] = true;
                    }
                }
            }
            None => {
                let t = support.translational_n_per_m.unwrap_or([0.0; 3]);
                let r = support.rotational_nm_per_rad.unwrap_or([0.0; 3]);
                let stiffness = [t[0], t[1], t[2], r[0], r[1], r[2]];
                if stiffness.iter().any(|k| !(k.is_finite() && *k >= 0.0)) || stiffness.iter().all(|k| *k == 0.0) {
                    return Err(context
                        .error(&field("kind"), "spring stiffnesses must be finite, non-negative and not all zero"));
                }
                for node in &nodes {
                    model.ground_springs.push(GroundSpring { node: *node, stiffness });
                }
            }
        }
        support_positions.push(nodes.iter().map(|n| model.position(*n)[0]).sum::<f64>() / nodes.len() as f64);
        support_nodes.push(nodes);
    }
    for (node, fixed) in fixed_dofs {
        model.add_support(node, fixed);
    }
    for (index, masses) in input.point_masses.iter().enumerate() {
        let field = |name: &str| format!("{base}.point_masses[{index}].{name}");
        let nodes = node_group(&field("group"), &masses.group)?;
        check_positive(context, &field("mass_kg"), masses.mass_kg, true)?;
        for value in masses.rotary_inertia_kg_m2 {
            check_positive(context, &field("rotary_inertia_kg_m2"), value, true)?;
        }
        for node in nodes {
            model.point_masses.push(PointMass {
                node,
                mass: masses.mass_kg,
                rotary_inertia: masses.rotary_inertia_kg_m2,
            });
        }
    }
    let mut output_points = BTreeMap::new();
    for (index, point) in input.points.iter().enumerate() {
        let field = |name: &str| format!("{base}.points[{index}].{name}");
        let nodes = node_group(&field("group"), &point.group)?;
        if nodes.len() != 1 {
            return Err(context.error(
                &field("group"),
                format!("group `{}` holds {} nodes; a named point needs a group of one node", point.group, nodes.len()),
            ));
        }
        if output_points.insert(point.name.clone(), nodes[0]).is_some() {
            return Err(context.error(&field("name"), format!("the name `{}` is used twice", point.name)));
        }
    }
    model
        .validate()
        .map_err(|error| context.error(base, format!("the model from {}: {error}", mesh_file.display())))?;
    let deck_nodes: Vec<[f64; 3]> = if deck_shells.is_empty() {
        model.nodes.clone()
    } else {
        deck_shells.iter().flat_map(|s| model.shells[*s].nodes.as_slice().iter().map(|n| model.position(*n))).collect()
    };
    let range = |axis: usize| {
        deck_nodes
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[low, high], p| [low.min(p[axis]), high.max(p[axis])])
    };
    let (deck_x_range, deck_y_range) = (range(0), range(1));
    if let Some([low, high]) = input.carriageway_y_m
        && !(low.is_finite() && high.is_finite() && low < high)
    {
        return Err(context.error(&format!("{base}.carriageway_y_m"), "give [y_min, y_max] with y_min < y_max"));
    }
    Ok(MeshBridge {
        model,
        mesh_file,
        node_tags,
        group_names,
        shell_groups,
        beam_groups,
        deck_shells,
        deck_x_range,
        deck_y_range,
        carriageway: input.carriageway_y_m,
        support_nodes,
        support_positions,
        output_points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn physical_names_are_read_with_spaces_and_located_errors() {
        let text = b"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n1 3 \"left edge\"\n2 1 \"deck\"\n$EndPhysicalNames\n";
        let groups = read_physical_names(Path::new("a.msh"), text).unwrap_or_default();
        assert_eq!(groups.len(), 2);
        assert_eq!(groups[0], PhysicalGroup { dimension: 1, tag: 3, name: "left edge".into() });
        let broken = b"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 deck\n$EndPhysicalNames\n";
        let error = read_physical_names(Path::new("a.msh"), broken).expect_err("malformed");
        assert!(matches!(error, GmshError::PhysicalNames { line: 6, .. }), "{error}");
    }
}
