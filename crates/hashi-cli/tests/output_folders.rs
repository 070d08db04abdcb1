//! Output folders (issue 15, bullet 6): a folder being written by one process is refused to
//! every other writer (`hashi run`, `hashi mcs` with and without `--resume` and `--shard`,
//! `hashi mcs merge`, `hashi compare`, `hashi ride`, `hashi modes` with `--vtk`,
//! `--export-matrices` or `--plots`, `hashi report`) with a message naming it; a run (or ride,
//! or modes) into the folder of an earlier one leaves none of the earlier one's files; `hashi mcs merge` does not write into a
//! shard's folder.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use hashi_output::output_folder::{FolderLock, LOCK_FILE};

const SCENARIO: &str = r#"
title = "test: sprung mass on a rough road with a bump"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 20
supports = [{ kind = "pin" }, { kind = "roller" }]
[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 0.05
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 120.0
[modes]
up_to_hz = 40.0
[damping]
uniform = 0.02
[[vehicles]]
name = "sprung mass"
speed_kmh = 72.0
start_m = -2.0
model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }
[road]
spacing_m = 0.05
roughness = { iso_class = "B", seed = 1, tracks = "identical" }
bumps = [{ shape = "half_sine", start_m = 10.0, height_m = 0.02, length_m = 1.0 }]
[analysis]
time_step_s = 0.002
run_out_s = 0.2
[[outputs]]
name = "midspan"
x_m = 15.0
[[outputs]]
name = "quarter"
x_m = 7.5
[[outputs]]
name = "entrance_bearing"
quantity = "reaction"
support = 0
"#;

const STUDY: &str = r#"
title = "test study"
scenario = "scenario.toml"
samples = 2
seed = 42
[[variables]]
name = "speed_kmh"
target = "vehicles[0].speed_kmh"
distribution = { kind = "uniform", lower = 60.0, upper = 80.0 }
[[variants]]
name = "random"
[assessment]
span_m = 30.0
codes = ["aashto"]
"#;

const COMPARISON: &str = r#"
title = "speeds"
scenario = "scenario.toml"
columns = ["midspan.impact_factor"]
[[axes]]
name = "speed"
target = "vehicles[0].speed_kmh"
values = [36, 72]
"#;

const RIDE: &str = r#"
title = "smooth"
vehicle = { kind = "preset", name = "kim2003-two-axle" }
speeds_kmh = [40.0, 80.0]
distance_m = 50.0
[road]
spacing_m = 0.01
"#;

fn scratch(name: &str) -> PathBuf {
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("output-folders").join(name);
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    std::fs::write(directory.join("scenario.toml"), SCENARIO).unwrap();
    std::fs::write(directory.join("study.toml"), STUDY).unwrap();
    std::fs::write(directory.join("comparison.toml"), COMPARISON).unwrap();
    std::fs::write(directory.join("ride.toml"), RIDE).unwrap();
    // The scenario's bridge, modes and damping: a model file for `hashi modes`.
    std::fs::write(directory.join("model.toml"), SCENARIO.split("[[vehicles]]").next().unwrap()).unwrap();
    directory
}

fn hashi(arguments: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).output().unwrap()
}

