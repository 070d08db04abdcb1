//! `hashi influence SCENARIO --output NAME [--spacing M] [--out DIR] [--json]`: the influence
//! line of a transit output along each tyre track of the scenario's vehicles (a unit downward
//! force moved along the bridge), from the static solutions the DIF uses. Writes
//! `DIR/influence_NAME.csv` and `DIR/influence_NAME.png`/`.svg`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_engine::influence::influence_lines;
use hashi_engine::input::scenario::load_scenario;
use hashi_engine::transit_run::prepare_bridge_observed;
use hashi_output::output_folder::FolderLock;
use hashi_output::plots::{LineChart, PlotFormat, Series, write_line_chart};
use hashi_output::writers::write_atomically;

/// Arguments of `hashi influence`.
#[derive(clap::Args, Debug)]
pub struct InfluenceArguments {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// The output whose influence line is drawn (a displacement, reaction, section force or deck
    /// resultant; velocities and accelerations have none).
    #[arg(long)]
    output: String,
    /// The largest spacing of the line's points (m).
    #[arg(long, default_value_t = 0.1)]
    spacing: f64,
    /// Output folder (default: out/<scenario name>-influence).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the lines as JSON on standard output.
    #[arg(long)]
    json: bool,
}

/// Runs `hashi influence`.
pub fn run(arguments: &InfluenceArguments) -> Result<()> {
    let scenario = load_scenario(&arguments.scenario)?;
    let file = arguments.scenario.display().to_string();
    let mut bars = crate::progress::Bars::new();
    let bridge = prepare_bridge_observed(&scenario, &mut bars).with_context(|| file.clone());
    bars.finish();
    let bridge = bridge?;
    let lines =
        influence_lines(&bridge, &scenario, &arguments.output, arguments.spacing).with_context(|| file.clone())?;
    let stem = arguments.scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    let directory = arguments.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}-influence")));
    let _lock = FolderLock::acquire(&directory)?;
    let name = format!("influence_{}", lines.output);
    let csv = directory.join(format!("{name}.csv"));
    write_atomically(&csv, &hashi_output::tables::influence_csv(&lines)?)?;
    let chart = LineChart {
        title: format!("Influence line of {} ({})", lines.output, lines.quantity),
        x_label: "position of the unit load along the bridge, x (m)".into(),
        y_label: format!("{} per unit downward load ({})", lines.quantity, lines.unit),
        x_logarithmic: false,
        y_logarithmic: false,
        series: lines
            .tracks
            .iter()
            .map(|track| Series {
                label: format!("{} track, y = {} m", track.vehicle, track.y_m),
                x: lines.x_m.clone(),
                y: track.values.clone(),
                reference: None,
                band: None,
            })
            .collect(),
    };
    let plots = write_line_chart(&chart, &directory.join(&name), &[PlotFormat::Png, PlotFormat::Svg])?;
    if arguments.json {
        println!("{}", serde_json::to_string_pretty(&lines)?);
    } else {
        for track in &lines.tracks {
            let (low, high) =
                track.values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
            println!("{} track y = {} m: from {low:.4e} to {high:.4e} {}", track.vehicle, track.y_m, lines.unit);
        }
        println!("wrote {} and {} plot files", csv.display(), plots.len());
    }
    Ok(())
}
