//! `hashi run SCENARIO [--out DIR] [--json]`: a coupled vehicle-bridge transit.

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_core::eigen::{EigenOptions, solve_eigen};
use hashi_core::fem::{assemble, check_connectivity, check_stiffness};
use hashi_core::interaction::{
    BeamDeck, Deck, InfluenceField, ModalProperties, TransitOptions, simulate_with_progress, stiffness_factor,
};
use hashi_core::metrics::{MajorPeriod, dynamic_load_coefficient, impact};
use hashi_core::signal::{
    ThirdOctaveOptions, dominant_frequency_hz, overall_level_db, periodogram, root_mean_square, third_octave_levels,
    vibration_level_db,
};
use hashi_io::scenario::{Quantity, load_scenario};
use hashi_io::writers::write_atomically;

/// Arguments of `hashi run`.
#[derive(clap::Args, Debug)]
pub struct RunArguments {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// Output folder (default: out/<scenario name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as JSON on standard output.
    #[arg(long)]
    json: bool,
}

/// Runs `hashi run`.
pub fn run(arguments: &RunArguments) -> Result<()> {
    let scenario = load_scenario(&arguments.scenario)?;
    let file = arguments.scenario.display().to_string();
    let model = &scenario.bridge.model;
    check_connectivity(model).with_context(|| format!("{file}: the bridge"))?;
    let system = assemble(model).with_context(|| format!("{file}: the bridge"))?;
    check_stiffness(&system).with_context(|| format!("{file}: the bridge"))?;
    let options = EigenOptions { selection: scenario.selection, ..Default::default() };
    let modes = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options)?;
    if modes.count() == 0 {
        anyhow::bail!("{file}: no mode below the frequency cut-off; raise [modes]");
    }
    let omega = modes.circular_frequencies();
    let ratios = scenario.damping.ratios(&omega).with_context(|| format!("{file}: [damping]"))?;
    let positions: Vec<f64> = scenario.bridge.axis_nodes.iter().map(|n| model.position(*n)[0]).collect();
    let deck = BeamDeck::new(&scenario.bridge.axis_nodes, &positions, &system.dofs, modes.shapes.as_ref());
    let modal = ModalProperties { circular_frequencies: omega.clone(), damping_ratios: ratios };

    let periods: Vec<f64> = omega.iter().map(|w| 2.0 * std::f64::consts::PI / w).collect();
    let traffic = scenario.traffic(deck.extent_x(), &periods)?;
    let highest_hz = omega.iter().copied().fold(0.0, f64::max) / (2.0 * std::f64::consts::PI);
    let fastest = scenario.vehicles.iter().map(|v| v.speed.speed(0.0)).fold(0.0, f64::max);
    let mut warnings = Vec::new();
    let automatic = (1.0 / (20.0 * highest_hz))
        .min(scenario.shortest_bump.map_or(f64::INFINITY, |length| length / (10.0 * fastest)));
    let time_step = match scenario.time_step {
        Some(step) => {
            if step > 1.0 / (10.0 * highest_hz) {
                warnings.push(format!(
                    "time step {step} s is more than 1/10 of the period of the highest retained mode ({highest_hz:.2} Hz): \
                     its response is distorted; use at most {:.2e} s or fewer modes",
                    1.0 / (10.0 * highest_hz)
                ));
            }
            step
        }
        None => automatic,
    };
    let mut end_time: f64 = 0.0;
    for (vehicle, traveller) in scenario.vehicles.iter().zip(&traffic) {
        let clear = traveller
            .time_to_clear(deck.extent_x())
            .with_context(|| format!("{file}: vehicle `{}` stops before it has crossed the bridge", vehicle.name))?;
        end_time = end_time.max(clear);
    }
    end_time += scenario.run_out;
    let steps = (end_time / time_step).ceil() as usize;
    // The road must cover every tyre from t = 0 to the end, with a margin.
    let (mut lower, mut upper) = deck.extent_x();
    for traveller in &traffic {
        for tyre in &traveller.vehicle.tyres {
            for time in [0.0, end_time] {
                let x = traveller.tyre_position(tyre, time).0;
                lower = lower.min(x);
                upper = upper.max(x);
            }
        }
    }
    let road = scenario.road_surface(lower - 5.0, upper + 5.0)?;
    let transit_options = TransitOptions {
        time_step,
        steps,
        scheme: scenario.scheme,
        solver: scenario.solver,
        convective: scenario.convective,
    };
    let bar = indicatif::ProgressBar::new(steps as u64);
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) || steps < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let result = simulate_with_progress(&deck, &modal, Some(&road), &traffic, &transit_options, &mut |step| {
        if step % 256 == 0 {
            bar.set_position(step as u64);
        }
    })?;
    bar.finish_and_clear();
    let sample_rate = 1.0 / time_step;

    let factor = stiffness_factor(&system)?;
    let mut columns: Vec<(String, Vec<f64>)> = Vec::new();
    let mut output_summaries = serde_json::Map::new();
    let mut phi = vec![0.0; modes.count()];
    let mut slope = vec![0.0; modes.count()];
    for output in &scenario.outputs {
        deck.modal_vectors(output.x, output.y, &mut phi, &mut slope);
        let derivative = match output.quantity {
            Quantity::Displacement => 0,
            Quantity::Velocity => 1,
            Quantity::Acceleration => 2,
        };
        let dynamic = result.superpose(&phi, derivative);
        columns.push((output.name.clone(), dynamic.clone()));
        let maximum = dynamic.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let minimum = dynamic.iter().copied().fold(f64::INFINITY, f64::min);
        let mut summary = serde_json::json!({
            "quantity": format!("{:?}", output.quantity).to_lowercase(),
            "x_m": output.x,
            "y_m": output.y,
            "max_dynamic": maximum,
            "min_dynamic": minimum,
        });
        match output.quantity {
            Quantity::Displacement => {
                let distribution = deck.distribution(output.x, output.y).unwrap_or_default();
                let field = InfluenceField::new(&factor, &distribution);
                let static_history = field.static_history(&deck, &traffic, &result.times);
                match impact(&dynamic, &static_history, sample_rate, MajorPeriod::Dominant) {
                    Ok(metrics) => {
                        summary["static_extreme"] = serde_json::json!(metrics.static_extreme);
                        summary["dynamic_extreme"] = serde_json::json!(metrics.dynamic_extreme);
                        summary["dif"] = serde_json::json!(metrics.dynamic_increment_factor);
                        summary["dif_increment_ratio"] = serde_json::json!(metrics.increment_ratio);
                        summary["impact_factor"] = serde_json::json!(metrics.impact_factor);
                    }
                    Err(error) => warnings.push(format!("output `{}`: no impact metrics ({error})", output.name)),
                }
                columns.push((format!("{}_static", output.name), static_history));
            }
            Quantity::Acceleration => {
                let spectrum = periodogram(&dynamic, sample_rate)?;
                let bands = third_octave_levels(&dynamic, sample_rate, &ThirdOctaveOptions::default())?;
                let levels: Vec<f64> = bands.iter().filter(|b| b.rms > 0.0).map(|b| b.level_db).collect();
                let rms = root_mean_square(&dynamic);
                summary["rms"] = serde_json::json!(rms);
                summary["vl_db"] = serde_json::json!(vibration_level_db(rms));
                summary["oal_db"] = serde_json::json!(overall_level_db(&levels));
                summary["dominant_frequency_hz"] = serde_json::json!(dominant_frequency_hz(&spectrum));
            }
            Quantity::Velocity => {}
        }
        output_summaries.insert(output.name.clone(), summary);
    }

    let mut wheel_summaries = Vec::new();
    for (index, (vehicle, traveller)) in scenario.vehicles.iter().zip(&traffic).enumerate() {
        let tyres = traveller.vehicle.tyres.len();
        let tyre_names = vehicle.model.tyre_names();
        let prefix = vehicle.name.replace([' ', ','], "_");
        for (tyre_index, tyre) in traveller.vehicle.tyres.iter().enumerate() {
            let loads: Vec<f64> = result.wheel_loads[index].iter().skip(tyre_index).step_by(tyres).copied().collect();
            let lift_off = result.lift_off_steps[index][tyre_index];
            let tyre_name = tyre_names.get(tyre_index).cloned().unwrap_or_else(|| format!("tyre {tyre_index}"));
            if lift_off > 0 {
                warnings.push(format!(
                    "vehicle `{}` tyre `{tyre_name}`: the wheel load went into tension in {lift_off} steps (the tyre would lift off; the linear model kept it in contact)",
                    vehicle.name
                ));
            }
            wheel_summaries.push(serde_json::json!({
                "vehicle": vehicle.name,
                "tyre": tyre_index,
                "tyre_name": tyre_name,
                "static_load_n": tyre.static_load,
                "max_load_n": loads.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                "min_load_n": loads.iter().copied().fold(f64::INFINITY, f64::min),
                "dlc": dynamic_load_coefficient(&loads, tyre.static_load).ok(),
                "lift_off_steps": lift_off,
            }));
            columns.push((format!("{prefix}_tyre{tyre_index}_load_n"), loads));
        }
        let dofs = traveller.vehicle.dof_count();
        for (dof, name) in vehicle.model.dof_names().iter().enumerate() {
            let dof_name = name.replace([' ', ','], "_");
            let pick = |values: &[f64]| values.iter().skip(dof).step_by(dofs).copied().collect::<Vec<f64>>();
            columns.push((format!("{prefix}_{dof_name}"), pick(&result.vehicle_displacements[index])));
            columns.push((format!("{prefix}_{dof_name}_acceleration"), pick(&result.vehicle_accelerations[index])));
        }
    }
    let summary = serde_json::json!({
        "title": scenario.title,
        "scenario": file,
        "hashi_version": env!("CARGO_PKG_VERSION"),
        "modes": modes.count(),
        "highest_mode_hz": highest_hz,
        "time_step_s": time_step,
        "steps": steps,
        "scheme": format!("{:?}", scenario.scheme),
        "solver": format!("{:?}", scenario.solver),
        "max_iterations_per_step": result.max_iterations,
        "duration_s": steps as f64 * time_step,
        "outputs": output_summaries,
        "wheels": wheel_summaries,
        "warnings": warnings,
    });

    let stem = arguments.scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    let directory = arguments.out.clone().unwrap_or_else(|| PathBuf::from("out").join(stem));
    std::fs::create_dir_all(&directory).with_context(|| format!("cannot create {}", directory.display()))?;
    let mut csv = String::from("time_s");
    for (name, _) in &columns {
        csv.push(',');
        csv.push_str(name);
    }
    csv.push('\n');
    for (step, time) in result.times.iter().enumerate() {
        csv.push_str(&format!("{time:.9}"));
        for (_, values) in &columns {
            csv.push_str(&format!(",{:.9e}", values[step]));
        }
        csv.push('\n');
    }
    write_atomically(&directory.join("histories.csv"), csv.as_bytes())?;
    let text = serde_json::to_string_pretty(&summary)?;
    write_atomically(&directory.join("summary.json"), text.as_bytes())?;
    if arguments.json {
        println!("{text}");
    } else {
        println!("{}", if scenario.title.is_empty() { file.clone() } else { scenario.title.clone() });
        println!("{} modes (up to {highest_hz:.2} Hz), {steps} steps of {time_step:.2e} s", modes.count());
        for (name, output) in &output_summaries {
            println!("  {name}: {}", serde_json::to_string(output)?);
        }
        for wheel in &wheel_summaries {
            println!("  {}", serde_json::to_string(wheel)?);
        }
        for warning in &warnings {
            println!("warning: {warning}");
        }
        println!("wrote {}/summary.json and histories.csv", directory.display());
    }
    Ok(())
}
