//! VTK output of mode shapes for ParaView: one XML unstructured grid (`.vtu`, written by vtkio)
//! per mode, a `.pvd` collection indexing them, and a JSON legend of the element groups.
//!
//! `DIR/mode_0001.vtu`, … hold the same mesh: points (m, global axes) and cells (shells as
//! `VTK_QUAD`/`VTK_TRIANGLE`, beams as `VTK_LINE`); point data `displacement`, the mode's
//! translations (ux, uy, uz) at each point, mass-normalised (m per unit modal coordinate, so
//! Φᵀ M Φ = I) and `rotation` (rx, ry, rz; rad per unit modal coordinate); cell data `group`, an
//! integer id whose name is in `DIR/groups.json` and in the `.pvd`'s comment. `DIR/modes.pvd`
//! lists the modes with timestep = mode number (1-based) and a `name` attribute with the
//! frequency, so ParaView's time control steps through the modes.
//!
//! A beam with rigid end offsets is drawn between its offset ends (extra points that move with
//! their node as a rigid body, u + θ × offset); spring links, ties and rigid links are not drawn.
//! Every file is written atomically (temporary name, then rename).

use std::path::{Path, PathBuf};

use hashi_core::fem::{Dof, DofMap, Model, ShellNodes};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArrayBase, DataSet, ElementType, IOBuffer,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

use crate::model_file::GeneratedBridge;
use crate::writers::write_atomically;

/// Why the VTK files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// A file or the folder could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// vtkio could not encode the grid.
    #[error("{path}: VTK encoding: {message}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// vtkio's message.
        message: String,
    },
    /// The shapes do not match the model.
    #[error("{shapes} mode shapes with {rows} rows for {frequencies} frequencies and {equations} equations")]
    Mismatch {
        /// Columns of the shapes.
        shapes: usize,
        /// Rows of the shapes.
        rows: usize,
        /// Frequencies given.
        frequencies: usize,
        /// Equations of the DOF map.
        equations: usize,
    },
}

/// The mesh drawn for a bridge: points, cells and their groups.
#[derive(Clone, Debug, PartialEq)]
pub struct VtkMesh {
    /// Points (m): the model's nodes, then the offset ends of beams with rigid offsets.
    pub points: Vec<[f64; 3]>,
    /// For each point: the model node it moves with and its offset from that node (m).
    pub point_nodes: Vec<(usize, [f64; 3])>,
    /// Cells: VTK type and point indices.
    pub cells: Vec<(CellType, Vec<usize>)>,
    /// Group id of each cell (index into `group_names`).
    pub cell_groups: Vec<i32>,
    /// Group names.
    pub group_names: Vec<String>,
}

fn group_id(names: &mut Vec<String>, name: &str) -> i32 {
    let index = names.iter().position(|n| n == name).unwrap_or_else(|| {
        names.push(name.to_string());
        names.len() - 1
    });
    i32::try_from(index).unwrap_or(i32::MAX)
}

