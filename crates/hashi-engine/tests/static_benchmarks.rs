//! Static benchmarks of `hashi static`'s load paths (`hashi_core::fem::assemble_loads` and
//! `solve_load_cases` through `hashi_engine::statics::solve_statics`): self-weight, shell
//! pressure, nodal loads, beam line loads and support settlements against published values and
//! closed forms (`hashi_core::analytical::statics`). No load is lumped by hand here.
#![allow(clippy::unwrap_used)]

use hashi_core::analytical::statics::{
    CLAMPED_SQUARE_PLATE_CENTRE, PINCHED_CYLINDER_DEFLECTION, SCORDELIS_LO_FREE_EDGE_DEFLECTION,
    SIMPLY_SUPPORTED_SQUARE_PLATE_CENTRE, TwoSpanSettlement, fixed_fixed_uniform_load_deflection,
    fixed_fixed_uniform_load_end_moment,
};
use hashi_core::analytical::{NavierPlate, simply_supported_uniform_load_deflection};
use hashi_core::fem::{
    BeamSection, Dof, DofSet, LineLoad, LineLoadAxes, LoadCase, MassKind, Model, NodalLoad, NodeId, PressureDirection,
    PressureLoad, PressureValue, Settlement, ShellMaterial, ShellNodes, ShellSection,
};
use hashi_engine::statics::{NamedCombination, NamedLoadCase, StaticRequest, StaticResults, solve_statics};

fn relative(value: f64, reference: f64) -> f64 {
    ((value - reference) / reference).abs()
}

