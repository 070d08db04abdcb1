//! `hashi mcs STUDY [--out DIR] [--threads N] [--resume | --overwrite] [--shard i/N] [--json]` and
//! `hashi mcs merge DIR... --out DIR [--json]`: Monte Carlo studies.
//!
//! The output folder holds `samples.csv` (one row per job, appended in job order as the jobs
//! finish), `shard.json` (which study and which slice of its jobs the rows are) and, for a
//! whole study, `summary.json` and the tables `convergence.csv` (running mean and standard
//! deviation after every sample) and `probability_papers.csv` (the points on the normal,
//! lognormal and extreme type I papers with the fitted lines), all computed from `samples.csv`
//! and written atomically (see `hashi_engine::study::Study::tables`). `--resume` checks the rows
//! already there against the study (header, sample, variant and the inputs drawn; the result
//! columns of the first, last and one other kept row by running them again), drops a torn
//! last line and runs the remaining jobs. `merge` checks that the shards are of one study,
//! complete and cover every job once (and runs three of the study's rows again), and writes
//! the rows of one run.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use hashi_engine::core::montecarlo::{RunnerError, Shard};
use hashi_engine::study::{MergeError, Study, TABLE_FILES, load_study, normalise_samples_text};
use hashi_engine::transit_run::{PreparedBridge, prepare_bridge_observed};
use hashi_output::output_folder::{FolderLock, clear_owned};
use hashi_output::study_folder::{STUDY_OWNED, shard_record, write_study_results};
use hashi_output::writers::write_atomically;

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

fn write_summary(study: &Study, directory: &Path, text: &str, json_output: bool, no_plots: bool) -> Result<()> {
    let (summary, rendered) = write_study_results(directory, study, text, !no_plots)?;
    if json_output {
        println!("{rendered}");
    } else {
        println!("{}", if summary.title.is_empty() { summary.study.clone() } else { summary.title.clone() });
        for variant in &summary.variants {
            println!("variant `{}`: {} samples", variant.name, variant.samples);
            for (name, output) in &variant.outputs {
                println!(
                    "  {name}: {} mean {:?}, std {:?}",
                    output.metric, output.statistics.mean, output.statistics.std
                );
            }
        }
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
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "study".into());
    let directory = arguments.out.clone().unwrap_or_else(|| {
        let name =
            if shard == Shard::WHOLE { stem } else { format!("{stem}-shard-{}-of-{}", shard.index, shard.count) };
        PathBuf::from("out").join(name)
    });
    // Held until the study has written everything (rows, summary, plots).
    let _lock = FolderLock::acquire(&directory)?;
    let jobs = shard.jobs(study.job_count());
    let csv_path = directory.join("samples.csv");
    let record_path = directory.join("shard.json");
    let record = shard_record(&study, shard);

    let mut done = 0u64;
    let mut bridge = None;
    if arguments.resume && csv_path.exists() {
        if record_path.exists() {
            let found: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&record_path)?)?;
            if found["fingerprint"] != record["fingerprint"] && found["shards"] == record["shards"] {
                bail!(
                    "{} was written by this study with other inputs: {}; its rows would not be this \
                     study's. Pass --overwrite to start afresh (or use another --out)",
                    directory.display(),
                    changed_inputs(&found, &record)
                );
            }
            if found["shard"] != record["shard"] || found["shards"] != record["shards"] {
                bail!(
                    "{} is from another study or shard ({}), not this one ({}); use another --out",
                    directory.display(),
                    found,
                    record
                );
            }
        }
        let original =
            std::fs::read_to_string(&csv_path).with_context(|| format!("cannot read {}", csv_path.display()))?;
        let text = normalise_samples_text(&original);
        let (length, rows) = study.check_rows(&text, jobs.start).with_context(|| csv_path.display().to_string())?;
        if rows > jobs.end - jobs.start {
            bail!("{} has {rows} rows, more than the {} jobs of this shard", csv_path.display(), jobs.end - jobs.start);
        }
        // A few kept rows run again (first, last, one between): an edited result value there is refused.
        let recomputed = study.rows_to_recompute(jobs.start, rows);
        if !recomputed.is_empty() {
            let ready = prepare(&study)?;
            study.recompute_rows(&ready, &text[..length], jobs.start, &recomputed).map_err(|error| {
                anyhow!("{}: {error}; pass --overwrite to start afresh (or use another --out)", csv_path.display())
            })?;
            bridge = Some(ready);
        }
        if length < text.len() {
            eprintln!("note: dropping a torn last line of {} ({} bytes)", csv_path.display(), text.len() - length);
        }
        if text.len() == original.len() {
            let file = std::fs::OpenOptions::new().write(true).open(&csv_path)?;
            file.set_len(length as u64)?;
        } else {
            // CRLF or trailing blank lines: the rows kept are rewritten with LF, as the new ones are.
            write_atomically(&csv_path, &text.as_bytes()[..length])?;
        }
        done = rows;
    } else {
        if csv_path.exists() && !arguments.overwrite {
            bail!(
                "{} exists: pass --resume to continue it or --overwrite to replace it (or use another --out)",
                csv_path.display()
            );
        }
        clear_owned(&directory, &STUDY_OWNED)?;
        std::fs::write(&csv_path, study.csv_header())?;
    }
    write_atomically(&record_path, serde_json::to_string_pretty(&record)?.as_bytes())?;

    let remaining = (jobs.start + done)..jobs.end;
    if !remaining.is_empty() {
        let bridge = match bridge {
            Some(bridge) => bridge,
            None => prepare(&study)?,
        };
        let mut bars = crate::progress::Bars::new();
        let mut file = std::fs::OpenOptions::new().append(true).open(&csv_path)?;
        // Estimated from the base scenario (the jobs' draws change it a little).
        let per_job = hashi_engine::transit_run::transit_memory_bytes(&bridge, &study.scenario).ok();
        let result = study.run_rows(
            &bridge,
            jobs.clone(),
            done,
            crate::worker_threads_for(arguments.threads, per_job),
            &mut bars,
            |_, row| -> std::io::Result<()> {
                file.write_all(row.as_bytes())?;
                file.flush()
            },
        );
        bars.finish();
        match result {
            Ok(_) => {}
            Err(RunnerError::Job { error, .. }) => return Err(anyhow!(error).context(study.path.display().to_string())),
            Err(RunnerError::Sink { error, .. }) => {
                return Err(anyhow!(error).context(format!("cannot write {}", csv_path.display())));
            }
            Err(error @ RunnerError::ThreadPool { .. }) => return Err(anyhow!("{error}")),
        }
    }
    if shard == Shard::WHOLE {
        let text = std::fs::read_to_string(&csv_path)?;
        write_summary(&study, &directory, &text, arguments.json, arguments.no_plots)?;
    } else if arguments.json {
        println!("{}", serde_json::to_string_pretty(&record)?);
    } else {
        println!(
            "shard {}/{}: jobs {}..{} in {}; combine the shards with `hashi mcs merge`",
            shard.index,
            shard.count,
            jobs.start,
            jobs.end,
            csv_path.display()
        );
    }
    Ok(())
}

