//! `hashi spectrum FILE.csv --column NAME [--weighting none|wk|wd] [--json]`.

use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use hashi_engine::core::signal::FrequencyWeighting;
use hashi_engine::input::history_csv::load_time_histories;
use hashi_engine::spectra::analyse_signal;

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
}

impl WeightingArgument {
    fn name(self) -> &'static str {
        match self {
            WeightingArgument::None => "none",
            WeightingArgument::Wk => "wk",
            WeightingArgument::Wd => "wd",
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
    let weighting = match arguments.weighting {
        WeightingArgument::Wk => FrequencyWeighting::Wk,
        WeightingArgument::Wd => FrequencyWeighting::Wd,
        WeightingArgument::None => FrequencyWeighting::None,
    };
    let fs = histories.sample_rate_hz;
    let analysed =
        analyse_signal(signal, fs, weighting).with_context(|| format!("{file}: column `{}`", arguments.column))?;
    let (spectrum, dominant, rms, overall, bands) =
        (&analysed.spectrum, analysed.dominant_frequency_hz, analysed.rms, analysed.oal_db, &analysed.bands);
    if arguments.json {
        let report = analysed.report(&arguments.column, fs, signal.len(), arguments.weighting.name());
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "{file}: column `{}`, {} samples at {fs:.3} Hz, weighting {}",
        arguments.column,
        signal.len(),
        arguments.weighting.name()
    );
    match dominant {
        Some(frequency) => {
            println!("dominant frequency: {frequency:.4} Hz (resolution {:.4} Hz)", spectrum.resolution_hz)
        }
        None => println!("dominant frequency: none"),
    }
    println!("RMS (mean removed): {rms:.6e}; VL = {:.2} dB re 1e-5; OAL (1-100 Hz) = {overall:.2} dB", analysed.vl_db);
    println!();
    println!("{:>10}  {:>10}", "centre Hz", "VAL dB");
    for band in bands {
        if band.rms > 0.0 {
            println!("{:>10.3}  {:>10.2}", band.centre_hz, band.level_db);
        } else {
            println!("{:>10.3}  {:>10}", band.centre_hz, "-");
        }
    }
    Ok(())
}