fn run_ok(arguments: &[&str]) -> Output {
    let output = hashi(arguments);
    assert!(output.status.success(), "hashi {arguments:?} failed:\n{}", String::from_utf8_lossy(&output.stderr));
    output
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The names in `folder`, sorted.
fn names(folder: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(folder).unwrap().map(|entry| entry.unwrap().file_name().to_string_lossy().into()).collect();
    names.sort();
    names
}

/// With the folder's lock held (here by the test, as another process would), every writer is
/// refused with a message naming the folder and writes nothing; once the lock is released the
/// same command succeeds.
#[test]
fn a_locked_output_folder_is_refused_to_every_writer_naming_the_folder() {
    let directory = scratch("locked");
    let (scenario, study, comparison) =
        (directory.join("scenario.toml"), directory.join("study.toml"), directory.join("comparison.toml"));
    let (ride, model) = (directory.join("ride.toml"), directory.join("model.toml"));
    let shards = [directory.join("shard-1"), directory.join("shard-2")];
    for (i, shard) in shards.iter().enumerate() {
        run_ok(&["mcs", text(&study), "--out", text(shard), "--shard", &format!("{}/2", i + 1), "--threads", "1"]);
    }
    let out = directory.join("out");
    let lock = FolderLock::acquire(&out).unwrap();
    let commands: Vec<Vec<&str>> = vec![
        vec!["run", text(&scenario), "--out", text(&out)],
        vec!["mcs", text(&study), "--out", text(&out), "--threads", "1"],
        vec!["mcs", text(&study), "--out", text(&out), "--threads", "1", "--resume"],
        vec!["mcs", text(&study), "--out", text(&out), "--threads", "1", "--overwrite"],
        vec!["mcs", text(&study), "--out", text(&out), "--threads", "1", "--shard", "1/2"],
        vec!["mcs", "merge", text(&shards[0]), text(&shards[1]), "--out", text(&out)],
        vec!["compare", text(&comparison), "--out", text(&out), "--threads", "1"],
        vec!["ride", text(&ride), "--out", text(&out)],
        vec!["modes", text(&model), "--vtk", text(&out)],
        vec!["modes", text(&model), "--export-matrices", text(&out)],
        vec!["modes", text(&model), "--plots", text(&out)],
        vec!["report", text(&out)],
    ];
    for command in &commands {
        let output = hashi(command);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "hashi {command:?} wrote into a locked folder");
        assert!(
            stderr.contains(&format!("{} is being written by another hashi process", out.display())),
            "hashi {command:?}: {stderr}"
        );
        assert_eq!(names(&out), [LOCK_FILE], "hashi {command:?} wrote into the locked folder");
    }
    drop(lock);
    run_ok(&commands[0]);
    assert!(out.join("summary.json").exists());
}

/// A run into the folder of an earlier run removes what the earlier run wrote (a plot of an
/// output since removed, an input since renamed, a ParaView folder, a report) and keeps the
/// user's own files.
#[test]
fn a_run_into_an_earlier_runs_folder_leaves_no_stale_file() {
    let directory = scratch("stale-run");
    let out = directory.join("out");
    run_ok(&["run", text(&directory.join("scenario.toml")), "--out", text(&out)]);
    let fresh_plots = names(&out.join("plots"));
    assert!(!fresh_plots.is_empty());
    std::fs::write(out.join("plots/removed_output_history.png"), "stale").unwrap();
    std::fs::write(out.join("inputs/old-name.toml"), "stale").unwrap();
    std::fs::create_dir_all(out.join("paraview")).unwrap();
    std::fs::write(out.join("paraview/transit.pvd"), "stale").unwrap();
    std::fs::write(out.join("report.html"), "stale").unwrap();
    std::fs::write(out.join("my-notes.txt"), "mine").unwrap();
    run_ok(&["run", text(&directory.join("scenario.toml")), "--out", text(&out)]);
    assert_eq!(names(&out.join("plots")), fresh_plots);
    assert_eq!(names(&out.join("inputs")), ["scenario.toml"]);
    assert!(!out.join("paraview").exists());
    assert!(!out.join("report.html").exists());
    assert_eq!(std::fs::read_to_string(out.join("my-notes.txt")).unwrap(), "mine");
    // Without plots, the earlier run's plots go too.
    run_ok(&["run", text(&directory.join("scenario.toml")), "--out", text(&out), "--no-plots"]);
    assert!(!out.join("plots").exists());
}

