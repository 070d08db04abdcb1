//! Benchmark: the chapter-4 deck Monte Carlo study (issue 8), samples per second and parallel
//! efficiency on this machine, measured in one run: the same jobs on 1 thread and on all
//! threads, and the whole study (eigen-analysis included) against the ideal
//! (one eigen-analysis + the jobs' transit time / threads).
//!
//! Run: `cargo bench -p hashi-cli --bench mcs` (HASHI_BENCH_JOBS limits the jobs, default all).

use std::path::PathBuf;
use std::time::Instant;

use hashi_core::montecarlo::{Flow, run_ordered};
use hashi_io::study::load_study;
use hashi_io::transit_run::prepare_bridge;

fn main() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/kim2003-ch4-deck-impact-mcs.toml");
    let study = load_study(&path).expect("the shipped study is valid");
    let jobs: u64 = std::env::var("HASHI_BENCH_JOBS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(study.job_count())
        .min(study.job_count());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());

    let start = Instant::now();
    let bridge = prepare_bridge(&study.scenario).expect("the bridge prepares");
    let eigen_seconds = start.elapsed().as_secs_f64();

    let run = |thread_count: usize| -> (f64, Vec<String>) {
        let start = Instant::now();
        let mut rows = Vec::new();
        run_ordered(
            0..jobs,
            thread_count,
            |job| study.run_job(&bridge, job).map(|outcome| study.csv_row(&outcome)),
            |_, row| -> Result<Flow, std::convert::Infallible> {
                rows.push(row);
                Ok(Flow::Continue)
            },
        )
        .expect("the study runs");
        (start.elapsed().as_secs_f64(), rows)
    };
    // Best of two, alternating, so that warm-up and frequency changes hit both alike.
    let (first_serial, serial_rows) = run(1);
    let (first_parallel, parallel_rows) = run(threads);
    let (second_serial, _) = run(1);
    let (second_parallel, _) = run(threads);
    let serial = first_serial.min(second_serial);
    let parallel = first_parallel.min(second_parallel);
    println!(
        "runs: 1 thread {first_serial:.3} s, {second_serial:.3} s; {threads} threads {first_parallel:.3} s, {second_parallel:.3} s"
    );
    assert_eq!(serial_rows, parallel_rows, "rows must be identical for any thread count");
    let efficiency = serial / (parallel * threads as f64);
    let whole = eigen_seconds + parallel;
    let ideal = eigen_seconds + serial / threads as f64;
    println!("study: {} ({jobs} jobs = samples x variants)", path.display());
    println!("bridge preparation (assembly, eigen, static factor): {eigen_seconds:.3} s");
    println!("1 thread: {serial:.3} s ({:.1} jobs/s)", jobs as f64 / serial);
    println!("{threads} threads: {parallel:.3} s ({:.1} jobs/s)", jobs as f64 / parallel);
    println!("parallel efficiency: {:.1} %", 100.0 * efficiency);
    println!("whole study / (eigen + transits / threads): {:.3}", whole / ideal);
}
