//! The unstructured plate deck (`MeshDeck`): equal to `GridDeck` on a structured mesh, shape
//! weights that are a partition of unity reproducing linear fields on a distorted mixed mesh,
//! slopes equal to the derivative of the interpolated field, no gaps in the bucket search, and
//! Maxwell-Betti reciprocity of its static influence fields.

use std::collections::BTreeMap;

use hashi_core::eigen::{EigenOptions, EigenSolution, ModeSelection, solve_eigen};
use hashi_core::fem::{
    AssembledSystem, DofSet, MassKind, Model, NodeId, ShellMaterial, ShellNodes, ShellSection, assemble,
};
use hashi_core::interaction::{Deck, GridDeck, InfluenceField, MeshDeck, MeshDeckError, stiffness_factor};

const LENGTH: f64 = 8.0;
const WIDTH: f64 = 4.0;
const CELLS_X: usize = 8;
const CELLS_Y: usize = 4;

/// A deterministic sequence in [0, 1) (a 64-bit LCG, Knuth's MMIX constants).
struct Sequence(u64);

impl Sequence {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

struct Plate {
    model: Model,
    x_stations: Vec<f64>,
    y_stations: Vec<f64>,
    nodes: Vec<Vec<NodeId>>,
    shells: Vec<usize>,
}

/// A steel plate 8 m × 4 m, t = 0.1 m, simply supported on x = 0 and x = 8 m, meshed 8 × 4 on
/// non-uniform x stations. `distort` moves the interior nodes by up to 0.2 cell sizes and splits
/// every third cell into two triangles.
fn plate(distort: bool) -> Plate {
    let x_stations: Vec<f64> = (0..=CELLS_X).map(|i| LENGTH * (i as f64 / CELLS_X as f64).powf(1.2)).collect();
    let y_stations: Vec<f64> = (0..=CELLS_Y).map(|j| -WIDTH / 2.0 + WIDTH * j as f64 / CELLS_Y as f64).collect();
    let mut model = Model::new();
    let mut sequence = Sequence(7);
    let mut nodes = Vec::new();
    for (i, x) in x_stations.iter().enumerate() {
        let mut row = Vec::new();
        for (j, y) in y_stations.iter().enumerate() {
            let interior = i > 0 && i < CELLS_X && j > 0 && j < CELLS_Y;
            let (mut px, mut py) = (*x, *y);
            if distort && interior {
                px += 0.2
                    * (sequence.next() - 0.5)
                    * 2.0
                    * (x_stations[i + 1] - x_stations[i]).min(x - x_stations[i - 1]);
                py += 0.2 * (sequence.next() - 0.5) * 2.0 * (WIDTH / CELLS_Y as f64);
            }
            row.push(model.add_node([px, py, 0.0]));
        }
        nodes.push(row);
    }
    let section = ShellSection {
        thickness: 0.1,
        density: 7850.0,
        material: ShellMaterial::Isotropic { youngs_modulus: 2.1e11, poisson_ratio: 0.3 },
        prestress: None,
    };
    let mut shells = Vec::new();
    for i in 0..CELLS_X {
        for j in 0..CELLS_Y {
            let quad = [nodes[i][j], nodes[i + 1][j], nodes[i + 1][j + 1], nodes[i][j + 1]];
            if distort && (i * CELLS_Y + j).is_multiple_of(3) {
                shells.push(model.add_shell(
                    ShellNodes::Triangle([quad[0], quad[1], quad[2]]),
                    section,
                    MassKind::Consistent,
                ));
                shells.push(model.add_shell(
                    ShellNodes::Triangle([quad[0], quad[2], quad[3]]),
                    section,
                    MassKind::Consistent,
                ));
            } else {
                shells.push(model.add_shell(ShellNodes::Quad(quad), section, MassKind::Consistent));
            }
        }
    }
    for j in 0..=CELLS_Y {
        model.add_support(nodes[0][j], DofSet([true, true, true, false, false, true]));
        model.add_support(nodes[CELLS_X][j], DofSet([false, true, true, false, false, true]));
    }
    Plate { model, x_stations, y_stations, nodes, shells }
}

fn modes(model: &Model) -> (AssembledSystem, EigenSolution) {
    let system = assemble(model).expect("assembles");
    let options = EigenOptions { selection: ModeSelection::Lowest(12), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("modes");
    (system, solution)
}

/// Largest |φ| over the modes at the nodes (m per unit modal coordinate), for relative tolerances.
fn scale(deck: &dyn Deck, plate: &Plate) -> f64 {
    let m = deck.mode_count();
    let (mut phi, mut slope) = (vec![0.0; m], vec![0.0; m]);
    let mut largest: f64 = 0.0;
    for row in &plate.nodes {
        for node in row {
            let p = plate.model.position(*node);
            if deck.modal_vectors(p[0], p[1], &mut phi, &mut slope) {
                largest = phi.iter().fold(largest, |m, v| m.max(v.abs()));
            }
        }
    }
    largest
}

fn merged(terms: &[(usize, f64)]) -> BTreeMap<usize, f64> {
    let mut map = BTreeMap::new();
    for (equation, coefficient) in terms {
        *map.entry(*equation).or_insert(0.0) += coefficient;
    }
    map
}

/// Goal: on a structured grid (8 × 4 MITC4 quadrilaterals on non-uniform x stations, the
/// deck of a girder bridge) `MeshDeck` is `GridDeck`: the same φ, ∂φ/∂x and distribution vector
/// ψ at 500 pseudo-random points, the same extents, and both off the deck at the same points.
/// Parameters: steel plate 8 m × 4 m, t = 0.1 m, 12 modes.
/// Tolerance: 1e-12 of the largest modal value (φ) and of it per metre (slope): the two decks
/// compute the same bilinear weights by different arithmetic (GridDeck from the station
/// interval, MeshDeck by one Newton step on the affine map), so only round-off may differ.
#[test]
fn mesh_deck_equals_grid_deck_on_a_structured_mesh() {
    let plate = plate(false);
    let (system, solution) = modes(&plate.model);
    let shapes = solution.shapes.as_ref();
    let grid = GridDeck::new(&plate.x_stations, &plate.y_stations, &plate.nodes, &system.dofs, shapes);
    let mesh = MeshDeck::new(&plate.model, &plate.shells, &system.dofs, shapes).expect("deck");
    assert_eq!(grid.extent_x(), mesh.extent_x());
    assert_eq!(grid.extent_y(), mesh.extent_y());
    let m = solution.count();
    let size = scale(&grid, &plate);
    let (mut phi_grid, mut slope_grid, mut phi_mesh, mut slope_mesh) =
        (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let mut sequence = Sequence(11);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        // Some points a little off the deck.
        let x = -0.2 + (LENGTH + 0.4) * sequence.next();
        let y = -WIDTH / 2.0 - 0.2 + (WIDTH + 0.4) * sequence.next();
        let on_grid = grid.modal_vectors(x, y, &mut phi_grid, &mut slope_grid);
        let on_mesh = mesh.modal_vectors(x, y, &mut phi_mesh, &mut slope_mesh);
        assert_eq!(on_grid, on_mesh, "({x}, {y})");
        if !on_grid {
            assert!(mesh.distribution(x, y).is_none());
            continue;
        }
        for mode in 0..m {
            worst = worst.max((phi_grid[mode] - phi_mesh[mode]).abs() / size);
            worst = worst.max((slope_grid[mode] - slope_mesh[mode]).abs() / size);
        }
        let (a, b) = (merged(&grid.distribution(x, y).expect("on")), merged(&mesh.distribution(x, y).expect("on")));
        assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
        for (key, value) in &a {
            worst = worst.max((value - b[key]).abs());
        }
    }
    println!("MeshDeck - GridDeck: largest difference {worst:.2e} (relative)");
    assert!(worst < 1e-12, "{worst:.2e}");
}

/// Goal: on a distorted mesh of quadrilaterals and triangles, the shape weights at any point are
/// a partition of unity that reproduces linear fields (Σ wₖ = 1, Σ wₖ xₖ = x, Σ wₖ yₖ = y: the
/// isoparametric property, which checks the inversion of the bilinear map), every point of the
/// deck's outline is found (no gaps from the bucket grid), and direct_weight returns a node's
/// weight.
/// Parameters: 2,000 pseudo-random points; interior nodes moved by up to 0.2 cell sizes; every
/// third cell two triangles.
/// Tolerance: 1e-12 (m for coordinates, on an 8 m deck): Newton stops at steps below 1e-14 in
/// natural coordinates, so the residual is round-off.
#[test]
fn shape_weights_are_a_partition_of_unity_that_reproduces_linear_fields() {
    let plate = plate(true);
    let (system, solution) = modes(&plate.model);
    let deck = MeshDeck::new(&plate.model, &plate.shells, &system.dofs, solution.shapes.as_ref()).expect("deck");
    let mut sequence = Sequence(3);
    let (mut sum_error, mut position_error): (f64, f64) = (0.0, 0.0);
    for _ in 0..2000 {
        let x = LENGTH * sequence.next();
        let y = -WIDTH / 2.0 + WIDTH * sequence.next();
        let weights = deck.shape_weights(x, y).unwrap_or_else(|| panic!("({x}, {y}) not found"));
        let sum: f64 = weights.iter().map(|(_, w)| w).sum();
        let px: f64 = weights.iter().map(|(n, w)| w * plate.model.nodes[*n][0]).sum();
        let py: f64 = weights.iter().map(|(n, w)| w * plate.model.nodes[*n][1]).sum();
        sum_error = sum_error.max((sum - 1.0).abs());
        position_error = position_error.max((px - x).abs()).max((py - y).abs());
        assert!(weights.iter().all(|(_, w)| *w >= -1e-10 && *w <= 1.0 + 1e-10), "{weights:?}");
        let (node, weight) = weights[0];
        assert_eq!(deck.direct_weight(x, y, node, 0), weight);
        assert_eq!(deck.direct_weight(x, y, node, 2), 0.0);
    }
    println!("partition of unity {sum_error:.2e}; linear reproduction {position_error:.2e} m");
    assert!(sum_error < 1e-12 && position_error < 1e-12);
}

/// Goal: on the distorted mixed mesh, ∂φ/∂x is the derivative of the interpolated φ (central
/// difference with h = 1e-5 m, at points whose neighbours x ± h lie in the same element), and ψ
/// agrees with φ (ψᵀΦ = φᵀ).
/// Tolerances: slope within 1e-6 of the largest modal value per metre (the field is bilinear in
/// natural coordinates, not in x, on a distorted quadrilateral: the central difference has an
/// O(h²) error, ~1e-10 relative here, plus round-off ~1e-16 / h = 1e-11); ψᵀΦ = φ to 1e-12.
#[test]
fn slopes_are_derivatives_and_the_distribution_matches_the_modal_vectors() {
    let plate = plate(true);
    let (system, solution) = modes(&plate.model);
    let deck = MeshDeck::new(&plate.model, &plate.shells, &system.dofs, solution.shapes.as_ref()).expect("deck");
    let m = solution.count();
    let size = scale(&deck, &plate);
    let h = 1e-5;
    let (mut phi, mut slope, mut left, mut right, mut unused) =
        (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let mut sequence = Sequence(5);
    let (mut checked, mut slope_error, mut psi_error): (usize, f64, f64) = (0, 0.0, 0.0);
    for _ in 0..400 {
        let x = 0.1 + (LENGTH - 0.2) * sequence.next();
        let y = -WIDTH / 2.0 + WIDTH * sequence.next();
        let nodes = |x: f64| deck.shape_weights(x, y).map(|w| w.iter().map(|(n, _)| *n).collect::<Vec<_>>());
        if nodes(x - h) != nodes(x) || nodes(x + h) != nodes(x) {
            continue;
        }
        checked += 1;
        assert!(deck.modal_vectors(x, y, &mut phi, &mut slope));
        deck.modal_vectors(x - h, y, &mut left, &mut unused);
        deck.modal_vectors(x + h, y, &mut right, &mut unused);
        let terms = deck.distribution(x, y).expect("on");
        for mode in 0..m {
            slope_error = slope_error.max(((right[mode] - left[mode]) / (2.0 * h) - slope[mode]).abs() / size);
            let from_psi: f64 = terms.iter().map(|(eq, c)| c * solution.shapes[(*eq, mode)]).sum();
            psi_error = psi_error.max((from_psi - phi[mode]).abs() / size);
        }
    }
    println!("{checked} points: slope vs central difference {slope_error:.2e}, psi vs phi {psi_error:.2e}");
    assert!(checked > 300);
    assert!(slope_error < 1e-6 && psi_error < 1e-12);
}

/// Maxwell (1864), Betti (1872): the static deflection at A under a unit load at B equals that
/// at B under a unit load at A.
///
/// Goal: the influence fields of the unstructured deck (loads spread and deflections read with
/// the same weights ψ) are reciprocal, for points in a quadrilateral and in a triangle.
/// Parameters: the distorted mixed mesh; three pairs of points.
/// Tolerance: 1e-9 relative: one Cholesky factor of K, both responses ψ_Aᵀ K⁻¹ ψ_B, round-off only.
#[test]
fn maxwell_betti_reciprocity_on_an_unstructured_deck() {
    let plate = plate(true);
    let (system, solution) = modes(&plate.model);
    let deck = MeshDeck::new(&plate.model, &plate.shells, &system.dofs, solution.shapes.as_ref()).expect("deck");
    let factor = stiffness_factor(&system).expect("factor");
    for (a, b) in [((2.3, -0.7), (5.6, 1.2)), ((0.4, -1.8), (7.1, 0.3)), ((4.0, 0.05), (4.2, -0.1))] {
        let field_a = InfluenceField::new(&factor, &deck.distribution(a.0, a.1).expect("on"));
        let field_b = InfluenceField::new(&factor, &deck.distribution(b.0, b.1).expect("on"));
        let at_a_from_b = field_a.unit_load_response(&deck, b.0, b.1);
        let at_b_from_a = field_b.unit_load_response(&deck, a.0, a.1);
        println!("reciprocity {a:?} {b:?}: {at_a_from_b:.9e} vs {at_b_from_a:.9e}");
        assert!(at_a_from_b < 0.0 && (at_a_from_b - at_b_from_a).abs() < 1e-9 * at_a_from_b.abs());
    }
}

/// Goal: a deck made of no shell, of a shell index out of range or of a vertical shell is refused.
#[test]
fn bad_decks_are_refused() {
    let plate = plate(false);
    let (system, solution) = modes(&plate.model);
    let shapes = solution.shapes.as_ref();
    assert_eq!(MeshDeck::new(&plate.model, &[], &system.dofs, shapes).err(), Some(MeshDeckError::Empty));
    assert!(matches!(
        MeshDeck::new(&plate.model, &[1000], &system.dofs, shapes),
        Err(MeshDeckError::ShellOutOfRange { shell: 1000, .. })
    ));
    let mut vertical = plate.model.clone();
    let base = vertical.nodes.len();
    for position in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]] {
        vertical.add_node(position);
    }
    let section = vertical.shells[0].section;
    let shell = vertical.add_shell(
        ShellNodes::Quad([NodeId(base), NodeId(base + 1), NodeId(base + 2), NodeId(base + 3)]),
        section,
        MassKind::Consistent,
    );
    assert!(matches!(MeshDeck::new(&vertical, &[shell], &system.dofs, shapes), Err(MeshDeckError::NoPlanArea { .. })));
}