/// The same for a comparison (an earlier comparison's case folder) and a study started afresh
/// with --overwrite (an earlier study's plot).
#[test]
fn a_comparison_or_study_into_an_earlier_folder_leaves_no_stale_file() {
    let directory = scratch("stale-compare-study");
    let out = directory.join("compare");
    run_ok(&["compare", text(&directory.join("comparison.toml")), "--out", text(&out), "--threads", "1", "--no-plots"]);
    let cases = names(&out.join("cases"));
    std::fs::create_dir_all(out.join("cases/09-removed-case")).unwrap();
    std::fs::write(out.join("cases/09-removed-case/summary.json"), "{}").unwrap();
    std::fs::create_dir_all(out.join("plots")).unwrap();
    std::fs::write(out.join("plots/old.png"), "stale").unwrap();
    run_ok(&["compare", text(&directory.join("comparison.toml")), "--out", text(&out), "--threads", "1", "--no-plots"]);
    assert_eq!(names(&out.join("cases")), cases);
    assert!(!out.join("plots").exists());

    let out = directory.join("study");
    run_ok(&["mcs", text(&directory.join("study.toml")), "--out", text(&out), "--threads", "1", "--no-plots"]);
    std::fs::create_dir_all(out.join("plots")).unwrap();
    std::fs::write(out.join("plots/histogram_removed_output.png"), "stale").unwrap();
    run_ok(&[
        "mcs",
        text(&directory.join("study.toml")),
        "--out",
        text(&out),
        "--threads",
        "1",
        "--no-plots",
        "--overwrite",
    ]);
    assert!(!out.join("plots").exists());
    assert!(out.join("summary.json").exists());
}

/// `hashi mcs merge` refuses an output folder that is one of its shards, or that holds another
/// shard's rows, and leaves the shard's rows as they were.
#[test]
fn merge_refuses_to_write_into_a_shard_folder() {
    let directory = scratch("merge-into-shard");
    let study = directory.join("study.toml");
    let shards = [directory.join("shard-1"), directory.join("shard-2")];
    for (i, shard) in shards.iter().enumerate() {
        run_ok(&["mcs", text(&study), "--out", text(shard), "--shard", &format!("{}/2", i + 1), "--threads", "1"]);
    }
    let rows = std::fs::read_to_string(shards[0].join("samples.csv")).unwrap();
    let output = hashi(&["mcs", "merge", text(&shards[0]), text(&shards[1]), "--out", text(&shards[0]), "--no-plots"]);
    assert!(!output.status.success(), "merged into its own shard");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&format!("{} is one of the shards being merged", shards[0].display())), "{stderr}");
    assert_eq!(std::fs::read_to_string(shards[0].join("samples.csv")).unwrap(), rows);

    // A copy of a shard's folder, not given to the merge, is a shard folder too.
    let copy = directory.join("copy-of-shard-1");
    std::fs::create_dir_all(&copy).unwrap();
    for name in ["samples.csv", "shard.json"] {
        std::fs::copy(shards[0].join(name), copy.join(name)).unwrap();
    }
    let output = hashi(&["mcs", "merge", text(&shards[0]), text(&shards[1]), "--out", text(&copy), "--no-plots"]);
    assert!(!output.status.success(), "merged into a shard's copy");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&format!("{} holds shard 1 of 2", copy.display())), "{stderr}");

    let merged = directory.join("merged");
    run_ok(&["mcs", "merge", text(&shards[0]), text(&shards[1]), "--out", text(&merged), "--no-plots"]);
    assert!(merged.join("summary.json").exists());
}

/// A run refused by the run itself (here a time step missing the highest mode) takes no lock
/// and so creates no output folder.
#[test]
fn a_failed_run_leaves_no_output_folder() {
    let directory = scratch("failed-run");
    let scenario = directory.join("coarse.toml");
    std::fs::write(&scenario, SCENARIO.replace("time_step_s = 0.002", "time_step_s = 0.05")).unwrap();
    let out = directory.join("out");
    let output = hashi(&["run", text(&scenario), "--out", text(&out)]);
    assert!(!output.status.success(), "a time step of 0.05 s was accepted with modes up to 40 Hz");
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("time_step_s"),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(!out.exists(), "the failed run created {}", out.display());
}

