//! The parametric girder-bridge generator (issue 7): a "3-D plane" model (deck shells, eccentric
//! girder beams) against the closed-form frequency of the equivalent composite beam, the
//! stiffness check of generated models, and typed errors naming the field at fault.
#![allow(clippy::unwrap_used)]

mod common;

use common::relative;
use hashi_core::bridges::{
    Bearing, CrossBeams, Deck, Fidelity, GirderBridge, Girders, Material, MeshDensity, OutputPoint, Pavement,
    PlateGirderSection,
};
use hashi_core::eigen::{EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{AssembledSystem, Dof, DofSet, MassKind, assemble, check_connectivity, check_stiffness};
use hashi_core::modal::{ModeLabel, label_mode};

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
        },
        cross_beams: Vec::new(),
        rails: Vec::new(),
        bearings: vec![Bearing::Pin, Bearing::Roller],
        carriageway: None,
        mesh: MeshDensity { element_length: 1.0, element_width: 0.5 },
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
    bridge.mesh = MeshDensity { element_length: 2.0, element_width: 1.0 };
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
