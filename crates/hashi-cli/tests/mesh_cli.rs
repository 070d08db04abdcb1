//! The binary on the Gmsh examples: `hashi modes --vtk` and `hashi run` on a mesh bridge.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn hashi() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hashi"))
}

/// Goal: `hashi modes FILE --vtk DIR --json` on a mesh bridge prints the modes and writes one
/// `.vtu` per mode, the `.pvd` and the legend; the `.pvd` names each mode's frequency as printed.
#[test]
fn modes_on_a_mesh_bridge_write_vtk_files() {
    let directory = std::env::temp_dir().join(format!("hashi-mesh-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    let output = hashi()
        .arg("modes")
        .arg(root().join("examples/gmsh-plate-deck-modes.toml"))
        .arg("--json")
        .arg("--vtk")
        .arg(&directory)
        .output()
        .expect("runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("json on stdout");
    let frequencies = json["frequencies_hz"].as_array().expect("frequencies").clone();
    assert_eq!(frequencies.len(), 6);
    let collection = std::fs::read_to_string(directory.join("modes.pvd")).expect("pvd");
    for (mode, frequency) in frequencies.iter().enumerate() {
        let frequency = frequency.as_f64().expect("number");
        assert!(directory.join(format!("mode_{:04}.vtu", mode + 1)).is_file());
        assert!(collection.contains(&format!("mode {}: {frequency:.6} Hz", mode + 1)), "{collection}");
    }
    assert!(directory.join("groups.json").is_file());
    let _ = std::fs::remove_dir_all(&directory);
}

/// Goal: `hashi run` on a scenario with `[bridge.mesh]` runs the transit on the unstructured
/// deck and reports the centre output with its static counterpart.
#[test]
fn run_on_a_mesh_bridge() {
    let directory = std::env::temp_dir().join(format!("hashi-mesh-run-{}", std::process::id()));
    let output = hashi()
        .arg("run")
        .arg(root().join("examples/gmsh-plate-deck-transit.toml"))
        .arg("--json")
        .arg("--out")
        .arg(&directory)
        .output()
        .expect("runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("json on stdout");
    let centre = &json["outputs"]["centre"];
    let static_extreme = centre["static_extreme"].as_f64().expect("static extreme");
    let dynamic_extreme = centre["dynamic_extreme"].as_f64().expect("dynamic extreme");
    assert!(static_extreme < 0.0 && dynamic_extreme < 0.0, "{centre}");
    let _ = std::fs::remove_dir_all(&directory);
}

/// Goal: a mesh scenario without `deck_group` is refused by `hashi run` with the field named.
#[test]
fn run_without_a_deck_group_is_refused() {
    let source = std::fs::read_to_string(root().join("examples/gmsh-plate-deck-transit.toml")).expect("example");
    let source = source
        .replace("deck_group = \"deck\"\n", "")
        .replace("meshes/", &format!("{}/", root().join("examples/meshes").display()));
    let file = std::env::temp_dir().join(format!("hashi-mesh-no-deck-{}.toml", std::process::id()));
    std::fs::write(&file, source).expect("written");
    let output = hashi().arg("run").arg(&file).arg("--json").output().expect("runs");
    let _ = std::fs::remove_file(&file);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("deck_group"), "{message}");
}
