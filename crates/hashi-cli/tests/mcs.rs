//! `hashi mcs`: bit-identical results (samples.csv and the result tables) for 1 and 2 threads,
//! a study killed half-way and resumed, shards merged, and located errors in bad study files.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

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

fn study_text(samples: u64) -> String {
    format!(
        r#"
title = "test study"
scenario = "scenario.toml"
samples = {samples}
seed = 42
[[variables]]
name = "speed_kmh"
target = "vehicles[0].speed_kmh"
distribution = {{ kind = "truncated_normal", mean = 72.0, std = 8.0, lower = 40.0, upper = 100.0 }}
[[variables]]
name = "offset_m"
target = "vehicles[0].lateral_offset_m"
distribution = {{ kind = "normal", mean = 0.0, std = 0.2 }}
[[variables]]
name = "weight_factor"
target = "vehicles[0].axle_weight_factor"
distribution = {{ kind = "lognormal", mean = 1.0, std = 0.1 }}
scale_springs = true
[[variables]]
name = "bump_m"
target = "road.bumps[0].height_m"
distribution = {{ kind = "extreme_type_i", mean = 0.02, std = 0.005 }}
[[variables]]
name = "road_seed"
target = "road.roughness.seed"
[[variants]]
name = "random"
[[variants]]
name = "40 kmh smooth"
set = {{ "vehicles[0].speed_kmh" = 40.0 }}
without_bumps = true
without_roughness = true
[assessment]
span_m = 30.0
codes = ["aashto", "din1072", "jshb", "ohbdc", "lrfd_other"]
traffic = {{ vehicles_per_hour_per_lane = 862.0, heavy_fraction = 0.2, class_fraction = 0.3 }}
"#
    )
}

fn scratch(name: &str) -> PathBuf {
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("mcs").join(name);
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

/// A folder with the scenario and a study of `samples` samples (2 variants).
fn study_folder(name: &str, samples: u64) -> PathBuf {
    let directory = scratch(name);
    std::fs::write(directory.join("scenario.toml"), SCENARIO).unwrap();
    std::fs::write(directory.join("study.toml"), study_text(samples)).unwrap();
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

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()))
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

const SAMPLES: u64 = 8;

/// The result tables next to summary.json.
const TABLES: [&str; 2] = ["convergence.csv", "probability_papers.csv"];

/// The reference: the 8-sample study on 1 thread (samples.csv, summary.json, the tables).
fn reference() -> &'static (String, String, Vec<String>) {
    static REFERENCE: OnceLock<(String, String, Vec<String>)> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let directory = study_folder("reference", SAMPLES);
        let out = directory.join("out");
        run_ok(&["mcs", text(&directory.join("study.toml")), "--out", text(&out), "--threads", "1"]);
        let tables = TABLES.iter().map(|name| read(&out.join(name))).collect();
        (read(&out.join("samples.csv")), read(&out.join("summary.json")), tables)
    })
}

