//! The parametric girder-bridge generator (issue 7): a "3-D plane" model (deck shells, eccentric
//! girder beams) against the closed-form frequency of the equivalent composite beam, the
//! stiffness check of generated models, and typed errors naming the field at fault.
#![allow(clippy::unwrap_used)]

mod common;

use common::relative;
use hashi_core::bridges::{
    Bearing, Brackets, CrossBeams, Deck, EndBlockKind, EndBlocks, Fidelity, GirderBridge, Girders, Material,
    MeshDensity, OutputPoint, Pavement, PlateGirderSection, Rail, RailSection, Stiffeners, Stringer,
};
use hashi_core::eigen::{EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{AssembledSystem, Dof, DofSet, MassKind, assemble, check_connectivity, check_stiffness};
use hashi_core::modal::{ModeLabel, energy_shares, label_mode};

const STEEL: Material = Material { youngs_modulus: 2.0e11, poisson_ratio: 0.3, density: 7850.0 };
const CONCRETE: Material = Material { youngs_modulus: 3.0e10, poisson_ratio: 0.2, density: 2500.0 };

fn plate_girder() -> PlateGirderSection {
    PlateGirderSection {
        web_height: 2.0,
        web_thickness: 0.012,
        top_flange_width: 0.4,
        top_flange_thickness: 0.025,
        bottom_flange_width: 0.5,
        bottom_flange_thickness: 0.035,
    }
}

/// A simply supported 40 m span, two girders 5 m apart, an 8 m wide 0.22 m deck, no cross
/// beams, pin at x = 0 and roller at x = 40 m under every girder; mesh 1 m × 0.5 m.
fn simply_supported_two_girder() -> GirderBridge {
    GirderBridge {
        spans: vec![40.0],
        steel: STEEL,
        concrete: CONCRETE,
        deck: Deck { width: 8.0, thickness: 0.22, end_thickening: None, pavement: None, additional_mass_per_area: 0.0 },
        girders: Girders {
            positions_y: vec![-2.5, 2.5],
            sections: vec![plate_girder()],
            additional_mass_per_length: 0.0,
            stiffeners: None,
        },
        cross_beams: Vec::new(),
        rails: Vec::new(),
        brackets: Vec::new(),
        stringers: Vec::new(),
        end_blocks: EndBlocks { kind: EndBlockKind::None, thickness: 0.0 },
        bearings: vec![Bearing::Pin, Bearing::Roller],
        carriageway: None,
        mesh: MeshDensity { element_length: 1.0, element_width: 0.5, web_elements: 4 },
        mass: MassKind::Consistent,
        fidelity: Fidelity::Plane,
        output_points: Vec::new(),
    }
}

/// Flexural rigidity (N m²) of the composite section: the full deck width (E_c b t) and the
/// girders (E_s), about their common neutral axis; the deck mid-surface is z = 0 and the steel
/// centroid is t/2 + c below it.
fn composite_flexural_rigidity(bridge: &GirderBridge) -> f64 {
    let deck = &bridge.deck;
    let girder = bridge.girders.sections[0];
    let count = bridge.girders.positions_y.len() as f64;
    let deck_axial = bridge.concrete.youngs_modulus * deck.width * deck.thickness;
    let steel_axial = count * bridge.steel.youngs_modulus * girder.area();
    let steel_z = -(deck.thickness / 2.0 + girder.centroid_depth());
    let neutral = steel_axial * steel_z / (deck_axial + steel_axial);
    bridge.concrete.youngs_modulus * deck.width * deck.thickness.powi(3) / 12.0
        + deck_axial * neutral.powi(2)
        + count * bridge.steel.youngs_modulus * girder.second_moment_vertical()
        + steel_axial * (steel_z - neutral).powi(2)
}

/// Timoshenko's shear factor on the first simply supported bending frequency,
/// 1 / √(1 + π² EI / (L² G A_w)), with the webs' clear area A_w = n h_w t_w carrying the shear
/// (first-order shear deformation of a beam in its first sine mode; rotary inertia left out).
fn web_shear_factor(bridge: &GirderBridge) -> f64 {
    let girder = bridge.girders.sections[0];
    let count = bridge.girders.positions_y.len() as f64;
    let shear_rigidity = bridge.steel.shear_modulus() * count * girder.web_height * girder.web_thickness;
    let length = bridge.length();
    let parameter =
        std::f64::consts::PI.powi(2) * composite_flexural_rigidity(bridge) / (length * length * shear_rigidity);
    1.0 / (1.0 + parameter).sqrt()
}

fn lowest_modes(system: &AssembledSystem, count: usize) -> (Vec<f64>, Vec<ModeLabel>) {
    let options = EigenOptions { selection: ModeSelection::Lowest(count), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let labels = (0..solution.count())
        .map(|mode| {
            let shape: Vec<f64> = (0..solution.shapes.nrows()).map(|row| solution.shapes[(row, mode)]).collect();
            label_mode(system, &shape)
        })
        .collect();
    (solution.frequencies_hz(), labels)
}

/// Source: Euler-Bernoulli simply supported beam, f₁ = (π / 2L²) √(EI / m) (Blevins 1979,
/// *Formulas for Natural Frequency and Mode Shape*, table 8-1 case 5).
/// Goal: the plane model (deck shells + girders on rigid offsets) has the first vertical
/// bending frequency of its composite beam.
/// Parameters: L = 40 m; two girders 5 m apart (web 2000 × 12 mm, flanges 400 × 25 and
/// 500 × 35 mm, E_s = 200 GPa, 7850 kg/m³); deck 8 m × 0.22 m (E_c = 30 GPa, ν = 0.2,
/// 2500 kg/m³); mesh 1 m × 0.5 m; EI from the full deck width, m = the model's total mass / L.
/// Supports: rollers under both ends' bottom flanges and ux held at the girders' mid-span deck
/// nodes. (With a pin under the bottom flange, 1.9 m below the neutral axis, the end rotation
/// swings the whole bridge along x, adding 2 (π d / L)² ≈ 4 % to the kinetic energy; that is real
/// bearing physics, not the closed form's beam, so it is held out of this comparison.)
/// Tolerance 2 %: the closed form ignores shear lag in the deck (b/L = 0.2, a fraction of a
/// per cent in the first mode), the deck's Poisson coupling and anticlastic plate bending (the
/// deck's own bending is 1 % of EI), the longitudinal inertia of the section rotating about its
/// neutral axis ((π r / L)² ≈ 0.3 %) and the shell/beam discretisation (40 elements per span).
#[test]
fn blevins_simply_supported_composite_girder_bridge_first_bending() {
    let bridge = simply_supported_two_girder();
    let mut generated = bridge.build().unwrap();
    // The pins at x = 0 become rollers; ux is held at mid-span instead.
    for support in &mut generated.model.supports {
        if generated.bearing_nodes[0].contains(&support.node) {
            support.fixed = DofSet([false, true, true, false, false, false]);
        }
    }
    for name in ["G1-mid", "G2-mid"] {
        let node = generated.output_point(name).unwrap();
        generated.model.add_support(node, DofSet::of(&[Dof::TranslationX]));
    }
    check_connectivity(&generated.model).unwrap();
    let system = assemble(&generated.model).unwrap();
    check_stiffness(&system).unwrap();
    let length = bridge.length();
    let mass_per_length = generated.model.total_mass() / length;
    let expected = std::f64::consts::PI / (2.0 * length * length)
        * (composite_flexural_rigidity(&bridge) / mass_per_length).sqrt();
    let (frequencies, labels) = lowest_modes(&system, 6);
    let first_bending = labels.iter().position(|label| *label == ModeLabel::VerticalBending).unwrap();
    let error = relative(frequencies[first_bending], expected);
    eprintln!(
        "first vertical bending {:.4} Hz (mode {}), closed form {expected:.4} Hz, error {:.3} %; modes {frequencies:?} {labels:?}",
        frequencies[first_bending],
        first_bending + 1,
        100.0 * error
    );
    assert!(error < 0.02, "first bending {} Hz vs closed form {expected} Hz", frequencies[first_bending]);
}

/// Goal: the model's total mass equals the hand sum of its parts (deck concrete, pavement over
/// the carriageway, steel girders with added mass, cross beams).
/// Parameters: the 40 m bridge above with a 0.08 m × 2300 kg/m³ pavement on a 7 m carriageway,
/// 150 kg/m added to each girder and three cross beams (web 1000 × 10 mm, flanges 250 × 16 mm)
/// between the girders at 0, 20 and 40 m. Tolerance 1e-9 (exact sums, rounding only).
#[test]
fn girder_bridge_total_mass_is_the_sum_of_its_parts() {
    let mut bridge = simply_supported_two_girder();
    bridge.deck.pavement = Some(Pavement { thickness: 0.08, density: 2300.0 });
    bridge.carriageway = Some([-3.5, 3.5]);
    bridge.girders.additional_mass_per_length = 150.0;
    let cross = PlateGirderSection {
        web_height: 1.0,
        web_thickness: 0.010,
        top_flange_width: 0.25,
        top_flange_thickness: 0.016,
        bottom_flange_width: 0.25,
        bottom_flange_thickness: 0.016,
    };
    bridge.cross_beams = vec![CrossBeams {
        positions_x: vec![0.0, 20.0, 40.0],
        section: cross,
        top_below_deck: 0.1,
        additional_mass_per_length: 0.0,
    }];
    let generated = bridge.build().unwrap();
    let length = 40.0;
    let expected = length * (8.0 * 0.22 * 2500.0 + 7.0 * 0.08 * 2300.0)
        + 2.0 * length * (7850.0 * plate_girder().area() + 150.0)
        + 3.0 * 5.0 * 7850.0 * cross.area();
    let total = generated.model.total_mass();
    assert!(relative(total, expected) < 1e-9, "total mass {total} kg vs {expected} kg");
    assert_eq!(generated.carriageway, [-3.5, 3.5]);
}

/// Goal: a two-span bridge on elastomeric bearings (six springs per bearing, the source's
/// double node; Kim 2003 Table 5-2 translational springs, no rotational springs) with cross
/// beams has no mechanism and no unconnected part, and its named output points resolve to
/// nodes at the stated places. Parameters: 2 × 30 m, the two-girder section above.
#[test]
fn kim2003_table5_2_elastomeric_two_span_has_no_mechanism() {
    let mut bridge = simply_supported_two_girder();
    bridge.spans = vec![30.0, 30.0];
    bridge.mesh = MeshDensity { element_length: 2.0, element_width: 1.0, web_elements: 4 };
    let springs = |kx: f64, ky: f64, kz: f64| Bearing::Elastomeric { stiffness: [kx, ky, kz, 0.0, 0.0, 0.0] };
    bridge.bearings = vec![
        springs(4.4718e5, 6.4332e5, 1.4834e9),
        springs(9.8067e5, 7.3746e5, 1.0564e10),
        springs(4.4718e5, 6.0409e5, 5.5547e9),
    ];
    bridge.cross_beams = vec![CrossBeams {
        positions_x: vec![0.0, 15.0, 30.0, 45.0, 60.0],
        section: plate_girder(),
        top_below_deck: 0.0,
        additional_mass_per_length: 0.0,
    }];
    bridge.output_points = vec![OutputPoint { name: "H1".into(), x: 15.0, y: -2.5, height: -1.2 }];
    let generated = bridge.build().unwrap();
    check_connectivity(&generated.model).unwrap();
    let system = assemble(&generated.model).unwrap();
    check_stiffness(&system).unwrap();
    let h1 = generated.output_point("H1").unwrap();
    assert_eq!(generated.model.position(h1), [15.0, -2.5, -1.2]);
    let mid = generated.output_point("G2-span2-mid").unwrap();
    assert_eq!(generated.model.position(mid), [45.0, 2.5, 0.0]);
    let bearing = generated.output_point("G1-bearing3").unwrap();
    assert!((generated.model.position(bearing)[2] + (0.11 + plate_girder().depth())).abs() < 1e-12);
    assert_eq!(generated.deck_element_nodes().len(), generated.deck_shells.len());
    assert!(generated.check_wheel_path("lane.y", 3.9).is_ok());
    assert_eq!(generated.check_wheel_path("lane.y", 4.5).unwrap_err().field, "lane.y");
}

/// Goal: bad input gives a typed error naming the field: overlapping girders, a girder outside
/// the deck, an elastomeric bearing with no stiffness, a non-positive plate dimension, a wrong
/// number of bearing lines, a carriageway off the deck.
#[test]
fn girder_bridge_bad_input_names_the_field() {
    let field = |edit: &dyn Fn(&mut GirderBridge)| {
        let mut bridge = simply_supported_two_girder();
        edit(&mut bridge);
        bridge.build().unwrap_err().field
    };
    assert_eq!(field(&|b| b.girders.positions_y = vec![-0.2, 0.2]), "girders.positions_y[1]");
    assert_eq!(field(&|b| b.girders.positions_y = vec![-2.5, 3.9]), "girders.positions_y[1]");
    assert_eq!(field(&|b| b.bearings[1] = Bearing::Elastomeric { stiffness: [0.0; 6] }), "bearings[1].stiffness");
    assert_eq!(field(&|b| b.girders.sections[0].web_thickness = 0.0), "girders.sections[0].web_thickness");
    assert_eq!(field(&|b| b.deck.thickness = f64::NAN), "deck.thickness");
    assert_eq!(field(&|b| b.bearings.push(Bearing::Pin)), "bearings");
    assert_eq!(field(&|b| b.bearings = vec![Bearing::Roller, Bearing::Roller]), "bearings");
    assert_eq!(field(&|b| b.carriageway = Some([-5.0, 3.0])), "carriageway");
    assert_eq!(field(&|b| b.girders.sections.push(plate_girder())), "girders.sections");
    let message = simply_supported_two_girder();
    let mut overlapping = message.clone();
    overlapping.girders.positions_y = vec![-0.2, 0.2];
    let error = overlapping.build().unwrap_err();
    assert!(error.message.contains("overlaps G1"), "{error}");
}

/// Deck uz at the mid-span deck nodes of G1 and G2, and the largest deck uz, of one mode shape.
fn girder_deflections(
    generated: &hashi_core::bridges::GirderBridgeModel,
    system: &AssembledSystem,
    shape: &[f64],
) -> ([f64; 2], f64) {
    let uz = |node| -> f64 {
        system.dofs.expansion(node, Dof::TranslationZ).iter().map(|(equation, c)| c * shape[*equation]).sum()
    };
    let g1 = uz(generated.output_point("G1-mid").unwrap());
    let g2 = uz(generated.output_point("G2-mid").unwrap());
    let largest = generated.deck_nodes.iter().flatten().map(|node| uz(*node).abs()).fold(0.0, f64::max);
    ([g1, g2], largest)
}

/// Frequencies (Hz) of the lowest `count` modes, with the index of the first vertical bending
/// mode (both girders' mid-span deck nodes move together, by more than 30 % of the largest deck
/// deflection) and of the first torsion mode (they move in opposite senses).
fn bending_and_torsion(
    generated: &hashi_core::bridges::GirderBridgeModel,
    system: &AssembledSystem,
    count: usize,
) -> (Vec<f64>, Option<usize>, Option<usize>) {
    let options = EigenOptions { selection: ModeSelection::Lowest(count), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let (mut bending, mut torsion) = (None, None);
    for mode in 0..solution.count() {
        let shape: Vec<f64> = (0..solution.shapes.nrows()).map(|row| solution.shapes[(row, mode)]).collect();
        let ([g1, g2], largest) = girder_deflections(generated, system, &shape);
        if (g1.abs() + g2.abs()) / 2.0 < 0.3 * largest || energy_shares(system, &shape)[2] < 0.5 {
            continue;
        }
        let symmetry = g1 * g2 / (g1.abs() * g2.abs()).max(f64::MIN_POSITIVE);
        let balance = g1.abs().min(g2.abs()) / g1.abs().max(g2.abs());
        if symmetry > 0.0 && balance > 0.8 && bending.is_none() {
            bending = Some(mode);
        }
        if symmetry < 0.0 && balance > 0.8 && torsion.is_none() {
            torsion = Some(mode);
        }
    }
    (solution.frequencies_hz(), bending, torsion)
}

/// The 40 m two-girder bridge in full fidelity: 2 m elements along x, 4 web elements.
fn full_two_girder() -> GirderBridge {
    let mut bridge = simply_supported_two_girder();
    bridge.fidelity = Fidelity::Full;
    bridge.mesh = MeshDensity { element_length: 2.0, element_width: 0.5, web_elements: 4 };
    bridge
}

/// Source: simply supported beam, f₁ = (π / 2L²) √(EI / m) (Blevins 1979, table 8-1 case 5),
/// times Timoshenko's shear factor 1 / √(1 + π² EI / (L² G A_w)) (Timoshenko 1921; the webs
/// carry the shear).
/// Goal: the full model (deck, webs and flanges all shells, top flange on rigid links at its
/// real eccentricity) has the first vertical bending frequency of its composite Timoshenko
/// beam. Unlike the plane model's Euler-Bernoulli beams, its web shells deform in shear:
/// π² EI / (L² G A_w) = 0.065 here, a factor 0.969 on the frequency.
/// Parameters: the 40 m bridge of `simply_supported_two_girder` (web 2000 × 12 mm, flanges
/// 400 × 25 and 500 × 35 mm, deck 8 m × 0.22 m), full fidelity, 2 m × 0.5 m deck mesh, 4 web
/// elements, no cross beams or stiffeners; supports as in the plane test (rollers under the
/// bottom flanges, ux held at the mid-span deck nodes over the girders).
/// Tolerance 2 %, as the plane test (shear lag, Poisson coupling, rotary inertia,
/// discretisation with 20 elements per span); the web panel modelled between the flanges'
/// mid-planes is 1.5 % taller than the clear web, a fraction of a per cent on EI. Measured:
/// 2.5964 Hz against 2.5948 Hz (+0.06 %); against the Euler-Bernoulli form alone it is −3.0 %.
#[test]
fn blevins_full_fidelity_composite_girder_bridge_first_bending() {
    let bridge = full_two_girder();
    let mut generated = bridge.build().unwrap();
    for support in &mut generated.model.supports {
        if generated.bearing_nodes[0].contains(&support.node) {
            support.fixed = DofSet([false, true, true, false, false, false]);
        }
    }
    for name in ["G1-mid", "G2-mid"] {
        let node = generated.output_point(name).unwrap();
        generated.model.add_support(node, DofSet::of(&[Dof::TranslationX]));
    }
    check_connectivity(&generated.model).unwrap();
    let system = assemble(&generated.model).unwrap();
    check_stiffness(&system).unwrap();
    let length = bridge.length();
    let mass_per_length = generated.model.total_mass() / length;
    let expected = std::f64::consts::PI / (2.0 * length * length)
        * (composite_flexural_rigidity(&bridge) / mass_per_length).sqrt()
        * web_shear_factor(&bridge);
    let (frequencies, bending, torsion) = bending_and_torsion(&generated, &system, 8);
    let bending = bending.unwrap();
    let error = relative(frequencies[bending], expected);
    eprintln!(
        "full fidelity: first vertical bending {:.4} Hz (mode {}), closed form {expected:.4} Hz, error {:.3} %; first torsion mode {torsion:?}; modes {frequencies:?}",
        frequencies[bending],
        bending + 1,
        100.0 * error
    );
    assert!(error < 0.02, "first bending {} Hz vs closed form {expected} Hz", frequencies[bending]);
}

/// Source: Kim (2003) section 5.x compares its "3-D plane" and "full 3-D" models of one bridge;
/// the expected ratio of their first bending frequencies is Timoshenko's shear factor
/// 1 / √(1 + π² EI / (L² G A_w)) (the plane model's girders are Euler-Bernoulli beams, the full
/// model's webs are shells that deform in shear).
/// Goal: the two fidelities of one bridge have the same mass and first vertical bending
/// frequencies in that ratio.
/// Parameters: the 40 m two-girder bridge, pin / roller under the bottom flanges as built, cross
/// beams at 0, 20 and 40 m (web 1000 × 10 mm, flanges 250 × 16 mm, 0.2 m below the soffit),
/// stiffener pairs 180 × 16 mm there, 0.3 × 0.9 m parapets at y = ±3.85 m; plane mesh
/// 2 m × 0.5 m, full mesh the same grid plus the top flanges' edge lines, 4 web elements. EI in
/// the factor is that of deck + girders (the parapets left out, 0.969).
/// Tolerance 2 % on the ratio: the parapets differ (beams on offsets in the plane model, walls
/// of shells from the deck's mid-surface, overlapping the deck's upper half, in the full one)
/// and the factor leaves them out; the cross beams hang from the webs in one model and from
/// the deck in the other. Measured: full / plane = 0.980 (2.5878 / 2.6405 Hz) against 0.969.
#[test]
fn kim2003_plane_and_full_fidelity_first_bending_agree() {
    let mut plane = simply_supported_two_girder();
    plane.mesh = MeshDensity { element_length: 2.0, element_width: 0.5, web_elements: 4 };
    plane.cross_beams = vec![CrossBeams {
        positions_x: vec![0.0, 20.0, 40.0],
        section: PlateGirderSection {
            web_height: 1.0,
            web_thickness: 0.010,
            top_flange_width: 0.25,
            top_flange_thickness: 0.016,
            bottom_flange_width: 0.25,
            bottom_flange_thickness: 0.016,
        },
        top_below_deck: 0.2,
        additional_mass_per_length: 0.0,
    }];
    plane.girders.stiffeners = Some(STIFFENERS);
    plane.rails = [-3.85, 3.85]
        .iter()
        .map(|y| Rail { y: *y, section: RailSection::Rectangle { width: 0.3, height: 0.9 } })
        .collect();
    let mut full = plane.clone();
    full.fidelity = Fidelity::Full;
    let mut results = Vec::new();
    for bridge in [&plane, &full] {
        let generated = bridge.build().unwrap();
        check_connectivity(&generated.model).unwrap();
        let system = assemble(&generated.model).unwrap();
        check_stiffness(&system).unwrap();
        let (frequencies, bending, torsion) = bending_and_torsion(&generated, &system, 10);
        let bending = bending.unwrap();
        eprintln!(
            "{:?}: {} nodes, {} equations, total mass {:.1} kg, first bending {:.4} Hz (mode {}), first torsion {:?} Hz; modes {frequencies:?}",
            bridge.fidelity,
            generated.model.node_count(),
            system.dofs.equation_count(),
            generated.model.total_mass(),
            frequencies[bending],
            bending + 1,
            torsion.map(|mode| frequencies[mode])
        );
        results.push((frequencies[bending], generated.model.total_mass()));
    }
    assert!(relative(results[1].1, results[0].1) < 1e-9, "the two fidelities' masses differ: {results:?}");
    let ratio = results[1].0 / results[0].0;
    let expected = web_shear_factor(&plane);
    eprintln!("full / plane first bending {ratio:.4}, Timoshenko factor {expected:.4}");
    assert!(
        (ratio - expected).abs() < 0.02,
        "plane {} Hz vs full {} Hz: ratio {ratio}, expected {expected}",
        results[0].0,
        results[1].0
    );
}

/// Stiffener pairs 180 × 16 mm each side of the web.
const STIFFENERS: Stiffeners = Stiffeners { width: 0.18, thickness: 0.016 };

fn cross_beam_section() -> PlateGirderSection {
    PlateGirderSection {
        web_height: 1.0,
        web_thickness: 0.010,
        top_flange_width: 0.25,
        top_flange_thickness: 0.016,
        bottom_flange_width: 0.25,
        bottom_flange_thickness: 0.016,
    }
}

fn bracket_section() -> PlateGirderSection {
    PlateGirderSection {
        web_height: 0.6,
        web_thickness: 0.010,
        top_flange_width: 0.2,
        top_flange_thickness: 0.012,
        bottom_flange_width: 0.2,
        bottom_flange_thickness: 0.012,
    }
}

fn stringer_section() -> PlateGirderSection {
    PlateGirderSection {
        web_height: 0.4,
        web_thickness: 0.009,
        top_flange_width: 0.15,
        top_flange_thickness: 0.012,
        bottom_flange_width: 0.15,
        bottom_flange_thickness: 0.012,
    }
}

/// A bridge with every member: a `length` m single span, 10 m wide deck (cantilevers of 2.5 m
/// beyond girders at ±2.5 m) on brackets with tips at ±4.6 m at the cross-beam stations, a
/// stringer at y = 0, parapets at ±4.85 m, pavement over ±4 m, added masses.
fn every_member(length: f64, fidelity: Fidelity) -> GirderBridge {
    let mut bridge = simply_supported_two_girder();
    bridge.spans = vec![length];
    bridge.fidelity = fidelity;
    bridge.deck.width = 10.0;
    bridge.deck.pavement = Some(Pavement { thickness: 0.08, density: 2300.0 });
    bridge.deck.additional_mass_per_area = 50.0;
    bridge.carriageway = Some([-4.0, 4.0]);
    bridge.girders.additional_mass_per_length = 120.0;
    bridge.girders.stiffeners = Some(STIFFENERS);
    bridge.mesh = MeshDensity { element_length: 2.0, element_width: 0.8, web_elements: 4 };
    let stations: Vec<f64> = (0..=4).map(|k| length * k as f64 / 4.0).collect();
    bridge.cross_beams = vec![CrossBeams {
        positions_x: stations.clone(),
        section: cross_beam_section(),
        top_below_deck: 0.2,
        additional_mass_per_length: 30.0,
    }];
    bridge.brackets = vec![Brackets {
        positions_x: stations,
        tips_y: vec![-4.6, 4.6],
        section: bracket_section(),
        top_below_deck: 0.0,
        additional_mass_per_length: 10.0,
    }];
    bridge.stringers =
        vec![Stringer { y: 0.0, section: stringer_section(), top_below_deck: 0.0, additional_mass_per_length: 5.0 }];
    bridge.rails = [-4.85, 4.85]
        .iter()
        .map(|y| Rail { y: *y, section: RailSection::Rectangle { width: 0.3, height: 0.9 } })
        .collect();
    bridge
}

/// The hand sum (kg) of the masses of `every_member(length, _)` with blocks of `blocks`.
fn every_member_hand_mass(length: f64, blocks: EndBlocks) -> f64 {
    let steel = STEEL.density;
    let concrete = CONCRETE.density;
    let deck = length * (10.0 * 0.22 * concrete + 10.0 * 50.0 + 8.0 * 0.08 * 2300.0);
    let girders = 2.0 * length * (steel * plate_girder().area() + 120.0);
    let cross_beams = 5.0 * 5.0 * (steel * cross_beam_section().area() + 30.0);
    let brackets = 5.0 * 2.0 * 2.1 * (steel * bracket_section().area() + 10.0);
    let stringer = length * (steel * stringer_section().area() + 5.0);
    let rails = 2.0 * length * concrete * 0.3 * 0.9;
    let stiffeners = 5.0 * 2.0 * STIFFENERS.mass(plate_girder().web_height, steel);
    let block = |kind: EndBlockKind| -> f64 {
        let between = blocks.thickness * (0.2 + cross_beam_section().depth()) - cross_beam_section().area();
        let cantilever = blocks.thickness * bracket_section().depth() - bracket_section().area();
        match kind {
            EndBlockKind::None => 0.0,
            EndBlockKind::BetweenGirders | EndBlockKind::EndsAndPiers => 2.0 * 5.0 * concrete * between,
            EndBlockKind::UpToBrackets => 2.0 * concrete * (5.0 * between + 2.0 * 2.1 * cantilever),
        }
    };
    deck + girders + cross_beams + brackets + stringer + rails + stiffeners + block(blocks.kind)
}

/// Goal: the full model's total mass equals the hand sum of its plates and members: deck
/// concrete, pavement over the carriageway and added mass per area; girder webs and flanges
/// with their added mass; cross beams (web shells + flange beams) with theirs; brackets; a
/// stringer; parapet walls; and the RC blocks of WB (concrete of thickness × height minus the
/// encased steel). Parameters: `every_member` with a 24 m span, WO and WB (0.5 m blocks).
/// Tolerance 1e-9: the sums are exact (shell densities are scaled to the real plate heights),
/// so only rounding remains.
#[test]
fn full_fidelity_total_mass_is_the_hand_sum_of_its_plates() {
    for kind in [EndBlockKind::None, EndBlockKind::UpToBrackets] {
        for fidelity in [Fidelity::Plane, Fidelity::Full] {
            let mut bridge = every_member(24.0, fidelity);
            let blocks = EndBlocks { kind, thickness: 0.5 };
            bridge.end_blocks = blocks;
            let generated = bridge.build().unwrap();
            let total = generated.model.total_mass();
            let expected = every_member_hand_mass(24.0, blocks);
            eprintln!("{fidelity:?} {kind:?}: total mass {total:.3} kg, hand sum {expected:.3} kg");
            assert!(relative(total, expected) < 1e-9, "{fidelity:?} {kind:?}: {total} kg vs {expected} kg");
        }
    }
}

/// Goal: a small full model with every member (girders, cross beams, brackets, stringer,
/// parapets, WB blocks) has no mechanism when supported, and exactly six rigid-body modes
/// (≈ 0 Hz) when its supports are removed; its named points resolve to the members at their
/// heights (H = a web node, V3 = the top flange, V1 = the parapet's top).
/// Parameters: `every_member` with a 12 m span, 0.5 m WB blocks. The rigid modes come out at
/// |f| below 1e-3 Hz (round-off of the shifted factorisation, σ = −1 rad²/s²); the first
/// elastic mode is above 1 Hz, so the count cannot be blurred.
#[test]
fn full_fidelity_has_no_mechanism_and_six_rigid_modes_when_free() {
    let mut bridge = every_member(12.0, Fidelity::Full);
    bridge.end_blocks = EndBlocks { kind: EndBlockKind::UpToBrackets, thickness: 0.5 };
    bridge.output_points = vec![
        OutputPoint { name: "H1".into(), x: 6.0, y: -2.5, height: -1.2 },
        OutputPoint { name: "V3".into(), x: 6.0, y: -2.5, height: -0.13 },
        OutputPoint { name: "V1".into(), x: 0.0, y: -4.85, height: 1.01 },
    ];
    let generated = bridge.build().unwrap();
    check_connectivity(&generated.model).unwrap();
    let system = assemble(&generated.model).unwrap();
    check_stiffness(&system).unwrap();
    let position = |name: &str| generated.model.position(generated.output_point(name).unwrap());
    let h1 = position("H1");
    let top = -(0.11 + 0.0125);
    let bottom = -(0.11 + 0.025 + 2.0 + 0.0175);
    assert!(h1[0] == 6.0 && h1[1] == -2.5, "H1 at {h1:?}");
    assert!(h1[2] < top && h1[2] > bottom && (h1[2] + 1.2).abs() <= (top - bottom) / 8.0 + 1e-12, "H1 at {h1:?}");
    assert!((position("V3")[2] - top).abs() < 1e-12, "V3 at {:?}", position("V3"));
    assert!((position("V1")[2] - 1.01).abs() < 1e-12, "V1 at {:?}", position("V1"));
    let mut free = generated.model.clone();
    free.supports.clear();
    let system = assemble(&free).unwrap();
    let options = EigenOptions { selection: ModeSelection::Lowest(8), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let frequencies = solution.frequencies_hz();
    eprintln!("free full model: {} equations, lowest frequencies {frequencies:?}", system.dofs.equation_count());
    let rigid = frequencies.iter().filter(|f| f.abs() < 1e-3).count();
    assert_eq!(rigid, 6, "rigid-body modes: {frequencies:?}");
    assert!(frequencies[6] > 1.0, "first elastic mode {} Hz", frequencies[6]);
}

/// Source: Kim (2003) chapter 6, end-cross-beam reinforcement by RC blocks, WO (none) vs WB
/// (up to the brackets).
/// Goal: the WB blocks add exactly their concrete's mass (hand sum: ρ_c (thickness × height −
/// encased steel area) × length, between the girders down to the cross beam's bottom and under
/// the cantilevers down to the brackets' bottom), in both fidelities; the frequencies of the
/// first bending and torsion modes with and without blocks are reported, not asserted (the
/// blocks add mass at the supports, where it hardly moves, and stiffen the end cross-section;
/// which wins in each mode has not been derived here).
/// Parameters: `every_member` with a 24 m span, 0.5 m blocks. Tolerance 1e-9 (exact sums).
#[test]
fn kim2003_ch6_wo_vs_wb_blocks_add_their_mass() {
    for fidelity in [Fidelity::Plane, Fidelity::Full] {
        let mut masses = Vec::new();
        for kind in [EndBlockKind::None, EndBlockKind::UpToBrackets] {
            let mut bridge = every_member(24.0, fidelity);
            bridge.end_blocks = EndBlocks { kind, thickness: 0.5 };
            let generated = bridge.build().unwrap();
            let system = assemble(&generated.model).unwrap();
            check_stiffness(&system).unwrap();
            let (frequencies, bending, torsion) = bending_and_torsion(&generated, &system, 12);
            eprintln!(
                "{fidelity:?} {kind:?}: first bending {:?} Hz, first torsion {:?} Hz; modes {frequencies:?}",
                bending.map(|mode| frequencies[mode]),
                torsion.map(|mode| frequencies[mode])
            );
            masses.push(generated.model.total_mass());
        }
        let added = masses[1] - masses[0];
        let expected = every_member_hand_mass(24.0, EndBlocks { kind: EndBlockKind::UpToBrackets, thickness: 0.5 })
            - every_member_hand_mass(24.0, EndBlocks { kind: EndBlockKind::None, thickness: 0.5 });
        assert!(relative(added, expected) < 1e-9, "{fidelity:?}: blocks add {added} kg, hand sum {expected} kg");
    }
}

/// Goal: bad brackets, stringers and blocks give a typed error naming the field: a bracket tip
/// outside the deck or between the girders, a block kind that needs brackets when there are
/// none, a non-positive block thickness, a block with no cross beam to encase, a stringer under
/// a girder's flange, zero web elements, unequal top flanges in the full fidelity.
#[test]
fn girder_bridge_members_bad_input_names_the_field() {
    let field = |edit: &dyn Fn(&mut GirderBridge)| {
        let mut bridge = every_member(24.0, Fidelity::Full);
        edit(&mut bridge);
        bridge.build().unwrap_err().field
    };
    assert_eq!(field(&|b| b.brackets[0].tips_y[1] = 5.2), "brackets[0].tips_y[1]");
    assert_eq!(field(&|b| b.brackets[0].tips_y[0] = 1.0), "brackets[0].tips_y[0]");
    assert_eq!(
        field(&|b| {
            b.brackets.clear();
            b.end_blocks = EndBlocks { kind: EndBlockKind::UpToBrackets, thickness: 0.5 };
        }),
        "end_blocks.kind"
    );
    assert_eq!(
        field(&|b| b.end_blocks = EndBlocks { kind: EndBlockKind::BetweenGirders, thickness: 0.0 }),
        "end_blocks.thickness"
    );
    assert_eq!(
        field(&|b| b.end_blocks = EndBlocks { kind: EndBlockKind::BetweenGirders, thickness: -0.5 }),
        "end_blocks.thickness"
    );
    assert_eq!(
        field(&|b| {
            b.cross_beams[0].positions_x.remove(0);
            b.end_blocks = EndBlocks { kind: EndBlockKind::BetweenGirders, thickness: 0.5 };
        }),
        "end_blocks"
    );
    assert_eq!(field(&|b| b.stringers[0].y = 2.4), "stringers[0].y");
    assert_eq!(field(&|b| b.mesh.web_elements = 0), "mesh.web_elements");
    assert_eq!(field(&|b| b.girders.positions_y = vec![-0.2, 0.2]), "girders.positions_y[1]");
    assert_eq!(
        field(&|b| {
            b.spans = vec![12.0, 12.0];
            b.bearings = vec![Bearing::Pin, Bearing::Roller, Bearing::Roller];
            let mut second = plate_girder();
            second.top_flange_width = 0.45;
            b.girders.sections = vec![plate_girder(), second];
        }),
        "girders.sections[1].top_flange_width"
    );
    assert_eq!(field(&|b| b.cross_beams[0].top_below_deck = 1.5), "cross_beams[0].top_below_deck");
}

/// Source: Kim (2003) chapter 5, "WR": the end cross beams and the cross beam over the pier
/// encased in RC blocks linked to the deck.
/// Goal: on a two-span bridge whose girder sections change at the pier (bottom flange 35 → 45
/// mm in span 2), both fidelities build without mechanism, WR blocks sit at the three bearing
/// lines and add exactly their concrete's mass (hand sum ρ_c (thickness × height − encased
/// steel area) × 5 m at each line), and the full model's mass equals the plane model's but for
/// the documented trapezoids and sloping bottom flanges next to the pier (−1.51 kg, computed
/// below).
/// Parameters: `every_member` with 2 × 12 m spans (cross beams, brackets and stiffeners every
/// 6 m), pin / roller / roller, 0.5 m blocks. Tolerance 1e-9 (exact sums).
#[test]
fn kim2003_ch5_wr_blocks_at_ends_and_pier_with_sections_per_span() {
    let mut masses = Vec::new();
    for fidelity in [Fidelity::Plane, Fidelity::Full] {
        let mut bridge = every_member(24.0, fidelity);
        bridge.spans = vec![12.0, 12.0];
        bridge.bearings = vec![Bearing::Pin, Bearing::Roller, Bearing::Roller];
        let mut second = plate_girder();
        second.bottom_flange_thickness = 0.045;
        bridge.girders.sections = vec![plate_girder(), second];
        let without = bridge.build().unwrap().model.total_mass();
        bridge.end_blocks = EndBlocks { kind: EndBlockKind::EndsAndPiers, thickness: 0.5 };
        let generated = bridge.build().unwrap();
        check_connectivity(&generated.model).unwrap();
        let system = assemble(&generated.model).unwrap();
        check_stiffness(&system).unwrap();
        let with = generated.model.total_mass();
        let block = 0.5 * (0.2 + cross_beam_section().depth()) - cross_beam_section().area();
        let expected = 3.0 * 5.0 * CONCRETE.density * block;
        eprintln!("{fidelity:?}: WR blocks add {:.3} kg, hand sum {expected:.3} kg", with - without);
        assert!(relative(with - without, expected) < 1e-9, "{fidelity:?}: {} kg vs {expected} kg", with - without);
        masses.push(with);
    }
    // The full model's pier station takes span 1's geometry, so the two span-2 web elements
    // next to it (2 m long, one per girder) are trapezoids whose left edge is (bf₁ − bf₂) / 2
    // shorter than the right one while their density is scaled to span 2's panel height.
    let (first, second) = (plate_girder(), {
        let mut second = plate_girder();
        second.bottom_flange_thickness = 0.045;
        second
    });
    let panel = second.top_flange_thickness / 2.0 + second.web_height + second.bottom_flange_thickness / 2.0;
    let web_mass_per_length = STEEL.density * second.web_thickness * second.web_height + 120.0;
    let trapezoid =
        2.0 * web_mass_per_length / panel * 2.0 * (first.bottom_flange_thickness - second.bottom_flange_thickness)
            / 4.0;
    // Their bottom flanges slope by (bf₂ − bf₁) / 2 over the 2 m, so are longer by the secant.
    let drop = (second.bottom_flange_thickness - first.bottom_flange_thickness) / 2.0;
    let slope = 2.0
        * STEEL.density
        * second.bottom_flange_width
        * second.bottom_flange_thickness
        * ((4.0 + drop * drop).sqrt() - 2.0);
    let difference = masses[1] - masses[0];
    eprintln!("full − plane mass {difference:.5} kg, trapezoids {trapezoid:.5} kg, sloping flanges {slope:.5} kg");
    assert!(
        (difference - trapezoid - slope).abs() < 1e-9 * masses[0],
        "plane {} kg vs full {} kg",
        masses[0],
        masses[1]
    );
}
