//! Flat shell elements (MITC4 quadrilateral, MITC3 triangle, Allman-type drilling membrane)
//! through the model: patch tests, plate frequencies against closed forms with asserted
//! convergence rates, the MacNeal-Harder (1985) shell benchmarks, and typed errors.
#![allow(clippy::unwrap_used)]

mod common;

use common::relative;
use hashi_core::eigen::{EigenMethod, EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{
    Dof, DofSet, Entity, MassKind, MembranePrestress, Model, ModelError, NodalLoad, NodeId, ShellMaterial, ShellNodes,
    ShellSection, assemble, check_connectivity, check_stiffness, solve_static,
};
use nalgebra::{DMatrix, DVector, Rotation3, Vector3};

fn isotropic(thickness: f64, youngs_modulus: f64, poisson_ratio: f64, density: f64) -> ShellSection {
    ShellSection {
        thickness,
        density,
        material: ShellMaterial::Isotropic { youngs_modulus, poisson_ratio },
        prestress: None,
    }
}

/// Which element a mesh uses.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Element {
    Quad,
    /// Each quadrilateral cell split into two triangles along its diagonal 0-2.
    Triangle,
}

/// A structured mesh of `nx` × `ny` cells on the surface `map(s, t)`, s, t ∈ [0, 1];
/// returns the node ids indexed [j][i] (j along t, i along s).
fn mesh(
    model: &mut Model,
    nx: usize,
    ny: usize,
    element: Element,
    section: ShellSection,
    mass: MassKind,
    map: impl Fn(f64, f64) -> [f64; 3],
) -> Vec<Vec<NodeId>> {
    let grid: Vec<Vec<NodeId>> = (0..=ny)
        .map(|j| (0..=nx).map(|i| model.add_node(map(i as f64 / nx as f64, j as f64 / ny as f64))).collect())
        .collect();
    for j in 0..ny {
        for i in 0..nx {
            let [a, b, c, d] = [grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]];
            match element {
                Element::Quad => {
                    model.add_shell(ShellNodes::Quad([a, b, c, d]), section, mass);
                }
                Element::Triangle => {
                    model.add_shell(ShellNodes::Triangle([a, b, c]), section, mass);
                    model.add_shell(ShellNodes::Triangle([a, c, d]), section, mass);
                }
            }
        }
    }
    grid
}