#[test]
fn the_study_writes_one_row_per_job_in_order_with_a_summary() {
    let (samples, summary, tables) = reference();
    let lines: Vec<&str> = samples.lines().collect();
    assert_eq!(lines.len() as u64, 1 + 2 * SAMPLES);
    assert!(lines[0].starts_with("sample,variant,speed_kmh,offset_m,weight_factor,bump_m,road_seed,midspan_dif,"));
    for (job, line) in lines[1..].iter().enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields[0], (job / 2).to_string());
        assert_eq!(fields[1], if job % 2 == 0 { "random" } else { "40 kmh smooth" });
        if job % 2 == 1 {
            // The variant fixes the speed, removes bump and roughness, keeps offset and weight.
            let random: Vec<&str> = lines[job].split(',').collect();
            assert_eq!(fields[2], "40");
            assert_eq!((fields[3], fields[4]), (random[3], random[4]));
            assert_eq!((fields[5], fields[6]), ("", ""));
        }
    }
    // A new road profile per sample.
    let seeds: std::collections::BTreeSet<&str> =
        lines[1..].iter().step_by(2).map(|line| line.split(',').nth(6).unwrap()).collect();
    assert_eq!(seeds.len() as u64, SAMPLES);
    let summary: serde_json::Value = serde_json::from_str(summary).unwrap();
    assert_eq!(summary["rows"], 2 * SAMPLES);
    // Versioned, with the unit of every statistic (issue 14): the assessed ratios and the drawn
    // speed.
    assert_eq!(summary["schema_version"], 1);
    assert_eq!(summary["units"]["dlc"], "-");
    assert!(
        summary["units"].as_object().unwrap().iter().any(|(k, v)| k.ends_with("_kmh") && v == "km/h"),
        "{}",
        summary["units"]
    );
    let variant = &summary["variants"][0];
    assert_eq!(variant["samples"], SAMPLES);
    let midspan = &variant["outputs"]["midspan"];
    // Reactions have impact factors and are assessed too (all three outputs by default).
    assert_eq!(variant["outputs"].as_object().unwrap().len(), 3);
    assert_eq!(variant["outputs"]["entrance_bearing"]["statistics"]["count"], SAMPLES);
    assert_eq!(midspan["statistics"]["count"], SAMPLES);
    // The running statistics are in convergence.csv (every sample of every variant and output),
    // not in summary.json, which names the tables.
    assert!(midspan.get("convergence").is_none());
    assert_eq!(summary["tables"], serde_json::json!(TABLES));
    assert_eq!(tables[0].lines().count() as u64, 1 + 2 * 3 * SAMPLES);
    // The last running mean of the midspan in the random variant is the summary's mean.
    let last = tables[0].lines().rfind(|l| l.starts_with("random,midspan,")).unwrap();
    assert_eq!(
        last.split(',').nth(4).unwrap().parse::<f64>().unwrap(),
        midspan["statistics"]["mean"].as_f64().unwrap()
    );
    // SAMPLES points on each paper per variant and output; no lognormal paper where an impact
    // factor is <= 0 (counted from samples.csv).
    let header: Vec<&str> = lines[0].split(',').collect();
    for (v, variant) in ["random", "40 kmh smooth"].iter().enumerate() {
        for output in ["midspan", "quarter", "entrance_bearing"] {
            let k = header.iter().position(|h| *h == format!("{output}_impact_factor")).unwrap();
            let positive = lines[1..]
                .iter()
                .skip(v)
                .step_by(2)
                .all(|line| line.split(',').nth(k).unwrap().parse::<f64>().unwrap() > 0.0);
            for (paper, expected) in
                [("normal", SAMPLES), ("lognormal", if positive { SAMPLES } else { 0 }), ("extreme_type_i", SAMPLES)]
            {
                let prefix = format!("{variant},{output},{paper},");
                let count = tables[1].lines().filter(|l| l.starts_with(&prefix)).count() as u64;
                assert_eq!(count, expected, "{prefix}");
            }
        }
    }
    let fits = midspan["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 3);
    for fit in fits {
        assert!(fit["error"].is_null(), "{fit}");
        assert!(fit["ks_statistic"].as_f64().unwrap() > 0.0);
        let codes = fit["codes"].as_array().unwrap();
        assert_eq!(codes.len(), 5);
        for code in codes {
            let p = code["exceedance_probability"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&p));
            let per_day = code["expected_exceedances_per_day"].as_f64().unwrap();
            assert!((per_day - p * 862.0 * 24.0 * 0.2 * 0.3).abs() <= 1e-9 * per_day.max(1.0));
            assert_eq!(code["targets"].as_array().unwrap().len(), 3);
        }
    }
    // The mean in the summary is the mean of the impact-factor column.
    let column = header.iter().position(|h| *h == "midspan_impact_factor").unwrap();
    let values: Vec<f64> =
        lines[1..].iter().step_by(2).map(|line| line.split(',').nth(column).unwrap().parse().unwrap()).collect();
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let reported = midspan["statistics"]["mean"].as_f64().unwrap();
    assert!((reported - mean).abs() <= 1e-12 * mean.abs(), "{reported} vs {mean}");
    // Exceedance probabilities and indices against direct evaluations of eqs. 4.3 and 4.5 with
    // the reported parameters; the normal fit is the sample mean and deviation.
    let normal = &fits[0];
    let (mu, sigma) = (normal["parameters"]["mean"].as_f64().unwrap(), normal["parameters"]["std"].as_f64().unwrap());
    assert!((mu - mean).abs() <= 1e-12 * mean.abs());
    let std = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (values.len() as f64 - 1.0)).sqrt();
    assert!((sigma - std).abs() <= 1e-12 * std);
    let gumbel = &fits[2];
    let (u, scale) =
        (gumbel["parameters"]["location"].as_f64().unwrap(), gumbel["parameters"]["scale"].as_f64().unwrap());
    for k in 0..5 {
        let code = &normal["codes"][k];
        let value = code["code_value"].as_f64().unwrap();
        let p = hashi_core::stats::standard_normal_survival((value - mu) / sigma);
        let reported = code["exceedance_probability"].as_f64().unwrap();
        assert!((reported - p).abs() <= 1e-12 * p.max(1e-300), "normal, code {k}: {reported} vs {p}");
        if let Some(beta) = code["reliability_index"].as_f64() {
            assert!((beta - (value - mu) / sigma).abs() < 1e-8, "normal, code {k}: beta {beta}");
        }
        let code = &gumbel["codes"][k];
        let p = 1.0 - (-(-(value - u) / scale).exp()).exp();
        let reported = code["exceedance_probability"].as_f64().unwrap();
        assert!((reported - p).abs() <= 1e-9 * p + 1e-15, "Gumbel, code {k}: {reported} vs {p}");
    }
}

