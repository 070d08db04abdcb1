//! Benchmark: time per transit of the coupled vehicle-bridge step (issue 5).
//!
//! A three-span continuous beam (3 × 50 m, 900 elements, 5,400 equations) with its lowest
//! 400 modes; the source's 8-DOF three-axle truck (Kim 2003 Table 4-2), one or four of them
//! 30 m apart, at 72 km/h over a bumpy two-track road, 2,000 steps of 1 ms. For 50, 100, 200
//! and 400 retained modes it prints the time per transit with the Woodbury step (the default)
//! and, up to 200 modes, with a dense LU factorisation of the whole coupled matrix at every
//! step (the baseline), measured in the same run, and their ratio; and the eigen-analysis time
//! of the bridge, which a transit should not exceed. Then the time per step of one sprung mass
//! at 100 modes (10,000 steps), and a 100,000-step transit at 800 modes that records only ten
//! projections (the outputs' responses) through `Recorder::Projections`, with the memory its
//! result holds and the process's peak resident memory.
//!
//! Run: `cargo bench -p hashi-cli --bench transit`.

use std::time::Instant;

use hashi_core::bridges::{BeamSupport, ContinuousBeam};
use hashi_core::eigen::{EigenMethod, EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{BeamSection, MassKind, assemble};
use hashi_core::interaction::{
    BeamDeck, ModalProperties, ModalQuantity, Projection, Recorder, StepSolver, TransitOptions, TransitResult,
    TransitVehicle, Traveller, simulate, simulate_recorded,
};
use hashi_core::road::{Bump, BumpShape, BumpTracks, Profile, Surface};

fn best_of(repeats: usize, mut run: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let start = Instant::now();
            run();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let repeats: usize = std::env::var("HASHI_BENCH_REPEATS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    let bridge = ContinuousBeam {
        spans: vec![50.0, 50.0, 50.0],
        section: BeamSection {
            youngs_modulus: 3.0e10,
            shear_modulus: 1.25e10,
            area: 6.0,
            second_moment_y: 4.0,
            second_moment_z: 40.0,
            torsion_constant: 6.0,
            mass_per_length: 18000.0,
            rotary_inertia_per_length: 2.0e5,
        },
        elements_per_span: 300,
        supports: vec![BeamSupport::Pin, BeamSupport::Roller, BeamSupport::Roller, BeamSupport::Roller],
        mass: MassKind::Consistent,
    }
    .build()
    .expect("valid bridge");
    let system = assemble(&bridge.model).expect("valid model");
    let positions: Vec<f64> = bridge.axis_nodes.iter().map(|n| bridge.model.position(*n)[0]).collect();
    let truck = TransitVehicle::from_assembled(
        &hashi_core::vehicle::assemble(&hashi_core::vehicle::preset("kim2003-three-axle").expect("preset"))
            .expect("assembles"),
    );
    let bumps = [
        Bump {
            start_x_m: 2.0,
            shape: BumpShape::HalfSine { height_m: 0.016, length_m: 0.78 },
            tracks: BumpTracks::All,
        },
        Bump {
            start_x_m: 75.0,
            shape: BumpShape::HalfSine { height_m: 0.01, length_m: 0.5 },
            tracks: BumpTracks::Only(0),
        },
    ];
    let road = Surface::new(Profile::flat(-150.0, 250.0, 0.01, 2).expect("profile"), &bumps, None).expect("road");
    // HASHI_BENCH_LONG_ONLY=1: only the 100,000-step, 800-mode transit, so that the process's
    // peak memory is that run's (its eigen-analysis included).
    if std::env::var("HASHI_BENCH_LONG_ONLY").is_ok_and(|v| v == "1") {
        long_transit(&bridge, &system, &positions, &truck, &road);
        return;
    }
    let start = Instant::now();
    let options =
        EigenOptions { selection: ModeSelection::Lowest(400), method: EigenMethod::Lanczos, ..Default::default() };
    let modes = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("eigen");
    let eigen_400 = start.elapsed().as_secs_f64();
    let options =
        EigenOptions { selection: ModeSelection::Lowest(200), method: EigenMethod::Lanczos, ..Default::default() };
    let eigen_200 = best_of(1, || {
        solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("eigen");
    });
    println!(
        "bridge: {} equations; eigen-analysis: 200 modes {eigen_200:.3} s, 400 modes {eigen_400:.3} s (up to {:.1} Hz)",
        system.dofs.equation_count(),
        modes.circular_frequencies().last().copied().unwrap_or(0.0) / (2.0 * std::f64::consts::PI)
    );

    let steps = 2000;
    println!("transit: {steps} steps of 1 ms; times are the best of {repeats}");
    println!(
        "{:>6} {:>7} {:>14} {:>14} {:>8} {:>16}",
        "modes", "trucks", "Woodbury s", "dense LU s", "ratio", "Woodbury us/step"
    );
    for mode_count in [50, 100, 200, 400] {
        let shapes = modes.shapes.as_ref().subcols(0, mode_count);
        let deck = BeamDeck::new(&bridge.axis_nodes, &positions, &system.dofs, shapes);
        let modal = ModalProperties {
            circular_frequencies: modes.circular_frequencies()[..mode_count].to_vec(),
            damping_ratios: vec![0.02; mode_count],
        };
        for trucks in [1, 4] {
            let traffic: Vec<Traveller> = (0..trucks)
                .map(|k| {
                    Traveller::constant(
                        truck.clone(),
                        -1.0 - 30.0 * k as f64,
                        20.0,
                        if k % 2 == 0 { 1.8 } else { -1.8 },
                    )
                })
                .collect();
            let run = |solver| {
                let options = TransitOptions { time_step: 1e-3, steps, solver, ..Default::default() };
                simulate(&deck, &modal, Some(&road), &traffic, &options).expect("transit")
            };
            let woodbury = best_of(repeats, || {
                run(StepSolver::Woodbury);
            });
            let dense = if mode_count <= 200 {
                let reference = run(StepSolver::Dense);
                let fast = run(StepSolver::Woodbury);
                let difference = reference
                    .wheel_loads
                    .iter()
                    .flatten()
                    .zip(fast.wheel_loads.iter().flatten())
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(difference < 1e-6, "the two solvers differ by {difference} N");
                Some(best_of(1, || {
                    run(StepSolver::Dense);
                }))
            } else {
                None
            };
            println!(
                "{mode_count:>6} {trucks:>7} {woodbury:>14.4} {:>14} {:>8} {:>16.1}",
                dense.map_or("-".to_string(), |d| format!("{d:.4}")),
                dense.map_or("-".to_string(), |d| format!("{:.1}x", d / woodbury)),
                woodbury / steps as f64 * 1e6
            );
        }
    }

    // One sprung mass (5 t, 2 MN/m, 20 kN s/m) at 100 modes.
    let sprung = [Traveller::constant(TransitVehicle::sprung_mass(5000.0, 2.0e6, 2.0e4), -1.0, 20.0, 0.0)];
    let deck_100 = BeamDeck::new(&bridge.axis_nodes, &positions, &system.dofs, modes.shapes.as_ref().subcols(0, 100));
    let modal_100 = ModalProperties {
        circular_frequencies: modes.circular_frequencies()[..100].to_vec(),
        damping_ratios: vec![0.02; 100],
    };
    let sprung_steps = 10_000;
    let seconds = best_of(repeats, || {
        let options = TransitOptions { time_step: 1e-3, steps: sprung_steps, ..Default::default() };
        simulate(&deck_100, &modal_100, Some(&road), &sprung, &options).expect("transit");
    });
    println!(
        "one sprung mass, 100 modes, {sprung_steps} steps: {seconds:.4} s, {:.2} us/step",
        seconds / sprung_steps as f64 * 1e6
    );

    long_transit(&bridge, &system, &positions, &truck, &road);
}

/// A 100,000-step transit of one truck at 800 modes that records ten projections, with the
/// memory its result holds and the process's peak resident memory.
fn long_transit(
    bridge: &hashi_core::bridges::BeamBridge,
    system: &hashi_core::fem::AssembledSystem,
    positions: &[f64],
    truck: &TransitVehicle,
    road: &Surface,
) {
    // 100,000 steps at 800 modes, recording ten projections.
    let options_800 =
        EigenOptions { selection: ModeSelection::Lowest(800), method: EigenMethod::Lanczos, ..Default::default() };
    let modes_800 = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options_800).expect("eigen");
    println!("800-mode eigen-analysis done; peak resident memory so far {}", peak_resident_memory());
    let deck_800 = BeamDeck::new(&bridge.axis_nodes, positions, &system.dofs, modes_800.shapes.as_ref());
    let modal_800 =
        ModalProperties { circular_frequencies: modes_800.circular_frequencies(), damping_ratios: vec![0.02; 800] };
    let projections: Vec<Projection> = (0..10)
        .map(|k| Projection {
            participation: (0..800).map(|i| modes_800.shapes[(100 * k + 7, i)]).collect(),
            quantity: if k % 2 == 0 { ModalQuantity::Displacement } else { ModalQuantity::Acceleration },
        })
        .collect();
    let long_steps = 100_000;
    let slow = [Traveller::constant(truck.clone(), -1.0, 1.5, 1.8)];
    let start = Instant::now();
    let options = TransitOptions { time_step: 1e-3, steps: long_steps, ..Default::default() };
    let result = simulate_recorded(
        &deck_800,
        &modal_800,
        Some(road),
        &slow,
        &options,
        Recorder::Projections(&projections),
        &mut |_| std::ops::ControlFlow::Continue(()),
    )
    .expect("transit");
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "800 modes, {long_steps} steps, 10 projections: {seconds:.2} s ({:.1} us/step); result holds {:.1} MB \
         (the full modal histories would be {:.1} MB); peak resident memory of this process {}",
        seconds / long_steps as f64 * 1e6,
        result_bytes(&result) as f64 / 1e6,
        3.0 * (long_steps + 1) as f64 * 800.0 * 8.0 / 1e6,
        peak_resident_memory()
    );
}

/// Bytes of history a transit result holds.
fn result_bytes(result: &TransitResult) -> usize {
    let vectors = [&result.times, &result.modal_displacements, &result.modal_velocities, &result.modal_accelerations];
    let nested = [
        &result.vehicle_displacements,
        &result.vehicle_velocities,
        &result.vehicle_accelerations,
        &result.wheel_loads,
        &result.projections,
    ];
    8 * (vectors.iter().map(|v| v.capacity()).sum::<usize>()
        + nested.iter().map(|list| list.iter().map(|v| v.capacity()).sum::<usize>()).sum::<usize>())
}

/// VmHWM from /proc/self/status (Linux), or "unknown".
fn peak_resident_memory() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|status| {
            status
                .lines()
                .find(|line| line.starts_with("VmHWM"))
                .map(|line| line.trim_start_matches("VmHWM:").trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string())
}