fn isotropic(thickness: f64, youngs_modulus: f64, poisson_ratio: f64, density: f64) -> ShellSection {
    ShellSection {
        thickness,
        density,
        material: ShellMaterial::Isotropic { youngs_modulus, poisson_ratio },
        prestress: None,
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Element {
    Quad,
    /// Each cell split into two triangles along its diagonal 0-2.
    Triangle,
}

/// A structured n_s × n_t mesh of the surface `map(s, t)`, s, t ∈ [0, 1]; node ids [j][i].
fn mesh(
    model: &mut Model,
    ns: usize,
    nt: usize,
    element: Element,
    section: ShellSection,
    map: impl Fn(f64, f64) -> [f64; 3],
) -> Vec<Vec<NodeId>> {
    let grid: Vec<Vec<NodeId>> = (0..=nt)
        .map(|j| (0..=ns).map(|i| model.add_node(map(i as f64 / ns as f64, j as f64 / nt as f64))).collect())
        .collect();
    for j in 0..nt {
        for i in 0..ns {
            let [a, b, c, d] = [grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]];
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
    }
    grid
}

fn one_case(model: &Model, case: LoadCase, points: Vec<(String, NodeId)>) -> StaticResults {
    let request = StaticRequest {
        cases: vec![NamedLoadCase { name: "case".into(), case }],
        points,
        beam_forces: !model.beams.is_empty(),
        shell_resultants: !model.shells.is_empty(),
        ..Default::default()
    };
    solve_statics(model, "test", &request).unwrap()
}

/// Σ reactions + Σ applied loads = 0 in z, relative to the applied load.
fn assert_vertical_equilibrium(results: &StaticResults) {
    for result in &results.results {
        let (reaction, applied) = (result.reaction_sum_n[2], result.applied_sum_n[2]);
        assert!((reaction + applied).abs() <= 1e-9 * applied.abs(), "{}: {reaction} vs {applied}", result.name);
    }
}

// ---------------------------------------------------------------------------------------------
// Scordelis-Lo roof under self-weight
// ---------------------------------------------------------------------------------------------

/// The free-edge mid-point's downward deflection (ft) of the quarter roof on n × n cells under
/// its self-weight from `LoadCase::gravity`, and the results (for equilibrium).
fn scordelis_lo_self_weight(n: usize, element: Element) -> (f64, StaticResults) {
    let (radius, half_length, angle, thickness) = (25.0, 25.0, 40f64.to_radians(), 0.25);
    // Weight 90 lb/ft² of surface as mass ρ t = 90 under g = 1 (consistent units, lb and ft).
    let section = isotropic(thickness, 4.32e8, 0.0, 90.0 / thickness);
    let mut model = Model::new();
    let grid = mesh(&mut model, n, n, element, section, |s, t| {
        let phi = angle * s;
        [radius * phi.sin(), half_length * t, radius * phi.cos()]
    });
    for j in 0..=n {
        for i in 0..=n {
            let mut fixed = Vec::new();
            if i == 0 {
                fixed.extend([Dof::TranslationX, Dof::RotationY, Dof::RotationZ]); // crown symmetry
            }
            if j == 0 {
                fixed.extend([Dof::TranslationY, Dof::RotationX, Dof::RotationZ]); // mid-span symmetry
            }
            if j == n {
                fixed.extend([Dof::TranslationX, Dof::TranslationZ]); // rigid diaphragm
            }
            fixed.sort();
            fixed.dedup();
            if !fixed.is_empty() {
                model.add_support(grid[j][i], DofSet::of(&fixed));
            }
        }
    }
    let case = LoadCase { gravity: Some([0.0, 0.0, -1.0]), ..Default::default() };
    let results = one_case(&model, case, vec![("A".into(), grid[0][n])]);
    let w = -results.results[0].point("A").unwrap().displacement_m[2];
    (w, results)
}

/// MacNeal & Harder, "A proposed standard set of problems to test finite element accuracy",
/// Finite Elements in Analysis and Design 1 (1985) 3-20, Fig. 5 and Table 6: the Scordelis-Lo
/// roof under its self-weight.
///
/// ```text
///            diaphragm (ux = uz = 0)
///              _______
///           .-'   |   '-.      R = 25 ft, L = 50 ft, 80° arc (±40°), t = 0.25 ft
///         .'      |      '.    E = 4.32e8 lb/ft², ν = 0
///        /  free  |  (crown)\  self-weight 90 lb/ft² of surface (ρ t = 90, g = (0, 0, −1))
///       A edge    |          \ A = mid-point of the free edge: w_A = 0.3024 ft down
///   quarter model: φ ∈ [0, 40°], y ∈ [0, 25 ft], symmetry at φ = 0 and y = 0, n × n cells
/// ```
/// Goal: the load path of self-weight (f = M r, consistent mass) gives the benchmark's
/// deflection within 2 % at 16 × 16 and converges (error decreasing over 4, 8, 16 cells).
/// Parameters as sketched (unit-free: ft and lb); quadrilaterals (MITC4 + Allman membrane).
/// Tolerance: 2 % at 16 × 16 (the issue's; 0.3024 is itself ~0.5 % above what deep-shell
/// elements converge to, see crates/hashi-core/tests/shell.rs); the vertical reactions balance the
/// weight to 1e-9 (round-off only).
#[test]
fn macneal_harder_1985_scordelis_lo_roof_under_self_weight() {
    let reference = SCORDELIS_LO_FREE_EDGE_DEFLECTION;
    let mut errors = Vec::new();
    for n in [4, 8, 16] {
        let (w, results) = scordelis_lo_self_weight(n, Element::Quad);
        assert_vertical_equilibrium(&results);
        println!("Scordelis-Lo self-weight quad {n}x{n}: w_A = {w} ft, ratio {}", w / reference);
        errors.push(relative(w, reference));
    }
    println!("errors {errors:?}");
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "not converging: {errors:?}");
    assert!(errors[2] < 0.02, "16x16: error {}", errors[2]);
}

// ---------------------------------------------------------------------------------------------
// Square plates under uniform pressure
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum Edges {
    SimplySupported,
    Clamped,
}

/// Centre deflection (down positive, m) of the a = 1 m square plate on n × n cells under a
/// uniform downward pressure q (Pa) applied as `direction`.
fn plate_centre(
    n: usize,
    element: Element,
    edges: Edges,
    q: f64,
    direction: PressureDirection,
) -> (f64, StaticResults) {
    let (young, poisson, thickness) = (2.1e11, 0.3, 0.002);
    let mut model = Model::new();
    let grid = mesh(&mut model, n, n, element, isotropic(thickness, young, poisson, 7850.0), |s, t| [s, t, 0.0]);
    for j in 0..=n {
        for i in 0..=n {
            let mut fixed = vec![Dof::TranslationX, Dof::TranslationY, Dof::RotationZ];
            let (on_x_edge, on_y_edge) = (i == 0 || i == n, j == 0 || j == n);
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
            fixed.sort();
            fixed.dedup();
            model.add_support(grid[j][i], DofSet::of(&fixed));
        }
    }
    // Nodes go counter-clockwise about +z, so the facet normal is up: a downward load is −q
    // along the normal, or −q along global z.
    let pressure =
        PressureLoad { shells: (0..model.shells.len()).collect(), value: PressureValue::Uniform(-q), direction };
    let case = LoadCase { pressures: vec![pressure], ..Default::default() };
    let results = one_case(&model, case, vec![("centre".into(), grid[n / 2][n / 2])]);
    (-results.results[0].point("centre").unwrap().displacement_m[2], results)
}

/// Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed. (1959), §30 Table 8
/// (simply supported) and §44 Table 35 (clamped): the centre deflection of a uniformly loaded
/// square plate, w = α q a⁴ / D with α = 0.00406 and 0.00126 (ν = 0.3).
///
/// ```text
///   y ^   q (uniform pressure, down)
///     +-----+-----+-----+-----+     all four edges simply supported (hard: w = 0 and the
///     |     |     |     |     |     rotation about the edge normal held) or clamped
///     +-----+-----c-----+-----+     c = centre node; n × n cells, n = 8, 16, 32
///     |     |     |     |     |
///     +-----+-----+-----+-----+--> x      a = 1 m
/// ```
/// Goal: the pressure load path (consistent ∫Nᵢ p dA, along the facet normal for the simply
/// supported plate, along global z for the clamped one) gives Timoshenko's coefficients within
/// 1 % at 32 × 32, for quadrilaterals (MITC4) and triangles (DKT), converging.
/// Parameters: a = 1 m, t = 2 mm (t/a = 0.002: the Mindlin shear correction is ~1e-5),
/// E = 2.1e11 Pa, ν = 0.3, q = 1000 Pa; in-plane DOFs and drilling rotations held.
/// Tolerance: 1 % at 32 × 32 (the issue's); the tables give three digits (0.00126 stands for
/// 0.001265, 0.4 % off; 0.00406 for Navier's 0.004062), so the simply supported plate is also
/// held to Navier's series within 0.5 % at 32 × 32; its quadrilaterals' bending moments from
/// the engine's shell resultants within 2e-3 of the centre moment at the four centre cells
/// (measured 6.4e-4 in crates/hashi-core/tests/shell.rs).
#[test]
fn timoshenko_1959_square_plates_under_uniform_pressure() {
    let (q, a): (f64, f64) = (1000.0, 1.0);
    let rigidity = 2.1e11 * 0.002f64.powi(3) / (12.0 * (1.0 - 0.09));
    let scale = q * a.powi(4) / rigidity;
    let navier = NavierPlate { length_x: a, length_y: a, rigidity, poisson_ratio: 0.3, load: q }
        .response(0.5, 0.5, 399)
        .deflection;
    for (edges, alpha, direction) in [
        (Edges::SimplySupported, SIMPLY_SUPPORTED_SQUARE_PLATE_CENTRE, PressureDirection::Normal),
        (Edges::Clamped, CLAMPED_SQUARE_PLATE_CENTRE, PressureDirection::Global([0.0, 0.0, 1.0])),
    ] {
        for element in [Element::Quad, Element::Triangle] {
            let mut errors = Vec::new();
            for n in [8, 16, 32] {
                let (w, results) = plate_centre(n, element, edges, q, direction);
                assert_vertical_equilibrium(&results);
                println!("{edges:?} {element:?} {n}x{n}: w = {} q a^4/D (table {alpha})", w / scale);
                errors.push(relative(w / scale, alpha));
                if n == 32 && edges == Edges::SimplySupported {
                    assert!(relative(w, navier) < 5e-3, "{element:?}: {w} vs Navier {navier}");
                }
                if n == 32 && edges == Edges::SimplySupported && element == Element::Quad {
                    // The engine's shell resultants at the four centre cells against Navier's
                    // series at each cell's centroid (Hashi's M = ∫σ z dz, z up, is minus
                    // Timoshenko's sagging-positive M); crates/hashi-core/tests/shell.rs measured
                    // 6.4e-4 of the centre moment at 32 × 32.
                    let plate = NavierPlate { length_x: a, length_y: a, rigidity, poisson_ratio: 0.3, load: q };
                    let centre_moment = plate.response(0.5, 0.5, 399).moments[0];
                    let h = a / n as f64;
                    for (i, j) in [(n / 2 - 1, n / 2 - 1), (n / 2, n / 2 - 1), (n / 2 - 1, n / 2), (n / 2, n / 2)] {
                        let shell = &results.results[0].shell_resultants[j * n + i];
                        let exact = plate.response((i as f64 + 0.5) * h, (j as f64 + 0.5) * h, 399).moments;
                        for axis in 0..2 {
                            let error = (shell.bending_moments[axis] + exact[axis]).abs() / centre_moment;
                            println!("centre cell ({i}, {j}) M[{axis}]: error {error:e} of the centre moment");
                            assert!(
                                error < 2e-3,
                                "cell ({i}, {j}) M[{axis}]: {:?} vs {exact:?}",
                                shell.bending_moments
                            );
                        }
                    }
                }
            }
            assert!(errors[2] < 0.01, "{edges:?} {element:?}: errors {errors:?}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Pinched cylinder (nodal loads)
// ---------------------------------------------------------------------------------------------

fn pinched_cylinder(n: usize, element: Element) -> f64 {
    let (radius, half_length) = (300.0, 300.0);
    let mut model = Model::new();
    let grid = mesh(&mut model, n, n, element, isotropic(3.0, 3.0e6, 0.3, 0.0), |s, t| {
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
    let case = LoadCase { nodal_loads: vec![load], ..Default::default() };
    let results = one_case(&model, case, vec![("load".into(), grid[0][0])]);
    assert_vertical_equilibrium(&results);
    -results.results[0].point("load").unwrap().displacement_m[2]
}

/// MacNeal & Harder (1985), Fig. 8 and Table 10: the pinched cylinder with rigid diaphragms;
/// 1.82488e-5 in under each unit load (Belytschko et al. 1985's value of the reference).
///
/// ```text
///        P |                      R = 300 in, L = 600 in, t = 3 in
///      .---v---.                  E = 3e6 psi, ν = 0.3, P = 1 lb
///     /    |    \    diaphragms at both ends (ux = uz = 0 in their plane)
///    |     +     |   octant model: φ ∈ [0, 90°], y ∈ [0, 300 in], nodal load P/4 at
///     \    ^    /    (φ = 0, y = 0), symmetry at φ = 0, φ = 90° and y = 0; n × n cells
///      '---|---'
///        P
/// ```
/// Goal: the nodal-load path gives the reference within 3 % at 32 × 32 for quadrilaterals and
/// triangles, converging monotonically from below over 8, 16, 32 cells.
/// Parameters as sketched (unit-free: in and lb).
/// Tolerance: 3 % at 32 × 32 (the issue's): this bending-dominated point-load problem converges
/// slowly for bilinear shells (MITC4 is published at ~0.93 at 16 × 16).
#[test]
fn macneal_harder_1985_pinched_cylinder_with_nodal_loads() {
    for element in [Element::Quad, Element::Triangle] {
        let ratios: Vec<f64> =
            [8, 16, 32].iter().map(|n| pinched_cylinder(*n, element) / PINCHED_CYLINDER_DEFLECTION).collect();
        println!("pinched cylinder {element:?}: ratios at 8, 16, 32 cells {ratios:?}");
        assert!(ratios[0] < ratios[1] && ratios[1] < ratios[2] && ratios[2] < 1.0, "{element:?}: {ratios:?}");
        assert!((ratios[2] - 1.0).abs() < 0.03, "{element:?}: {ratios:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Beams: line loads, self-weight, settlements
// ---------------------------------------------------------------------------------------------

/// E = 2.1e11 Pa, I_y = 0.02 m⁴ (vertical bending), A = 0.1 m², m = 800 kg/m.
fn section() -> BeamSection {
    BeamSection {
        youngs_modulus: 2.1e11,
        shear_modulus: 8.1e10,
        area: 0.1,
        second_moment_y: 0.02,
        second_moment_z: 0.05,
        torsion_constant: 0.01,
        mass_per_length: 800.0,
        rotary_inertia_per_length: 120.0,
    }
}

/// A straight beam along x of `lengths` (m) split into `elements` elements each; the nodes at
/// the span ends get `supports[k]`. Returns the model and the axis nodes.
fn beam_model(spans: &[f64], elements: usize, supports: &[DofSet], mass: MassKind) -> (Model, Vec<NodeId>) {
    let mut model = Model::new();
    let mut nodes = vec![model.add_node([0.0, 0.0, 0.0])];
    let mut x = 0.0;
    let mut support_nodes = vec![nodes[0]];
    for span in spans {
        for e in 1..=elements {
            nodes.push(model.add_node([x + span * e as f64 / elements as f64, 0.0, 0.0]));
        }
        x += span;
        support_nodes.push(*nodes.last().unwrap());
    }
    for pair in nodes.windows(2) {
        model.add_beam([pair[0], pair[1]], section(), [0.0, 0.0, 1.0], mass);
    }
    for (node, fixed) in support_nodes.iter().zip(supports) {
        model.add_support(*node, *fixed);
    }
    (model, nodes)
}

const PIN: DofSet = DofSet([true, true, true, true, false, false]);
const ROLLER: DofSet = DofSet([false, true, true, true, false, false]);

/// Roark's *Formulas for Stress and Strain*, 8th ed., Table 8.1 cases 2e and 2d: a uniformly
/// loaded beam, simply supported (mid-span deflection 5 w L⁴ / 384 EI) and clamped at both ends
/// (mid-span q L⁴ / 384 EI, end moment w L² / 12).
///
/// ```text
///      w (N/m, down)                              w
///   vvvvvvvvvvvvvvvvvvvv                  vvvvvvvvvvvvvvvvvvvv
///   o==================o              |==================|
///   ^ pin       roller ^              clamped        clamped
///   <------ L = 20 m ------>
/// ```
/// Goal: the line-load path (consistent forces and fixed-end moments w L_e²/12) gives the
/// Euler-Bernoulli solution exactly at the nodes (the Hermite beam is nodally exact under
/// consistent loads), the clamped ends' reaction moments and the first element's end moment
/// equal w L² / 12, and the consistent self-weight (f = M r) equals the line load m g.
/// Parameters: L = 20 m, 10 elements, EI = 2.1e11 × 0.02 N m², w = 1e4 N/m; self-weight
/// m = 800 kg/m, g = 9.81 m/s².
/// Tolerance: 1e-8 relative (the solution is exact; only round-off of a 60-equation solve).
#[test]
fn roark_uniformly_loaded_beams_are_exact_at_the_nodes() {
    let (length, w, elements) = (20.0, 1.0e4, 10);
    let ei = 2.1e11 * 0.02;
    let line = |model: &Model| -> LoadCase {
        LoadCase {
            line_loads: (0..model.beams.len())
                .map(|beam| LineLoad { beam, force_per_length: [0.0, 0.0, -w], axes: LineLoadAxes::Global })
                .collect(),
            ..Default::default()
        }
    };
    // Simply supported.
    let (model, nodes) = beam_model(&[length], elements, &[PIN, ROLLER], MassKind::Consistent);
    let mid = nodes[elements / 2];
    let results = one_case(&model, line(&model), vec![("mid".into(), mid)]);
    assert_vertical_equilibrium(&results);
    let deflection = -results.results[0].point("mid").unwrap().displacement_m[2];
    let exact = simply_supported_uniform_load_deflection(w, length, ei);
    println!("simply supported: {deflection} m vs {exact} m");
    assert!(relative(deflection, exact) < 1e-8);
    // Self-weight with consistent mass = the line load m g; lumped mass carries the same total.
    let gravity = LoadCase { gravity: Some([0.0, 0.0, -9.81]), ..Default::default() };
    let weight = one_case(&model, gravity.clone(), vec![("mid".into(), mid)]);
    let exact_weight = simply_supported_uniform_load_deflection(800.0 * 9.81, length, ei);
    let by_gravity = -weight.results[0].point("mid").unwrap().displacement_m[2];
    println!("self-weight: {by_gravity} m vs {exact_weight} m");
    assert!(relative(by_gravity, exact_weight) < 1e-8);
    let (lumped, _) = beam_model(&[length], elements, &[PIN, ROLLER], MassKind::Lumped);
    let lumped_weight = one_case(&lumped, gravity, Vec::new());
    assert!(relative(lumped_weight.results[0].reaction_sum_n[2], 800.0 * 9.81 * length) < 1e-12);

    // Clamped at both ends.
    let (model, nodes) = beam_model(&[length], elements, &[DofSet::ALL, DofSet::ALL], MassKind::Consistent);
    let results = one_case(&model, line(&model), vec![("mid".into(), nodes[elements / 2])]);
    let result = &results.results[0];
    let deflection = -result.point("mid").unwrap().displacement_m[2];
    let exact = fixed_fixed_uniform_load_deflection(w, length, ei);
    let moment = fixed_fixed_uniform_load_end_moment(w, length);
    // The left clamp holds the hogging end moment. A simply supported end would rotate by
    // θy = −dw/dx > 0 (about +y, global y to the left); the clamp's moment on the beam is
    // −w L²/12 about y. Local y of a beam along +x with local z = global z is global +y, and the
    // first element's end force M_y at end A (on the element) is the clamp's moment.
    let reaction = result.reaction(nodes[0], Dof::RotationY).unwrap();
    let end_moment = result.beam_forces[0].end_a[4];
    println!(
        "clamped: {deflection} vs {exact}; reaction M_y {reaction}, element M_y(A) {end_moment}, w L^2/12 {moment}"
    );
    assert!(relative(deflection, exact) < 1e-8);
    assert!(relative(reaction, -moment) < 1e-8, "{reaction} vs {moment}");
    assert!(relative(end_moment, -moment) < 1e-8, "{end_moment} vs {moment}");
    assert!(
        (reaction - end_moment).abs() < 1e-8 * moment,
        "the support holds the element's end: {reaction} vs {end_moment}"
    );
}

/// A two-span continuous beam whose middle support settles (force method; the closed form is in
/// `hashi_core::analytical::statics::TwoSpanSettlement`: P = 6 EI δ / L³ at the middle,
/// w(x) = δ x (3 L² − x²) / (2 L³)).
///
/// ```text
///   o=================o=================o
///   ^ pin             v δ = 10 mm down   ^ roller
///   <----- L = 10 m ----><----- L = 10 m ----->
/// ```
/// Goal: the settlement path (K_ff u_f = −K_fp u_p, element by element) gives the closed-form
/// deflections at every node, the middle reaction −6 EI δ / L³ (pulling down), the end
/// reactions 3 EI δ / L³ and the moment over the middle support 3 EI δ / L² (from the beam end
/// forces), and a combination of the settlement with a line load equals both loads solved
/// together (superposition).
/// Parameters: L = 10 m, 8 elements per span, EI = 4.2e9 N m², δ = 0.01 m.
/// Tolerance: 1e-8 relative (the Hermite beam is exact for this cubic deflection).
#[test]
fn two_span_beam_with_a_settled_middle_support_matches_the_force_method() {
    let (span, elements, delta) = (10.0, 8, 0.01);
    let ei = 2.1e11 * 0.02;
    let (model, nodes) = beam_model(&[span, span], elements, &[PIN, ROLLER, ROLLER], MassKind::Consistent);
    let middle = nodes[elements];
    let settlement = LoadCase {
        settlements: vec![Settlement { node: middle, dof: Dof::TranslationZ, value: -delta }],
        ..Default::default()
    };
    let line = LoadCase {
        line_loads: (0..model.beams.len())
            .map(|beam| LineLoad { beam, force_per_length: [0.0, 0.0, -2.0e4], axes: LineLoadAxes::Global })
            .collect(),
        ..Default::default()
    };
    let mut both = line.clone();
    both.settlements = settlement.settlements.clone();
    let points: Vec<(String, NodeId)> = nodes.iter().map(|node| (format!("n{}", node.0), *node)).collect();
    let request = StaticRequest {
        cases: vec![
            NamedLoadCase { name: "settlement".into(), case: settlement },
            NamedLoadCase { name: "line".into(), case: line },
            NamedLoadCase { name: "both".into(), case: both },
        ],
        combinations: vec![NamedCombination { name: "sum".into(), factors: vec![(0, 1.0), (1, 1.0)] }],
        points,
        beam_forces: true,
        shell_resultants: false,
        outputs: Vec::new(),
    };
    let results = solve_statics(&model, "two-span", &request).unwrap();
    let closed = TwoSpanSettlement { span, flexural_rigidity: ei, settlement: delta };
    let result = results.get("settlement").unwrap();
    for (node, point) in nodes.iter().zip(&result.points) {
        let x = model.position(*node)[0];
        let exact = -closed.deflection(x);
        assert!(
            (point.displacement_m[2] - exact).abs() < 1e-8 * delta,
            "x = {x}: {} vs {exact}",
            point.displacement_m[2]
        );
    }
    let middle_reaction = result.reaction(middle, Dof::TranslationZ).unwrap();
    let end_reaction = result.reaction(nodes[0], Dof::TranslationZ).unwrap();
    println!(
        "settlement: middle reaction {middle_reaction} N (closed {}), end {end_reaction} N (closed {})",
        -closed.middle_reaction_down(),
        closed.end_reaction_up()
    );
    assert!(relative(middle_reaction, -closed.middle_reaction_down()) < 1e-8);
    assert!(relative(end_reaction, closed.end_reaction_up()) < 1e-8);
    // Over the middle support: end B of the last element of span 1. A sagging moment M (the
    // beam is bent down there, tension at the bottom) acts on an element's right end as −M
    // about local y (= global +y, to the left), so M_y(B) = −3 EI δ / L².
    let moment = result.beam_forces[elements - 1].end_b[4];
    println!("moment over the middle support {moment} N m (closed sagging {})", closed.middle_moment());
    assert!(relative(moment, -closed.middle_moment()) < 1e-8);
    // Superposition: the combination equals the case with both loads.
    let (sum, together) = (results.get("sum").unwrap(), results.get("both").unwrap());
    for (a, b) in sum.points.iter().zip(&together.points) {
        assert!((a.displacement_m[2] - b.displacement_m[2]).abs() < 1e-10 * delta);
    }
    for (a, b) in sum.reactions.iter().zip(&together.reactions) {
        assert!((a.value - b.value).abs() < 1e-9 * 2.0e4 * span);
    }
}
