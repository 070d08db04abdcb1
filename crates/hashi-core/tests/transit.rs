//! Verification of the coupled transit (FE beam → modes → contact → Newmark with Woodbury)
//! against independent references: Frýba's moving-force series and a sprung mass crossing a
//! simply supported beam integrated by Runge-Kutta in the beam's continuous modes.
#![allow(clippy::unwrap_used)]

mod common;

use hashi_core::analytical::{SimplySupportedBeam, SprungMassCrossing};
use hashi_core::bridges::BeamSupport;
use hashi_core::eigen::{EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{Dof, MassKind, assemble};
use hashi_core::interaction::{BeamDeck, ModalProperties, TransitOptions, TransitVehicle, Traveller, simulate};
use hashi_core::road::{Bump, BumpShape, BumpTracks, Profile, Surface};
use nalgebra::{DMatrix, DVector};

const SPAN: f64 = 30.0;

/// The test bridge: 30 m simply supported, E I = 4.2e9 N m², m = 800 kg/m (f1 = 4.00 Hz),
/// 60 consistent-mass elements; all modes below `cut_hz` with damping ratio `damping`.
struct Bridge {
    deck: BeamDeck,
    modal: ModalProperties,
    /// Modal participation of the mid-span vertical displacement.
    midspan: Vec<f64>,
    beam: SimplySupportedBeam,
    vertical_modes: usize,
}

fn bridge(cut_hz: f64, damping: f64) -> Bridge {
    let generated =
        common::beam_bridge(vec![SPAN], 60, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent)
            .build()
            .unwrap();
    let system = assemble(&generated.model).unwrap();
    let options = EigenOptions { selection: ModeSelection::UpToFrequency(cut_hz), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let positions: Vec<f64> = generated.axis_nodes.iter().map(|n| generated.model.position(*n)[0]).collect();
    let deck = BeamDeck::new(&generated.axis_nodes, &positions, &system.dofs, solution.shapes.as_ref());
    let middle = generated.axis_nodes[30];
    let midspan = (0..solution.count())
        .map(|mode| {
            system
                .dofs
                .expansion(middle, Dof::TranslationZ)
                .iter()
                .map(|(eq, c)| c * solution.shapes[(*eq, mode)])
                .sum()
        })
        .collect();
    let section = common::section();
    let beam = SimplySupportedBeam {
        length: SPAN,
        flexural_rigidity: section.youngs_modulus * section.second_moment_y,
        mass_per_length: section.mass_per_length,
        damping_ratio: damping,
    };
    let vertical_modes =
        (1..).take_while(|n| beam.circular_frequency(*n) / (2.0 * std::f64::consts::PI) < cut_hz).count();
    Bridge {
        deck,
        modal: ModalProperties {
            circular_frequencies: solution.circular_frequencies(),
            damping_ratios: vec![damping; solution.count()],
        },
        midspan,
        beam,
        vertical_modes,
    }
}

/// Frýba (1972/1999), §1.3: a constant force P crossing a simply supported beam. Goal: the
/// transit's mid-span deflection history equals the modal series (same modes, exact damped
/// modal responses) while the force is on the span, across the speed parameter
/// α = v / (2 f1 L) = 0.1 … 1 (including the resonant range α ≈ 0.5–0.7), undamped and with
/// 2 % damping. Parameters: P = 100 kN, modes below 150 Hz (6 vertical), Δt = T_cross / 2000.
/// Tolerance: 1e-3 of the static deflection P L³/(48 EI) at every instant, which bounds the
/// Newmark period error of the highest mode kept, (ω6 Δt)²/12 ≤ 1e-3 weighted by its 1/n⁴ share,
/// and the FE frequency error (1e-7); measured errors are printed.
///
/// ```text
///        P → v
///   ─────▼──────────────────────
///   △                          ○
/// ```
#[test]
fn fryba_moving_force_on_a_simply_supported_beam() {
    for damping in [0.0, 0.02] {
        let bridge = bridge(150.0, damping);
        let static_midspan = 1e5 * SPAN.powi(3) / (48.0 * bridge.beam.flexural_rigidity);
        let f1 = bridge.beam.circular_frequency(1) / (2.0 * std::f64::consts::PI);
        for alpha in [0.1, 0.3, 0.5, 0.7, 1.0] {
            let speed = alpha * 2.0 * f1 * SPAN;
            let crossing = SPAN / speed;
            let steps = 2000;
            let options = TransitOptions { time_step: crossing / steps as f64, steps, ..Default::default() };
            let traffic = [Traveller::constant(TransitVehicle::moving_force(1e5), 0.0, speed, 0.0)];
            let result = simulate(&bridge.deck, &bridge.modal, None, &traffic, &options).unwrap();
            let computed = result.superpose(&bridge.midspan, 0);
            let mut worst: f64 = 0.0;
            let mut peak_computed: f64 = 0.0;
            let mut peak_exact: f64 = 0.0;
            for (step, time) in result.times.iter().enumerate() {
                let exact = bridge.beam.moving_force_deflection(1e5, speed, SPAN / 2.0, *time, bridge.vertical_modes);
                assert!(exact.is_finite() && computed[step].is_finite());
                worst = worst.max((-computed[step] - exact).abs());
                peak_computed = peak_computed.max(-computed[step]);
                peak_exact = peak_exact.max(exact);
            }
            println!(
                "h = {damping}, alpha = {alpha}: DAF {:.5} (series {:.5}), largest error {:.2e} of static",
                peak_computed / static_midspan,
                peak_exact / static_midspan,
                worst / static_midspan
            );
            assert!(worst < 1e-3 * static_midspan, "alpha {alpha}: error {:.2e} of static", worst / static_midspan);
        }
    }
}

fn sprung_mass() -> TransitVehicle {
    TransitVehicle {
        mass: DMatrix::from_element(1, 1, 5000.0),
        // The only spring and dashpot are the contact ("tyre") ones: no internal suspension.
        damping: DMatrix::zeros(1, 1),
        stiffness: DMatrix::zeros(1, 1),
        tyres: vec![hashi_core::interaction::TransitTyre {
            displacement_map: DVector::from_element(1, 1.0),
            stiffness: 2e6,
            damping: 2e4,
            static_load: 5000.0 * 9.81,
            longitudinal_position: 0.0,
            lateral_position: 0.0,
            track: 0,
        }],
    }
}

/// A sprung mass crossing a simply supported beam, against the reference of
/// `analytical::SprungMassCrossing` (the beam's continuous sine modes and the mass integrated
/// together by fourth-order Runge-Kutta at Δt = 1e-5 s, with convective terms; independent of
/// the finite elements, Newmark and Woodbury). The mass: M = 5 t on k = 2 MN/m, c = 20 kN s/m
/// (3.2 Hz, 10 % damping), v = 20 m/s; bridge damping 2 %, modes below 150 Hz. Cases: smooth
/// road, and a 20 mm × 1 m half-sine bump at x = 10 m (a road Surface shared by both solvers).
/// Goal: mid-span deflection and contact force histories. Tolerance: 1e-3 of the static
/// deflection / static load at every instant. Newmark at Δt = 1e-4 s: on the smooth road the
/// error is 5e-7; on the bump it is 6e-4, set by the road's piecewise-linear sampling (5 mm,
/// slope discontinuous at every sample, 2 mm of travel per step): it was 1.6e-3 at Δt = 2e-4 s,
/// i.e. it falls with Δt at close to second order, so it is time discretisation of a kinked
/// input, not a coupling error.
#[test]
fn sprung_mass_crossing_matches_the_runge_kutta_reference() {
    let bridge = bridge(150.0, 0.02);
    let static_midspan = 5000.0 * 9.81 * SPAN.powi(3) / (48.0 * bridge.beam.flexural_rigidity);
    for bump in [false, true] {
        let bumps = if bump {
            vec![Bump {
                start_x_m: 10.0,
                shape: BumpShape::HalfSine { height_m: 0.02, length_m: 1.0 },
                tracks: BumpTracks::All,
            }]
        } else {
            Vec::new()
        };
        let surface = Surface::new(Profile::flat(-5.0, 40.0, 0.005, 1).unwrap(), &bumps, None).unwrap();
        let speed = 20.0;
        let dt = 1e-4;
        let steps = (SPAN / speed / dt).round() as usize;
        let options = TransitOptions { time_step: dt, steps, ..Default::default() };
        let traffic = [Traveller::constant(sprung_mass(), 0.0, speed, 0.0)];
        let result = simulate(&bridge.deck, &bridge.modal, Some(&surface), &traffic, &options).unwrap();
        let computed = result.superpose(&bridge.midspan, 0);
        let reference =
            SprungMassCrossing { beam: bridge.beam, mass: 5000.0, stiffness: 2e6, damping: 2e4, speed, gravity: 9.81 }
                .integrate(bridge.vertical_modes, 1e-5, 20, &|x| surface.elevation(0, x).unwrap(), &|x| {
                    surface.slope(0, x).unwrap()
                });
        let mut worst_deflection: f64 = 0.0;
        let mut worst_force: f64 = 0.0;
        for (index, time) in reference.times.iter().enumerate() {
            let step = (time / dt).round() as usize;
            if step >= result.times.len() {
                break;
            }
            assert!((result.times[step] - time).abs() < 1e-9);
            worst_deflection = worst_deflection.max((-computed[step] - reference.midspan_deflection[index]).abs());
            worst_force = worst_force.max((result.wheel_loads[0][step] - reference.contact_force[index]).abs());
        }
        let peak_force = reference.contact_force.iter().copied().fold(0.0, f64::max);
        println!(
            "bump {bump}: deflection error {:.2e} of static, force error {:.2e} of static (peak force / static {:.3})",
            worst_deflection / static_midspan,
            worst_force / (5000.0 * 9.81),
            peak_force / (5000.0 * 9.81)
        );
        assert!(worst_deflection < 1e-3 * static_midspan);
        assert!(worst_force < 1e-3 * 5000.0 * 9.81);
    }
}

/// Second-order convergence of Newmark's average-acceleration rule: the moving-force error
/// against the series drops by 4 per halving of Δt (α = 0.5, undamped, modes below 40 Hz so
/// that the series and the FE modes agree to 1e-7 and time discretisation dominates).
/// Tolerance: observed order within 0.2 of 2.
#[test]
fn newmark_average_acceleration_converges_at_second_order() {
    let bridge = bridge(40.0, 0.0);
    let f1 = bridge.beam.circular_frequency(1) / (2.0 * std::f64::consts::PI);
    let speed = 0.5 * 2.0 * f1 * SPAN;
    let crossing = SPAN / speed;
    let errors: Vec<f64> = [100, 200, 400]
        .iter()
        .map(|steps| {
            let options = TransitOptions { time_step: crossing / *steps as f64, steps: *steps, ..Default::default() };
            let traffic = [Traveller::constant(TransitVehicle::moving_force(1e5), 0.0, speed, 0.0)];
            let result = simulate(&bridge.deck, &bridge.modal, None, &traffic, &options).unwrap();
            let computed = result.superpose(&bridge.midspan, 0);
            result
                .times
                .iter()
                .enumerate()
                .map(|(step, time)| {
                    (-computed[step]
                        - bridge.beam.moving_force_deflection(1e5, speed, SPAN / 2.0, *time, bridge.vertical_modes))
                    .abs()
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|pair| (pair[0] / pair[1]).log2()).collect();
    println!("errors {errors:?}, orders {orders:?}");
    for order in orders {
        assert!((order - 2.0).abs() < 0.2, "{order}");
    }
}

/// Roark (8th ed.), Table 8.1 case 1e: the mid-span deflection of a simply supported beam under
/// a point load P at a ≤ L/2 is P a (3 L² − 4 a²) / (48 EI). Goal: the influence field by
/// reciprocity (K u = ψ at mid-span, read with ψ at the load) reproduces this influence line,
/// at nodes and inside elements (a = 7.25 m is an element midpoint): the deflection under a
/// nodal point load is piecewise cubic, which the Hermite interpolation holds exactly.
/// Tolerance 1e-9 relative (round-off).
#[test]
fn roark_influence_line_of_midspan_deflection() {
    let generated =
        common::beam_bridge(vec![SPAN], 60, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent)
            .build()
            .unwrap();
    let system = assemble(&generated.model).unwrap();
    let options = EigenOptions { selection: ModeSelection::Lowest(4), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let positions: Vec<f64> = generated.axis_nodes.iter().map(|n| generated.model.position(*n)[0]).collect();
    let deck = BeamDeck::new(&generated.axis_nodes, &positions, &system.dofs, solution.shapes.as_ref());
    let factor = hashi_core::interaction::stiffness_factor(&system).unwrap();
    let output = deck.distribution(SPAN / 2.0, 0.0).unwrap();
    let field = hashi_core::interaction::InfluenceField::new(&factor, &output);
    let ei = common::section().youngs_modulus * common::section().second_moment_y;
    for a in [0.0, 3.0, 7.25, 10.0, 15.0] {
        let exact = -(a * (3.0 * SPAN * SPAN - 4.0 * a * a)) / (48.0 * ei);
        let computed = field.unit_load_response(&deck, a, 0.0);
        assert!((computed - exact).abs() <= 1e-9 * exact.abs().max(1e-12), "a = {a}: {computed} vs {exact}");
    }
    assert_eq!(field.unit_load_response(&deck, -1.0, 0.0), 0.0);
}