/// The study's bridge, prepared with progress bars.
fn prepare(study: &Study) -> Result<PreparedBridge> {
    let mut bars = crate::progress::Bars::new();
    let bridge = prepare_bridge_observed(&study.scenario, &mut bars);
    bars.finish();
    bridge.with_context(|| study.scenario.path.display().to_string())
}

fn merge(arguments: &MergeArguments) -> Result<()> {
    let mut parts = Vec::new();
    for directory in &arguments.shards {
        let record_path = directory.join("shard.json");
        let record: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(&record_path).with_context(|| format!("cannot read {}", record_path.display()))?,
        )
        .with_context(|| record_path.display().to_string())?;
        let csv_path = directory.join("samples.csv");
        let text = normalise_samples_text(
            &std::fs::read_to_string(&csv_path).with_context(|| format!("cannot read {}", csv_path.display()))?,
        );
        parts.push((directory.clone(), record, text));
    }
    let first = &parts[0].1;
    let study_path = PathBuf::from(first["study"].as_str().ok_or_else(|| anyhow!("shard.json has no study"))?);
    let study = load_study(&study_path)?;
    let fingerprint = format!("{:016x}", study.fingerprint);
    let count = first["shards"].as_u64().unwrap_or(0);
    for (directory, record, _) in &parts {
        if record["fingerprint"].as_str() != Some(fingerprint.as_str()) {
            bail!(
                "{} is not a shard of {} as it is now: {}",
                directory.display(),
                study_path.display(),
                changed_inputs(record, &shard_record(&study, Shard::WHOLE))
            );
        }
        if record["shards"].as_u64() != Some(count) {
            bail!("{} is a shard of a {}-way split, not {count}", directory.display(), record["shards"]);
        }
    }
    let texts: Vec<(u64, String)> =
        parts.iter().map(|(_, record, text)| (record["shard"].as_u64().unwrap_or(0), text.clone())).collect();
    let located = |error: MergeError| {
        let folder = match &error {
            MergeError::Rows { index, .. } | MergeError::Incomplete { index, .. } => parts
                .iter()
                .find(|(_, record, _)| record["shard"].as_u64() == Some(*index))
                .map(|(directory, _, _)| format!("{}: ", directory.display())),
            MergeError::Shards { .. } => None,
        };
        anyhow!("{}{error}", folder.unwrap_or_default())
    };
    let merged = study.merge_shard_rows(count, &texts).map_err(located)?;
    // A few rows run again (the study's first, last and one between): an edited result is refused.
    study.recompute_shard_rows(&prepare(&study)?, count, &texts).map_err(located)?;
    let _lock = FolderLock::acquire(&arguments.out)?;
    refuse_shard_folder(&arguments.out, &arguments.shards)?;
    clear_owned(&arguments.out, &STUDY_OWNED)?;
    write_atomically(&arguments.out.join("samples.csv"), merged.as_bytes())?;
    let record = shard_record(&study, Shard::WHOLE);
    write_atomically(&arguments.out.join("shard.json"), serde_json::to_string_pretty(&record)?.as_bytes())?;
    write_summary(&study, &arguments.out, &merged, arguments.json, arguments.no_plots)
}

