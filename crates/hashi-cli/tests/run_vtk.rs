//! `hashi run SCENARIO --vtk [DIR]`: the ParaView transit animation from the command line; the
//! `.pvd` and every `.vtu` parsed as XML with quick-xml (independently of vtkio, which wrote
//! them).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn hashi() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hashi"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn output_directory(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-run-vtk-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    directory
}

/// The elements of an XML file: (name, attributes) of every start or empty element, in order.
fn elements(path: &Path) -> Vec<(String, HashMap<String, String>)> {
    let source = std::fs::read_to_string(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
    let mut reader = quick_xml::Reader::from_str(&source);
    let mut found = Vec::new();
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(element)) | Ok(quick_xml::events::Event::Empty(element)) => {
                let name = String::from_utf8_lossy(element.name().as_ref()).into_owned();
                let attributes = element
                    .attributes()
                    .map(|a| {
                        let a = a.unwrap_or_else(|error| panic!("{}: attribute: {error}", path.display()));
                        (
                            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                            a.unescape_value().expect("value").into_owned(),
                        )
                    })
                    .collect();
                found.push((name, attributes));
            }
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(_) => {}
            Err(error) => panic!("{}: not XML at {}: {error}", path.display(), reader.buffer_position()),
        }
    }
    found
}

/// Checks `DIR/transit.pvd` and its files; returns the frame times.
fn check_collection(directory: &Path, bridge_points: usize, vehicle_points: usize) -> Vec<f64> {
    let collection = elements(&directory.join("transit.pvd"));
    assert_eq!(collection[0].0, "VTKFile");
    assert_eq!(collection[0].1["type"], "Collection");
    let datasets: Vec<&HashMap<String, String>> =
        collection.iter().filter(|(name, _)| name == "DataSet").map(|(_, a)| a).collect();
    assert!(!datasets.is_empty() && datasets.len().is_multiple_of(2));
    let mut times = Vec::new();
    for pair in datasets.chunks(2) {
        let (bridge, vehicles) = (pair[0], pair[1]);
        assert_eq!((bridge["part"].as_str(), vehicles["part"].as_str()), ("0", "1"));
        assert_eq!(bridge["timestep"], vehicles["timestep"]);
        let time: f64 = bridge["timestep"].parse().expect("time");
        assert!(times.last().is_none_or(|last| time > *last), "times increase: {time}");
        times.push(time);
        for (attributes, points, prefix) in
            [(bridge, bridge_points, "bridge_"), (vehicles, vehicle_points, "vehicles_")]
        {
            let file = &attributes["file"];
            assert!(file.starts_with(prefix) && file.ends_with(".vtu"), "{file}");
            let grid = elements(&directory.join(file));
            assert_eq!(grid[0].1["type"], "UnstructuredGrid", "{file}");
            let piece = grid.iter().find(|(name, _)| name == "Piece").expect("piece");
            assert_eq!(piece.1["NumberOfPoints"], points.to_string(), "{file}");
            let arrays: Vec<&str> = grid
                .iter()
                .filter(|(name, _)| name == "DataArray")
                .filter_map(|(_, a)| a.get("Name"))
                .map(String::as_str)
                .collect();
            let expected: &[&str] = if prefix == "bridge_" {
                &["displacement", "velocity", "acceleration", "group"]
            } else {
                &["wheel_load", "vehicle", "kind"]
            };
            for name in expected {
                assert!(arrays.contains(name), "{file}: {name} in {arrays:?}");
            }
        }
    }
    times
}

/// Goal: `--vtk` writes into the output folder's `paraview/` at most `--vtk-fps` frames per
/// simulated second, the teaching beam's 31 nodes and the sprung mass's tyre and body; `--vtk
/// DIR` and `--vtk-max-frames` are obeyed; a bad limit fails naming the scenario and the file.
#[test]
fn run_writes_the_transit_for_paraview() {
    let scenario = root().join("examples/teaching-sprung-mass-beam.toml");
    let out = output_directory("default");
    let status = hashi()
        .args(["run", scenario.to_str().expect("path"), "--no-plots", "--out", out.to_str().expect("path")])
        .args(["--vtk", "--vtk-fps", "10"])
        .output()
        .expect("runs");
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(stdout.contains("transit.pvd"), "{stdout}");
    let times = check_collection(&out.join("paraview"), 31, 2);
    // 2 s at 0.2 ms in 10 frames per second: every 500th of 10,001 recorded steps.
    assert_eq!(times.len(), 21);
    for (frame, time) in times.iter().enumerate() {
        assert!((time - frame as f64 * 0.1).abs() < 1e-9, "frame {frame}: {time}");
    }
    let legend: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("paraview/transit.json")).expect("legend"))
            .expect("json");
    assert_eq!(legend["frame_stride_steps"], 500);

    let elsewhere = output_directory("explicit");
    let status = hashi()
        .args(["run", scenario.to_str().expect("path"), "--no-plots", "--out", out.to_str().expect("path")])
        .args(["--vtk", elsewhere.to_str().expect("path"), "--vtk-max-frames", "5"])
        .output()
        .expect("runs");
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let times = check_collection(&elsewhere, 31, 2);
    assert!(times.len() <= 5 && times.len() >= 4, "{} frames", times.len());

    let status = hashi()
        .args(["run", scenario.to_str().expect("path"), "--no-plots", "--out", out.to_str().expect("path")])
        .args(["--vtk", elsewhere.to_str().expect("path"), "--vtk-fps", "0"])
        .output()
        .expect("runs");
    assert!(!status.status.success());
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert!(stderr.contains("teaching-sprung-mass-beam.toml") && stderr.contains("transit.pvd"), "{stderr}");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&elsewhere);
}
