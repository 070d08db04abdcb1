//! VTK output: mode shapes written with vtkio, read back with vtkio, compared with the model
//! and the eigen-solution, for a beam bridge, a girder bridge and a mesh bridge.

use std::path::{Path, PathBuf};

use hashi_core::eigen::{EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{Dof, NodeId, assemble};
use hashi_input::model_file::{ValidatedModel, load_model_file, parse_model_file};
use hashi_output::vtk::{vtk_mesh, write_modes};
use vtkio::model::{Attribute, CellType, DataSet, IOBuffer, Piece, VertexNumbers, Vtk};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn output_directory(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-vtk-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    directory
}

fn f64s(buffer: &IOBuffer) -> Vec<f64> {
    match buffer {
        IOBuffer::F64(values) => values.clone(),
        IOBuffer::F32(values) => values.iter().map(|v| f64::from(*v)).collect(),
        other => panic!("not a float buffer: {other:?}"),
    }
}

/// Writes the lowest 4 modes of `model` and checks every file read back against the model.
///
/// Tolerances: point coordinates and mode-shape vectors exactly equal (vtkio writes the f64
/// values in binary, base64-encoded, which round-trips bit for bit); counts exactly.
fn check_round_trip(model: &ValidatedModel, name: &str) {
    let system = assemble(model.bridge.model()).expect("assembles");
    let options = EigenOptions { selection: ModeSelection::Lowest(4), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("modes");
    let frequencies = solution.frequencies_hz();
    let directory = output_directory(name);
    let written =
        write_modes(&directory, &model.bridge, &model.title, &system.dofs, solution.shapes.as_ref(), &frequencies)
            .expect("written");
    assert_eq!(written.grids.len(), 4);
    let mesh = vtk_mesh(&model.bridge);
    let model_ref = model.bridge.model();
    assert_eq!(mesh.cells.len(), model_ref.shells.len() + model_ref.beams.len());
    for (mode, path) in written.grids.iter().enumerate() {
        let vtk = Vtk::import(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
        let Piece::Inline(piece) = &pieces[0] else { panic!("not inline") };
        let points = f64s(&piece.points);
        assert_eq!(points.len(), 3 * mesh.points.len(), "{name}: point count");
        assert_eq!(
            points[..3 * model_ref.nodes.len()],
            model_ref.nodes.iter().flatten().copied().collect::<Vec<_>>()[..]
        );
        assert_eq!(piece.cells.types.len(), mesh.cells.len(), "{name}: cell count");
        let quads = piece.cells.types.iter().filter(|t| **t == CellType::Quad).count();
        let triangles = piece.cells.types.iter().filter(|t| **t == CellType::Triangle).count();
        let lines = piece.cells.types.iter().filter(|t| **t == CellType::Line).count();
        assert_eq!(quads + triangles, model_ref.shells.len());
        assert_eq!(lines, model_ref.beams.len());
        let VertexNumbers::XML { connectivity, .. } = &piece.cells.cell_verts else { panic!("legacy cells") };
        let expected: Vec<u64> = mesh.cells.iter().flat_map(|(_, nodes)| nodes.iter().map(|n| *n as u64)).collect();
        assert_eq!(connectivity, &expected);
        let displacement = piece
            .data
            .point
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(array) if array.name == "displacement" => Some(f64s(&array.data)),
                _ => None,
            })
            .expect("displacement");
        // The mode shape's translations at every model node.
        for node in 0..model_ref.nodes.len() {
            for (k, dof) in [Dof::TranslationX, Dof::TranslationY, Dof::TranslationZ].into_iter().enumerate() {
                let value: f64 = system
                    .dofs
                    .expansion(NodeId(node), dof)
                    .iter()
                    .map(|(eq, c)| c * solution.shapes[(*eq, mode)])
                    .sum();
                assert_eq!(displacement[3 * node + k], value, "{name}: mode {} node {node} {dof}", mode + 1);
            }
        }
        let groups = piece.data.cell.iter().find(|a| matches!(a, Attribute::DataArray(array) if array.name == "group"));
        let Some(Attribute::DataArray(groups)) = groups else { panic!("no group cell data") };
        let IOBuffer::I32(ids) = &groups.data else { panic!("group ids are not i32") };
        assert_eq!(ids, &mesh.cell_groups);
    }
    let collection = std::fs::read_to_string(&written.collection).expect("pvd");
    for mode in 1..=4 {
        assert!(collection.contains(&format!("timestep=\"{mode}\"")), "{collection}");
        assert!(collection.contains(&format!("file=\"mode_{mode:04}.vtu\"")));
        assert!(collection.contains(&format!("mode {mode}: {:.6} Hz", frequencies[mode - 1])));
    }
    let legend: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&written.legend).expect("legend")).expect("json");
    assert_eq!(legend["groups"].as_array().map(Vec::len), Some(mesh.group_names.len()));
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&directory)
        .expect("dir")
        .filter_map(Result::ok)
        .filter(|entry| entry.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty());
    println!("{name}: {} points, {} cells, groups {:?}", mesh.points.len(), mesh.cells.len(), mesh.group_names);
    let _ = std::fs::remove_dir_all(&directory);
}