/// Issue 15, bullet 4: `--threads 100000` spawned threads until the system refused. It is
/// lowered to the core count with a notice on stderr, and the study's files are those of one
/// thread.
#[test]
fn threads_beyond_the_core_count_are_lowered_with_a_notice() {
    let (samples, _, _) = reference();
    let directory = study_folder("many-threads", SAMPLES);
    let out = directory.join("out");
    let output = run_ok(&["mcs", text(&directory.join("study.toml")), "--out", text(&out), "--threads", "100000"]);
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains(&format!("--threads 100000 lowered to {cores}")), "{stderr}");
    assert_eq!(&read(&out.join("samples.csv")), samples);
}

#[test]
fn one_and_two_threads_give_byte_identical_files() {
    let (samples, summary, tables) = reference();
    let directory = study_folder("two-threads", SAMPLES);
    let out = directory.join("out");
    run_ok(&["mcs", text(&directory.join("study.toml")), "--out", text(&out), "--threads", "2"]);
    assert_eq!(&read(&out.join("samples.csv")), samples);
    for (name, table) in TABLES.iter().zip(tables) {
        assert_eq!(&read(&out.join(name)), table, "{name}");
    }
    // The summary names the study file, which is in another folder here.
    let strip = |s: &str| s.lines().filter(|l| !l.contains("\"study\":")).collect::<Vec<_>>().join("\n");
    assert_eq!(strip(&read(&out.join("summary.json"))), strip(summary));
}

#[test]
fn a_study_killed_half_way_resumes_without_losing_or_repeating_samples() {
    // A longer study, so that it is still running when it is killed.
    let samples = 120;
    let directory = study_folder("killed", samples);
    let study = directory.join("study.toml");
    let out = directory.join("out");
    let csv = out.join("samples.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_hashi"))
        .args(["mcs", text(&study), "--out", text(&out), "--threads", "2"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&csv).map(|t| t.lines().count().saturating_sub(1)).unwrap_or(0);
        if rows >= 6 {
            break;
        }
        assert!(child.try_wait().unwrap().is_none(), "the study ended before it could be killed");
        assert!(start.elapsed() < Duration::from_secs(300), "no rows after 300 s");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let killed = read(&csv);
    let rows_at_kill = killed.lines().count() - 1;
    assert!((rows_at_kill as u64) < 2 * samples, "the study finished before the kill ({rows_at_kill} rows)");
    // A torn last line, as if the kill had come in the middle of a write.
    let mut torn = killed.clone();
    if torn.ends_with('\n') {
        torn.push_str(&format!("{},random,7", rows_at_kill / 2));
    }
    std::fs::write(&csv, &torn).unwrap();
    // Without --resume the folder is not overwritten.
    let refused = hashi(&["mcs", text(&study), "--out", text(&out)]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));

    run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "2", "--resume"]);
    let resumed = read(&csv);
    // The rows kept are the rows written before the kill.
    assert!(resumed.starts_with(killed.rsplit_once('\n').map_or("", |(kept, _)| kept)));

    let whole = directory.join("whole");
    run_ok(&["mcs", text(&study), "--out", text(&whole), "--threads", "2"]);
    let expected = read(&whole.join("samples.csv"));
    assert_eq!(resumed.lines().count() as u64, 1 + 2 * samples);
    assert_eq!(resumed, expected, "the resumed study differs from one run");
    assert_eq!(read(&out.join("summary.json")), read(&whole.join("summary.json")));
    for name in TABLES {
        assert_eq!(read(&out.join(name)), read(&whole.join(name)), "resumed {name}");
    }
    // Resuming a finished study changes nothing.
    run_ok(&["mcs", text(&study), "--out", text(&out), "--resume"]);
    assert_eq!(read(&csv), expected);
}