/// A ride into an earlier ride's folder removes that ride's histories (here one of a speed no
/// longer run) and keeps the user's own files, histories-like names included.
#[test]
fn a_ride_into_an_earlier_rides_folder_leaves_no_stale_file() {
    let directory = scratch("stale-ride");
    let (ride, out) = (directory.join("ride.toml"), directory.join("out"));
    run_ok(&["ride", text(&ride), "--out", text(&out)]);
    let fresh = names(&out);
    assert_eq!(fresh, [LOCK_FILE, "histories_0_40.00kmh.csv", "histories_1_80.00kmh.csv", "summary.json"]);
    std::fs::write(out.join("histories_2_120.00kmh.csv"), "stale").unwrap();
    std::fs::write(out.join("histories_1_80.00kmh.csv"), "stale").unwrap();
    std::fs::write(out.join("histories_mine.csv"), "mine").unwrap();
    std::fs::write(out.join("my-notes.txt"), "mine").unwrap();
    run_ok(&["ride", text(&ride), "--out", text(&out)]);
    let mut expected = fresh.clone();
    expected.extend(["histories_mine.csv".to_string(), "my-notes.txt".to_string()]);
    expected.sort();
    assert_eq!(names(&out), expected);
    assert_ne!(std::fs::read_to_string(out.join("histories_1_80.00kmh.csv")).unwrap(), "stale");
    assert_eq!(std::fs::read_to_string(out.join("histories_mine.csv")).unwrap(), "mine");
}

/// `hashi modes` with one folder for `--vtk`, `--export-matrices` and `--plots` locks it once;
/// run again with fewer modes and only `--vtk`, it removes the earlier run's matrices, plots
/// and the grids of the modes no longer computed, and keeps the user's files.
#[test]
fn modes_into_an_earlier_folder_leave_no_stale_file() {
    let directory = scratch("stale-modes");
    let (model, out) = (directory.join("model.toml"), directory.join("out"));
    let out_text = text(&out);
    run_ok(&[
        "modes",
        text(&model),
        "--count",
        "4",
        "--vtk",
        out_text,
        "--export-matrices",
        out_text,
        "--plots",
        out_text,
    ]);
    let first = names(&out);
    for name in ["K.mtx", "M.mtx", "modes.pvd", "groups.json", "mode_0004.vtu", "mode_04.png", "mode_04.svg"] {
        assert!(first.iter().any(|found| found == name), "{name} not in {first:?}");
    }
    std::fs::write(out.join("my-notes.txt"), "mine").unwrap();
    std::fs::write(out.join("mode_sketch.png"), "mine").unwrap();
    run_ok(&["modes", text(&model), "--count", "2", "--vtk", out_text]);
    assert_eq!(
        names(&out),
        [LOCK_FILE, "groups.json", "mode_0001.vtu", "mode_0002.vtu", "mode_sketch.png", "modes.pvd", "my-notes.txt"]
    );
}

/// `hashi report` takes the folder's lock: refused while a run holds it (and writes no
/// report), written once it is released, and it removes nothing; a missing folder is refused
/// without being created.
#[test]
fn a_report_waits_for_no_run_and_clears_nothing() {
    let directory = scratch("report-lock");
    let out = directory.join("out");
    run_ok(&["run", text(&directory.join("scenario.toml")), "--out", text(&out), "--no-plots"]);
    std::fs::write(out.join("my-notes.txt"), "mine").unwrap();
    let before = names(&out);
    let lock = FolderLock::acquire(&out).unwrap();
    let output = hashi(&["report", text(&out)]);
    assert!(!output.status.success(), "a report was written into a locked folder");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&format!("{} is being written by another hashi process", out.display())), "{stderr}");
    assert_eq!(names(&out), before);
    drop(lock);
    run_ok(&["report", text(&out)]);
    let mut expected = before;
    expected.push("report.html".into());
    expected.sort();
    assert_eq!(names(&out), expected);
    let missing = directory.join("missing");
    let output = hashi(&["report", text(&missing)]);
    assert!(!output.status.success());
    assert!(!missing.exists(), "the report created {}", missing.display());
}