/// The mesh of a bridge. Groups: a beam bridge's beams are `beam`; a girder bridge's are `deck`
/// (the deck shells), `shell` (other shells), `longitudinal beam` and `cross beam` (by the
/// beam's direction in plan); a mesh bridge's are its model file's shell and beam groups.
pub fn vtk_mesh(bridge: &GeneratedBridge) -> VtkMesh {
    let model: &Model = bridge.model();
    let mut group_names = Vec::new();
    let shell_group: Vec<i32> = match bridge {
        GeneratedBridge::Beam(_) => (0..model.shells.len()).map(|_| group_id(&mut group_names, "shell")).collect(),
        GeneratedBridge::Girder(girder) => (0..model.shells.len())
            .map(|s| group_id(&mut group_names, if girder.deck_shells.contains(&s) { "deck" } else { "shell" }))
            .collect(),
        GeneratedBridge::Mesh(mesh) => {
            for name in &mesh.group_names {
                group_id(&mut group_names, name);
            }
            mesh.shell_groups.iter().map(|g| i32::try_from(*g).unwrap_or(i32::MAX)).collect()
        }
    };
    let beam_group: Vec<i32> = match bridge {
        GeneratedBridge::Beam(_) => (0..model.beams.len()).map(|_| group_id(&mut group_names, "beam")).collect(),
        GeneratedBridge::Girder(_) => model
            .beams
            .iter()
            .map(|beam| {
                let [a, b] = model.end_positions(beam);
                let longitudinal = (b[0] - a[0]).abs() >= (b[1] - a[1]).abs();
                group_id(&mut group_names, if longitudinal { "longitudinal beam" } else { "cross beam" })
            })
            .collect(),
        GeneratedBridge::Mesh(mesh) => mesh.beam_groups.iter().map(|g| i32::try_from(*g).unwrap_or(i32::MAX)).collect(),
    };
    let mut points: Vec<[f64; 3]> = model.nodes.clone();
    let mut point_nodes: Vec<(usize, [f64; 3])> = (0..model.nodes.len()).map(|n| (n, [0.0; 3])).collect();
    let mut cells = Vec::with_capacity(model.shells.len() + model.beams.len());
    let mut cell_groups = Vec::with_capacity(cells.capacity());
    for (shell, group) in model.shells.iter().zip(&shell_group) {
        let (kind, nodes) = match &shell.nodes {
            ShellNodes::Quad(nodes) => (CellType::Quad, nodes.iter().map(|n| n.0).collect()),
            ShellNodes::Triangle(nodes) => (CellType::Triangle, nodes.iter().map(|n| n.0).collect()),
        };
        cells.push((kind, nodes));
        cell_groups.push(*group);
    }
    for (beam, group) in model.beams.iter().zip(&beam_group) {
        let mut ends = Vec::with_capacity(2);
        for end in 0..2 {
            let node = beam.nodes[end].0;
            let offset = beam.offsets[end];
            if offset == [0.0; 3] {
                ends.push(node);
            } else {
                let p = model.nodes[node];
                points.push([p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]]);
                point_nodes.push((node, offset));
                ends.push(points.len() - 1);
            }
        }
        cells.push((CellType::Line, ends));
        cell_groups.push(*group);
    }
    VtkMesh { points, point_nodes, cells, cell_groups, group_names }
}

/// Translations and rotations of every point of `mesh` in mode `mode` of `shapes`.
fn point_motion(mesh: &VtkMesh, dofs: &DofMap, shapes: faer::MatRef<'_, f64>, mode: usize) -> (Vec<f64>, Vec<f64>) {
    let value = |node: usize, dof: Dof| -> f64 {
        dofs.expansion(hashi_core::fem::NodeId(node), dof).iter().map(|(eq, c)| c * shapes[(*eq, mode)]).sum()
    };
    let mut translations = Vec::with_capacity(3 * mesh.points.len());
    let mut rotations = Vec::with_capacity(3 * mesh.points.len());
    for (node, offset) in &mesh.point_nodes {
        let u = [value(*node, Dof::TranslationX), value(*node, Dof::TranslationY), value(*node, Dof::TranslationZ)];
        let t = [value(*node, Dof::RotationX), value(*node, Dof::RotationY), value(*node, Dof::RotationZ)];
        // u + θ × offset.
        let r = offset;
        translations.extend_from_slice(&[
            u[0] + t[1] * r[2] - t[2] * r[1],
            u[1] + t[2] * r[0] - t[0] * r[2],
            u[2] + t[0] * r[1] - t[1] * r[0],
        ]);
        rotations.extend_from_slice(&t);
    }
    (translations, rotations)
}

/// The `.vtu` grid of one mode.
fn mode_grid(mesh: &VtkMesh, translations: Vec<f64>, rotations: Vec<f64>, title: &str) -> Vtk {
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(mesh.cells.len());
    for (_, nodes) in &mesh.cells {
        connectivity.extend(nodes.iter().map(|n| *n as u64));
        offsets.push(connectivity.len() as u64);
    }
    Vtk {
        version: Version::new_xml(1, 0),
        title: title.to_string(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(mesh.points.iter().flatten().copied().collect()),
            cells: Cells {
                cell_verts: VertexNumbers::XML { connectivity, offsets },
                types: mesh.cells.iter().map(|(kind, _)| *kind).collect(),
            },
            data: Attributes {
                point: vec![
                    Attribute::DataArray(DataArrayBase {
                        name: "displacement".into(),
                        elem: ElementType::Vectors,
                        data: IOBuffer::F64(translations),
                    }),
                    Attribute::DataArray(DataArrayBase {
                        name: "rotation".into(),
                        elem: ElementType::Vectors,
                        data: IOBuffer::F64(rotations),
                    }),
                ],
                cell: vec![Attribute::DataArray(DataArrayBase {
                    name: "group".into(),
                    elem: ElementType::Scalars { num_comp: 1, lookup_table: None },
                    data: IOBuffer::I32(mesh.cell_groups.clone()),
                })],
            },
        }),
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace("--", "- -")
}

