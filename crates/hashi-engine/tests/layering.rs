//! The layering of the workspace (issue 14), checked from the manifests and the lock file
//! rather than by eye:
//!
//! - the five crates depend on each other as the layers say: cli -> engine, output;
//!   output -> engine; engine -> input, core; input -> core;
//! - nothing the engine links in normal builds draws or writes images or VTK (plotters, vtkio,
//!   image), so a Python wheel built on it stays lean (what `cargo tree -p hashi-engine -e
//!   normal` shows; here the closure is taken over `Cargo.lock`, which can only list more);
//! - the command-line program depends on no numerics crate;
//! - the engine parses no file format: no TOML parser among its dependencies, no TOML read in
//!   its source (every format is hashi-input's);
//! - no function of the workspace returns `Result<_, String>` (errors are typed).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()))
}

/// The names of `crates/<name>/Cargo.toml`'s `[dependencies]` (normal ones, not dev or build).
fn normal_dependencies(name: &str) -> BTreeSet<String> {
    let path = workspace().join("crates").join(name).join("Cargo.toml");
    let manifest: toml::Table = toml::from_str(&read(&path)).unwrap_or_else(|error| panic!("{name}: {error}"));
    manifest
        .get("dependencies")
        .and_then(toml::Value::as_table)
        .map(|table| table.keys().cloned().collect())
        .unwrap_or_default()
}

fn hashi_dependencies(name: &str) -> BTreeSet<String> {
    normal_dependencies(name).into_iter().filter(|dependency| dependency.starts_with("hashi-")).collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|name| name.to_string()).collect()
}

#[test]
fn the_crates_depend_on_each_other_as_the_layers_say() {
    assert_eq!(hashi_dependencies("hashi-core"), set(&[]));
    assert_eq!(hashi_dependencies("hashi-input"), set(&["hashi-core"]));
    assert_eq!(hashi_dependencies("hashi-engine"), set(&["hashi-core", "hashi-input"]));
    assert_eq!(hashi_dependencies("hashi-output"), set(&["hashi-engine"]));
    assert_eq!(hashi_dependencies("hashi-cli"), set(&["hashi-engine", "hashi-output"]));
}

#[test]
fn the_command_line_program_depends_on_no_numerics_crate() {
    let numerics = set(&["faer", "nalgebra", "rayon", "realfft", "rustfft", "statrs", "rand", "rand_distr"]);
    let found: Vec<String> = normal_dependencies("hashi-cli").intersection(&numerics).cloned().collect();
    assert!(found.is_empty(), "hashi-cli depends on {found:?}");
}

/// Every package the normal dependencies of workspace crate `name` reach, by name, through
/// `Cargo.lock` (the workspace's own crates by their manifests' normal dependencies, so that
/// their dev dependencies, which the lock lists too, are left out).
fn closure(name: &str) -> BTreeSet<String> {
    let lock: toml::Table = toml::from_str(&read(&workspace().join("Cargo.lock"))).expect("Cargo.lock is TOML");
    let mut packages: BTreeMap<String, Vec<(String, Vec<String>)>> = BTreeMap::new();
    for package in lock.get("package").and_then(toml::Value::as_array).expect("Cargo.lock lists packages") {
        let field = |key: &str| package.get(key).and_then(toml::Value::as_str).unwrap_or("").to_string();
        let dependencies = package
            .get("dependencies")
            .and_then(toml::Value::as_array)
            .map(|list| list.iter().filter_map(toml::Value::as_str).map(str::to_string).collect())
            .unwrap_or_default();
        packages.entry(field("name")).or_default().push((field("version"), dependencies));
    }
    let workspace_crates = set(&["hashi-core", "hashi-input", "hashi-engine", "hashi-output", "hashi-cli"]);
    let mut reached = BTreeSet::new();
    let mut pending: Vec<String> = normal_dependencies(name).into_iter().collect();
    while let Some(entry) = pending.pop() {
        // "name" or "name version" (when the lock holds several versions of it).
        let mut parts = entry.split(' ');
        let name = parts.next().unwrap_or("").to_string();
        let version = parts.next();
        if !reached.insert(entry.clone()) {
            continue;
        }
        if workspace_crates.contains(&name) {
            pending.extend(normal_dependencies(&name));
            continue;
        }
        for (candidate, dependencies) in packages.get(&name).into_iter().flatten() {
            if version.is_none_or(|version| version == candidate) {
                pending.extend(dependencies.iter().cloned());
            }
        }
    }
    reached.into_iter().map(|entry| entry.split(' ').next().unwrap_or("").to_string()).collect()
}

