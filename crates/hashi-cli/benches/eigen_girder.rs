//! Benchmark: the chapter-5 two-girder bridge as a full 3-D shell model
//! (examples/kim2003-ch5-two-girder-full.toml) and a refined copy of at least 50,000 equations:
//! model generation, assembly, the lowest 200 modes and all modes up to 100 Hz by Hashi's
//! shift-invert block Lanczos, with wall and CPU time and the peak memory of each solve (each
//! case and selection in its own process, so that the peaks are not mixed; a process's peak
//! includes its generation, assembly and Matrix Market export). Writes
//! `target/bench-eigen-girder/<case>/{K.mtx, M.mtx, hashi-200.json, hashi-100hz.json}` so that
//! `bench/eigen_girder_vs_scipy.py` runs SciPy's eigsh on the same matrices and prints the
//! ratios. The threads are rayon's default (one per core) or `RAYON_NUM_THREADS`.
//!
//! Run: `python3 bench/eigen_girder_vs_scipy.py` (builds and runs this bench first), or
//! `cargo bench -p hashi-cli --bench eigen_girder` alone.

mod common;
use common::{cpu_seconds, peak_memory_kb};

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
/// The two selections: the lowest 200 modes and all modes up to 100 Hz.
const SOLVES: [&str; 2] = ["200", "100hz"];

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_case(case: &str, solve: &str) {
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
    if solve == SOLVES[0] {
        write_matrix_market(&directory.join("K.mtx"), system.stiffness.as_ref(), case).expect("write K");
        write_matrix_market(&directory.join("M.mtx"), system.mass.as_ref(), case).expect("write M");
    }
    let selection = match solve {
        "200" => ModeSelection::Lowest(200),
        "100hz" => ModeSelection::UpToFrequency(100.0),
        other => panic!("HASHI_BENCH_SOLVE = {other:?}: expected one of {SOLVES:?}"),
    };
    let options = EigenOptions { selection, method: EigenMethod::Lanczos, ..Default::default() };
    let cpu_start = cpu_seconds();
    let start = Instant::now();
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("eigen succeeds");
    let seconds = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - cpu_start;
    let frequencies = solution.frequencies_hz();
    let peak_kb = peak_memory_kb().unwrap_or(0);
    println!(
        "{case}: {} nodes, {} shells, {} beams, {n} equations, nnz(K) = {}; generation {generation:.3} s, assembly {assembly:.3} s",
        model.bridge.model().node_count(),
        model.bridge.model().shells.len(),
        model.bridge.model().beams.len(),
        system.stiffness.compute_nnz(),
    );
    println!(
        "{case} {solve}: {} modes in {seconds:.3} s ({cpu:.2} s CPU, threads {}), highest {:.3} Hz, residual {:.1e}, \
         {} applications, {} restarts, {} slices; peak memory {} MB",
        solution.count(),
        std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "default".to_string()),
        frequencies.last().copied().unwrap_or(0.0),
        solution.report.max_relative_residual,
        solution.report.operator_applications,
        solution.report.restarts,
        solution.report.slices,
        peak_kb / 1024,
    );
    let list = |values: &[f64]| values.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(", ");
    let json = format!(
        "{{\"case\": \"{case}\", \"solve\": \"{solve}\", \"equations\": {n}, \"shift\": {}, \
         \"generation_seconds\": {generation}, \"assembly_seconds\": {assembly}, \"seconds\": {seconds}, \
         \"cpu_seconds\": {cpu}, \"peak_memory_kb\": {peak_kb}, \"eigenvalues\": [{}]}}",
        options.shift,
        list(&solution.eigenvalues),
    );
    std::fs::write(directory.join(format!("hashi-{solve}.json")), json).expect("write hashi json");
}

fn main() {
    if let (Ok(case), Ok(solve)) = (std::env::var("HASHI_BENCH_CASE"), std::env::var("HASHI_BENCH_SOLVE")) {
        run_case(&case, &solve);
        return;
    }
    let executable = std::env::current_exe().expect("the bench knows its own path");
    // HASHI_BENCH_CASES=ch5-full (a comma-separated list) runs only those cases.
    let only = std::env::var("HASHI_BENCH_CASES").ok();
    for case in CASES.iter().filter(|case| only.as_deref().is_none_or(|list| list.split(',').any(|c| c == **case))) {
        for solve in SOLVES {
            let status = std::process::Command::new(&executable)
                .env("HASHI_BENCH_CASE", case)
                .env("HASHI_BENCH_SOLVE", solve)
                .status()
                .expect("the bench can run itself");
            assert!(status.success(), "case {case}, solve {solve} failed");
        }
    }
}
