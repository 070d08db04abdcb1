//! VTK output for ParaView: mode shapes (one XML unstructured grid, `.vtu` written by vtkio, per
//! mode, a `.pvd` collection indexing them, and a JSON legend of the element groups) and the
//! deformed bridge with the vehicles as markers during a transit (a `.pvd` time series).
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
//!
//! A transit ([`write_transit`], `hashi run SCENARIO --vtk`) is a time series in
//! `DIR/transit.pvd` with the simulated time (s) as timestep and two parts per frame. Part 0,
//! `bridge_NNNN.vtu`: the same mesh with point data `displacement`, `velocity` and
//! `acceleration`, the translations of D = Φ a(t), Φ a'(t), Φ a''(t) (m, m/s, m/s²; global x, y,
//! z; from static equilibrium, so the dead load is not in them) and cell data `group`. Part 1,
//! `vehicles_NNNN.vtu`: one `VTK_VERTEX` per tyre contact, then one per vehicle body. A tyre is
//! at its (x, y) as the transit places it ([`Traveller::tyre_position`]) and at z = the deck's
//! displacement under it (φ(x, y)ᵀ a, as the contact sees it; 0 off the deck, on the approach or
//! run-out) + the road elevation of its track. A body is at its centre of gravity's (x, y) and
//! at z = its bounce (m, from static equilibrium; a sprung mass is one body above its tyre, a
//! moving force has no body). Point data: `wheel_load` (N, compression positive; 0 for bodies),
//! `vehicle` (index in the scenario), `kind` (0 tyre, 1 body), `index` (tyre or body in the
//! vehicle), `on_deck` (1 over the deck) and `vehicle_displacement` (m: the axle point above a
//! tyre, g_jᵀ q, or a body's bounce). Frames are every k-th step (see [`frame_steps`]);
//! `DIR/transit.json` names the groups, the arrays, each marker and each frame's step.

use std::path::{Path, PathBuf};

use hashi_engine::core::fem::{Dof, DofMap, Model, ShellNodes};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataArrayBase, DataSet, ElementType, IOBuffer,
    UnstructuredGridPiece, Version, VertexNumbers, Vtk,
};

use hashi_engine::core::interaction::Traveller;
use hashi_engine::core::vehicle::Motion;

