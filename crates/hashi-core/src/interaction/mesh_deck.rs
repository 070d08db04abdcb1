//! An unstructured plate deck: any set of shells (quadrilaterals and triangles, of any size and
//! shape) seen from above. A tyre at (x, y) is located in the shells by a uniform bucket grid
//! over the deck's plan; it sees the vertical displacement interpolated from the element's
//! corner nodes' uz with the element's own functions, bilinear on a quadrilateral (as the MITC4
//! element's w, inverted from the plan coordinates by Newton's method) and linear on a triangle;
//! the slope ∂w/∂x is that of the same field (continuous inside an element, with a kink at its
//! edges). On a structured rectangular grid this is exactly [`super::GridDeck`].

use crate::fem::{Dof, DofMap, Model, ShellNodes};

use super::deck::Deck;

/// Why a [`MeshDeck`] cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshDeckError {
    /// No shell given.
    #[error("the deck has no shell")]
    Empty,
    /// A shell index beyond the model's shells.
    #[error("deck shell {shell} does not exist (the model has {count} shells)")]
    ShellOutOfRange {
        /// The index.
        shell: usize,
        /// The model's shell count.
        count: usize,
    },
    /// A shell whose plan (projection on the x-y plane) has no area: a vertical shell.
    #[error("deck shell {shell} has no area seen from above (plan area {area} m²); a deck shell must not be vertical")]
    NoPlanArea {
        /// The index.
        shell: usize,
        /// Its plan area (m²).
        area: f64,
    },
}

/// Relative tolerance on natural coordinates for a point on an element's boundary.
const INSIDE_TOLERANCE: f64 = 1e-10;

#[derive(Clone, Debug)]
enum Element {
    Triangle([usize; 3]),
    Quad([usize; 4]),
}

impl Element {
    fn nodes(&self) -> &[usize] {
        match self {
            Element::Triangle(nodes) => nodes,
            Element::Quad(nodes) => nodes,
        }
    }
}

/// The interpolation at a point: the element, its nodes (deck indices), weights and x-slopes.
struct Location {
    nodes: [usize; 4],
    weights: [f64; 4],
    slopes: [f64; 4],
    count: usize,
}

/// A deck made of arbitrary shells (see the module documentation).
#[derive(Clone, Debug)]
pub struct MeshDeck {
    modes: usize,
    /// Model node index of each deck node.
    node_ids: Vec<usize>,
    /// Plan position (m) of each deck node.
    positions: Vec<[f64; 2]>,
    /// Per deck node, per mode: uz.
    vertical: Vec<f64>,
    /// Per deck node: the expansion of uz into equations.
    expansions: Vec<Vec<(usize, f64)>>,
    elements: Vec<Element>,
    /// Bucket grid: lower corner (m), cell size (m), cells along x and y, element lists.
    origin: [f64; 2],
    cell: [f64; 2],
    cells: [usize; 2],
    buckets: Vec<Vec<usize>>,
    extent: [[f64; 2]; 2],
    carriageway: Option<(f64, f64)>,
}

