//! `hashi compare FILE [--out DIR] [--threads N] [--json] [--no-plots] [--no-case-folders]`:
//! deterministic cases (the product of a comparison file's axes) run as one command and
//! tabulated side by side. Writes `DIR/summary.json`, `cases.csv`, `comparison.md`, `plots/`,
//! `inputs/` and per case `DIR/cases/NN-name/` (the case's scenario, summary, histories, plots).

use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use hashi_engine::compare::{Case, ComparisonRunError, load_comparison};
use hashi_engine::transit_run::{RunOutcome, TransitSummary};
use hashi_output::comparison_plots::write_comparison_plots;
use hashi_output::output_folder::{FolderLock, clear_owned};
use hashi_output::run_folder::write_run_folder;
use hashi_output::writers::write_atomically;

/// The files and folders `hashi compare` writes (and removes before writing): the tables, the
/// copied inputs, the plots, the case folders and the report of `hashi report`.
const COMPARISON_OWNED: [&str; 8] =
    ["summary.json", "cases.csv", "comparison.md", "plots", "inputs", "cases", "report.html", "manifest.json"];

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
    let stem =
        arguments.comparison.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "compare".into());
    let directory = arguments.out.clone().unwrap_or_else(|| PathBuf::from("out").join(stem));
    // Held until everything is written; then what an earlier comparison left is removed.
    let _lock = FolderLock::acquire(&directory)?;
    clear_owned(&directory, &COMPARISON_OWNED)?;
    let file = arguments.comparison.display().to_string();
    let count = comparison.cases.len();
    let started = std::time::Instant::now();
    let mut bars = crate::progress::Bars::new();
    let write_case = |_: usize, case: &Case, outcome: &RunOutcome| -> Result<()> {
        if !arguments.no_case_folders {
            let folder = directory.join(&case.folder);
            write_run_folder(&folder, outcome, &[], !arguments.no_plots)
                .with_context(|| format!("case `{}`", case.name))?;
            write_atomically(&folder.join("inputs").join("scenario.toml"), case.scenario_text.as_bytes())?;
        }
        Ok(())
    };
    let finished = comparison.run_cases(
        &|per_case| crate::worker_threads_for(arguments.threads, per_case),
        &mut bars,
        &write_case,
    );
    bars.finish();
    let finished = match finished {
        Ok(finished) => finished,
        Err(ComparisonRunError::Case { case, error }) => return Err(error.context(format!("{file}: case `{case}`"))),
        Err(error) => return Err(anyhow!("{file}: {error}")),
    };
    let (summaries, spectra): (Vec<TransitSummary>, Vec<Vec<hashi_engine::compare::CaseSpectrum>>) =
        finished.into_iter().unzip();
    if summaries.len() != count {
        return Err(anyhow!("{file}: {} of {count} cases finished", summaries.len()));
    }
    let summary = comparison.summarize(&summaries, !arguments.no_case_folders);
    let json = serde_json::to_string_pretty(&summary)?;
    write_atomically(&directory.join("summary.json"), json.as_bytes())?;
    write_atomically(&directory.join("cases.csv"), &hashi_output::tables::cases_csv(&comparison, &summaries)?)?;
    let markdown = summary.markdown();
    write_atomically(&directory.join("comparison.md"), markdown.as_bytes())?;
    hashi_output::report::copy_inputs(
        &directory,
        &[arguments.comparison.as_path(), comparison.scenario_path.as_path()],
    )?;
    let plots = if arguments.no_plots {
        Vec::new()
    } else {
        write_comparison_plots(
            &comparison,
            &summary,
            &summaries,
            &spectra,
            &directory.join("plots"),
            &[hashi_output::plots::PlotFormat::Png, hashi_output::plots::PlotFormat::Svg],
        )?
    };
    let mut files: Vec<PathBuf> =
        ["summary.json", "cases.csv", "comparison.md"].iter().map(|name| directory.join(name)).collect();
    files.extend(hashi_output::manifest::input_files(&directory));
    files.extend(plots.iter().cloned());
    hashi_output::manifest::write_manifest(&directory, "comparison", &files, &|name: &str| format!("`{name}`"))?;
    if arguments.json {
        println!("{json}");
    } else {
        print!("{markdown}");
        println!(
            "\n{count} cases on {} bridge(s) in {:.1} s; wrote {}/summary.json, cases.csv, comparison.md{}",
            comparison.bridges.len(),
            started.elapsed().as_secs_f64(),
            directory.display(),
            if plots.is_empty() { String::new() } else { format!(" and {} plots", plots.len()) }
        );
        for case in summary.cases.iter().filter(|case| !case.warnings.is_empty()) {
            println!(
                "warning ({}): {}{}",
                case.name,
                case.warnings[0],
                match case.warnings.len() {
                    1 => String::new(),
                    n => format!(" (and {} more in summary.json)", n - 1),
                }
            );
        }
    }
    Ok(())
}