/// Dense copy of a sparse matrix.
fn dense(matrix: &faer::sparse::SparseColMat<usize, f64>) -> DMatrix<f64> {
    let m = matrix.as_ref();
    let mut out = DMatrix::zeros(m.nrows(), m.ncols());
    let (col_ptr, row_idx, values) = (m.col_ptr(), m.row_idx(), m.val());
    for column in 0..m.ncols() {
        for entry in col_ptr[column]..col_ptr[column + 1] {
            out[(row_idx[entry], column)] += values[entry];
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Patch tests
// ---------------------------------------------------------------------------------------------

/// The MacNeal-Harder (1985) patch: a 0.24 × 0.12 rectangle with four interior nodes, five
/// distorted quadrilaterals (or ten triangles), placed in 3-D by `rotation` about a point.
fn patch_model(element: Element, rotation: &Rotation3<f64>) -> (Model, Vec<[f64; 2]>) {
    let plane = vec![
        [0.0, 0.0],
        [0.24, 0.0],
        [0.24, 0.12],
        [0.0, 0.12],
        [0.04, 0.02],
        [0.18, 0.03],
        [0.16, 0.08],
        [0.08, 0.08],
    ];
    let cells = [[0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7], [4, 5, 6, 7]];
    let mut model = Model::new();
    for [x, y] in &plane {
        let p = rotation * Vector3::new(*x, *y, 0.0) + Vector3::new(1.0, 2.0, 3.0);
        model.add_node([p.x, p.y, p.z]);
    }
    // MacNeal-Harder: E = 1e6, ν = 0.25, t = 0.001.
    let section = isotropic(0.001, 1.0e6, 0.25, 1.0);
    for [a, b, c, d] in cells {
        let [a, b, c, d] = [NodeId(a), NodeId(b), NodeId(c), NodeId(d)];
        match element {
            Element::Quad => {
                model.add_shell(ShellNodes::Quad([a, b, c, d]), section, MassKind::Consistent);
            }
            Element::Triangle => {
                model.add_shell(ShellNodes::Triangle([a, b, c]), section, MassKind::Consistent);
                model.add_shell(ShellNodes::Triangle([a, c, d]), section, MassKind::Consistent);
            }
        }
    }
    (model, plane)
}

/// Exact membrane + bending field in the patch's own axes at (x, y):
/// (u, v, w, θx, θy, θz) with u = 1e-3 (x + y/2) − ω y, v = 1e-3 (y + x/2) + ω x, θz = ω,
/// w = 1e-3 (x² + xy + y²)/2, θx = ∂w/∂y, θy = −∂w/∂x (zero transverse shear).
fn patch_field(x: f64, y: f64, membrane: bool, bending: bool) -> [f64; 6] {
    let omega = 2.0e-4;
    let mut d = [0.0; 6];
    if membrane {
        d[0] = 1e-3 * (x + y / 2.0) - omega * y;
        d[1] = 1e-3 * (y + x / 2.0) + omega * x;
        d[5] = omega;
    }
    if bending {
        d[2] = 1e-3 * (x * x + x * y + y * y) / 2.0;
        d[3] = 1e-3 * (y + x / 2.0);
        d[4] = -1e-3 * (x + y / 2.0);
    }
    d
}

/// Form B of the patch test: the exact field imposed at the four boundary nodes, the interior
/// nodes' 24 DOFs solved from K_ii u_i = −K_ib u_b; returns the largest error of the interior
/// DOFs relative to the field's largest value.
fn patch_error(element: Element, membrane: bool, bending: bool) -> f64 {
    let rotation = Rotation3::from_euler_angles(0.5, -0.3, 0.9);
    let (model, plane) = patch_model(element, &rotation);
    let system = assemble(&model).unwrap();
    let k = dense(&system.stiffness);
    // With no supports, equation 6 node + dof is that DOF (DofMap numbers free DOFs in order).
    let exact: Vec<f64> = plane
        .iter()
        .flat_map(|[x, y]| {
            let d = patch_field(*x, *y, membrane, bending);
            let u = rotation * Vector3::new(d[0], d[1], d[2]);
            let r = rotation * Vector3::new(d[3], d[4], d[5]);
            [u.x, u.y, u.z, r.x, r.y, r.z]
        })
        .collect();
    let (boundary, interior): (Vec<usize>, Vec<usize>) = (0..48).partition(|i| i / 6 < 4);
    let k_ii = DMatrix::from_fn(24, 24, |a, b| k[(interior[a], interior[b])]);
    let k_ib = DMatrix::from_fn(24, 24, |a, b| k[(interior[a], boundary[b])]);
    let u_b = DVector::from_fn(24, |a, _| exact[boundary[a]]);
    let u_i = k_ii.lu().solve(&(-(k_ib * u_b))).unwrap();
    let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    (0..24).map(|a| (u_i[a] - exact[interior[a]]).abs()).fold(0.0, f64::max) / scale
}

/// MacNeal & Harder, "A proposed standard set of problems to test finite element accuracy",
/// Finite Elements in Analysis and Design 1 (1985) 3-20, Fig. 2 (patch test).
///
/// ```text
///  (0,0.12) 4 ___________________ 3 (0.24,0.12)
///           |  \8_________7 /    |     interior nodes 5 (0.04,0.02), 6 (0.18,0.03),
///           |   |         |      |                    7 (0.16,0.08), 8 (0.08,0.08)
///           |   |5________ 6\    |
///  (0,0)    1 /______________\___2 (0.24,0)
/// ```
/// Goal: a constant membrane strain with a rigid in-plane rotation (u = 1e-3 (x + y/2) − ω y,
/// v = 1e-3 (y + x/2) + ω x, θz = ω = 2e-4 rad) and a constant curvature (w = 1e-3 (x² + xy +
/// y²)/2, θx = ∂w/∂y, θy = −∂w/∂x) imposed at the corners are reproduced exactly at the
/// interior nodes, in all six DOFs, on the patch tilted in 3-D (Euler angles 0.5, −0.3, 0.9 rad),
/// for the quadrilateral (5 elements) and the triangle (10 elements).
/// Parameters: E = 1e6 Pa, ν = 0.25, t = 0.001 m (MacNeal-Harder's). Units: m, rad.
/// Tolerance: 1e-9 of the largest nodal value: an exact field leaves only the round-off of a
/// 24-equation solve whose stiffnesses span ~10 orders of magnitude (membrane E t vs bending
/// E t³ / 12 on 0.1 m elements).
#[test]
fn macneal_harder_1985_patch_test_membrane_and_bending() {
    for element in [Element::Quad, Element::Triangle] {
        let membrane = patch_error(element, true, false);
        let bending = patch_error(element, false, true);
        let both = patch_error(element, true, true);
        println!("{element:?}: membrane {membrane:e}, bending {bending:e}, both {both:e}");
        assert!(membrane < 1e-9, "{element:?} membrane patch error {membrane:e}");
        assert!(bending < 1e-9, "{element:?} bending patch error {bending:e}");
        assert!(both < 1e-9, "{element:?} combined patch error {both:e}");
    }
}

// ---------------------------------------------------------------------------------------------
// Square plate frequencies
// ---------------------------------------------------------------------------------------------

/// Plate of the frequency tests: a = 1 m, t = 2 mm (t/a = 0.002: the Reissner-Mindlin shear
/// correction to the Kirchhoff frequency is ~1e-5, far below the discretisation errors
/// measured), steel E = 2.1e11 Pa, ν = 0.3, ρ = 7850 kg/m³.
const SIDE: f64 = 1.0;
const PLATE_THICKNESS: f64 = 0.002;

fn plate_rigidity() -> f64 {
    2.1e11 * PLATE_THICKNESS.powi(3) / (12.0 * (1.0 - 0.09))
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Edges {
    /// Hard simple support: w = 0 and the rotation about the edge normal (the slope along the
    /// edge) = 0.
    SimplySupported,
    /// w = 0 and both rotations = 0.
    Clamped,
}

/// Supports the edges of the square plate meshed as `grid` ([j][i]) and holds the in-plane DOFs
/// and the drilling rotations everywhere (a pure plate problem).
fn support_plate_edges(model: &mut Model, grid: &[Vec<NodeId>], edges: Edges) {
    let n = grid.len() - 1;
    for j in 0..=n {
        for i in 0..=n {
            let mut fixed = vec![Dof::TranslationX, Dof::TranslationY, Dof::RotationZ];
            let on_x_edge = i == 0 || i == n; // edge parallel to y
            let on_y_edge = j == 0 || j == n; // edge parallel to x
            if on_x_edge || on_y_edge {
                fixed.push(Dof::TranslationZ);
                match edges {
                    Edges::Clamped => fixed.extend([Dof::RotationX, Dof::RotationY]),
                    Edges::SimplySupported => {
                        if on_x_edge {
                            fixed.push(Dof::RotationX);
                        }
                        if on_y_edge {
                            fixed.push(Dof::RotationY);
                        }
                    }
                }
            }
            model.add_support(grid[j][i], DofSet::of(&fixed));
        }
    }
}

/// Lowest frequency (Hz) of the square plate with `n` × `n` cells, in-plane DOFs and drilling
/// rotations held (a pure plate problem).
fn plate_frequency(n: usize, element: Element, mass: MassKind, edges: Edges, prestress: Option<f64>) -> f64 {
    let mut section = isotropic(PLATE_THICKNESS, 2.1e11, 0.3, 7850.0);
    section.prestress =
        prestress.map(|n| MembranePrestress { force_x: n, force_y: n, force_xy: 0.0, x_axis: [1.0, 0.0, 0.0] });
    let mut model = Model::new();
    let grid = mesh(&mut model, n, n, element, section, mass, |s, t| [SIDE * s, SIDE * t, 0.0]);
    support_plate_edges(&mut model, &grid, edges);
    let system = assemble(&model).unwrap();
    let options =
        EigenOptions { selection: ModeSelection::Lowest(1), method: EigenMethod::Automatic, ..Default::default() };
    solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap().frequencies_hz()[0]
}

fn simply_supported_exact_hz() -> f64 {
    // Leissa (1969) eq. 4.20 / Table 4.1, mode (1,1): f = (π/2)(2/a²) √(D/ρt).
    std::f64::consts::FRAC_PI_2 * (2.0 / (SIDE * SIDE)) * (plate_rigidity() / (7850.0 * PLATE_THICKNESS)).sqrt()
}

/// Observed rates log₂(e_n / e_2n) for the meshes given.
fn rates(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|pair| (pair[0] / pair[1]).log2()).collect()
}

/// Meshes (cells per side) of the convergence studies.
const MESHES: [usize; 4] = [4, 8, 16, 32];

/// Leissa, *Vibration of Plates*, NASA SP-160 (1969), eq. 4.20 (Navier solution), mode (1,1)
/// of the simply supported square plate: f = (π/2)(2/a²) √(D/ρt), D = E t³ / (12 (1 − ν²)).
///
/// ```text
///   y ^   ss (w = 0, rx = 0 on x = 0, a; ry = 0 on y = 0, a)
///     +-----+-----+-----+-----+
///     |     |     |     |     |   n × n quadrilaterals (or 2 n² triangles),
///     +-----+-----+-----+-----+   n = 4, 8, 16, 32
///     |     |     |     |     |
///     +-----+-----+-----+-----+--> x      a = 1 m
/// ```
/// Goal: the fundamental frequency converges at second order (bilinear / DKT kinematics) for
/// both elements and both mass kinds; consistent mass from above, lumped from below.
/// Parameters: a = 1 m, t = 2 mm, E = 2.1e11 Pa, ν = 0.3, ρ = 7850 kg/m³ (exact 9.834 Hz);
/// in-plane DOFs and drilling rotations held (a pure plate problem); hard simple supports.
/// Tolerances: observed rates on the two finest pairs within 2 ± 0.1 (measured 1.95-2.02: the
/// reference is exact, the errors 1e-2..5e-4 are far above the solver's 1e-10 and the
/// Kirchhoff-Mindlin difference ~1e-5); the 32 × 32 error below 0.15 % (measured 0.04-0.12 %).
#[test]
fn leissa_1969_simply_supported_square_plate_frequency_converges_at_second_order() {
    let exact = simply_supported_exact_hz();
    for element in [Element::Quad, Element::Triangle] {
        for mass in [MassKind::Consistent, MassKind::Lumped] {
            let frequencies: Vec<f64> =
                MESHES.iter().map(|n| plate_frequency(*n, element, mass, Edges::SimplySupported, None)).collect();
            let errors: Vec<f64> = frequencies.iter().map(|f| relative(*f, exact)).collect();
            let observed = rates(&errors);
            println!("SS {element:?} {mass:?}: exact {exact} Hz, computed {frequencies:?}, rates {observed:?}");
            for rate in &observed[1..] {
                assert!((rate - 2.0).abs() < 0.1, "{element:?} {mass:?}: rates {observed:?}");
            }
            assert!(errors[3] < 1.5e-3, "{element:?} {mass:?}: errors {errors:?}");
            for f in &frequencies {
                match mass {
                    MassKind::Consistent => assert!(*f > exact, "{element:?} consistent below: {frequencies:?}"),
                    MassKind::Lumped => assert!(*f < exact, "{element:?} lumped above: {frequencies:?}"),
                }
            }
        }
    }
}

/// Leissa (1969), Table 4.23: fully clamped square plate, λ² = ω a² √(ρt/D) = 35.99.
///
/// ```text
///   ///////////////////////
///   /+-----+-----+-----+ /   all four edges clamped: w = rx = ry = 0
///   /|     |     |     | /   n × n cells, n = 4, 8, 16, 32
///   /+-----+-----+-----+ /
///   ///////////////////////
/// ```
/// Goal: second-order convergence to Leissa's value, both elements and mass kinds.
/// Parameters: as for the simply supported plate (exact 17.93 Hz from λ² = 35.99).
/// Tolerances: Leissa's four digits (±0.005 in λ², 1.4e-4 relative) are too few for a rate from
/// errors at the finest meshes, so the rate is the reference-free log₂((f₈ − f₁₆)/(f₁₆ − f₃₂)),
/// within 2 ± 0.25 (measured 1.91-2.18; the coarse meshes are still pre-asymptotic), and the
/// Richardson extrapolation f₃₂ + (f₃₂ − f₁₆)/3 must agree with Leissa within 5e-4 (measured
/// ≤ 3e-4; reference uncertainty 1.4e-4).
#[test]
fn leissa_1969_clamped_square_plate_frequency_converges_at_second_order() {
    let exact =
        35.99 / (2.0 * std::f64::consts::PI * SIDE * SIDE) * (plate_rigidity() / (7850.0 * PLATE_THICKNESS)).sqrt();
    for element in [Element::Quad, Element::Triangle] {
        for mass in [MassKind::Consistent, MassKind::Lumped] {
            let f: Vec<f64> = MESHES.iter().map(|n| plate_frequency(*n, element, mass, Edges::Clamped, None)).collect();
            let rate = ((f[1] - f[2]) / (f[2] - f[3])).log2();
            let extrapolated = f[3] + (f[3] - f[2]) / 3.0;
            println!(
                "CC {element:?} {mass:?}: exact {exact} Hz, computed {f:?}, rate {rate}, extrapolated {extrapolated} ({:e})",
                relative(extrapolated, exact)
            );
            assert!((rate - 2.0).abs() < 0.25, "{element:?} {mass:?}: rate {rate}, {f:?}");
            assert!(relative(extrapolated, exact) < 5e-4, "{element:?} {mass:?}: {extrapolated} vs {exact}");
        }
    }
}

/// Membrane prestress: for the simply supported plate under uniform tension N_x = N_y = N
/// (N/m), the Navier mode (1,1) gives ω² ρt = D k⁴ + N k², k² = 2 (π/a)² (Leissa 1969, §4.1
/// with in-plane forces; Timoshenko & Woinowsky-Krieger's plate equation D∇⁴w − N∇²w + ρt ẅ = 0).
///
/// ```text
///   N -> +-------+ <- N ... and N in y: tension stiffens the plate out of plane
/// ```
/// Goal: the geometric stiffness of the prestress raises the frequency by the exact factor.
/// Parameters: the plate above, N = 200 N/m (a 3.2 % frequency rise), quadrilaterals and
/// triangles, consistent mass, 16 × 16 and 32 × 32.
/// Tolerances: the ratio f(N)/f(0) on one mesh cancels most of the discretisation error; at
/// 32 × 32 it must match the exact ratio within 1e-4 (measured ~4e-5 for the quadrilateral;
/// 1.7e-4 at 16 × 16, where it is not asserted); the frequency itself converges at second
/// order (rate 16 → 32 within 2 ± 0.1).
#[test]
fn leissa_1969_prestressed_simply_supported_plate_frequency() {
    let n_force = 200.0;
    let k2 = 2.0 * (std::f64::consts::PI / SIDE).powi(2);
    let exact = ((plate_rigidity() * k2 * k2 + n_force * k2) / (7850.0 * PLATE_THICKNESS)).sqrt()
        / (2.0 * std::f64::consts::PI);
    let exact_ratio = exact / simply_supported_exact_hz();
    for element in [Element::Quad, Element::Triangle] {
        let mut errors = Vec::new();
        for n in [8, 16, 32] {
            let with = plate_frequency(n, element, MassKind::Consistent, Edges::SimplySupported, Some(n_force));
            let without = plate_frequency(n, element, MassKind::Consistent, Edges::SimplySupported, None);
            let ratio = with / without;
            println!("prestress {element:?} {n}: {with} Hz vs {exact}; ratio {ratio} vs {exact_ratio}");
            if n == 32 {
                assert!(relative(ratio, exact_ratio) < 1e-4, "{element:?} {n}: {ratio} vs {exact_ratio}");
            }
            errors.push(relative(with, exact));
        }
        let observed = rates(&errors);
        assert!((observed[1] - 2.0).abs() < 0.1, "{element:?}: {observed:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// MacNeal-Harder shell benchmarks
// ---------------------------------------------------------------------------------------------

fn scordelis_lo(n: usize, element: Element) -> f64 {
    let (radius, half_length, angle) = (25.0, 25.0, 40f64.to_radians());
    let section = isotropic(0.25, 4.32e8, 0.0, 0.0);
    let mut model = Model::new();
    let grid = mesh(&mut model, n, n, element, section, MassKind::Consistent, |s, t| {
        let phi = angle * s;
        [radius * phi.sin(), half_length * t, radius * phi.cos()]
    });
    for j in 0..=n {
        for i in 0..=n {
            let mut fixed = Vec::new();
            if i == 0 {
                // Symmetry about x = 0 (the crown line).
                fixed.extend([Dof::TranslationX, Dof::RotationY, Dof::RotationZ]);
            }
            if j == 0 {
                // Symmetry about y = 0 (mid-span).
                fixed.extend([Dof::TranslationY, Dof::RotationX, Dof::RotationZ]);
            }
            if j == n {
                // Rigid diaphragm: no displacement in its plane (x, z).
                fixed.extend([Dof::TranslationX, Dof::TranslationZ]);
            }
            fixed.sort();
            fixed.dedup();
            if !fixed.is_empty() {
                model.add_support(grid[j][i], DofSet::of(&fixed));
            }
        }
    }
    // Self weight 90 lb/ft² of shell surface: consistent nodal loads q ∫ Nᵢ dA = q A/4 for
    // the rectangular facets (A/3 of each triangle's area for triangles).
    let mut loads = vec![0.0; model.node_count()];
    for shell in &model.shells {
        let nodes = shell.nodes.as_slice();
        let p: Vec<Vector3<f64>> = nodes.iter().map(|node| Vector3::from(model.position(*node))).collect();
        let area = if nodes.len() == 4 {
            0.5 * (p[2] - p[0]).cross(&(p[3] - p[1])).norm()
        } else {
            0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm()
        };
        for node in nodes {
            loads[node.0] += 90.0 * area / nodes.len() as f64;
        }
    }
    let loads: Vec<NodalLoad> = loads
        .iter()
        .enumerate()
        .map(|(node, value)| NodalLoad { node: NodeId(node), components: [0.0, 0.0, -value, 0.0, 0.0, 0.0] })
        .collect();
    let system = assemble(&model).unwrap();
    let solution = solve_static(&system, &[loads]).unwrap();
    -solution[0].displacement(grid[0][n], Dof::TranslationZ)
}

/// MacNeal & Harder (1985), Fig. 5 and Table 6: the Scordelis-Lo roof. A cylindrical roof
/// under its own weight, supported on rigid diaphragms at its curved ends, free along its
/// straight edges; reference vertical displacement at the mid-point of a free edge 0.3024 ft.
///
/// ```text
///            diaphragm (ux = uz = 0)
///              _______
///           .-'   |   '-.      R = 25 ft, L = 50 ft, 80° arc (±40°)
///         .'      |      '.    t = 0.25 ft, E = 4.32e8 lb/ft², ν = 0
///        /  free  |  (crown)\  gravity 90 lb/ft² of surface
///       A edge    |          \ A = mid-point of the free edge: w_A
///   quarter model: φ ∈ [0, 40°], y ∈ [0, 25 ft], symmetry at φ = 0 and y = 0, n × n cells
/// ```
/// Goal: the vertical displacement at A within the benchmark's accepted accuracy on a
/// practical mesh, and converged (mesh-independent).
/// Parameters as sketched (units ft, lb); consistent nodal loads q A / (nodes) per facet.
/// Tolerances: 0.3024 is itself ~0.5 % above the value that deep-shell elements converge to
/// (≈ 0.300-0.301 ft; our 24 × 24 quadrilaterals give 0.3014), so 1 % at 16 × 16 for the
/// quadrilateral (measured 0.998) and 2 % for the triangle at 24 × 24 (measured 0.989; the
/// Allman triangle's membrane converges more slowly on this membrane-dominated problem); the
/// 16 → 24 change of the quadrilateral below 0.2 % (measured 0.1 %).
#[test]
fn macneal_harder_1985_scordelis_lo_roof() {
    let reference = 0.3024;
    let quad_16 = scordelis_lo(16, Element::Quad);
    let quad_24 = scordelis_lo(24, Element::Quad);
    let triangle_24 = scordelis_lo(24, Element::Triangle);
    println!(
        "Scordelis-Lo ratios: quad 16x16 {}, quad 24x24 {}, triangle 24x24 {}",
        quad_16 / reference,
        quad_24 / reference,
        triangle_24 / reference
    );
    assert!(relative(quad_16, reference) < 0.01, "quad 16x16: {quad_16} ft");
    assert!(relative(quad_24, quad_16) < 0.002, "quad 16 -> 24: {quad_16} -> {quad_24}");
    assert!(relative(triangle_24, reference) < 0.02, "triangle 24x24: {triangle_24} ft");
}

fn pinched_cylinder(n: usize, element: Element) -> f64 {
    let (radius, half_length) = (300.0, 300.0);
    let section = isotropic(3.0, 3.0e6, 0.3, 0.0);
    let mut model = Model::new();
    let grid = mesh(&mut model, n, n, element, section, MassKind::Consistent, |s, t| {
        let phi = std::f64::consts::FRAC_PI_2 * s;
        [radius * phi.sin(), half_length * t, radius * phi.cos()]
    });
    for j in 0..=n {
        for i in 0..=n {
            let mut fixed = Vec::new();
            if i == 0 {
                fixed.extend([Dof::TranslationX, Dof::RotationY, Dof::RotationZ]);
            }
            if i == n {
                fixed.extend([Dof::TranslationZ, Dof::RotationX, Dof::RotationY]);
            }
            if j == 0 {
                fixed.extend([Dof::TranslationY, Dof::RotationX, Dof::RotationZ]);
            }
            if j == n {
                fixed.extend([Dof::TranslationX, Dof::TranslationZ]);
            }
            fixed.sort();
            fixed.dedup();
            if !fixed.is_empty() {
                model.add_support(grid[j][i], DofSet::of(&fixed));
            }
        }
    }
    let load = NodalLoad { node: grid[0][0], components: [0.0, 0.0, -0.25, 0.0, 0.0, 0.0] };
    let system = assemble(&model).unwrap();
    let solution = solve_static(&system, &[vec![load]]).unwrap();
    -solution[0].displacement(grid[0][0], Dof::TranslationZ)
}

/// MacNeal & Harder (1985), Fig. 8 and Table 10: the pinched cylinder with end diaphragms.
/// Two opposite radial point loads P at mid-length; reference radial displacement under the
/// load 1.8248e-5 in for P = 1 lb.
///
/// ```text
///        P |                      R = 300 in, L = 600 in, t = 3 in
///      .---v---.                  E = 3e6 psi, ν = 0.3, P = 1 lb
///     /    |    \    diaphragms at both ends (ux = uz = 0 in their plane)
///    |     +     |   octant model: φ ∈ [0, 90°], y ∈ [0, 300 in], load P/4 at (φ = 0, y = 0),
///     \    ^    /    symmetry at φ = 0, φ = 90° and y = 0; n × n cells
///      '---|---'
///        P
/// ```
/// Goal: the displacement under the load converges (from below) to the reference.
/// Parameters as sketched (units in, lb).
/// Tolerances: this bending-dominated point-load problem converges slowly for bilinear shells
/// (MITC4 is published at ~0.93 at 16 × 16); at 32 × 32 we require 1.5 % for the quadrilateral
/// (measured 0.989) and 1 % for the DKT triangle (measured 0.998), and monotone convergence
/// from below over 8, 16, 32 cells.
#[test]
fn macneal_harder_1985_pinched_cylinder() {
    let reference = 1.8248e-5;
    for (element, tolerance) in [(Element::Quad, 0.015), (Element::Triangle, 0.01)] {
        let w: Vec<f64> = [8, 16, 32].iter().map(|n| pinched_cylinder(*n, element)).collect();
        let ratios: Vec<f64> = w.iter().map(|w| w / reference).collect();
        println!("pinched cylinder {element:?}: ratios at 8, 16, 32 cells {ratios:?}");
        assert!(ratios[0] < ratios[1] && ratios[1] < ratios[2] && ratios[2] < 1.0, "{element:?}: {ratios:?}");
        assert!(relative(w[2], reference) < tolerance, "{element:?}: {ratios:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Facets at angles, connectivity, mechanisms, typed errors
// ---------------------------------------------------------------------------------------------

/// A free box girder segment (four walls of quadrilaterals, corners where facets meet at 90°,
/// plus one triangle-meshed wall) has exactly six zero-stiffness modes: the drilling stiffness
/// and the local frames join the facets without spurious mechanisms. Tolerance 1e-9 of the
/// largest eigenvalue (round-off on a 200-DOF matrix).
#[test]
fn free_box_segment_has_exactly_six_rigid_body_modes() {
    let section = isotropic(0.02, 2.1e11, 0.3, 7850.0);
    let mut model = Model::new();
    // Cross-section corners (y, z) going round the box; 2 cells along x (3 m), 2 per wall.
    let corners = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.5], [0.0, 1.5]];
    let per_wall = 2;
    let ring: Vec<[f64; 2]> = (0..4)
        .flat_map(|w| {
            let (a, b) = (corners[w], corners[(w + 1) % 4]);
            (0..per_wall).map(move |k| {
                let s = k as f64 / per_wall as f64;
                [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]
            })
        })
        .collect();
    let stations = 3;
    let ids: Vec<Vec<NodeId>> =
        (0..stations).map(|i| ring.iter().map(|[y, z]| model.add_node([1.5 * i as f64, *y, *z])).collect()).collect();
    for i in 0..stations - 1 {
        for k in 0..ring.len() {
            let next = (k + 1) % ring.len();
            let [a, b, c, d] = [ids[i][k], ids[i][next], ids[i + 1][next], ids[i + 1][k]];
            if k / per_wall == 3 {
                model.add_shell(ShellNodes::Triangle([a, b, c]), section, MassKind::Consistent);
                model.add_shell(ShellNodes::Triangle([a, c, d]), section, MassKind::Consistent);
            } else {
                model.add_shell(ShellNodes::Quad([a, b, c, d]), section, MassKind::Lumped);
            }
        }
    }
    let system = assemble(&model).unwrap();
    let k = dense(&system.stiffness);
    let mut values: Vec<f64> = k.symmetric_eigen().eigenvalues.iter().copied().collect();
    values.sort_by(f64::total_cmp);
    let largest = values[values.len() - 1];
    let zeros = values.iter().filter(|v| v.abs() < 1e-9 * largest).count();
    assert_eq!(zeros, 6, "lowest eigenvalues {:?}", &values[..8]);
    // Supported at one end, it is a proper structure: no mechanism, all DOFs stiff.
    for node in &ids[0] {
        model.add_support(*node, DofSet::ALL);
    }
    let system = assemble(&model).unwrap();
    check_connectivity(&model).unwrap();
    check_stiffness(&system).unwrap();
    assert!(relative(model.total_mass(), 7850.0 * 0.02 * 3.0 * 7.0) < 1e-12);
}

/// A plate held only out of plane (uz at its corners) can slide and spin in its plane: the
/// mechanism check finds it; an unconnected node and a part with no support are reported.
#[test]
fn shell_models_report_mechanisms_and_connectivity_errors() {
    let section = isotropic(0.01, 2.1e11, 0.3, 7850.0);
    let mut model = Model::new();
    let grid = mesh(&mut model, 2, 2, Element::Quad, section, MassKind::Consistent, |s, t| [s, t, 0.0]);
    for corner in [grid[0][0], grid[0][2], grid[2][0], grid[2][2]] {
        model.add_support(corner, DofSet::of(&[Dof::TranslationZ]));
    }
    check_connectivity(&model).unwrap();
    let error = check_stiffness(&assemble(&model).unwrap()).unwrap_err();
    assert!(matches!(error, ModelError::Mechanism { .. }), "{error}");

    let loose = model.add_node([5.0, 5.0, 0.0]);
    assert_eq!(check_connectivity(&model).unwrap_err(), ModelError::UnconnectedNode { node: loose });

    let mut floating = Model::new();
    mesh(&mut floating, 1, 1, Element::Triangle, section, MassKind::Consistent, |s, t| [s, t, 0.0]);
    assert!(matches!(check_connectivity(&floating).unwrap_err(), ModelError::UnsupportedPart { node_count: 4, .. }));
}

/// Every kind of bad shell input is a typed error naming shell 1 (shell 0 is valid).
#[test]
fn bad_shell_input_gives_typed_errors_naming_the_shell() {
    let good = isotropic(0.01, 2.1e11, 0.3, 7850.0);
    let build = |positions: &[[f64; 3]], section: ShellSection| -> ModelError {
        let mut model = Model::new();
        let base: Vec<NodeId> =
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]].iter().map(|p| model.add_node(*p)).collect();
        model.add_shell(ShellNodes::Triangle([base[0], base[1], base[2]]), good, MassKind::Consistent);
        let nodes: Vec<NodeId> = positions.iter().map(|p| model.add_node(*p)).collect();
        let shell = match nodes.len() {
            4 => ShellNodes::Quad([nodes[0], nodes[1], nodes[2], nodes[3]]),
            _ => ShellNodes::Triangle([nodes[0], nodes[1], nodes[2]]),
        };
        model.add_shell(shell, section, MassKind::Lumped);
        assemble(&model).unwrap_err()
    };
    let square = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];

    let error = build(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]], good);
    assert!(matches!(error, ModelError::ZeroAreaShell { shell: 1, .. }), "{error}");
    let error = build(&[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.0, 2.0, 0.0]], good);
    assert_eq!(error, ModelError::DegenerateShell { shell: 1, corner: 2 });
    let error = build(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.2], [1.0, 1.0, 0.0], [0.0, 1.0, 0.2]], good);
    assert!(matches!(error, ModelError::WarpedShell { shell: 1, .. }), "{error}");

    let thin = ShellSection { thickness: 0.0, ..good };
    assert_eq!(
        build(&square, thin),
        ModelError::NonPositiveSectionProperty { entity: Entity::Shell(1), property: "thickness", value: 0.0 }
    );
    let heavy = ShellSection { density: -1.0, ..good };
    assert!(matches!(build(&square, heavy), ModelError::NegativeMass { entity: Entity::Shell(1), .. }));
    let rubber = isotropic(0.01, 2.1e11, 0.5, 7850.0);
    assert!(matches!(build(&square, rubber), ModelError::InvalidMaterial { entity: Entity::Shell(1), .. }));
    let soft = isotropic(0.01, -2.1e11, 0.3, 7850.0);
    assert!(matches!(
        build(&square, soft),
        ModelError::NonPositiveSectionProperty { entity: Entity::Shell(1), property: "youngs_modulus", .. }
    ));
    let orthotropic = |nu12: f64, axis_1: [f64; 3]| ShellSection {
        material: ShellMaterial::Orthotropic {
            youngs_modulus_1: 1e10,
            youngs_modulus_2: 4e10,
            poisson_ratio_12: nu12,
            shear_modulus_12: 1e9,
            shear_modulus_13: 1e9,
            shear_modulus_23: 1e9,
            axis_1,
        },
        ..good
    };
    assert!(matches!(
        build(&square, orthotropic(0.6, [1.0, 0.0, 0.0])),
        ModelError::InvalidMaterial { entity: Entity::Shell(1), .. }
    ));
    assert_eq!(
        build(&square, orthotropic(0.2, [0.0, 0.0, 1.0])),
        ModelError::AxisNormalToShell { shell: 1, field: "axis_1" }
    );
    let nan = ShellSection { thickness: f64::NAN, ..good };
    assert!(matches!(build(&square, nan), ModelError::NonFiniteValue { entity: Entity::Shell(1), .. }));

    let mut model = Model::new();
    let a = model.add_node([0.0; 3]);
    let b = model.add_node([1.0, 0.0, 0.0]);
    model.add_shell(ShellNodes::Triangle([a, b, NodeId(7)]), good, MassKind::Consistent);
    assert!(matches!(
        model.validate().unwrap_err(),
        ModelError::NodeOutOfRange { entity: Entity::Shell(0), node: NodeId(7), .. }
    ));
    model.shells[0].nodes = ShellNodes::Triangle([a, b, b]);
    assert_eq!(model.validate().unwrap_err(), ModelError::SelfConnected { entity: Entity::Shell(0), node: b });
}

