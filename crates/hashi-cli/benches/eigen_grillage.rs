//! Benchmark: the lowest 200 modes of a synthetic 36,000-DOF grillage by Hashi's shift-invert
//! block Lanczos. Prints figures and writes `target/bench-eigen/{K.mtx, M.mtx, hashi.json}` so
//! that `bench/eigen_vs_scipy.py` can run SciPy on the same matrices and print the ratio.
//!
//! Run: `cargo bench -p hashi-cli --bench eigen_grillage` (or through the Python script).

mod common;
use common::{cpu_seconds, peak_memory_kb};

use std::path::PathBuf;
use std::time::Instant;

use hashi_core::bridges::Grillage;
use hashi_core::eigen::{EigenMethod, EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{BeamSection, MassKind, assemble};
use hashi_output::writers::write_matrix_market;

fn section(second_moment: f64, mass_per_length: f64) -> BeamSection {
    BeamSection {
        youngs_modulus: 3.0e10,
        shear_modulus: 1.25e10,
        area: 0.4,
        second_moment_y: second_moment,
        second_moment_z: 4.0 * second_moment,
        torsion_constant: 0.5 * second_moment,
        mass_per_length,
        rotary_inertia_per_length: 0.05 * mass_per_length,
    }
}

fn main() {
    let modes: usize = std::env::var("HASHI_BENCH_MODES").ok().and_then(|v| v.parse().ok()).unwrap_or(200);
    let repeats: usize = std::env::var("HASHI_BENCH_REPEATS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    let grillage = Grillage {
        length: 60.0,
        width: 12.0,
        longitudinal_divisions: 99,
        transverse_divisions: 60,
        longitudinal: section(0.08, 1500.0),
        transverse: section(0.01, 300.0),
        diagonal: Some(section(0.002, 50.0)),
        mass: MassKind::Consistent,
    };
    let start = Instant::now();
    let model = grillage.build().expect("grillage parameters are valid");
    let system = assemble(&model).expect("grillage model is valid");
    let assembly_seconds = start.elapsed().as_secs_f64();
    let n = system.dofs.equation_count();
    println!(
        "grillage: {} nodes, {} beams, {n} equations, nnz(K) = {}",
        model.node_count(),
        model.beams.len(),
        system.stiffness.compute_nnz()
    );
    println!("build + assembly: {assembly_seconds:.3} s");

    let directory = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/bench-eigen");
    std::fs::create_dir_all(&directory).expect("can create target/bench-eigen");
    write_matrix_market(&directory.join("K.mtx"), system.stiffness.as_ref(), "benchmark grillage stiffness")
        .expect("write K");
    write_matrix_market(&directory.join("M.mtx"), system.mass.as_ref(), "benchmark grillage mass").expect("write M");

    let block_size: usize = std::env::var("HASHI_BENCH_BLOCK")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(EigenOptions::default().block_size);
    // HASHI_BENCH_BASIS overrides the basis capacity (EigenOptions::max_basis).
    let max_basis: Option<usize> = std::env::var("HASHI_BENCH_BASIS").ok().and_then(|v| v.parse().ok());
    let options = EigenOptions {
        selection: ModeSelection::Lowest(modes),
        method: EigenMethod::Lanczos,
        block_size,
        max_basis,
        ..Default::default()
    };
    let mut best = f64::INFINITY;
    let mut best_cpu = f64::INFINITY;
    let mut solution = None;
    for repeat in 0..repeats {
        let cpu_start = cpu_seconds();
        let start = Instant::now();
        let result =
            solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("eigen-analysis succeeds");
        let seconds = start.elapsed().as_secs_f64();
        let cpu = cpu_seconds() - cpu_start;
        println!(
            "run {}: {seconds:.3} s wall, {cpu:.3} s CPU ({} operator applications, basis {}, {} restarts)",
            repeat + 1,
            result.report.operator_applications,
            result.report.subspace_dimension,
            result.report.restarts
        );
        if seconds < best {
            best_cpu = cpu;
        }
        best = best.min(seconds);
        solution = Some(result);
    }
    let solution = solution.expect("at least one repeat");
    let frequencies = solution.frequencies_hz();
    println!(
        "hashi block Lanczos, {modes} modes: best {best:.3} s; f1 = {:.4} Hz, f{modes} = {:.4} Hz; max relative residual {:.2e}; \
         M-orthonormality {:.2e}; Sylvester {} below shift, {} computed",
        frequencies[0],
        frequencies[modes - 1],
        solution.report.max_relative_residual,
        solution.report.max_orthonormality_error,
        solution.report.sturm.count_below,
        solution.report.sturm.computed_below,
    );
    let json = format!(
        "{{\"equations\": {n}, \"modes\": {modes}, \"best_seconds\": {best}, \"best_cpu_seconds\": {best_cpu}, \"peak_kb\": {}, \"threads\": \"{}\", \"shift\": {}, \"eigenvalues\": [{}]}}",
        peak_memory_kb().unwrap_or(0),
        std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "default".to_string()),
        options.shift,
        solution.eigenvalues.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(", ")
    );
    std::fs::write(directory.join("hashi.json"), json).expect("write hashi.json");
}
