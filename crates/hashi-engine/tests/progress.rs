//! Progress and cancellation of the engine's long phases (issue 14): every phase reports to the
//! observer (assembly, the eigen-analysis as converged modes of the wanted count, the static
//! solutions, the transit steps), the reports end at their totals, and an observer that cancels
//! stops the phase with a typed error instead of a result.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::Path;

use hashi_core::eigen::{EigenMethod, ModeSelection};
use hashi_engine::modes::{MasterDofs, ModesError, ModesRequest, assemble_model, solve_modes};
use hashi_engine::progress::{Control, Phase, Progress, Silent};
use hashi_engine::transit_run::{RunError, prepare_bridge_observed, run_transit};
use hashi_input::model_file::parse_model_file;
use hashi_input::scenario::{Scenario, parse_scenario};

/// A 30 m simply supported beam of 40 elements (239 equations), 6 modes by Lanczos (the
/// automatic choice would be dense at this size), one moving force, the mid-span deflection.
fn beam() -> String {
    format!("{}\n[modes]\ncount = 6\nmethod = \"lanczos\"\n", common::simply_supported_beam(40))
}

fn scenario() -> Scenario {
    let text = format!(
        r#"{}
[[vehicles]]
name = "force"
speed_kmh = 72.0
model = {{ kind = "moving_force", load_n = 1.0e5 }}

[road]
spacing_m = 0.01

[[outputs]]
name = "midspan"
x_m = 15.0
"#,
        beam()
    );
    parse_scenario(Path::new("scenario.toml"), &text).expect("scenario")
}

/// Goal: the bridge's preparation reports assembly, then the eigen-analysis with non-decreasing
/// converged counts that end at the wanted count (6 modes plus the one that bounds the next
/// eigenvalue), then the static solutions, in that order.
#[test]
fn preparation_reports_assembly_eigen_analysis_and_static_solutions_in_order() {
    let mut reports: Vec<Progress> = Vec::new();
    let bridge = prepare_bridge_observed(&scenario(), &mut |progress| {
        reports.push(progress);
        Control::Continue
    })
    .expect("bridge");
    assert_eq!(bridge.modes.count(), 6);
    let phases: Vec<Phase> = reports.iter().map(|p| p.phase).collect();
    assert_eq!(phases.first(), Some(&Phase::Assembly));
    assert_eq!(phases.last(), Some(&Phase::StaticSolutions));
    let eigen: Vec<&Progress> = reports.iter().filter(|p| p.phase == Phase::EigenAnalysis).collect();
    assert!(!eigen.is_empty(), "no eigen-analysis report in {reports:?}");
    assert!(eigen.windows(2).all(|w| w[0].done <= w[1].done), "{eigen:?}");
    let last = eigen.last().unwrap();
    assert_eq!(last.total, Some(7));
    assert_eq!(last.done, 7, "{eigen:?}");
}

/// Goal: cancelling at the first eigen-analysis report ends the preparation with
/// `Cancelled { EigenAnalysis }`, and cancelling the transit after 10 steps ends it with
/// `Cancelled { Transit }` after exactly 10 step reports; an uncancelled transit reports every
/// step up to its total.
#[test]
fn cancelling_stops_the_eigen_analysis_and_the_transit() {
    let scenario = scenario();
    let cancelled = prepare_bridge_observed(&scenario, &mut |progress: Progress| match progress.phase {
        Phase::EigenAnalysis => Control::Cancel,
        _ => Control::Continue,
    });
    assert!(matches!(cancelled, Err(RunError::Cancelled { phase: Phase::EigenAnalysis })));

    let bridge = prepare_bridge_observed(&scenario, &mut Silent).expect("bridge");
    let mut steps = 0;
    let stopped = run_transit(&bridge, &scenario, &mut |progress: Progress| {
        assert_eq!(progress.phase, Phase::Transit);
        steps += 1;
        if progress.done == 10 { Control::Cancel } else { Control::Continue }
    });
    assert!(matches!(stopped, Err(RunError::Cancelled { phase: Phase::Transit })));
    assert_eq!(steps, 10);

    let mut last = None;
    let outcome = run_transit(&bridge, &scenario, &mut |progress: Progress| {
        last = Some(progress);
        Control::Continue
    })
    .expect("transit");
    let last = last.expect("a report");
    assert_eq!(last.total, Some(outcome.summary.steps as u64));
    assert_eq!(last.done, outcome.summary.steps as u64);
}

