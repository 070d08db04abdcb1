//! Static load cases (`fem::assemble_loads`, `fem::solve_load_cases`): equilibrium of forces and
//! moments through rigid links, ties, end offsets and a warped quadrilateral; the resultants of
//! the consistent loads; a settlement carried through a rigid link; typed errors.
#![allow(clippy::unwrap_used)]

mod common;

use hashi_core::fem::{
    AssembledLoads, BeamPointLoad, Dof, DofSet, LineLoad, LineLoadAxes, LoadCase, LoadError, MassKind, Model,
    NodalLoad, NodeId, PointMass, PressureDirection, PressureLoad, PressureValue, RigidLink, Settlement, ShellMaterial,
    ShellNodes, ShellSection, Tie, assemble, assemble_loads, solve_load_cases,
};

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Σ F and Σ (x × F + M) about the origin of nodal vectors.
fn resultant(model: &Model, forces: &[[f64; 6]]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (node, f) in forces.iter().enumerate() {
        let arm = cross(model.nodes[node], [f[0], f[1], f[2]]);
        for axis in 0..3 {
            out[axis] += f[axis];
            out[3 + axis] += arm[axis] + f[3 + axis];
        }
    }
    out
}

/// A frame of everything: a beam on end offsets, hanging from a bearing node by a rigid link; a
/// second beam tied (translations) to the first one's end; a slightly warped quadrilateral shell
/// and a triangle; a point mass; supports at the bearing node (all six) and at the far end.
fn frame() -> Model {
    let mut model = Model::new();
    let bearing = model.add_node([0.0, 0.0, -1.0]);
    let a = model.add_node([0.0, 0.0, 0.0]);
    let b = model.add_node([6.0, 0.0, 0.0]);
    let b_twin = model.add_node([6.0, 0.0, 0.0]);
    let c = model.add_node([10.0, 0.5, 0.0]);
    let section = common::section();
    let beam = model.add_beam([a, b], section, [0.0, 0.0, 1.0], MassKind::Consistent);
    model.beams[beam].offsets = [[0.0, 0.0, -0.3], [0.0, 0.0, -0.3]];
    model.add_beam([b_twin, c], section, [0.0, 0.0, 1.0], MassKind::Lumped);
    model.rigid_links.push(RigidLink { leader: bearing, follower: a });
    model.ties.push(Tie { leader: b, follower: b_twin, dofs: DofSet::TRANSLATIONS });
    // Shells: a quadrilateral warped by 2 cm at one corner, and a triangle, joined to the beam.
    let d = model.add_node([0.0, 3.0, 0.02]);
    let e = model.add_node([6.0, 3.0, 0.0]);
    let f = model.add_node([10.0, 3.0, 0.0]);
    let shell = ShellSection {
        thickness: 0.2,
        density: 2500.0,
        material: ShellMaterial::Isotropic { youngs_modulus: 3.0e10, poisson_ratio: 0.2 },
        prestress: None,
    };
    model.add_shell(ShellNodes::Quad([a, b, e, d]), shell, MassKind::Consistent);
    model.add_shell(ShellNodes::Triangle([b, c, f]), shell, MassKind::Lumped);
    model.point_masses.push(PointMass { node: e, mass: 500.0, rotary_inertia: [10.0, 10.0, 10.0] });
    model.add_support(bearing, DofSet::ALL);
    model.add_support(c, DofSet::TRANSLATIONS);
    model.add_support(f, DofSet::of(&[Dof::TranslationZ]));
    model
}