impl MeshDeck {
    /// Builds the deck from the shells `shells` (indices into `model.shells`), the DOF map and
    /// the mass-normalised mode shapes (equations × modes).
    pub fn new(
        model: &Model,
        shells: &[usize],
        dofs: &DofMap,
        shapes: faer::MatRef<'_, f64>,
    ) -> Result<MeshDeck, MeshDeckError> {
        if shells.is_empty() {
            return Err(MeshDeckError::Empty);
        }
        let modes = shapes.ncols();
        let mut deck_index = std::collections::HashMap::new();
        let mut node_ids = Vec::new();
        let mut elements = Vec::with_capacity(shells.len());
        for shell in shells {
            let element = model
                .shells
                .get(*shell)
                .ok_or(MeshDeckError::ShellOutOfRange { shell: *shell, count: model.shells.len() })?;
            let mut local = |node: crate::fem::NodeId| -> usize {
                *deck_index.entry(node.0).or_insert_with(|| {
                    node_ids.push(node.0);
                    node_ids.len() - 1
                })
            };
            let element = match element.nodes {
                ShellNodes::Triangle(n) => Element::Triangle([local(n[0]), local(n[1]), local(n[2])]),
                ShellNodes::Quad(n) => Element::Quad([local(n[0]), local(n[1]), local(n[2]), local(n[3])]),
            };
            elements.push(element);
        }
        let positions: Vec<[f64; 2]> = node_ids
            .iter()
            .map(|n| {
                let p = model.nodes[*n];
                [p[0], p[1]]
            })
            .collect();
        for (shell, element) in shells.iter().zip(&elements) {
            let nodes = element.nodes();
            let mut twice_area = 0.0;
            for k in 0..nodes.len() {
                let (a, b) = (positions[nodes[k]], positions[nodes[(k + 1) % nodes.len()]]);
                twice_area += a[0] * b[1] - b[0] * a[1];
            }
            let longest = (0..nodes.len())
                .map(|k| {
                    let (a, b) = (positions[nodes[k]], positions[nodes[(k + 1) % nodes.len()]]);
                    (a[0] - b[0]).hypot(a[1] - b[1])
                })
                .fold(0.0, f64::max);
            if twice_area.is_nan() || twice_area.abs() <= 1e-8 * longest * longest {
                return Err(MeshDeckError::NoPlanArea { shell: *shell, area: 0.5 * twice_area.abs() });
            }
        }
        let mut vertical = Vec::with_capacity(node_ids.len() * modes);
        let mut expansions = Vec::with_capacity(node_ids.len());
        for node in &node_ids {
            let expansion = dofs.expansion(crate::fem::NodeId(*node), Dof::TranslationZ).to_vec();
            for mode in 0..modes {
                vertical.push(expansion.iter().map(|(equation, c)| c * shapes[(*equation, mode)]).sum());
            }
            expansions.push(expansion);
        }
        let mut extent = [[f64::INFINITY, f64::NEG_INFINITY]; 2];
        for p in &positions {
            for axis in 0..2 {
                extent[axis][0] = extent[axis][0].min(p[axis]);
                extent[axis][1] = extent[axis][1].max(p[axis]);
            }
        }
        // About one element per bucket.
        let width = [extent[0][1] - extent[0][0], extent[1][1] - extent[1][0]];
        let side = (width[0] * width[1] / elements.len() as f64).sqrt().max(1e-9 * width[0].max(width[1]));
        let cells =
            [((width[0] / side).ceil() as usize).clamp(1, 4096), ((width[1] / side).ceil() as usize).clamp(1, 4096)];
        let cell =
            [width[0].max(f64::MIN_POSITIVE) / cells[0] as f64, width[1].max(f64::MIN_POSITIVE) / cells[1] as f64];
        let origin = [extent[0][0], extent[1][0]];
        let mut buckets = vec![Vec::new(); cells[0] * cells[1]];
        let bucket_of = |value: f64, axis: usize| -> usize {
            (((value - origin[axis]) / cell[axis]).floor().max(0.0) as usize).min(cells[axis] - 1)
        };
        for (index, element) in elements.iter().enumerate() {
            let mut low = [f64::INFINITY; 2];
            let mut high = [f64::NEG_INFINITY; 2];
            for node in element.nodes() {
                for axis in 0..2 {
                    low[axis] = low[axis].min(positions[*node][axis]);
                    high[axis] = high[axis].max(positions[*node][axis]);
                }
            }
            for i in bucket_of(low[0], 0)..=bucket_of(high[0], 0) {
                for j in bucket_of(low[1], 1)..=bucket_of(high[1], 1) {
                    buckets[i * cells[1] + j].push(index);
                }
            }
        }
        Ok(MeshDeck {
            modes,
            node_ids,
            positions,
            vertical,
            expansions,
            elements,
            origin,
            cell,
            cells,
            buckets,
            extent,
            carriageway: None,
        })
    }

