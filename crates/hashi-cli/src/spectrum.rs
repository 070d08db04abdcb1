//! `hashi spectrum FILE.csv --column NAME [--weighting none|wk|wd] [--json]`.

use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use hashi_engine::core::signal::FrequencyWeighting;
use hashi_engine::input::history_csv::load_time_histories;
use hashi_engine::spectra::analyse_signal;
use hashi_output::terminal::spectrum_table;

/// Arguments of `hashi spectrum`.
#[derive(clap::Args, Debug)]
pub struct SpectrumArguments {
    /// A CSV file: header row, first column time (s), other columns named signals.
    file: PathBuf,
    /// The signal to analyse (an acceleration in m/s² for the levels to mean dB re 1e-5 m/s²).
    #[arg(long)]
    column: String,
    /// Frequency weighting.
    #[arg(long, value_enum, default_value_t = WeightingArgument::None)]
    weighting: WeightingArgument,
    /// Print one JSON object on standard output instead of a table.
    #[arg(long)]
    json: bool,
}

/// `--weighting`: the frequency weighting of the levels.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum WeightingArgument {
    /// No weighting.
    None,
    /// ISO 2631-1 Wk (vertical whole-body vibration).
    Wk,
    /// ISO 2631-1 Wd (horizontal whole-body vibration).
    Wd,
    /// The JIS C 1510 vibration level meter's vertical characteristic (fitted to the standard's
    /// octave reference responses).
    #[value(name = "jis_vertical")]
    JisVertical,
}

impl From<WeightingArgument> for FrequencyWeighting {
    fn from(weighting: WeightingArgument) -> Self {
        match weighting {
            WeightingArgument::None => FrequencyWeighting::None,
            WeightingArgument::Wk => FrequencyWeighting::Wk,
            WeightingArgument::Wd => FrequencyWeighting::Wd,
            WeightingArgument::JisVertical => FrequencyWeighting::JisVertical,
        }
    }
}

/// Runs `hashi spectrum`.
pub fn run(arguments: &SpectrumArguments) -> Result<()> {
    let histories = load_time_histories(&arguments.file)?;
    let file = arguments.file.display();
    let signal = histories.column(&arguments.column).ok_or_else(|| {
        anyhow!("{file}: no column `{}`; the columns are: {}", arguments.column, histories.names.join(", "))
    })?;
    let fs = histories.sample_rate_hz;
    let analysed = analyse_signal(signal, fs, arguments.weighting.into())
        .with_context(|| format!("{file}: column `{}`", arguments.column))?;
    let report = analysed.report(&arguments.column, fs, signal.len());
    if arguments.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", spectrum_table(&file.to_string(), &report, analysed.spectrum.resolution_hz));
    }
    Ok(())
}