/// Goal: `hashi modes`' computation (now in the engine) reports its eigen-analysis, gives the
/// same frequencies with a vertical Guyan reduction within the reduction's upper-bound
/// property (reduced ≥ full, first mode within 1 %: 41 masters of a uniform beam), and can be
/// cancelled.
#[test]
fn modes_report_progress_reduce_and_cancel() {
    let model = parse_model_file(Path::new("model.toml"), &beam()).expect("model");
    let system = assemble_model(&model).expect("assembly");
    let request =
        ModesRequest { selection: ModeSelection::Lowest(4), method: EigenMethod::Lanczos, threads: None, reduce: None };
    let mut reports = 0;
    let full = solve_modes(&model, &system, &request, &mut |progress: Progress| {
        assert_eq!(progress.phase, Phase::EigenAnalysis);
        reports += 1;
        Control::Continue
    })
    .expect("modes");
    assert!(reports > 0);
    assert_eq!(full.labels.len(), 4);
    let reduced = solve_modes(
        &model,
        &system,
        &ModesRequest { reduce: Some(MasterDofs::Vertical), method: EigenMethod::Dense, ..request },
        &mut Silent,
    )
    .expect("reduced modes");
    assert_eq!(reduced.reduction.map(|r| r.masters), Some(MasterDofs::Vertical));
    let (f_full, f_reduced) = (full.solution.frequencies_hz(), reduced.solution.frequencies_hz());
    assert!(f_reduced[0] >= f_full[0] * (1.0 - 1e-9) && f_reduced[0] <= f_full[0] * 1.01, "{f_full:?} {f_reduced:?}");
    let cancelled = solve_modes(&model, &system, &request, &mut |_: Progress| Control::Cancel);
    assert!(matches!(cancelled, Err(ModesError::Cancelled)));
}

/// Goal: a comparison reports each finished case (`Phase::Cases`, done 1, 2, 3 of 3, after the
/// preparation of its one bridge), and an observer that cancels at the first case ends the
/// run with `ComparisonRunError::Cancelled`.
#[test]
fn a_comparison_reports_its_cases_and_can_be_cancelled() {
    use hashi_engine::compare::{ComparisonRunError, parse_comparison};
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/teaching-sprung-mass-beam.toml");
    let text = format!(
        "scenario = \"{}\"\ncolumns = [\"midspan.dif\"]\n\n[[axes]]\nname = \"speed\"\ntarget = \"vehicles[0].speed_kmh\"\nvalues = [36, 54, 72]\n",
        scenario.display()
    );
    let comparison = parse_comparison(Path::new("comparison.toml"), &text).expect("comparison");
    let no_folder = |_: usize, _: &hashi_engine::compare::Case, _: &hashi_engine::transit_run::RunOutcome| Ok(());
    let mut reports: Vec<Progress> = Vec::new();
    let finished = comparison
        .run_cases::<RunError>(
            &|_| 1,
            &mut |progress: Progress| {
                reports.push(progress);
                Control::Continue
            },
            &no_folder,
        )
        .expect("cases");
    assert_eq!(finished.len(), 3);
    let cases: Vec<(u64, Option<u64>)> =
        reports.iter().filter(|p| p.phase == Phase::Cases).map(|p| (p.done, p.total)).collect();
    assert_eq!(cases, [(1, Some(3)), (2, Some(3)), (3, Some(3))]);
    let first_case = reports.iter().position(|p| p.phase == Phase::Cases).unwrap();
    assert!(reports[..first_case].iter().any(|p| p.phase == Phase::Assembly), "{reports:?}");
    let cancelled = comparison.run_cases::<RunError>(
        &|_| 1,
        &mut |progress: Progress| if progress.phase == Phase::Cases { Control::Cancel } else { Control::Continue },
        &no_folder,
    );
    assert!(matches!(cancelled, Err(ComparisonRunError::Cancelled)));
}