    /// Limits the y range (m) tyres may use (see [`super::BeamDeck::with_carriageway`]).
    pub fn with_carriageway(mut self, lower: f64, upper: f64) -> MeshDeck {
        self.carriageway = Some((lower, upper));
        self
    }

    /// The shape weights at (x, y) (m): pairs of (model node index, weight of its uz), summing
    /// to 1; `None` off the deck's shells.
    pub fn shape_weights(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>> {
        let location = self.locate(x, y)?;
        Some((0..location.count).map(|k| (self.node_ids[location.nodes[k]], location.weights[k])).collect())
    }

    /// Natural coordinates of (x, y) in element `element` and the interpolation there, if inside.
    fn interpolate(&self, element: &Element, x: f64, y: f64) -> Option<Location> {
        let p = |k: usize| self.positions[k];
        match element {
            Element::Triangle(n) => {
                let (a, b, c) = (p(n[0]), p(n[1]), p(n[2]));
                let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
                // λ₁, λ₂ of nodes 2 and 3; λ₀ = 1 − λ₁ − λ₂.
                let l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
                let l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
                let l0 = 1.0 - l1 - l2;
                if l0 < -INSIDE_TOLERANCE || l1 < -INSIDE_TOLERANCE || l2 < -INSIDE_TOLERANCE {
                    return None;
                }
                let d1 = (c[1] - a[1]) / det;
                let d2 = -(b[1] - a[1]) / det;
                Some(Location {
                    nodes: [n[0], n[1], n[2], 0],
                    weights: [l0, l1, l2, 0.0],
                    slopes: [-d1 - d2, d1, d2, 0.0],
                    count: 3,
                })
            }
            Element::Quad(n) => {
                let corners = [p(n[0]), p(n[1]), p(n[2]), p(n[3])];
                let signs = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
                let (mut xi, mut eta) = (0.0f64, 0.0f64);
                let mut converged = false;
                for _ in 0..30 {
                    let mut residual = [-x, -y];
                    let mut jacobian = [[0.0; 2]; 2];
                    for k in 0..4 {
                        let (s, t) = (signs[k][0], signs[k][1]);
                        let shape = 0.25 * (1.0 + s * xi) * (1.0 + t * eta);
                        let (d_xi, d_eta) = (0.25 * s * (1.0 + t * eta), 0.25 * t * (1.0 + s * xi));
                        for axis in 0..2 {
                            residual[axis] += shape * corners[k][axis];
                            jacobian[0][axis] += d_xi * corners[k][axis];
                            jacobian[1][axis] += d_eta * corners[k][axis];
                        }
                    }
                    // J = [[x_ξ, y_ξ], [x_η, y_η]]; solve Jᵀ δ = −r.
                    let det = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
                    if det.is_nan() || det == 0.0 {
                        return None;
                    }
                    let d_xi = -(jacobian[1][1] * residual[0] - jacobian[1][0] * residual[1]) / det;
                    let d_eta = -(-jacobian[0][1] * residual[0] + jacobian[0][0] * residual[1]) / det;
                    xi += d_xi;
                    eta += d_eta;
                    if !(xi.abs() < 10.0 && eta.abs() < 10.0) {
                        return None;
                    }
                    if d_xi.abs().max(d_eta.abs()) < 1e-14 {
                        converged = true;
                        break;
                    }
                }
                if !converged || xi.abs() > 1.0 + INSIDE_TOLERANCE || eta.abs() > 1.0 + INSIDE_TOLERANCE {
                    return None;
                }
                // The Jacobian at the converged point.
                let mut jacobian = [[0.0; 2]; 2];
                for k in 0..4 {
                    let (s, t) = (signs[k][0], signs[k][1]);
                    let (d_xi, d_eta) = (0.25 * s * (1.0 + t * eta), 0.25 * t * (1.0 + s * xi));
                    for axis in 0..2 {
                        jacobian[0][axis] += d_xi * corners[k][axis];
                        jacobian[1][axis] += d_eta * corners[k][axis];
                    }
                }
                let det = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
                let mut weights = [0.0; 4];
                let mut slopes = [0.0; 4];
                for k in 0..4 {
                    let (s, t) = (signs[k][0], signs[k][1]);
                    weights[k] = 0.25 * (1.0 + s * xi) * (1.0 + t * eta);
                    let (d_xi, d_eta) = (0.25 * s * (1.0 + t * eta), 0.25 * t * (1.0 + s * xi));
                    // ∂N/∂x = (y_η N_ξ − y_ξ N_η) / det J.
                    slopes[k] = (jacobian[1][1] * d_xi - jacobian[0][1] * d_eta) / det;
                }
                Some(Location { nodes: *n, weights, slopes, count: 4 })
            }
        }
    }

    /// The element holding (x, y) and its interpolation; `None` off the shells.
    fn locate(&self, x: f64, y: f64) -> Option<Location> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let margin = |axis: usize| 1e-12 * (self.extent[axis][1] - self.extent[axis][0]).max(1.0);
        if x < self.extent[0][0] - margin(0)
            || x > self.extent[0][1] + margin(0)
            || y < self.extent[1][0] - margin(1)
            || y > self.extent[1][1] + margin(1)
        {
            return None;
        }
        let index = |value: f64, axis: usize| -> usize {
            (((value - self.origin[axis]) / self.cell[axis]).floor().max(0.0) as usize).min(self.cells[axis] - 1)
        };
        let bucket = &self.buckets[index(x, 0) * self.cells[1] + index(y, 1)];
        bucket.iter().find_map(|element| self.interpolate(&self.elements[*element], x, y))
    }
}

