//! `hashi compare FILE [--out DIR] [--threads N] [--json] [--no-plots] [--no-case-folders]`:
//! deterministic cases (the product of a comparison file's axes) run as one command and
//! tabulated side by side. Writes `DIR/summary.json`, `cases.csv`, `comparison.md`, `plots/`,
//! `inputs/` and per case `DIR/cases/NN-name/` (the case's scenario, summary, histories, plots).

use std::path::PathBuf;

use anyhow::Result;
use hashi_engine::compare::load_comparison;
use hashi_output::comparison_folder::{ComparisonFolderOptions, run_comparison_into};
use hashi_output::output_folder::default_folder;

use crate::progress::with_bars;

/// Arguments of `hashi compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArguments {
    /// The comparison file (TOML).
    comparison: PathBuf,
    /// Output folder (default: out/<file name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads for the cases of one bridge (default: one per core). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Print summary.json on standard output instead of the tables.
    #[arg(long)]
    json: bool,
    /// Do not write plots (neither the comparison's nor the cases').
    #[arg(long)]
    no_plots: bool,
    /// Do not write a folder per case (only the comparison's files).
    #[arg(long)]
    no_case_folders: bool,
}

/// Runs `hashi compare`.
pub fn run(arguments: &CompareArguments) -> Result<()> {
    let comparison = load_comparison(&arguments.comparison)?;
    let directory = arguments.out.clone().unwrap_or_else(|| default_folder(&arguments.comparison, "compare", ""));
    let started = std::time::Instant::now();
    let options = ComparisonFolderOptions { plots: !arguments.no_plots, case_folders: !arguments.no_case_folders };
    let threads = |per_case| crate::worker_threads_for(arguments.threads, per_case);
    let written = with_bars(|bars| run_comparison_into(&directory, &comparison, options, &threads, bars))?;
    if arguments.json {
        println!("{}", written.summary_json);
        return Ok(());
    }
    print!("{}", written.markdown);
    println!(
        "\n{} cases on {} bridge(s) in {:.1} s; wrote {}/summary.json, cases.csv, comparison.md{}",
        comparison.cases.len(),
        comparison.bridges.len(),
        started.elapsed().as_secs_f64(),
        directory.display(),
        if written.plots.is_empty() { String::new() } else { format!(" and {} plots", written.plots.len()) }
    );
    print!("{}", hashi_output::terminal::comparison_warnings(&written.summary));
    Ok(())
}