/// Tip displacements (in the load's direction) of the MacNeal-Harder twisted beam on an
/// `nw` × `nl` mesh: (load along the tip's width, load normal to the tip's plane).
fn twisted_beam(nw: usize, nl: usize, element: Element) -> (f64, f64) {
    let (length, width, twist) = (12.0, 1.1, std::f64::consts::FRAC_PI_2);
    let section = isotropic(0.32, 29.0e6, 0.22, 0.0);
    let mut model = Model::new();
    let grid = mesh(&mut model, nl, nw, element, section, MassKind::Consistent, |s, t| {
        let angle = twist * s;
        let across = width * (t - 0.5);
        [length * s, across * angle.cos(), across * angle.sin()]
    });
    for row in &grid {
        model.add_support(row[0], DofSet::ALL);
    }
    // Unit tip load shared by the tip nodes like a linear edge's consistent load.
    let shares: Vec<f64> =
        (0..=nw).map(|j| if j == 0 || j == nw { 0.5 / nw as f64 } else { 1.0 / nw as f64 }).collect();
    let case = |direction: [f64; 3]| -> Vec<NodalLoad> {
        (0..=nw)
            .map(|j| NodalLoad {
                node: grid[j][nl],
                components: [0.0, shares[j] * direction[1], shares[j] * direction[2], 0.0, 0.0, 0.0],
            })
            .collect()
    };
    // At the tip the width is along z: "in-plane" is z, "out-of-plane" is y.
    let system = assemble(&model).unwrap();
    let solution = solve_static(&system, &[case([0.0, 0.0, 1.0]), case([0.0, 1.0, 0.0])]).unwrap();
    let tip = grid[nw / 2][nl];
    (solution[0].displacement(tip, Dof::TranslationZ), solution[1].displacement(tip, Dof::TranslationY))
}