#[test]
fn shards_merged_equal_one_run() {
    let (samples, summary, tables) = reference();
    let directory = study_folder("shards", SAMPLES);
    let study = directory.join("study.toml");
    let parts: Vec<PathBuf> = (1..=3).map(|i| directory.join(format!("part{i}"))).collect();
    for (i, part) in parts.iter().enumerate() {
        run_ok(&["mcs", text(&study), "--out", text(part), "--shard", &format!("{}/3", i + 1), "--threads", "1"]);
        assert!(!part.join("summary.json").exists());
        assert!(!part.join(TABLES[0]).exists());
    }
    let merged = directory.join("merged");
    // Merge refuses an incomplete set of shards.
    let missing = hashi(&["mcs", "merge", text(&parts[0]), text(&parts[2]), "--out", text(&merged)]);
    assert!(!missing.status.success());
    run_ok(&["mcs", "merge", text(&parts[2]), text(&parts[0]), text(&parts[1]), "--out", text(&merged)]);
    assert_eq!(&read(&merged.join("samples.csv")), samples);
    for (name, table) in TABLES.iter().zip(tables) {
        assert_eq!(&read(&merged.join(name)), table, "merged {name}");
    }
    let strip = |s: &str| s.lines().filter(|l| !l.contains("\"study\":")).collect::<Vec<_>>().join("\n");
    assert_eq!(strip(&read(&merged.join("summary.json"))), strip(summary));
    // The merged study has its plots and inputs, as one run has.
    let plots: Vec<String> = std::fs::read_dir(merged.join("plots"))
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(plots.iter().any(|name| name.starts_with("histogram_") && name.ends_with(".png")), "{plots:?}");
    assert!(plots.iter().any(|name| name.starts_with("probability_paper_")), "{plots:?}");
    assert!(merged.join("inputs/study.toml").exists());
}

#[test]
fn resume_refuses_rows_of_another_study() {
    let directory = study_folder("other-seed", 2);
    let study = directory.join("study.toml");
    let out = directory.join("out");
    run_ok(&["mcs", text(&study), "--out", text(&out)]);
    // Same header, another seed: the rows' inputs are not this study's.
    std::fs::write(&study, study_text(2).replace("seed = 42", "seed = 43")).unwrap();
    std::fs::remove_file(out.join("shard.json")).unwrap();
    let output = hashi(&["mcs", text(&study), "--out", text(&out), "--resume"]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("samples.csv line 2") && message.contains("not this study's"), "{message}");
}