fn everything(model: &Model) -> LoadCase {
    LoadCase {
        gravity: Some([0.3, -0.2, -9.81]),
        pressures: vec![
            PressureLoad {
                shells: vec![0, 1],
                value: PressureValue::PerNode((0..model.node_count()).map(|n| -1000.0 - 50.0 * n as f64).collect()),
                direction: PressureDirection::Normal,
            },
            PressureLoad {
                shells: vec![0],
                value: PressureValue::Uniform(700.0),
                direction: PressureDirection::Global([1.0, 2.0, -3.0]),
            },
        ],
        line_loads: vec![
            LineLoad { beam: 0, force_per_length: [100.0, -2.0e3, -5.0e3], axes: LineLoadAxes::Global },
            LineLoad { beam: 1, force_per_length: [0.0, 1.0e3, -3.0e3], axes: LineLoadAxes::Local },
        ],
        nodal_loads: vec![NodalLoad { node: NodeId(5), components: [1e3, 2e3, -4e3, 5e2, -3e2, 1e2] }],
        // A point load inside beam 1 (offset ends), as its consistent nodal load.
        beam_point_loads: vec![BeamPointLoad {
            beam: 1,
            nodal: [0.0, 0.0, -2.0e3, 1.0e2, 3.0e2, 0.0, 0.0, 0.0, -1.0e3, 5.0e1, -2.0e2, 0.0],
        }],
        settlements: Vec::new(),
    }
}

/// Goal: the reactions balance the applied loads in all six components (forces and moments
/// about the origin) through a rigid link (the bearing collects its follower's forces and their
/// moments), a tie, beam end offsets, a warped quadrilateral (its forces act at the projected
/// corners, reaching the nodes with o × f) and lumped and consistent masses; and the consistent
/// loads have the resultants of the loads they stand for (the line loads' q L, the total weight
/// m g). Tolerance 1e-9 of the largest load (round-off of a small solve).
#[test]
fn reactions_balance_every_load_in_force_and_moment() {
    let model = frame();
    let system = assemble(&model).unwrap();
    let case = everything(&model);
    let loads = assemble_loads(&model, &case).unwrap();
    let solutions = solve_load_cases(&model, &system, std::slice::from_ref(&loads)).unwrap();
    let applied = resultant(&model, &loads.forces);
    let mut reactions = vec![[0.0; 6]; model.node_count()];
    for reaction in &solutions[0].reactions {
        reactions[reaction.node.0][reaction.dof.index()] += reaction.value;
    }
    let reacted = resultant(&model, &reactions);
    let scale = applied.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("applied {applied:?}\nreacted {reacted:?}");
    for axis in 0..6 {
        assert!((applied[axis] + reacted[axis]).abs() < 1e-9 * scale, "component {axis}: {applied:?} vs {reacted:?}");
    }

    // Resultants of single loads: the weight m g of the whole model, a line load's q L.
    let weight = assemble_loads(&model, &LoadCase { gravity: Some([0.0, 0.0, -9.81]), ..Default::default() }).unwrap();
    let total = resultant(&model, &weight.forces);
    assert!((total[2] + 9.81 * model.total_mass()).abs() < 1e-9 * 9.81 * model.total_mass(), "{total:?}");
    let line = LineLoad { beam: 0, force_per_length: [0.0, 0.0, -5.0e3], axes: LineLoadAxes::Global };
    let one = assemble_loads(&model, &LoadCase { line_loads: vec![line], ..Default::default() }).unwrap();
    let total = resultant(&model, &one.forces);
    // 6 m of elastic beam at z = −0.3 from x = 0 to 6: F_z = −3e4 N at x = 3 m, so M_y = +9e4 N m.
    assert!((total[2] + 3.0e4).abs() < 1e-9 * 3.0e4 && (total[4] - 9.0e4).abs() < 1e-9 * 9.0e4, "{total:?}");
}