use crate::writers::write_atomically;
use hashi_engine::input::model_file::GeneratedBridge;
use hashi_engine::input::scenario::{Scenario, VehicleModel};
use hashi_engine::transit_run::{PreparedBridge, RunOutcome};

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
    /// The frame options are invalid, or the transit has no frames to give.
    #[error("{path}: {error}")]
    Options {
        /// The collection that was to be written.
        path: PathBuf,
        /// What is wrong.
        error: FrameError,
    },
    /// The transit's results do not match the bridge or the scenario.
    #[error("{path}: {message}")]
    Transit {
        /// The collection that was to be written.
        path: PathBuf,
        /// What does not match.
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
    /// A static result's nodal displacements do not match the model.
    #[error("static result `{result}`: {given} nodal displacements for a model of {nodes} nodes")]
    NodeCount {
        /// The case or combination.
        result: String,
        /// Displacements given.
        given: usize,
        /// Nodes of the model.
        nodes: usize,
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

/// Translations and rotations of every point of `mesh` for the equation values `values` (a
/// mode shape's column, or D = Φ a at one time).
fn point_motion(mesh: &VtkMesh, dofs: &DofMap, values: &dyn Fn(usize) -> f64) -> (Vec<f64>, Vec<f64>) {
    let value = |node: usize, dof: Dof| -> f64 {
        dofs.expansion(hashi_engine::core::fem::NodeId(node), dof).iter().map(|(eq, c)| c * values(*eq)).sum()
    };
    point_motion_of_nodes(mesh, &|node| Dof::ALL.map(|dof| value(node, dof)))
}

/// The points' translations (node translation plus rotation × offset) and rotations from every
/// node's (ux, uy, uz, rx, ry, rz).
fn point_motion_of_nodes(mesh: &VtkMesh, nodal: &dyn Fn(usize) -> [f64; 6]) -> (Vec<f64>, Vec<f64>) {
    let mut translations = Vec::with_capacity(3 * mesh.points.len());
    let mut rotations = Vec::with_capacity(3 * mesh.points.len());
    for (node, offset) in &mesh.point_nodes {
        let d = nodal(*node);
        let (u, t) = ([d[0], d[1], d[2]], [d[3], d[4], d[5]]);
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

/// A point data array of 3-vectors.
fn vectors(name: &str, values: Vec<f64>) -> Attribute {
    Attribute::DataArray(DataArrayBase { name: name.into(), elem: ElementType::Vectors, data: IOBuffer::F64(values) })
}

/// A data array of scalars.
fn scalars(name: &str, data: IOBuffer) -> Attribute {
    Attribute::DataArray(DataArrayBase {
        name: name.into(),
        elem: ElementType::Scalars { num_comp: 1, lookup_table: None },
        data,
    })
}

/// An XML unstructured grid (`.vtu`).
fn unstructured_grid(
    points: &[[f64; 3]],
    cells: &[(CellType, Vec<usize>)],
    point: Vec<Attribute>,
    cell: Vec<Attribute>,
    title: &str,
) -> Vtk {
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(cells.len());
    for (_, nodes) in cells {
        connectivity.extend(nodes.iter().map(|n| *n as u64));
        offsets.push(connectivity.len() as u64);
    }
    Vtk {
        version: Version::new_xml(1, 0),
        title: title.to_string(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(points.iter().flatten().copied().collect()),
            cells: Cells {
                cell_verts: VertexNumbers::XML { connectivity, offsets },
                types: cells.iter().map(|(kind, _)| *kind).collect(),
            },
            data: Attributes { point, cell },
        }),
    }
}

/// The `.vtu` grid of one mode.
fn mode_grid(mesh: &VtkMesh, translations: Vec<f64>, rotations: Vec<f64>, title: &str) -> Vtk {
    unstructured_grid(
        &mesh.points,
        &mesh.cells,
        vec![vectors("displacement", translations), vectors("rotation", rotations)],
        vec![scalars("group", IOBuffer::I32(mesh.cell_groups.clone()))],
        title,
    )
}

/// Encodes `grid` as XML and writes it atomically to `path`.
fn write_grid(path: &Path, grid: Vtk) -> Result<(), VtkError> {
    let mut bytes = Vec::new();
    grid.write_xml(&mut bytes)
        .map_err(|error| VtkError::Encode { path: path.to_path_buf(), message: error.to_string() })?;
    write_atomically(path, &bytes).map_err(|source| VtkError::Io { path: path.to_path_buf(), source })
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace("--", "- -")
}

/// Writes the ParaView collection `DIR/NAME` (`file`: (NAME, what its time steps are)) of the
/// data sets in `entries`, and the legend `DIR/groups.json`: the cell groups, `point_data` and
/// the listed data sets (`list`: (key, records)). Returns both paths.
fn write_collection(
    directory: &Path,
    mesh: &VtkMesh,
    title: &str,
    file: (&str, &str),
    entries: &str,
    point_data: serde_json::Value,
    list: (&str, Vec<serde_json::Value>),
) -> Result<(PathBuf, PathBuf), VtkError> {
    let legend_text: Vec<String> =
        mesh.group_names.iter().enumerate().map(|(id, name)| format!("{id} = {}", escape(name))).collect();
    let collection_text = format!(
        "<?xml version=\"1.0\"?>\n<!-- Hashi {}: {}; {}; cell data `group`: {} -->\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n{entries}  </Collection>\n</VTKFile>\n",
        env!("CARGO_PKG_VERSION"),
        escape(title),
        file.1,
        legend_text.join(", ")
    );
    let collection = directory.join(file.0);
    write_atomically(&collection, collection_text.as_bytes())
        .map_err(|source| VtkError::Io { path: collection.clone(), source })?;
    let legend = directory.join("groups.json");
    let groups: Vec<serde_json::Value> =
        mesh.group_names.iter().enumerate().map(|(id, name)| serde_json::json!({ "id": id, "name": name })).collect();
    let mut legend_json = serde_json::json!({
        "title": title,
        "cell_data": "group",
        "groups": groups,
        "point_data": point_data,
    });
    legend_json[list.0] = serde_json::Value::Array(list.1);
    let legend_bytes = serde_json::to_vec_pretty(&legend_json).unwrap_or_default();
    write_atomically(&legend, &legend_bytes).map_err(|source| VtkError::Io { path: legend.clone(), source })?;
    Ok((collection, legend))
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
        let (translations, rotations) = point_motion(&mesh, dofs, &|eq| shapes[(eq, mode)]);
        let label = format!("mode {}: {frequency:.6} Hz", mode + 1);
        write_grid(&path, mode_grid(&mesh, translations, rotations, &label))?;
        entries.push_str(&format!(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{name}\" name=\"{}\"/>\n",
            mode + 1,
            escape(&label)
        ));
        modes_json.push(serde_json::json!({ "mode": mode + 1, "frequency_hz": frequency, "file": name }));
        grids.push(path);
    }
    let point_data = serde_json::json!({
        "displacement": "translations (m per unit modal coordinate, mass-normalised)",
        "rotation": "rotations (rad per unit modal coordinate)",
    });
    let (collection, legend) = write_collection(
        directory,
        &mesh,
        title,
        ("modes.pvd", "mode shapes, timestep = mode number"),
        &entries,
        point_data,
        ("modes", modes_json),
    )?;
    Ok(WrittenModes { collection, grids, legend })
}

/// The files written by [`write_static`].
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenStatic {
    /// The collection (`DIR/static.pvd`).
    pub collection: PathBuf,
    /// One `.vtu` per load case and combination.
    pub grids: Vec<PathBuf>,
    /// The group legend (`DIR/groups.json`).
    pub legend: PathBuf,
}

/// Writes the displaced shapes of a static analysis's cases and combinations (`results`, on
/// `bridge`) into `directory` (created if needed): `NAME.vtu` per result, with the point data
/// `displacement` (m) and `rotation` (rad), global axes, z up; `static.pvd` (timestep = the
/// result's index, in the order of `results.json`) and `groups.json`.
pub fn write_static(
    directory: &Path,
    bridge: &GeneratedBridge,
    results: &hashi_engine::statics::StaticResults,
) -> Result<WrittenStatic, VtkError> {
    let nodes = bridge.model().node_count();
    if let Some(result) = results.results.iter().find(|result| result.nodal_displacements.len() != nodes) {
        return Err(VtkError::NodeCount {
            result: result.name.clone(),
            given: result.nodal_displacements.len(),
            nodes,
        });
    }
    std::fs::create_dir_all(directory).map_err(|source| VtkError::Io { path: directory.to_path_buf(), source })?;
    let mesh = vtk_mesh(bridge);
    let mut grids = Vec::with_capacity(results.results.len());
    let mut entries = String::new();
    let mut listed = Vec::new();
    for (index, result) in results.results.iter().enumerate() {
        let name = format!("{}.vtu", result.name);
        let path = directory.join(&name);
        let (translations, rotations) = point_motion_of_nodes(&mesh, &|node| result.nodal_displacements[node]);
        let label = format!("{} {}", result.kind, result.name);
        write_grid(&path, mode_grid(&mesh, translations, rotations, &label))?;
        entries.push_str(&format!(
            "    <DataSet timestep=\"{index}\" group=\"\" part=\"0\" file=\"{}\" name=\"{}\"/>\n",
            escape(&name),
            escape(&label)
        ));
        listed.push(serde_json::json!({ "timestep": index, "name": result.name, "kind": result.kind, "file": name }));
        grids.push(path);
    }
    let point_data =
        serde_json::json!({ "displacement": "translations (m, global axes, z up)", "rotation": "rotations (rad)" });
    let (collection, legend) = write_collection(
        directory,
        &mesh,
        &results.title,
        ("static.pvd", "static displacements, timestep = result index"),
        &entries,
        point_data,
        ("results", listed),
    )?;
    Ok(WrittenStatic { collection, grids, legend })
}

/// What [`write_transit`] writes: the frame rate and frame count limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitVtkOptions {
    /// Largest frame rate (frames per second of simulated time, finite and > 0).
    pub frames_per_second: f64,
    /// Largest number of frames (≥ 1).
    pub max_frames: usize,
}

impl Default for TransitVtkOptions {
    /// 25 frames per simulated second, at most 500 frames.
    fn default() -> TransitVtkOptions {
        TransitVtkOptions { frames_per_second: 25.0, max_frames: 500 }
    }
}

/// Why no frames can be chosen ([`frame_steps`]).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// The frame rate is not finite and positive.
    #[error("the frame rate must be finite and positive, not {0}")]
    Rate(f64),
    /// The largest number of frames is 0.
    #[error("the number of frames must be at least 1")]
    NoFrames,
    /// The transit recorded no time.
    #[error("the transit recorded no time")]
    NoTime,
    /// The recorded times do not increase (their mean step, s).
    #[error("the recorded times do not increase (mean step {0} s)")]
    NotIncreasing(f64),
}