#[test]
fn bad_study_files_give_located_errors() {
    let cases = [
        (
            "target = \"vehicles[0].speed_kmh\"",
            "target = \"vehicles[3].speed_kmh\"",
            "variables[0].target",
            "vehicle 3",
        ),
        (
            "kind = \"truncated_normal\", mean = 72.0, std = 8.0, lower = 40.0",
            "kind = \"normal\", mean = 72.0, std = 8.0, lower = 40.0",
            "",
            "unknown field",
        ),
        (
            "kind = \"truncated_normal\", mean = 72.0, std = 8.0, lower = 40.0, upper = 100.0",
            "kind = \"normal\", mean = 72.0, std = 8.0",
            "variables[0].distribution",
            "must stay positive",
        ),
        (
            "kind = \"normal\", mean = 0.0, std = 0.2",
            "kind = \"normal\", mean = 0.0, std = -0.2",
            "variables[1].distribution",
            "",
        ),
        ("\"lrfd_other\"", "\"eurocode\"", "assessment.codes[4]", "eurocode"),
        ("samples = 3", "samples = 0", "samples", "at least 1"),
    ];
    for (index, (from, to, field, message)) in cases.iter().enumerate() {
        let directory = study_folder(&format!("bad-{index}"), 3);
        let study = directory.join("study.toml");
        let source = read(&study);
        assert!(source.contains(from), "case {index}: `{from}` not in the study");
        let changed = source.replacen(from, to, 1);
        std::fs::write(&study, &changed).unwrap();
        let output = hashi(&["mcs", text(&study), "--out", text(&directory.join("out"))]);
        assert!(!output.status.success(), "case {index}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        // file:line:column, on the line that was changed.
        let line = changed.lines().position(|l| l.contains(to)).unwrap() + 1;
        assert!(stderr.contains(&format!("study.toml:{line}:")), "case {index}: no line {line} in {stderr}");
        if !field.is_empty() {
            assert!(stderr.contains(&format!("field `{field}`")), "case {index}: {stderr}");
        }
        assert!(stderr.contains(message), "case {index}: {stderr}");
    }
}

/// `samples.csv` with field `column` of row `row` (0-based, after the header) changed in its
/// last digit, and the file cut after that row (as if the study had been killed there).
fn edited_and_cut(samples: &str, row: usize, column: usize) -> String {
    let mut lines: Vec<String> = samples.lines().take(row + 2).map(String::from).collect();
    let mut fields: Vec<String> = lines[row + 1].split(',').map(String::from).collect();
    let last = fields[column].pop().unwrap();
    assert!(last.is_ascii_digit(), "field {column} of row {row} does not end in a digit");
    fields[column].push(if last == '9' { '8' } else { '9' });
    lines[row + 1] = fields.join(",");
    lines.join("\n") + "\n"
}

/// A result value edited by hand in a kept row (the last one kept) is refused by `--resume`,
/// naming the line, the column and `--overwrite`, and nothing is changed; the same rows unedited
/// resume to the file of one run.
#[test]
fn resume_refuses_a_kept_row_whose_result_was_edited() {
    let directory = study_folder("edited-result", 2);
    let study = directory.join("study.toml");
    let out = directory.join("out");
    let csv = out.join("samples.csv");
    run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "1"]);
    let whole = read(&csv);
    let header: Vec<&str> = whole.lines().next().unwrap().split(',').collect();
    let column = header.iter().position(|name| *name == "midspan_dif").unwrap();
    // Row 1 (job 1) edited, rows after it gone.
    let edited = edited_and_cut(&whole, 1, column);
    assert_ne!(edited, whole[..edited.len()]);
    std::fs::write(&csv, &edited).unwrap();
    let output = hashi(&["mcs", text(&study), "--out", text(&out), "--resume"]);
    assert!(!output.status.success(), "an edited result was accepted");
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("samples.csv line 3")
            && message.contains("job 1")
            && message.contains("`midspan_dif`")
            && message.contains("--overwrite"),
        "{message}"
    );
    assert_eq!(read(&csv), edited, "a refused resume changed samples.csv");
    // The first kept row is checked too.
    let edited = edited_and_cut(&whole, 0, column + 1);
    let edited = edited + whole.lines().nth(2).unwrap() + "\n";
    std::fs::write(&csv, &edited).unwrap();
    let output = hashi(&["mcs", text(&study), "--out", text(&out), "--resume"]);
    assert!(!output.status.success(), "an edited first row was accepted");
    assert!(String::from_utf8_lossy(&output.stderr).contains("samples.csv line 2"));
    // Unedited, the same two rows resume to the file of one run.
    let kept: String = whole.lines().take(3).map(|line| format!("{line}\n")).collect();
    std::fs::write(&csv, &kept).unwrap();
    run_ok(&["mcs", text(&study), "--out", text(&out), "--resume", "--threads", "1"]);
    assert_eq!(read(&csv), whole);
}

