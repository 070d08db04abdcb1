//! `manifest.json`: the files one run, study or comparison wrote into its folder, each with the
//! report section it belongs to and a caption in words. `hashi report` reads it, so a report
//! shows the files of the run it describes and nothing an earlier run or a user left there.
//!
//! ```json
//! {"schema_version": 1, "kind": "run", "files": [
//!   {"path": "plots/history_midspan.png", "section": "time_histories",
//!    "caption": "Time history of midspan (vertical displacement, m) with its static counterpart"}]}
//! ```

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// The manifest's file name in a result folder.
pub const MANIFEST: &str = "manifest.json";
/// The layout version of `manifest.json`.
pub const MANIFEST_SCHEMA_VERSION: u32 = 1;

/// A section of the report, in the order the report shows them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Section {
    /// Result tables and data files (summary, histories, samples).
    Results,
    /// Time histories of the outputs with their static counterparts.
    TimeHistories,
    /// Spectra and vibration levels.
    SpectraAndLevels,
    /// Wheel loads.
    WheelLoads,
    /// Mode shapes.
    Modes,
    /// A study's distributions (histograms with fitted densities and code values).
    Distributions,
    /// A study's convergence of the mean.
    Convergence,
    /// A study's probability papers.
    ProbabilityPapers,
    /// A comparison's charts across cases.
    Comparisons,
    /// Copies of the input files.
    Inputs,
    /// ParaView files.
    Animation,
}

impl Section {
    /// The section's heading in the report.
    pub fn heading(self) -> &'static str {
        match self {
            Section::Results => "Result files",
            Section::TimeHistories => "Time histories",
            Section::SpectraAndLevels => "Spectra and vibration levels",
            Section::WheelLoads => "Wheel loads",
            Section::Modes => "Mode shapes",
            Section::Distributions => "Distributions",
            Section::Convergence => "Convergence",
            Section::ProbabilityPapers => "Probability papers",
            Section::Comparisons => "Comparison charts",
            Section::Inputs => "Input files",
            Section::Animation => "ParaView animation",
        }
    }

    /// The HTML id of the section.
    pub fn id(self) -> &'static str {
        match self {
            Section::Results => "result-files",
            Section::TimeHistories => "time-histories",
            Section::SpectraAndLevels => "spectra-and-levels",
            Section::WheelLoads => "wheel-loads-plots",
            Section::Modes => "modes",
            Section::Distributions => "distributions",
            Section::Convergence => "convergence",
            Section::ProbabilityPapers => "probability-papers",
            Section::Comparisons => "comparison-charts",
            Section::Inputs => "input-files",
            Section::Animation => "animation",
        }
    }
}

/// One file of a manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// Its path relative to the folder, with `/` separators.
    pub path: String,
    /// The report section it belongs to.
    pub section: Section,
    /// What it shows, in words.
    pub caption: String,
}

/// The files a command wrote into a folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// `run`, `study` or `comparison`.
    pub kind: String,
    /// The files, in the order they were written.
    pub files: Vec<ManifestEntry>,
}