/// The recorded steps written as frames: steps 0, k, 2k, … of `times` (s, uniform steps), with
/// k the smallest stride for which the frame rate 1/(k Δt) is at most
/// `options.frames_per_second` and the number of frames at most `options.max_frames`.
pub fn frame_steps(times: &[f64], options: &TransitVtkOptions) -> Result<Vec<usize>, FrameError> {
    let fps = options.frames_per_second;
    if !(fps.is_finite() && fps > 0.0) {
        return Err(FrameError::Rate(fps));
    }
    if options.max_frames == 0 {
        return Err(FrameError::NoFrames);
    }
    let count = times.len();
    if count == 0 {
        return Err(FrameError::NoTime);
    }
    if count == 1 {
        return Ok(vec![0]);
    }
    let step = (times[count - 1] - times[0]) / (count - 1) as f64;
    if !(step.is_finite() && step > 0.0) {
        return Err(FrameError::NotIncreasing(step));
    }
    // k Δt ≥ 1/fps, allowing for the round-off of Δt itself.
    let by_rate = (1.0 / (fps * step) * (1.0 - 1e-12)).ceil().clamp(1.0, count as f64) as usize;
    let by_count = count.div_ceil(options.max_frames);
    let stride = by_rate.max(by_count).max(1);
    Ok((0..count).step_by(stride).collect())
}

