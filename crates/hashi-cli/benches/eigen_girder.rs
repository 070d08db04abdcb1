//! Benchmark: the chapter-5 two-girder bridge as a full 3-D shell model
//! (examples/kim2003-ch5-two-girder-full.toml) and a refined copy of at least 50,000 equations:
//! model generation, assembly, the lowest 200 modes and all modes up to 100 Hz by Hashi's
//! shift-invert block Lanczos, and the peak memory of each case (its own process, so that the
//! peaks are not mixed). Writes `target/bench-eigen-girder/<case>/{K.mtx, M.mtx, hashi.json}`
//! so that `bench/eigen_girder_vs_scipy.py` runs SciPy's eigsh on the same matrices and prints
//! the ratios.
//!
//! Run: `python3 bench/eigen_girder_vs_scipy.py` (builds and runs this bench first), or
//! `cargo bench -p hashi-cli --bench eigen_girder` alone.

mod common;
use common::peak_memory_kb;

use std::path::PathBuf;
use std::time::Instant;

use hashi_core::eigen::{EigenMethod, EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::assemble;
use hashi_input::model_file::parse_model_file;
use hashi_output::writers::write_matrix_market;

/// The mesh line of the example and the refined replacement (about 4 × the example's elements).
const EXAMPLE_MESH: &str = "mesh = { element_length_m = 2.65, element_width_m = 1.5, web_elements = 4 }";
const REFINED_MESH: &str = "mesh = { element_length_m = 0.8, element_width_m = 0.5, web_elements = 10 }";
const CASES: [&str; 2] = ["ch5-full", "ch5-full-refined"];

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_case(case: &str) {
    let example = repository().join("examples/kim2003-ch5-two-girder-full.toml");
    let text = std::fs::read_to_string(&example).expect("the example exists");
    assert!(text.contains(EXAMPLE_MESH), "the example's mesh line changed; update the bench");
    let text = if case == "ch5-full-refined" { text.replace(EXAMPLE_MESH, REFINED_MESH) } else { text };
    let start = Instant::now();
    let model = parse_model_file(&example, &text).expect("the model is valid");
    let generation = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let system = assemble(model.bridge.model()).expect("the model assembles");
    let assembly = start.elapsed().as_secs_f64();
    let n = system.dofs.equation_count();
    let directory = repository().join("target/bench-eigen-girder").join(case);
    std::fs::create_dir_all(&directory).expect("can create the output folder");
    write_matrix_market(&directory.join("K.mtx"), system.stiffness.as_ref(), case).expect("write K");
    write_matrix_market(&directory.join("M.mtx"), system.mass.as_ref(), case).expect("write M");
    let solve = |selection: ModeSelection| {
        let options = EigenOptions { selection, method: EigenMethod::Lanczos, ..Default::default() };
        let start = Instant::now();
        let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("eigen succeeds");
        (start.elapsed().as_secs_f64(), solution, options.shift)
    };
    let (seconds_200, lowest, shift) = solve(ModeSelection::Lowest(200));
    let (seconds_100, up_to, _) = solve(ModeSelection::UpToFrequency(100.0));
    let frequencies = lowest.frequencies_hz();
    println!(
        "{case}: {} nodes, {} shells, {} beams, {n} equations, nnz(K) = {}; generation {generation:.3} s, assembly {assembly:.3} s",
        model.bridge.model().node_count(),
        model.bridge.model().shells.len(),
        model.bridge.model().beams.len(),
        system.stiffness.compute_nnz(),
    );
    println!(
        "{case}: 200 modes {seconds_200:.3} s (f200 = {:.3} Hz, residual {:.1e}); {} modes up to 100 Hz {seconds_100:.3} s \
         (residual {:.1e}); peak memory {} MB",
        frequencies[199],
        lowest.report.max_relative_residual,
        up_to.count(),
        up_to.report.max_relative_residual,
        peak_memory_kb().map_or(0, |kb| kb / 1024),
    );
    let list = |values: &[f64]| values.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(", ");
    let json = format!(
        "{{\"case\": \"{case}\", \"equations\": {n}, \"shift\": {shift}, \"generation_seconds\": {generation}, \
         \"assembly_seconds\": {assembly}, \"seconds_200\": {seconds_200}, \"seconds_100hz\": {seconds_100}, \
         \"peak_memory_kb\": {}, \"eigenvalues_200\": [{}], \"eigenvalues_100hz\": [{}]}}",
        peak_memory_kb().unwrap_or(0),
        list(&lowest.eigenvalues),
        list(&up_to.eigenvalues),
    );
    std::fs::write(directory.join("hashi.json"), json).expect("write hashi.json");
}

fn main() {
    if let Ok(case) = std::env::var("HASHI_BENCH_CASE") {
        run_case(&case);
        return;
    }
    let executable = std::env::current_exe().expect("the bench knows its own path");
    // HASHI_BENCH_CASES=ch5-full (a comma-separated list) runs only those cases.
    let only = std::env::var("HASHI_BENCH_CASES").ok();
    for case in CASES.iter().filter(|case| only.as_deref().is_none_or(|list| list.split(',').any(|c| c == **case))) {
        let status = std::process::Command::new(&executable)
            .env("HASHI_BENCH_CASE", case)
            .status()
            .expect("the bench can run itself");
        assert!(status.success(), "case {case} failed");
    }
}