/// MacNeal & Harder (1985), Fig. 9 and Table 11: the twisted beam, a cantilever strip twisted
/// through 90° from root to tip, loaded at the tip by a unit force along the tip's width
/// ("in-plane", reference 5.424e-3 in) or normal to it ("out-of-plane", reference 1.754e-3 in).
///
/// ```text
///   root (clamped)                               tip (width along z)
///   width along y  ===~~~~---___   ...  ___---~~~~|||   L = 12 in, width 1.1 in, t = 0.32 in
///                        90° twist about x                E = 29e6 psi, ν = 0.22, P = 1 lb
/// ```
/// Goal: warped quadrilaterals (every element of the twisted strip is warped, ~0.016 of its
/// diagonal, handled by projection plus rigid offsets) reproduce the reference on
/// MacNeal-Harder's own 2 × 12 mesh; the flat triangles converge to it.
/// Parameters as sketched (in, lb); the load is shared by the tip nodes like a consistent edge
/// load, and the displacement is read at the tip's middle node.
/// Tolerances: 1 % for the quadrilateral at 2 × 12 (measured 0.4 % and 0.3 %) and for the
/// triangle at 8 × 48 (measured 0.5 % and 0.8 %; DKT has no transverse shear, which this
/// fairly thick strip, t / width = 0.29, has a little of; at 2 × 12 the triangle is 1.6 % and 7 %
/// low).
#[test]
fn macneal_harder_1985_twisted_beam() {
    let (in_plane_reference, out_of_plane_reference) = (5.424e-3, 1.754e-3);
    for (element, nw, nl) in [(Element::Quad, 2, 12), (Element::Triangle, 8, 48)] {
        let (in_plane, out_of_plane) = twisted_beam(nw, nl, element);
        println!(
            "twisted beam {element:?} {nw}x{nl}: in-plane ratio {}, out-of-plane ratio {}",
            in_plane / in_plane_reference,
            out_of_plane / out_of_plane_reference
        );
        assert!(relative(in_plane, in_plane_reference) < 0.01, "{element:?}: in-plane {in_plane:e}");
        assert!(relative(out_of_plane, out_of_plane_reference) < 0.01, "{element:?}: out-of-plane {out_of_plane:e}");
    }
}