/// The files written by [`write_transit`].
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenTransit {
    /// The collection (`DIR/transit.pvd`).
    pub collection: PathBuf,
    /// The recorded step of each frame (indices into the transit's times).
    pub steps: Vec<usize>,
    /// The bridge grid of each frame (`DIR/bridge_NNNN.vtu`, part 0).
    pub bridge_frames: Vec<PathBuf>,
    /// The vehicle markers of each frame (`DIR/vehicles_NNNN.vtu`, part 1).
    pub vehicle_frames: Vec<PathBuf>,
    /// The legend (`DIR/transit.json`): groups, arrays, markers and frames.
    pub legend: PathBuf,
}

/// One vehicle marker: a tyre contact or a body's centre of gravity.
struct Marker {
    /// Index of the vehicle in the traffic.
    vehicle: usize,
    /// Tyre or body index in the vehicle.
    index: usize,
    /// Name of the tyre or body.
    name: String,
    /// Longitudinal and lateral position in the vehicle frame (m, from its reference point).
    local: [f64; 2],
    /// The tyre's road track, for a tyre; `None` for a body.
    track: Option<usize>,
    /// The row over the vehicle's DOFs q giving its upward displacement (m): g_j for a tyre
    /// (the axle point above it), the bounce row of T for a body.
    row: Vec<f64>,
}