impl Deck for MeshDeck {
    fn mode_count(&self) -> usize {
        self.modes
    }

    fn extent_x(&self) -> (f64, f64) {
        (self.extent[0][0], self.extent[0][1])
    }

    fn extent_y(&self) -> Option<(f64, f64)> {
        Some(self.carriageway.unwrap_or((self.extent[1][0], self.extent[1][1])))
    }

    fn modal_vectors(&self, x: f64, y: f64, phi: &mut [f64], slope: &mut [f64]) -> bool {
        let Some(location) = self.locate(x, y) else {
            return false;
        };
        for mode in 0..self.modes {
            let mut value = 0.0;
            let mut derivative = 0.0;
            for k in 0..location.count {
                let w = self.vertical[location.nodes[k] * self.modes + mode];
                value += location.weights[k] * w;
                derivative += location.slopes[k] * w;
            }
            phi[mode] = value;
            slope[mode] = derivative;
        }
        true
    }

    fn nodal_weights(&self, x: f64, y: f64) -> Option<Vec<(crate::fem::NodeId, crate::fem::Dof, f64)>> {
        Some(
            self.shape_weights(x, y)?
                .into_iter()
                .map(|(node, weight)| (crate::fem::NodeId(node), crate::fem::Dof::TranslationZ, weight))
                .collect(),
        )
    }

    fn distribution(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>> {
        let location = self.locate(x, y)?;
        let mut terms = Vec::new();
        for k in 0..location.count {
            for (equation, coefficient) in &self.expansions[location.nodes[k]] {
                terms.push((*equation, location.weights[k] * coefficient));
            }
        }
        Some(terms)
    }

    /// `node` is a model node index; component 0 (its uz) has the node's shape weight in the
    /// element holding (x, y), any other component 0.
    fn direct_weight(&self, x: f64, y: f64, node: usize, component: usize) -> f64 {
        if component != 0 {
            return 0.0;
        }
        let Some(location) = self.locate(x, y) else {
            return 0.0;
        };
        (0..location.count).filter(|k| self.node_ids[location.nodes[*k]] == node).map(|k| location.weights[k]).sum()
    }
}