/// What differs between the `shard.json` records `found` (in the folder) and `expected` (of
/// the study as it is now): the Hashi version, each input file whose content changed, appeared
/// or went, the resolved settings.
fn changed_inputs(found: &serde_json::Value, expected: &serde_json::Value) -> String {
    let mut changes = Vec::new();
    if found["hashi_version"] != expected["hashi_version"] {
        changes.push(format!(
            "the Hashi version was {}, is {}",
            found["hashi_version"].as_str().unwrap_or("unknown (an older Hashi)"),
            expected["hashi_version"]
        ));
    }
    let inputs = |record: &serde_json::Value| -> Vec<(String, String, String)> {
        record["inputs"]
            .as_array()
            .map(|inputs| {
                inputs
                    .iter()
                    .map(|input| {
                        let field = |key: &str| input[key].as_str().unwrap_or_default().to_string();
                        (field("role"), field("file"), field("content_hash"))
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    let (before, now) = (inputs(found), inputs(expected));
    for (role, file, hash) in &now {
        match before.iter().find(|(old_role, _, _)| old_role == role) {
            Some((_, old_file, _)) if old_file != file => {
                changes.push(format!("{role} was {old_file}, is {file}"));
            }
            Some((_, _, old_hash)) if old_hash != hash => {
                changes.push(format!("{file} ({role}) changed since"));
            }
            Some(_) => {}
            None if found["inputs"].is_array() => changes.push(format!("{file} ({role}) is new")),
            None => {}
        }
    }
    for (role, file, _) in &before {
        if !now.iter().any(|(new_role, _, _)| new_role == role) {
            changes.push(format!("{file} ({role}) is no longer read"));
        }
    }
    if changes.is_empty() && found["settings"] != expected["settings"] {
        changes.push("the resolved settings differ".into());
    }
    if changes.is_empty() {
        changes.push(format!("the fingerprint was {}, is {}", found["fingerprint"], expected["fingerprint"]));
    }
    changes.join("; ")
}

/// Refuses to merge into `out` when it is one of the `shards` or holds a shard's rows (a
/// `shard.json` of a split study): the merge would replace them.
fn refuse_shard_folder(out: &Path, shards: &[PathBuf]) -> Result<()> {
    let same = |a: &Path, b: &Path| match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if shards.iter().any(|shard| same(shard, out)) {
        bail!("{} is one of the shards being merged: give --out a folder of its own", out.display());
    }
    let record_path = out.join("shard.json");
    if let Ok(text) = std::fs::read_to_string(&record_path) {
        let record: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        if record["shards"].as_u64().is_some_and(|count| count > 1) {
            bail!(
                "{} holds shard {} of {} of a study (see its shard.json): give --out a folder of its own",
                out.display(),
                record["shard"],
                record["shards"]
            );
        }
    }
    Ok(())
}