/// The files written by [`write_modes`].
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenModes {
    /// The collection (`DIR/modes.pvd`).
    pub collection: PathBuf,
    /// One `.vtu` per mode.
    pub grids: Vec<PathBuf>,
    /// The group legend (`DIR/groups.json`).
    pub legend: PathBuf,
}

/// Writes the modes (`shapes`: equations × modes, mass-normalised; `frequencies_hz` one per
/// mode) of `bridge` into `directory` (created if needed): `mode_NNNN.vtu` per mode,
/// `modes.pvd` and `groups.json`.
pub fn write_modes(
    directory: &Path,
    bridge: &GeneratedBridge,
    title: &str,
    dofs: &DofMap,
    shapes: faer::MatRef<'_, f64>,
    frequencies_hz: &[f64],
) -> Result<WrittenModes, VtkError> {
    if shapes.ncols() != frequencies_hz.len() || shapes.nrows() != dofs.equation_count() {
        return Err(VtkError::Mismatch {
            shapes: shapes.ncols(),
            rows: shapes.nrows(),
            frequencies: frequencies_hz.len(),
            equations: dofs.equation_count(),
        });
    }
    std::fs::create_dir_all(directory).map_err(|source| VtkError::Io { path: directory.to_path_buf(), source })?;
    let mesh = vtk_mesh(bridge);
    let mut grids = Vec::with_capacity(frequencies_hz.len());
    let mut entries = String::new();
    let mut modes_json = Vec::new();
    for (mode, frequency) in frequencies_hz.iter().enumerate() {
        let name = format!("mode_{:04}.vtu", mode + 1);
        let path = directory.join(&name);
        let (translations, rotations) = point_motion(&mesh, dofs, shapes, mode);
        let label = format!("mode {}: {frequency:.6} Hz", mode + 1);
        let mut bytes = Vec::new();
        mode_grid(&mesh, translations, rotations, &label)
            .write_xml(&mut bytes)
            .map_err(|error| VtkError::Encode { path: path.clone(), message: error.to_string() })?;
        write_atomically(&path, &bytes).map_err(|source| VtkError::Io { path: path.clone(), source })?;
        entries.push_str(&format!(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{name}\" name=\"{}\"/>\n",
            mode + 1,
            escape(&label)
        ));
        modes_json.push(serde_json::json!({ "mode": mode + 1, "frequency_hz": frequency, "file": name }));
        grids.push(path);
    }
    let legend_text: Vec<String> =
        mesh.group_names.iter().enumerate().map(|(id, name)| format!("{id} = {}", escape(name))).collect();
    let collection_text = format!(
        "<?xml version=\"1.0\"?>\n<!-- Hashi {}: {}; mode shapes, timestep = mode number; cell data `group`: {} -->\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n{entries}  </Collection>\n</VTKFile>\n",
        env!("CARGO_PKG_VERSION"),
        escape(title),
        legend_text.join(", ")
    );
    let collection = directory.join("modes.pvd");
    write_atomically(&collection, collection_text.as_bytes())
        .map_err(|source| VtkError::Io { path: collection.clone(), source })?;
    let legend = directory.join("groups.json");
    let groups: Vec<serde_json::Value> =
        mesh.group_names.iter().enumerate().map(|(id, name)| serde_json::json!({ "id": id, "name": name })).collect();
    let legend_json = serde_json::json!({
        "title": title,
        "cell_data": "group",
        "groups": groups,
        "point_data": { "displacement": "translations (m per unit modal coordinate, mass-normalised)",
                        "rotation": "rotations (rad per unit modal coordinate)" },
        "modes": modes_json,
    });
    let legend_bytes = serde_json::to_vec_pretty(&legend_json).unwrap_or_default();
    write_atomically(&legend, &legend_bytes).map_err(|source| VtkError::Io { path: legend.clone(), source })?;
    Ok(WrittenModes { collection, grids, legend })
}