// ---------------------------------------------------------------------------------------------
// Stress resultants
// ---------------------------------------------------------------------------------------------

/// MacNeal & Harder (1985), Fig. 2 (the patch of the patch test above), for stress recovery.
///
/// Goal: the constant states imposed at all nodes (u, v from ε = (1, 1, 1)e-3 plus a rigid
/// rotation; w with κ = (−1, −1, −1)e-3, κ_x = ∂β_x/∂x with β the normal's rotation) give, in
/// every element, N = t C ε and M = t³/12 C κ exactly, in the patch's own axes although the
/// patch is tilted in 3-D (the reference axis is the patch's x), and zero transverse shear; the
/// axes turn with the reference axis: with x_r along the patch's y (and y_r along its −x), N_x
/// and N_y swap (equal here) and N_xy, M_xy change sign.
/// Parameters: E = 1e6 Pa, ν = 0.25, t = 0.001 m, Euler angles (0.5, −0.3, 0.9) rad.
/// Tolerance: 1e-9 of the largest resultant (measured 1.5e-13): the field is exact for both
/// elements, so only round-off of 6n-term products remains; the shear relative to
/// 5/6 t G × the largest rotation (the terms that cancel in γ = ∇w + β).
#[test]
fn macneal_harder_1985_patch_stress_resultants_are_exact() {
    use hashi_core::fem::shell_resultant_operator;
    let rotation = Rotation3::from_euler_angles(0.5, -0.3, 0.9);
    let (young, poisson, thickness) = (1.0e6, 0.25, 0.001);
    let c = young / (1.0 - poisson * poisson);
    let strain_resultant = |e: [f64; 3], rigidity: f64| {
        [
            rigidity * c * (e[0] + poisson * e[1]),
            rigidity * c * (poisson * e[0] + e[1]),
            rigidity * c * 0.5 * (1.0 - poisson) * e[2],
        ]
    };
    let membrane = strain_resultant([1e-3; 3], thickness);
    let moments = strain_resultant([-1e-3; 3], thickness.powi(3) / 12.0);
    // γ = ∇w + β cancels terms of the size of the largest rotation, 1e-3 (0.24 + 0.12/2) rad:
    // the transverse shear's round-off is relative to 5/6 t G times that.
    let shear_scale = 5.0 / 6.0 * thickness * young / (2.0 * (1.0 + poisson)) * 3e-4;
    let x_axis = rotation * Vector3::x();
    let y_axis = rotation * Vector3::y();
    for element in [Element::Quad, Element::Triangle] {
        let (model, plane) = patch_model(element, &rotation);
        let nodal: Vec<[f64; 6]> = plane
            .iter()
            .map(|[x, y]| {
                let d = patch_field(*x, *y, true, true);
                let u = rotation * Vector3::new(d[0], d[1], d[2]);
                let r = rotation * Vector3::new(d[3], d[4], d[5]);
                [u.x, u.y, u.z, r.x, r.y, r.z]
            })
            .collect();
        let mut worst: f64 = 0.0;
        for shell in &model.shells {
            let positions: Vec<[f64; 3]> = shell.nodes.as_slice().iter().map(|n| model.position(*n)).collect();
            let u: Vec<f64> = shell.nodes.as_slice().iter().flat_map(|n| nodal[n.0]).collect();
            for (axis, sign) in [(x_axis, 1.0), (y_axis, -1.0)] {
                let operator = shell_resultant_operator(&positions, &shell.section, [axis.x, axis.y, axis.z]).unwrap();
                let r = operator.apply(&u);
                let expected_n = [membrane[0], membrane[1], sign * membrane[2]];
                let expected_m = [moments[0], moments[1], sign * moments[2]];
                for i in 0..3 {
                    worst = worst.max((r.membrane_forces[i] - expected_n[i]).abs() / membrane[0]);
                    worst = worst.max((r.bending_moments[i] - expected_m[i]).abs() / moments[0].abs());
                }
                if let Some(q) = r.transverse_shear {
                    worst = worst.max(q[0].abs().max(q[1].abs()) / shear_scale);
                }
            }
        }
        println!("{element:?}: largest relative resultant error {worst:e}");
        assert!(worst < 1e-9, "{element:?}: {worst:e}");
    }
}