/// `hashi mcs merge` runs the study's last row again and refuses the shard whose copy of it was
/// edited, naming its folder.
#[test]
fn merge_refuses_a_shard_whose_result_was_edited() {
    let directory = study_folder("edited-shard", 2);
    let study = directory.join("study.toml");
    let parts: Vec<PathBuf> = (1..=2).map(|i| directory.join(format!("part{i}"))).collect();
    for (i, part) in parts.iter().enumerate() {
        run_ok(&["mcs", text(&study), "--out", text(part), "--shard", &format!("{}/2", i + 1), "--threads", "1"]);
    }
    let csv = parts[1].join("samples.csv");
    let rows = read(&csv);
    let column = rows.lines().next().unwrap().split(',').position(|name| name == "quarter_static_extreme").unwrap();
    // The last shard's last row is the study's last job.
    let edited = edited_and_cut(&rows, rows.lines().count() - 2, column);
    std::fs::write(&csv, &edited).unwrap();
    let merged = directory.join("merged");
    let output = hashi(&["mcs", "merge", text(&parts[0]), text(&parts[1]), "--out", text(&merged)]);
    assert!(!output.status.success(), "an edited shard was merged");
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains(text(&parts[1])) && message.contains("`quarter_static_extreme`"), "{message}");
    assert!(!merged.join("samples.csv").exists());
    std::fs::write(&csv, &rows).unwrap();
    run_ok(&["mcs", "merge", text(&parts[0]), text(&parts[1]), "--out", text(&merged)]);
}

/// Goal: a variable and a variant whose names hold a comma and quotes (allowed: every table of
/// a study is written and read through the `csv` crate) are quoted in samples.csv and in the
/// result tables, and read back whole: by the summary, by the plots, and by a resume, which
/// recognises the kept rows as this study's (a comma split would see too many fields and
/// refuse them) and, after a cut with a torn last line, gives the bytes of one run.
#[test]
fn quoted_names_round_trip_through_samples_csv_and_resume() {
    let directory = study_folder("quoted-names", 3);
    let named = study_text(3)
        .replace("name = \"offset_m\"", "name = \"offset, \\\"lateral\\\" (m)\"")
        .replace("name = \"40 kmh smooth\"", "name = \"40 km/h, \\\"smooth\\\"\"");
    let study = directory.join("study.toml");
    std::fs::write(&study, &named).unwrap();
    let whole = directory.join("whole");
    run_ok(&["mcs", text(&study), "--out", text(&whole)]);
    let samples = read(&whole.join("samples.csv"));
    let lines: Vec<&str> = samples.lines().collect();
    assert!(
        lines[0].starts_with("sample,variant,speed_kmh,\"offset, \"\"lateral\"\" (m)\",weight_factor,"),
        "{}",
        lines[0]
    );
    assert!(lines[2].starts_with("0,\"40 km/h, \"\"smooth\"\"\",40,"), "{}", lines[2]);
    assert_eq!(lines.len(), 1 + 2 * 3);
    let convergence = read(&whole.join("convergence.csv"));
    assert!(convergence.contains("\n\"40 km/h, \"\"smooth\"\"\",midspan,impact_factor,3,"), "{convergence}");
    assert!(read(&whole.join("probability_papers.csv")).contains("\n\"40 km/h, \"\"smooth\"\"\",midspan,normal,1,"));
    let summary: serde_json::Value = serde_json::from_str(&read(&whole.join("summary.json"))).unwrap();
    assert_eq!(summary["variants"][1]["name"], "40 km/h, \"smooth\"");
    assert_eq!(summary["variants"][1]["samples"], 3);
    assert_eq!(summary["variants"][1]["outputs"]["midspan"]["statistics"]["count"], 3);
    let plots: Vec<String> = std::fs::read_dir(whole.join("plots"))
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(plots.iter().any(|name| name.starts_with("histogram_midspan_40_km")), "{plots:?}");

    // The folder cut after three rows, with a torn fourth, and resumed.
    let out = directory.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::copy(whole.join("shard.json"), out.join("shard.json")).unwrap();
    let cut = format!("{}\n{}", lines[..4].join("\n"), &lines[4][..10]);
    std::fs::write(out.join("samples.csv"), cut).unwrap();
    run_ok(&["mcs", text(&study), "--out", text(&out), "--resume"]);
    assert_eq!(read(&out.join("samples.csv")), samples, "the resumed study differs from one run");
    for name in TABLES.iter().chain(&["summary.json"]) {
        assert_eq!(read(&out.join(name)), read(&whole.join(name)), "resumed {name}");
    }
}