#[test]
fn the_engine_links_no_plotting_vtk_or_image_crate() {
    let forbidden = ["plotters", "plotters-backend", "vtkio", "image", "ab_glyph", "hashi-output"];
    let engine = closure("hashi-engine");
    // The closure is real: it reaches the engine's own layers and their numerics, and the
    // writers' closure, taken the same way, does reach the drawing crates.
    for expected in ["hashi-core", "hashi-input", "faer", "csv", "toml"] {
        assert!(engine.contains(expected), "the engine's dependencies should reach {expected}: {engine:?}");
    }
    let output = closure("hashi-output");
    assert!(forbidden[..5].iter().all(|name| output.contains(*name)), "{output:?}");
    for name in forbidden {
        assert!(!engine.contains(name), "hashi-engine links {name}");
    }
}

/// Every `.rs` file under `folder`.
fn rust_files(folder: &Path, files: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(folder).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, files);
        } else if path.extension().is_some_and(|extension| extension == "rs") {
            files.push(path);
        }
    }
}

#[test]
fn no_function_of_the_workspace_returns_a_string_as_its_error() {
    let mut files = Vec::new();
    for name in ["hashi-core", "hashi-input", "hashi-engine", "hashi-output", "hashi-cli", "hashi-py"] {
        rust_files(&workspace().join("crates").join(name).join("src"), &mut files);
    }
    assert!(files.len() > 50, "the sources were found ({} files)", files.len());
    let mut found = Vec::new();
    for file in &files {
        for (number, line) in read(file).lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if let Some(start) = code.find("Result<")
                && code[start..].contains(", String>")
            {
                found.push(format!("{}:{}: {}", file.display(), number + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "typed errors, not strings:\n{}", found.join("\n"));
}

/// The text of every `.rs` file under `crates/<name>/src`, with its path.
fn sources(name: &str) -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    rust_files(&workspace().join("crates").join(name).join("src"), &mut files);
    files.into_iter().map(|file| (file.clone(), read(&file))).collect()
}

/// The lines of `sources` (outside `//` comments) that read TOML text: `toml::from_str`, the
/// `toml::de` deserialiser, a `DeTable`, or hashi-input's `parse_toml`.
fn toml_reads(sources: &[(PathBuf, String)]) -> Vec<String> {
    let reads = ["toml::from_str", "toml::from_slice", "toml::de", "DeTable", "parse_toml"];
    let mut found = Vec::new();
    for (file, text) in sources {
        for (number, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if reads.iter().any(|read| code.contains(read)) {
                found.push(format!("{}:{}: {}", file.display(), number + 1, line.trim()));
            }
        }
    }
    found
}

/// Every file format is parsed in hashi-input (issue 14): the engine has no TOML parser among
/// its normal dependencies and its source reads no TOML text; the study, comparison and ride
/// files are read by `hashi_input::{study_file, comparison_file, ride_file}`. The same scan over
/// hashi-input finds its readers, so the scan is not blind.
#[test]
fn the_engine_parses_no_file_format() {
    assert!(!normal_dependencies("hashi-engine").contains("toml"), "hashi-engine depends on toml");
    let engine = sources("hashi-engine");
    assert!(engine.len() > 10, "the engine's sources were found ({} files)", engine.len());
    let found = toml_reads(&engine);
    assert!(found.is_empty(), "hashi-engine reads TOML itself:\n{}", found.join("\n"));
    let input = toml_reads(&sources("hashi-input"));
    for module in ["study_file.rs", "comparison_file.rs", "ride_file.rs", "scenario.rs", "error.rs"] {
        assert!(
            input.iter().any(|line| line.contains(&format!("src/{module}:"))),
            "the scan should find hashi-input's TOML reading in {module}:\n{}",
            input.join("\n")
        );
    }
}