/// Navier's solution of the uniformly loaded simply supported square plate (Timoshenko &
/// Woinowsky-Krieger, *Theory of Plates and Shells*, 1959, §30, Table 8: centre M_x = 0.0479
/// q a², w = 0.00406 q a⁴ / D for ν = 0.3), against the resultants recovered at element centres.
///
/// ```text
///   y ^      q (uniform, downward)
///     +-----+-----+-----+-----+      ss on all edges (hard), n × n cells, n = 8, 16, 32
///     |     |     |     |     |      centre cells: M_x, M_y      corner cell: M_xy
///     +-----+--[c]+[c]--+-----+      edge-middle cell: Q_x (quadrilaterals)
///     |     |  [c]+[c]  |     |
///     +-----+-----+-----+-----+--> x     a = 1 m
/// ```
/// Goal: the bending moments at the four centre cells, the twisting moment at the corner cell and
/// (quadrilateral) the transverse shear at the cell by the middle of edge x = 0, each compared
/// with the series at the cell's own centroid, converge at second order (moments) or at least
/// first order (shear), for the quadrilateral and the triangle; the series reproduces Table 8.
/// Parameters: a = 1 m, t = 2 mm, E = 2.1e11 Pa, ν = 0.3, q = 1000 Pa; loads lumped at the nodes
/// (q × tributary area, the consistent load of a bilinear w on a rectangle).
/// Tolerances: the series (odd m, n ≤ 399 for moments, ≤ 3999 for shear) differs from its
/// half-length sum by < 1e-5 (moments) and < 2e-3 (shear) of the value, below the
/// discretisation errors asserted; Table 8 is given to three digits (±0.5 in the last).
/// Errors are relative to the centre moment (shear: to the exact shear there). Measured
/// (8, 16, 32): moments quadrilateral 1.0e-2, 2.6e-3, 6.4e-4 and triangle 4.5e-2, 1.2e-2,
/// 2.9e-3, rates 1.96-2.03, asserted 2 ± 0.1 and the 32 × 32 error < 4e-3; twist at the corner
/// cell 2.6e-2 → 3.4e-3 (quadrilateral) and 1.6e-2 → 1.5e-3 (triangle), rates 1.40-1.80
/// (the cell closes in on the corner, where the twist is largest and its gradient steepest),
/// asserted > 1.3 and < 4e-3; shear (quadrilateral) 8.0e-3, 2.0e-3, 5.0e-4, rates 1.97-2.04,
/// asserted > 1.8 and < 1e-3.
#[test]
fn timoshenko_1959_navier_plate_moments_and_shear_converge() {
    use hashi_core::analytical::NavierPlate;
    use hashi_core::fem::shell_resultant_operator;
    let (young, poisson, thickness, load) = (2.1e11, 0.3, PLATE_THICKNESS, 1000.0);
    let rigidity = young * thickness.powi(3) / (12.0 * (1.0 - poisson * poisson));
    let plate = NavierPlate { length_x: SIDE, length_y: SIDE, rigidity, poisson_ratio: poisson, load };
    let centre = plate.response(0.5, 0.5, 399);
    let qa2 = load * SIDE * SIDE;
    println!(
        "Navier centre: M_x = {} q a², w = {} q a⁴/D",
        centre.moments[0] / qa2,
        centre.deflection * rigidity / (qa2 * SIDE * SIDE)
    );
    assert!((centre.moments[0] / qa2 - 0.0479).abs() < 5e-5);
    assert!((centre.deflection * rigidity / (qa2 * SIDE * SIDE) - 0.00406).abs() < 5e-6);
    let half = plate.response(0.5, 0.5, 199);
    assert!(relative(half.moments[0], centre.moments[0]) < 1e-5);

    for element in [Element::Quad, Element::Triangle] {
        let mut moment_errors = Vec::new();
        let mut twist_errors = Vec::new();
        let mut shear_errors = Vec::new();
        for n in [8usize, 16, 32] {
            let section = isotropic(thickness, young, poisson, 7850.0);
            let mut model = Model::new();
            let grid = mesh(&mut model, n, n, element, section, MassKind::Lumped, |s, t| [SIDE * s, SIDE * t, 0.0]);
            support_plate_edges(&mut model, &grid, Edges::SimplySupported);
            let h = SIDE / n as f64;
            let loads: Vec<NodalLoad> = (0..=n)
                .flat_map(|j| (0..=n).map(move |i| (i, j)))
                .map(|(i, j)| {
                    let share = |k: usize| if k == 0 || k == n { 0.5 } else { 1.0 };
                    NodalLoad {
                        node: grid[j][i],
                        components: [0.0, 0.0, -load * h * h * share(i) * share(j), 0.0, 0.0, 0.0],
                    }
                })
                .collect();
            let system = assemble(&model).unwrap();
            let solution = solve_static(&system, &[loads]).unwrap().remove(0);
            // Shells of cell (i, j): one quadrilateral, or two triangles.
            let per_cell = if element == Element::Quad { 1 } else { 2 };
            let cell_shells = |i: usize, j: usize| (0..per_cell).map(move |k| (j * n + i) * per_cell + k);
            let resultants = |shell: usize| {
                let s = &model.shells[shell];
                let positions: Vec<[f64; 3]> = s.nodes.as_slice().iter().map(|node| model.position(*node)).collect();
                let u: Vec<f64> = s.nodes.as_slice().iter().flat_map(|node| solution.displacements[node.0]).collect();
                let centroid = [0, 1].map(|c| positions.iter().map(|p| p[c]).sum::<f64>() / positions.len() as f64);
                (shell_resultant_operator(&positions, &s.section, [1.0, 0.0, 0.0]).unwrap().apply(&u), centroid)
            };
            let (mut moment, mut twist, mut shear) = (0.0f64, 0.0f64, 0.0f64);
            for (i, j) in [(n / 2 - 1, n / 2 - 1), (n / 2, n / 2 - 1), (n / 2 - 1, n / 2), (n / 2, n / 2)] {
                for shell in cell_shells(i, j) {
                    let (r, [x, y]) = resultants(shell);
                    let exact = plate.response(x, y, 399);
                    // Hashi's M = ∫σ z dz with z up is minus Timoshenko's sagging-positive M.
                    moment = moment.max((r.bending_moments[0] + exact.moments[0]).abs() / centre.moments[0]);
                    moment = moment.max((r.bending_moments[1] + exact.moments[1]).abs() / centre.moments[0]);
                }
            }
            for shell in cell_shells(0, 0) {
                let (r, [x, y]) = resultants(shell);
                let exact = plate.response(x, y, 399);
                twist = twist.max((r.bending_moments[2] - exact.moments[2]).abs() / centre.moments[0]);
            }
            if element == Element::Quad {
                for shell in cell_shells(0, n / 2) {
                    let (r, [x, y]) = resultants(shell);
                    let exact = plate.response(x, y, 3999);
                    let coarse = plate.response(x, y, 1999);
                    assert!(relative(coarse.shear_forces[0], exact.shear_forces[0]) < 2e-3);
                    // Q along the normal (up) is minus Timoshenko's Q (along the load).
                    let q = r.transverse_shear.unwrap();
                    shear = shear.max((q[0] + exact.shear_forces[0]).abs() / exact.shear_forces[0].abs());
                }
            }
            moment_errors.push(moment);
            twist_errors.push(twist);
            shear_errors.push(shear);
        }
        println!("{element:?}: moment errors {moment_errors:?} rates {:?}", rates(&moment_errors));
        println!("{element:?}: twist errors {twist_errors:?} rates {:?}", rates(&twist_errors));
        println!("{element:?}: shear errors {shear_errors:?} rates {:?}", rates(&shear_errors));
        for rate in rates(&moment_errors) {
            assert!((rate - 2.0).abs() < 0.1, "{element:?}: moment errors {moment_errors:?}");
        }
        assert!(moment_errors[2] < 4e-3, "{element:?}: moment errors {moment_errors:?}");
        for rate in rates(&twist_errors) {
            assert!(rate > 1.3, "{element:?}: twist errors {twist_errors:?}");
        }
        assert!(twist_errors[2] < 4e-3, "{element:?}: twist errors {twist_errors:?}");
        if element == Element::Quad {
            for rate in rates(&shear_errors) {
                assert!(rate > 1.8, "shear errors {shear_errors:?}");
            }
            assert!(shear_errors[2] < 1e-3, "shear errors {shear_errors:?}");
        }
    }
}