/// Goal: a settlement of a support on a rigid link's leader moves the follower with it: a
/// simply supported beam hanging from its left bearing by a rigid link, the bearing settled by
/// δ, is statically determinate, so it moves as a rigid body (the left end by δ, the middle by
/// δ/2) with zero reactions. Tolerances: 1e-9 of δ for the displacements, 1e-6 N for the
/// reactions (the round-off of K u with K ~ 1e10 N/m; a hyperstatic beam would react with
/// 6 EI δ / L³ ≈ 8e4 N).
#[test]
fn a_settled_bearing_moves_its_rigid_link_followers() {
    let mut model = Model::new();
    let bearing = model.add_node([0.0, 0.0, -0.5]);
    let nodes: Vec<NodeId> = (0..=4).map(|i| model.add_node([2.5 * i as f64, 0.0, 0.0])).collect();
    for pair in nodes.windows(2) {
        model.add_beam([pair[0], pair[1]], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    }
    model.rigid_links.push(RigidLink { leader: bearing, follower: nodes[0] });
    model.add_support(bearing, DofSet([true, true, true, true, false, false]));
    model.add_support(nodes[4], DofSet([false, true, true, false, false, false]));
    let system = assemble(&model).unwrap();
    let delta = -0.02;
    let case = LoadCase {
        settlements: vec![Settlement { node: bearing, dof: Dof::TranslationZ, value: delta }],
        ..Default::default()
    };
    let loads = assemble_loads(&model, &case).unwrap();
    assert_eq!(loads.prescribed[nodes[0].0][2], delta);
    let solution = solve_load_cases(&model, &system, &[loads]).unwrap().remove(0);
    let w = |node: NodeId| solution.displacements[node.0][2];
    println!("left end {}, middle {}, reactions {:?}", w(nodes[0]), w(nodes[2]), solution.reactions);
    assert!((w(nodes[0]) - delta).abs() < 1e-9 * delta.abs());
    assert!((w(nodes[2]) - delta / 2.0).abs() < 1e-9 * delta.abs());
    for reaction in &solution.reactions {
        assert!(reaction.value.abs() < 1e-6, "{reaction:?}");
    }
}

/// Goal: every bad load is a typed error naming the load and the element, node or DOF at fault
/// (no panic).
#[test]
fn bad_loads_are_typed_errors_naming_what_is_at_fault() {
    let model = frame();
    let count = model.node_count();
    let check = |case: LoadCase, expected: LoadError| {
        assert_eq!(assemble_loads(&model, &case).unwrap_err(), expected);
    };
    let pressure = |shells: Vec<usize>, value: PressureValue, direction: PressureDirection| LoadCase {
        pressures: vec![PressureLoad { shells, value, direction }],
        ..Default::default()
    };
    check(
        pressure(vec![0, 7], PressureValue::Uniform(1.0), PressureDirection::Normal),
        LoadError::NoSuchShell { load: 0, shell: 7, count: 2 },
    );
    check(
        pressure(vec![0], PressureValue::PerNode(vec![1.0; 3]), PressureDirection::Normal),
        LoadError::PressureValueCount { load: 0, expected: count, got: 3 },
    );
    check(
        pressure(vec![0], PressureValue::Uniform(1.0), PressureDirection::Global([0.0; 3])),
        LoadError::ZeroDirection { load: 0 },
    );
    check(
        pressure(vec![0], PressureValue::Uniform(f64::NAN), PressureDirection::Normal),
        LoadError::NonFinite { what: "pressure", load: 0 },
    );
    check(
        LoadCase { gravity: Some([0.0, 0.0, f64::INFINITY]), ..Default::default() },
        LoadError::NonFinite { what: "gravity", load: 0 },
    );
    check(
        LoadCase {
            line_loads: vec![LineLoad { beam: 5, force_per_length: [0.0; 3], axes: LineLoadAxes::Global }],
            ..Default::default()
        },
        LoadError::NoSuchBeam { load: 0, beam: 5, count: 2 },
    );
    check(
        LoadCase { nodal_loads: vec![NodalLoad { node: NodeId(99), components: [0.0; 6] }], ..Default::default() },
        LoadError::NoSuchNode { what: "nodal load", load: 0, node: NodeId(99), count },
    );
    let settle = |node: usize, dof: Dof| Settlement { node: NodeId(node), dof, value: 0.01 };
    check(
        LoadCase { settlements: vec![settle(4, Dof::RotationX)], ..Default::default() },
        LoadError::NotFixed { load: 0, node: NodeId(4), dof: Dof::RotationX },
    );
    check(
        LoadCase {
            settlements: vec![settle(4, Dof::TranslationZ), settle(4, Dof::TranslationZ)],
            ..Default::default()
        },
        LoadError::SettledTwice { load: 1, node: NodeId(4), dof: Dof::TranslationZ },
    );
    // A valid case assembles.
    let loads: AssembledLoads = assemble_loads(&model, &everything(&model)).unwrap();
    assert_eq!(loads.forces.len(), count);
}
