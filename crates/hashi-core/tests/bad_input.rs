//! Bad models give typed errors naming the entity, node or DOF at fault, never a panic.
#![allow(clippy::unwrap_used)]

mod common;

use hashi_core::bridges::{BeamSupport, ContinuousBeam};
use hashi_core::fem::{
    Dof, DofSet, Entity, MassKind, Model, ModelError, NodeId, PointMass, SpringAxes, SpringLink, Tie, assemble,
    check_connectivity, check_stiffness,
};

fn two_beams_with_hinge() -> Model {
    // o=====o=====o  pin at x = 0, roller at x = 10, hinge at x = 5: a mechanism.
    let mut model = Model::new();
    let left = model.add_node([0.0; 3]);
    let middle_left = model.add_node([5.0, 0.0, 0.0]);
    let middle_right = model.add_node([5.0, 0.0, 0.0]);
    let right = model.add_node([10.0, 0.0, 0.0]);
    model.add_beam([left, middle_left], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    model.add_beam([middle_right, right], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    // Translations, twist and lateral rotation tied: only the vertical-bending rotation is free.
    model.ties.push(Tie {
        leader: middle_left,
        follower: middle_right,
        dofs: DofSet([true, true, true, true, false, true]),
    });
    model.add_support(left, DofSet([true, true, true, true, false, false]));
    model.add_support(right, DofSet([false, true, true, true, false, false]));
    model
}

#[test]
fn a_hinge_in_a_simply_supported_span_is_reported_as_a_mechanism() {
    let model = two_beams_with_hinge();
    check_connectivity(&model).unwrap();
    let system = assemble(&model).unwrap();
    let error = check_stiffness(&system).unwrap_err();
    let ModelError::Mechanism { node, dof, .. } = error.clone() else { panic!("expected a mechanism, got {error}") };
    // The mechanism is the vertical deflection of the hinge with the rotations of its beams.
    assert!([1, 2, 0, 3].contains(&node.0), "{error}");
    assert!([Dof::TranslationZ, Dof::RotationY].contains(&dof), "{error}");
    assert!(error.to_string().contains("mechanism"));
    // Tying the bending rotation too removes the mechanism.
    let mut fixed = two_beams_with_hinge();
    fixed.ties[0].dofs = DofSet::ALL;
    check_stiffness(&assemble(&fixed).unwrap()).unwrap();
}

#[test]
fn a_node_held_only_by_translational_springs_has_a_rotational_mechanism_at_that_node() {
    let bridge = common::beam_bridge(vec![10.0], 4, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent)
        .build()
        .unwrap();
    let mut model = bridge.model;
    let hanging = model.add_node([5.0, 0.0, -1.0]);
    model.springs.push(SpringLink {
        nodes: [bridge.axis_nodes[2], hanging],
        stiffness: [1e6, 1e6, 1e6, 0.0, 0.0, 0.0],
        axes: SpringAxes::Global,
    });
    model.point_masses.push(PointMass { node: hanging, mass: 100.0, rotary_inertia: [0.0; 3] });
    let error = check_stiffness(&assemble(&model).unwrap()).unwrap_err();
    let ModelError::Mechanism { node, dof, singular_count, .. } = error.clone() else { panic!("{error}") };
    assert_eq!(node, hanging, "{error}");
    assert!(matches!(dof, Dof::RotationX | Dof::RotationY | Dof::RotationZ), "{error}");
    assert_eq!(singular_count, 3, "{error}");
}

#[test]
fn a_part_without_support_is_reported_with_its_size() {
    let mut model = Model::new();
    let a = model.add_node([0.0; 3]);
    let b = model.add_node([5.0, 0.0, 0.0]);
    model.add_beam([a, b], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    let c = model.add_node([10.0, 0.0, 0.0]);
    let d = model.add_node([15.0, 0.0, 0.0]);
    model.add_beam([c, d], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    model.add_support(a, DofSet::ALL);
    let error = check_connectivity(&model).unwrap_err();
    assert_eq!(error, ModelError::UnsupportedPart { node: c, node_count: 2 });
    assert!(error.to_string().contains("node 2"), "{error}");
    model.add_node([20.0, 0.0, 0.0]);
    assert_eq!(check_connectivity(&model).unwrap_err(), ModelError::UnconnectedNode { node: NodeId(4) });
}

#[test]
fn a_zero_length_beam_is_named() {
    let mut model = Model::new();
    let a = model.add_node([1.0, 2.0, 3.0]);
    let b = model.add_node([1.0, 2.0, 3.0]);
    model.add_beam([a, b], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    model.add_support(a, DofSet::ALL);
    let error = assemble(&model).unwrap_err();
    assert!(matches!(error, ModelError::ZeroLengthBeam { beam: 0, .. }), "{error}");
    assert!(error.to_string().contains("beam 0"));
}

#[test]
fn negative_masses_are_named_with_their_field() {
    let mut model = Model::new();
    let a = model.add_node([0.0; 3]);
    let b = model.add_node([1.0, 0.0, 0.0]);
    let mut section = common::section();
    section.mass_per_length = -1.0;
    model.add_beam([a, b], section, [0.0, 0.0, 1.0], MassKind::Consistent);
    let error = assemble(&model).unwrap_err();
    assert_eq!(error, ModelError::NegativeMass { entity: Entity::Beam(0), field: "mass_per_length", value: -1.0 });
    model.beams[0].section = common::section();
    model.point_masses.push(PointMass { node: b, mass: -5.0, rotary_inertia: [0.0; 3] });
    let error = assemble(&model).unwrap_err();
    assert_eq!(error, ModelError::NegativeMass { entity: Entity::PointMass(0), field: "mass", value: -5.0 });
}

#[test]
fn constraint_conflicts_and_bad_references_are_named() {
    let mut model = two_beams_with_hinge();
    model.add_support(NodeId(2), DofSet::of(&[Dof::TranslationZ]));
    let error = assemble(&model).unwrap_err();
    assert!(matches!(error, ModelError::ConstrainedTwice { node: NodeId(2), dof: Dof::TranslationZ, .. }), "{error}");
    let mut model = two_beams_with_hinge();
    model.beams[1].nodes[1] = NodeId(99);
    assert!(matches!(assemble(&model).unwrap_err(), ModelError::NodeOutOfRange { entity: Entity::Beam(1), .. }));
    let mut model = two_beams_with_hinge();
    model.beams[0].orientation = [1.0, 0.0, 0.0];
    assert!(matches!(assemble(&model).unwrap_err(), ModelError::OrientationParallelToAxis { entity: Entity::Beam(0) }));
}

#[test]
fn generator_errors_name_the_field() {
    let mut bridge = common::beam_bridge(vec![10.0, -3.0], 4, vec![BeamSupport::Pin; 3], MassKind::Consistent);
    assert_eq!(bridge.build().unwrap_err().field, "spans[1]");
    bridge.spans[1] = 3.0;
    bridge.supports.pop();
    assert_eq!(bridge.build().unwrap_err().field, "supports");
    let bridge = ContinuousBeam {
        elements_per_span: 0,
        ..common::beam_bridge(vec![5.0], 1, vec![BeamSupport::Pin; 2], MassKind::Lumped)
    };
    assert_eq!(bridge.build().unwrap_err().field, "elements_per_span");
}