/// The markers of the traffic: every tyre, then every body (a sprung mass is one body at its
/// tyre; a moving force has none).
fn vehicle_markers(scenario: &Scenario, traffic: &[Traveller]) -> Vec<Marker> {
    let mut markers = Vec::new();
    for (v, (vehicle, traveller)) in scenario.vehicles.iter().zip(traffic).enumerate() {
        let names = vehicle.model.tyre_names();
        for (j, tyre) in traveller.vehicle.tyres.iter().enumerate() {
            markers.push(Marker {
                vehicle: v,
                index: j,
                name: names.get(j).cloned().unwrap_or_else(|| format!("tyre {j}")),
                local: [tyre.longitudinal_position, tyre.lateral_position],
                track: Some(tyre.track),
                row: tyre.displacement_map.iter().copied().collect(),
            });
        }
        match &vehicle.model {
            VehicleModel::MovingForce(_) => {}
            VehicleModel::SprungMass { .. } => markers.push(Marker {
                vehicle: v,
                index: 0,
                name: "mass".into(),
                local: [0.0; 2],
                track: None,
                row: vec![1.0],
            }),
            VehicleModel::Multibody { vehicle: description, assembled } => {
                for (b, body) in description.bodies.iter().enumerate() {
                    let bounce =
                        assembled.full_dofs.iter().position(|dof| dof.body == b && dof.motion == Motion::Bounce);
                    let row = match bounce {
                        Some(i) => assembled.transformation.row(i).iter().copied().collect(),
                        None => vec![0.0; assembled.dof_count()],
                    };
                    markers.push(Marker {
                        vehicle: v,
                        index: b,
                        name: body.name.clone(),
                        local: [body.x_m, body.y_m],
                        track: None,
                        row,
                    });
                }
            }
        }
    }
    markers
}