/// The section and caption of the file at `relative` (a path inside a result folder, as the
/// writers name their files); `describe_output` words an output's name (e.g. `midspan
/// (vertical displacement, m)`), when the folder's summary knows it.
pub fn describe(relative: &str, describe_output: &dyn Fn(&str) -> String) -> (Section, String) {
    let name = relative.rsplit('/').next().unwrap_or(relative);
    let stem = name.rsplit_once('.').map_or(name, |(stem, _)| stem);
    let in_plots = relative.starts_with("plots/");
    let after = |prefix: &str| stem.strip_prefix(prefix).map(str::to_string);
    if relative.starts_with("inputs/") {
        return (Section::Inputs, format!("Input file {name}, as read"));
    }
    if relative.starts_with("paraview/") || name.ends_with(".pvd") || name.ends_with(".vtu") {
        return (Section::Animation, format!("ParaView file {name}"));
    }
    if relative.starts_with("histories/") {
        return (Section::Results, format!("History {stem} as a float64 NPY array"));
    }
    if in_plots {
        if let Some(output) = after("history_") {
            let words = describe_output(&output);
            // An acceleration's history has its running vibration level below it
            // (`plots::write_transit_plots`); a run's words begin with the quantity's label
            // (`run_folder::write_run_manifest`).
            let levels = if words.starts_with("the vertical acceleration at ") {
                "; below it, its running vibration level (exponential τ = 0.63 s and 1 s linear, largest values dashed)"
            } else {
                ""
            };
            return (
                Section::TimeHistories,
                format!("Time history of {words}, with its static counterpart dashed where it has one{levels}"),
            );
        }
        if let Some(output) = after("psd_") {
            return (Section::SpectraAndLevels, format!("Power spectral density of {}", describe_output(&output)));
        }
        if let Some(output) = after("fourier_") {
            return (Section::SpectraAndLevels, format!("Fourier amplitude spectrum of {}", describe_output(&output)));
        }
        if let Some(output) = after("octave_") {
            return (
                Section::SpectraAndLevels,
                format!("1/3-octave band levels of {} (dB re 1e-5 m/s²)", describe_output(&output)),
            );
        }
        if let Some(vehicle) = after("wheels_") {
            return (
                Section::WheelLoads,
                format!("Wheel loads of vehicle {vehicle}, one panel per tyre, static loads dashed"),
            );
        }
        if let Some(mode) = after("mode_") {
            return (
                Section::Modes,
                format!(
                    "Mode {} of the bridge: undeformed in grey, the mode shape in colour",
                    mode.trim_start_matches('0')
                ),
            );
        }
        if let Some(rest) = after("histogram_") {
            return (
                Section::Distributions,
                format!(
                    "Histogram of {rest} (output_variant) with the fitted density and the code values as vertical lines"
                ),
            );
        }
        if let Some(output) = after("convergence_") {
            return (
                Section::Convergence,
                format!("Running mean of {} over the samples with a ±2 standard-error band", describe_output(&output)),
            );
        }
        if let Some(rest) = after("probability_paper_") {
            return (
                Section::ProbabilityPapers,
                format!("Probability paper {rest} (output_variant_distribution): the samples and the fitted line"),
            );
        }
        if let Some(rest) = after("correlation_") {
            return (
                Section::Comparisons,
                format!("Correlation {rest}: the cases with their least-squares lines and correlation coefficients"),
            );
        }
        if let Some(rest) = after("vrl_") {
            return (Section::Comparisons, format!("Vibration reduction level {rest} against the reference level"));
        }
        if let Some(rest) = after("bars_") {
            return (Section::Comparisons, format!("Bar chart {rest} across the cases"));
        }
        return (Section::Comparisons, format!("Chart {stem}"));
    }
    let caption = match name {
        "summary.json" => "Summary: every figure with its unit, the settings used and the warnings".to_string(),
        "histories.csv" => "Histories: time (s), then every output and its static counterpart".to_string(),
        "samples.csv" => "Samples: one row per job, the inputs drawn and the results".to_string(),
        "shard.json" => "The study's fingerprint and the jobs of this folder".to_string(),
        "cases.csv" => "Every metric of every case".to_string(),
        "comparison.md" => "The comparison's tables as Markdown".to_string(),
        other => other.to_string(),
    };
    (Section::Results, caption)
}

/// Writes `directory/manifest.json` of `kind` listing `files` (paths inside `directory`, or
/// absolute paths under it), each described by [`describe`].
pub fn write_manifest(
    directory: &Path,
    kind: &str,
    files: &[PathBuf],
    describe_output: &dyn Fn(&str) -> String,
) -> std::io::Result<()> {
    let mut entries = Vec::new();
    for file in files {
        let relative = file.strip_prefix(directory).unwrap_or(file);
        let path = relative.components().map(|part| part.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/");
        if entries.iter().any(|entry: &ManifestEntry| entry.path == path) {
            continue;
        }
        let (section, caption) = describe(&path, describe_output);
        entries.push(ManifestEntry { path, section, caption });
    }
    let manifest = Manifest { schema_version: MANIFEST_SCHEMA_VERSION, kind: kind.to_string(), files: entries };
    let text = serde_json::to_string_pretty(&manifest).map_err(std::io::Error::other)?;
    crate::writers::write_atomically(&directory.join(MANIFEST), text.as_bytes())
}

/// The files under `directory/inputs/` (for a manifest).
pub fn input_files(directory: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(directory.join("inputs"))
        .map(|entries| entries.filter_map(Result::ok).map(|entry| entry.path()).filter(|path| path.is_file()).collect())
        .unwrap_or_default();
    files.sort();
    files
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_put_in_sections_with_captions_in_words() {
        let words = |name: &str| format!("{name} (vertical displacement, m)");
        let (section, caption) = describe("plots/history_midspan.svg", &words);
        assert_eq!(section, Section::TimeHistories);
        assert!(caption.contains("midspan (vertical displacement, m)"), "{caption}");
        assert!(!caption.contains("running vibration level"), "{caption}");
        let run_words = |name: &str| format!("the vertical acceleration at {name} (m/s²)");
        let (_, caption) = describe("plots/history_V2.svg", &run_words);
        assert!(
            caption.contains("V2 (m/s²), with its static") && caption.contains("running vibration level"),
            "{caption}"
        );
        assert_eq!(describe("plots/mode_03.png", &words).0, Section::Modes);
        assert!(describe("plots/mode_03.png", &words).1.starts_with("Mode 3 "));
        assert_eq!(describe("plots/wheels_truck.png", &words).0, Section::WheelLoads);
        assert_eq!(describe("plots/octave_V2.png", &words).0, Section::SpectraAndLevels);
        assert_eq!(describe("plots/histogram_G1_mid_base.png", &words).0, Section::Distributions);
        assert_eq!(describe("inputs/scenario.toml", &words).0, Section::Inputs);
        assert_eq!(describe("summary.json", &words).0, Section::Results);
    }
}
