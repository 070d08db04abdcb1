//! `hashi mcs STUDY [--out DIR] [--threads N] [--resume | --overwrite] [--shard i/N] [--json]` and
//! `hashi mcs merge DIR... --out DIR [--json]`: Monte Carlo studies. The folder (`samples.csv`
//! in job order, `shard.json`, `summary.json`, the tables, `inputs/`, `plots/`) and the checks
//! that make resume and merge safe are `hashi_output::study_run`'s and `study_folder`'s. A study
//! file with `[design_loads]` has the codes' design effects computed once on the study's bridge
//! (before its jobs) and set beside the samples in the summary (`hashi_engine::study_design`).

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use hashi_engine::core::montecarlo::Shard;
use hashi_engine::study::{Study, TABLE_FILES, load_study};
use hashi_engine::study_design::StudyDesignEffects;
use hashi_output::output_folder::default_folder;
use hashi_output::study_folder::write_study_results;
use hashi_output::study_run::{Existing, StudyFolder, merge_shards, write_merged};

use crate::progress::with_bars;

/// Arguments of `hashi mcs`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct McsArguments {
    #[command(subcommand)]
    command: Option<McsCommand>,
    #[command(flatten)]
    study: StudyArguments,
}

#[derive(clap::Subcommand, Debug)]
enum McsCommand {
    /// Combine the output folders of the shards of one study into one.
    Merge(MergeArguments),
}

/// Arguments of a study run.
#[derive(clap::Args, Debug)]
struct StudyArguments {
    /// The study file (TOML).
    study: Option<PathBuf>,
    /// Output folder (default: out/<study name>, or out/<study name>-shard-i-of-N).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Continue an interrupted study in its output folder.
    #[arg(long, conflicts_with = "overwrite")]
    resume: bool,
    /// Start afresh, replacing the output folder's samples.csv.
    #[arg(long)]
    overwrite: bool,
    /// Run only slice i of N (1-based) of the study's jobs; combine with `hashi mcs merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Print the summary as JSON on standard output.
    #[arg(long)]
    json: bool,
    /// Do not write the plots (DIR/plots/*.png and *.svg).
    #[arg(long)]
    no_plots: bool,
}

/// Arguments of `hashi mcs merge`.
#[derive(clap::Args, Debug)]
struct MergeArguments {
    /// The shards' output folders, in any order.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output folder of the merged study.
    #[arg(long)]
    out: PathBuf,
    /// Print the summary as JSON on standard output.
    #[arg(long)]
    json: bool,
    /// Do not write the plots (DIR/plots/*.png and *.svg).
    #[arg(long)]
    no_plots: bool,
}

/// Runs `hashi mcs`.
pub fn run(arguments: &McsArguments) -> Result<()> {
    match &arguments.command {
        Some(McsCommand::Merge(merge_arguments)) => merge(merge_arguments),
        None => run_study(&arguments.study),
    }
}

fn write_summary(
    study: &Study,
    directory: &Path,
    text: &str,
    design: Option<&StudyDesignEffects>,
    json_output: bool,
    no_plots: bool,
) -> Result<()> {
    let (summary, rendered) = write_study_results(directory, study, text, design, !no_plots)?;
    if json_output {
        println!("{rendered}");
    } else {
        print!("{}", hashi_output::terminal::study_lines(&summary));
        println!("wrote {}/samples.csv, summary.json, {}", directory.display(), TABLE_FILES.join(", "));
    }
    Ok(())
}

fn run_study(arguments: &StudyArguments) -> Result<()> {
    let Some(path) = &arguments.study else { bail!("give a study file (or `hashi mcs merge DIR...`)") };
    let study = load_study(path)?;
    let shard = match &arguments.shard {
        Some(text) => Shard::parse(text)?,
        None => Shard::WHOLE,
    };
    let suffix =
        if shard == Shard::WHOLE { String::new() } else { format!("-shard-{}-of-{}", shard.index, shard.count) };
    let directory = arguments.out.clone().unwrap_or_else(|| default_folder(path, "study", &suffix));
    let existing = match (arguments.resume, arguments.overwrite) {
        (true, _) => Existing::Resume,
        (false, true) => Existing::Overwrite,
        (false, false) => Existing::Refuse,
    };
    // Locked until the study has written everything (rows, summary, plots).
    let mut folder = with_bars(|bars| StudyFolder::claim(&directory, &study, shard, existing, bars))?;
    if folder.dropped_bytes > 0 {
        eprintln!("note: dropped a torn last line of {} ({} bytes)", folder.samples.display(), folder.dropped_bytes);
    }
    let threads = |per_job| crate::worker_threads_for(arguments.threads, per_job);
    with_bars(|bars| folder.run_remaining(&study, threads, bars))?;
    if shard == Shard::WHOLE {
        let design = with_bars(|bars| folder.design_effects(&study, bars))?;
        write_summary(&study, &directory, &folder.rows()?, design.as_ref(), arguments.json, arguments.no_plots)?;
    } else if arguments.json {
        println!("{}", serde_json::to_string_pretty(&folder.record)?);
    } else {
        println!(
            "shard {}/{}: jobs {}..{} in {}; combine the shards with `hashi mcs merge`",
            shard.index,
            shard.count,
            folder.jobs.start,
            folder.jobs.end,
            folder.samples.display()
        );
    }
    Ok(())
}

fn merge(arguments: &MergeArguments) -> Result<()> {
    let merged = with_bars(|bars| merge_shards(&arguments.shards, bars))?;
    let _lock = write_merged(&arguments.out, &arguments.shards, &merged)?;
    write_summary(
        &merged.study,
        &arguments.out,
        &merged.rows,
        merged.design.as_ref(),
        arguments.json,
        arguments.no_plots,
    )
}