/// Issue 20 item 3 through `hashi mcs`: a study file's `[design_loads]` (HL-93 and LM1 on the
/// mid-span deflection and the entrance bearing's reaction, a 3.6 m carriageway in the
/// scenario) gives the design effects and each variant's ratios in `summary.json`, the table
/// printed and the report; the summary is the same for one run, two shards merged and a
/// resume of the finished folder (each of which computes the design effects on its own
/// prepared bridge). A code that cannot be placed (HL-93 on a 2 m carriageway, narrower than a
/// lane) fails before any job runs.
#[test]
fn a_study_with_design_loads_summarises_them_alike_when_run_merged_and_resumed() {
    let directory = scratch("design-loads");
    let scenario = |carriageway: &str| format!("{SCENARIO}\n[design_loads]\ncarriageway_y_m = {carriageway}\n");
    std::fs::write(directory.join("scenario.toml"), scenario("[-1.8, 1.8]")).unwrap();
    let design = "[design_loads]\ncodes = [\"hl93\", \"lm1\"]\noutputs = [\"midspan\", \"entrance_bearing\"]\n";
    let study = directory.join("study.toml");
    std::fs::write(&study, format!("{}{design}", study_text(3))).unwrap();

    let whole = directory.join("whole");
    let printed = run_ok(&["mcs", text(&study), "--out", text(&whole), "--threads", "1"]);
    let printed = String::from_utf8_lossy(&printed.stdout);
    assert!(printed.contains("design static effects") && printed.contains("dynamic extreme / design static effect"));
    let summary = read(&whole.join("summary.json"));
    let json: serde_json::Value = serde_json::from_str(&summary).unwrap();
    let effects = &json["design_loads"]["outputs"];
    assert_eq!(effects["midspan"]["unit"], "m");
    assert_eq!(effects["entrance_bearing"]["codes"][1]["code"], "lm1");
    assert!(effects.get("quarter").is_none(), "only the outputs asked for");
    let ratios = &json["variants"][0]["outputs"]["midspan"]["design_loads"][0];
    assert_eq!(ratios["code"], "hl93");
    assert!(ratios["maximum"].is_null() && ratios["minimum"]["samples"] == 3, "{ratios}");
    assert!(json["variants"][0]["outputs"]["quarter"].get("design_loads").is_none());
    let header = read(&whole.join("samples.csv")).lines().next().unwrap().to_string();
    assert!(header.contains("midspan_min_dynamic") && !header.contains("quarter_min_dynamic"), "{header}");

    let parts: Vec<PathBuf> = (1..=2).map(|i| directory.join(format!("part{i}"))).collect();
    for (i, part) in parts.iter().enumerate() {
        run_ok(&["mcs", text(&study), "--out", text(part), "--shard", &format!("{}/2", i + 1), "--threads", "1"]);
    }
    let merged = directory.join("merged");
    run_ok(&["mcs", "merge", text(&parts[0]), text(&parts[1]), "--out", text(&merged)]);
    let strip = |s: &str| s.lines().filter(|l| !l.contains("\"study\":")).collect::<Vec<_>>().join("\n");
    assert_eq!(strip(&read(&merged.join("summary.json"))), strip(&summary));
    run_ok(&["mcs", text(&study), "--out", text(&whole), "--resume"]);
    assert_eq!(read(&whole.join("summary.json")), summary);
    run_ok(&["report", text(&whole)]);
    let report = read(&whole.join("report.html"));
    assert!(report.contains("id=\"design-effects\"") && report.contains("id=\"variant-0-design\""));

    std::fs::write(directory.join("scenario.toml"), scenario("[-1.0, 1.0]")).unwrap();
    let narrow = directory.join("narrow");
    let refused = hashi(&["mcs", text(&study), "--out", text(&narrow), "--threads", "1"]);
    assert!(!refused.status.success());
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(message.contains("design loads on output `midspan`"), "{message}");
    let rows = read(&narrow.join("samples.csv"));
    assert_eq!(rows.lines().count(), 1, "no job ran before the design loads failed: {rows}");
}