/// Writes the transit `outcome` of `scenario` on `bridge` for ParaView into `directory` (created
/// if needed): per frame (see [`frame_steps`]) `bridge_NNNN.vtu`, the bridge mesh of
/// [`vtk_mesh`] with point data `displacement`, `velocity` and `acceleration` (m, m/s, m/s²,
/// global x, y, z: the translations of D = Φ a(t) and its derivatives) and cell data `group`;
/// and `vehicles_NNNN.vtu`, one vertex per tyre contact and per vehicle body (see the module
/// documentation for its coordinates and arrays); `transit.pvd`, the time series with the
/// simulated times (s) as timesteps, the bridge as part 0 and the vehicles as part 1; and
/// `transit.json`, the legend.
pub fn write_transit(
    directory: &Path,
    scenario: &Scenario,
    bridge: &PreparedBridge,
    outcome: &RunOutcome,
    options: &TransitVtkOptions,
) -> Result<WrittenTransit, VtkError> {
    let collection = directory.join("transit.pvd");
    let result = &outcome.result;
    let dofs = &bridge.system.dofs;
    let shapes = bridge.modes.shapes.as_ref();
    let modes = shapes.ncols();
    let steps_recorded = result.times.len();
    let inconsistent = |message: String| VtkError::Transit { path: collection.clone(), message };
    if shapes.nrows() != dofs.equation_count()
        || result.modes != modes
        || result.modal_displacements.len() != steps_recorded * modes
        || result.modal_velocities.len() != steps_recorded * modes
        || result.modal_accelerations.len() != steps_recorded * modes
    {
        return Err(inconsistent(format!(
            "the transit's {} modes over {} steps do not match the bridge's {modes} mode shapes of {} rows for {} equations",
            result.modes,
            steps_recorded,
            shapes.nrows(),
            dofs.equation_count()
        )));
    }
    let traffic = &outcome.traffic;
    if traffic.len() != scenario.vehicles.len()
        || result.wheel_loads.len() != traffic.len()
        || result.vehicle_displacements.len() != traffic.len()
    {
        return Err(inconsistent(format!(
            "the transit has {} vehicles, the scenario {}",
            traffic.len(),
            scenario.vehicles.len()
        )));
    }
    for (v, traveller) in traffic.iter().enumerate() {
        let (tyres, vehicle_dofs) = (traveller.vehicle.tyres.len(), traveller.vehicle.dof_count());
        if result.wheel_loads[v].len() != steps_recorded * tyres
            || result.vehicle_displacements[v].len() != steps_recorded * vehicle_dofs
        {
            return Err(inconsistent(format!(
                "vehicle {v}'s histories do not match its {tyres} tyres and {vehicle_dofs} DOFs"
            )));
        }
    }
    let steps =
        frame_steps(&result.times, options).map_err(|error| VtkError::Options { path: collection.clone(), error })?;
    std::fs::create_dir_all(directory).map_err(|source| VtkError::Io { path: directory.to_path_buf(), source })?;

    let mesh = vtk_mesh(&scenario.bridge);
    let markers = vehicle_markers(scenario, traffic);
    let deck: &dyn hashi_engine::core::interaction::Deck = &*bridge.deck;
    let (mut phi, mut slope) = (vec![0.0; modes], vec![0.0; modes]);
    let mut equation_values = vec![0.0; shapes.nrows()];
    let vertex_cells: Vec<(CellType, Vec<usize>)> = (0..markers.len()).map(|i| (CellType::Vertex, vec![i])).collect();
    let (mut bridge_frames, mut vehicle_frames) = (Vec::with_capacity(steps.len()), Vec::with_capacity(steps.len()));
    let mut entries = String::new();
    let mut frames_json = Vec::with_capacity(steps.len());
    for (frame, &step) in steps.iter().enumerate() {
        let time = result.times[step];
        let label = format!("{}: t = {time} s (step {step})", scenario.title);
        // The bridge: D = Φ a, Φ a', Φ a'' at every mesh point.
        let mut motion = |history: &[f64]| {
            let coordinates = &history[step * modes..(step + 1) * modes];
            equation_values.iter_mut().for_each(|value| *value = 0.0);
            for (mode, a) in coordinates.iter().enumerate() {
                for (eq, value) in equation_values.iter_mut().enumerate() {
                    *value += shapes[(eq, mode)] * a;
                }
            }
            point_motion(&mesh, dofs, &|eq| equation_values[eq]).0
        };
        let displacement = motion(&result.modal_displacements);
        let velocity = motion(&result.modal_velocities);
        let acceleration = motion(&result.modal_accelerations);
        let bridge_name = format!("bridge_{frame:04}.vtu");
        let bridge_path = directory.join(&bridge_name);
        let grid = unstructured_grid(
            &mesh.points,
            &mesh.cells,
            vec![
                vectors("displacement", displacement),
                vectors("velocity", velocity),
                vectors("acceleration", acceleration),
            ],
            vec![scalars("group", IOBuffer::I32(mesh.cell_groups.clone()))],
            &label,
        );
        write_grid(&bridge_path, grid)?;

        // The vehicles.
        let coordinates = &result.modal_displacements[step * modes..(step + 1) * modes];
        let mut points = Vec::with_capacity(markers.len());
        let mut wheel_load = Vec::with_capacity(markers.len());
        let mut vehicle_displacement = Vec::with_capacity(markers.len());
        let mut on_deck = Vec::with_capacity(markers.len());
        for marker in &markers {
            let traveller = &traffic[marker.vehicle];
            let (x, y) = traveller.point_position(marker.local[0], marker.local[1], time);
            let vehicle_dofs = traveller.vehicle.dof_count();
            let q = &result.vehicle_displacements[marker.vehicle][step * vehicle_dofs..(step + 1) * vehicle_dofs];
            let own: f64 = marker.row.iter().zip(q).map(|(g, q)| g * q).sum();
            let on = deck.modal_vectors(x, y, &mut phi, &mut slope);
            let z = match marker.track {
                Some(track) => {
                    let deck_w: f64 = if on { phi.iter().zip(coordinates).map(|(p, a)| p * a).sum() } else { 0.0 };
                    let road = outcome.road.elevation(track, x).map_err(|error| {
                        inconsistent(format!(
                            "vehicle {} tyre {} at x = {x} m, t = {time} s: the road: {error}",
                            marker.vehicle, marker.index
                        ))
                    })?;
                    let tyres = traveller.vehicle.tyres.len();
                    wheel_load.push(result.wheel_loads[marker.vehicle][step * tyres + marker.index]);
                    deck_w + road
                }
                None => {
                    wheel_load.push(0.0);
                    own
                }
            };
            points.push([x, y, z]);
            vehicle_displacement.push(own);
            on_deck.push(i32::from(on));
        }
        let int = |values: Vec<usize>| {
            IOBuffer::I32(values.into_iter().map(|v| i32::try_from(v).unwrap_or(i32::MAX)).collect())
        };
        let vehicle_name = format!("vehicles_{frame:04}.vtu");
        let vehicle_path = directory.join(&vehicle_name);
        let grid = unstructured_grid(
            &points,
            &vertex_cells,
            vec![
                scalars("wheel_load", IOBuffer::F64(wheel_load)),
                scalars("vehicle", int(markers.iter().map(|m| m.vehicle).collect())),
                scalars("kind", int(markers.iter().map(|m| usize::from(m.track.is_none())).collect())),
                scalars("index", int(markers.iter().map(|m| m.index).collect())),
                scalars("on_deck", IOBuffer::I32(on_deck)),
                scalars("vehicle_displacement", IOBuffer::F64(vehicle_displacement)),
            ],
            Vec::new(),
            &label,
        );
        write_grid(&vehicle_path, grid)?;
        for (part, name) in [(0, &bridge_name), (1, &vehicle_name)] {
            entries
                .push_str(&format!("    <DataSet timestep=\"{time}\" group=\"\" part=\"{part}\" file=\"{name}\"/>\n"));
        }
        frames_json.push(serde_json::json!({
            "frame": frame, "step": step, "time_s": time, "bridge": bridge_name, "vehicles": vehicle_name,
        }));
        bridge_frames.push(bridge_path);
        vehicle_frames.push(vehicle_path);
    }
    let legend_text: Vec<String> =
        mesh.group_names.iter().enumerate().map(|(id, name)| format!("{id} = {}", escape(name))).collect();
    let collection_text = format!(
        "<?xml version=\"1.0\"?>\n<!-- Hashi {}: {}; transit, timestep = simulated time (s); part 0 the bridge \
         (point data displacement, velocity, acceleration; cell data `group`: {}), part 1 the vehicles \
         (kind 0 tyre contact, 1 body) -->\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n{entries}  </Collection>\n</VTKFile>\n",
        env!("CARGO_PKG_VERSION"),
        escape(&scenario.title),
        legend_text.join(", ")
    );
    write_atomically(&collection, collection_text.as_bytes())
        .map_err(|source| VtkError::Io { path: collection.clone(), source })?;
    let legend = directory.join("transit.json");
    let groups: Vec<serde_json::Value> =
        mesh.group_names.iter().enumerate().map(|(id, name)| serde_json::json!({ "id": id, "name": name })).collect();
    let markers_json: Vec<serde_json::Value> = markers
        .iter()
        .enumerate()
        .map(|(point, m)| {
            serde_json::json!({
                "point": point,
                "vehicle": m.vehicle,
                "vehicle_name": scenario.vehicles[m.vehicle].name,
                "kind": if m.track.is_some() { "tyre" } else { "body" },
                "index": m.index,
                "name": m.name,
            })
        })
        .collect();
    let legend_json = serde_json::json!({
        "title": scenario.title,
        "scenario": scenario.path.display().to_string(),
        "time_step_s": outcome.summary.time_step_s,
        "frame_stride_steps": steps.get(1).copied().unwrap_or(1),
        "bridge": {
            "cell_data": { "group": "element group id, see groups" },
            "groups": groups,
            "point_data": {
                "displacement": "translations of D = Phi a(t) (m, global x, y, z)",
                "velocity": "translations of Phi a'(t) (m/s)",
                "acceleration": "translations of Phi a''(t) (m/s^2)",
            },
        },
        "vehicles": {
            "points": "tyre contacts (x, y of the tyre; z = deck displacement under it, 0 off the deck, + road elevation) \
                       and bodies (x, y of the centre of gravity; z = its bounce)",
            "point_data": {
                "wheel_load": "tyre load P (N, compression positive; 0 for bodies)",
                "vehicle": "vehicle index in the scenario",
                "kind": "0 tyre contact, 1 body",
                "index": "tyre or body index in the vehicle",
                "on_deck": "1 when the point is over the deck",
                "vehicle_displacement": "upward displacement from static equilibrium (m): the axle point above a tyre, a body's bounce",
            },
            "markers": markers_json,
        },
        "frames": frames_json,
    });
    let legend_bytes = serde_json::to_vec_pretty(&legend_json).unwrap_or_default();
    write_atomically(&legend, &legend_bytes).map_err(|source| VtkError::Io { path: legend.clone(), source })?;
    Ok(WrittenTransit { collection, steps, bridge_frames, vehicle_frames, legend })
}