/// Goal: the `.vtu` files of a beam bridge read back with vtkio give the model's points, its
/// beams as lines and the mode shapes exactly.
#[test]
fn beam_bridge_modes_round_trip_through_vtkio() {
    let model = load_model_file(&root().join("examples/kim2003-ch4-girder-beam.toml")).expect("model");
    assert_eq!(vtk_mesh(&model.bridge).group_names, vec!["beam".to_string()]);
    check_round_trip(&model, "beam");
}

/// Goal: the same for a girder bridge: deck shells as quadrilaterals, girders and cross beams as
/// lines between their offset ends (the extra points), groups deck / longitudinal / cross beam.
#[test]
fn girder_bridge_modes_round_trip_through_vtkio() {
    let model = load_model_file(&root().join("examples/kim2003-ch4-three-girder.toml")).expect("model");
    let mesh = vtk_mesh(&model.bridge);
    assert!(mesh.group_names.iter().any(|n| n == "deck"), "{:?}", mesh.group_names);
    assert!(mesh.points.len() > model.bridge.model().nodes.len(), "offset ends are extra points");
    check_round_trip(&model, "girder");
}

/// Goal: the same for a mesh bridge (the Gmsh plate of `tests/gmsh.rs`), groups named as in
/// the model file.
#[test]
fn mesh_bridge_modes_round_trip_through_vtkio() {
    let source = r#"
title = "Gmsh plate"
[bridge.mesh]
file = "plate_triangles.msh"
[[bridge.mesh.shells]]
group = "plate"
thickness_m = 0.002
material = { youngs_modulus_pa = 2.1e11, poisson_ratio = 0.3, density_kg_per_m3 = 7850.0 }
[[bridge.mesh.supports]]
group = "edges_x"
kind = "pin"
[[bridge.mesh.supports]]
group = "edges_y"
kind = "pin"
"#;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../hashi-engine/tests/data/model.toml");
    let model = parse_model_file(&path, source).expect("model");
    assert_eq!(vtk_mesh(&model.bridge).group_names, vec!["plate".to_string()]);
    check_round_trip(&model, "mesh");
}

/// `hashi static --vtk`: the displaced shapes of the shipped Scordelis-Lo example (two load
/// cases and a combination) read back with vtkio. Goal: every result's `.vtu` carries exactly
/// the solved nodal displacements and rotations (so the named point's deflection in ParaView is
/// the one in results.json), and the collection lists every result in order.
/// Tolerance: exact (binary f64 round trip; the roof has no rigid offsets, so the points are
/// the nodes).
#[test]
fn static_displacements_round_trip_through_vtkio() {
    let run = hashi_engine::statics::run_static_file(&root().join("examples/scordelis-lo-roof-static.toml"))
        .expect("the example solves");
    let directory = output_directory("static");
    let written = hashi_output::vtk::write_static(&directory, &run.bridge, &run.results).expect("written");
    assert_eq!(written.grids.len(), run.results.results.len());
    let collection = std::fs::read_to_string(&written.collection).expect("pvd");
    for (index, (result, path)) in run.results.results.iter().zip(&written.grids).enumerate() {
        assert!(
            collection.contains(&format!("timestep=\"{index}\" group=\"\" part=\"0\" file=\"{}.vtu\"", result.name))
        );
        let vtk = Vtk::import(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
        let Piece::Inline(piece) = &pieces[0] else { panic!("not inline") };
        let array = |name: &str| {
            piece
                .data
                .point
                .iter()
                .find_map(|a| match a {
                    Attribute::DataArray(array) if array.name == name => Some(f64s(&array.data)),
                    _ => None,
                })
                .unwrap_or_else(|| panic!("no {name}"))
        };
        let (displacement, rotation) = (array("displacement"), array("rotation"));
        assert_eq!(displacement.len(), 3 * result.nodal_displacements.len());
        for (node, d) in result.nodal_displacements.iter().enumerate() {
            assert_eq!(displacement[3 * node..3 * node + 3], d[..3], "{}: node {node}", result.name);
            assert_eq!(rotation[3 * node..3 * node + 3], d[3..], "{}: node {node}", result.name);
        }
        for point in &result.points {
            assert_eq!(displacement[3 * point.node..3 * point.node + 3], point.displacement_m[..]);
        }
    }
    // Results that do not match the bridge are refused, not written with zeros.
    let mut short = run.results.clone();
    short.results[0].nodal_displacements.pop();
    let Err(refused) = hashi_output::vtk::write_static(&directory, &run.bridge, &short) else { panic!("accepted") };
    assert!(refused.to_string().contains("nodal displacements for a model of"), "{refused}");
    let _ = std::fs::remove_dir_all(&directory);
}
