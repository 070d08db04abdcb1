//! Contact on the deck: where a tyre is, and the modal distribution vector there.
//!
//! For a point of the deck, φ = Φᵀ ψ is the vector of the retained modes' vertical
//! displacements at that point (the source's eq. 2.15, w = ψᵀ D = ψᵀ Φ a), and φ_x = ∂φ/∂x its
//! slope along the direction of travel (for the convective terms).

use crate::fem::{Dof, DofMap, NodeId};

/// A deck on which tyres run, seen through the retained modes.
pub trait Deck: Send + Sync {
    /// Number of retained modes.
    fn mode_count(&self) -> usize;
    /// Writes φ (m per unit modal coordinate) and ∂φ/∂x (1/m per unit modal coordinate) at
    /// (x, y) (m, global axes) into `phi` and `slope`, and returns `true`; returns `false` and
    /// leaves them untouched when the point is off the deck.
    fn modal_vectors(&self, x: f64, y: f64, phi: &mut [f64], slope: &mut [f64]) -> bool;
    /// The x range (m) covered by the deck.
    fn extent_x(&self) -> (f64, f64);
    /// The y range (m) on which tyres may run, if the deck knows it.
    fn extent_y(&self) -> Option<(f64, f64)> {
        None
    }
    /// The distribution vector ψ at (x, y) (m) over the model's equations (the source's eq.
    /// 2.16): the deck's vertical displacement there is w = Σ coefficient × D[equation]. `None`
    /// off the deck.
    fn distribution(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>>;
    /// The weight with which a vertical force at (x, y) loads component `component` of deck node
    /// `node` directly, for the share a support under that node takes without passing through
    /// the structure (0 unless the deck's own nodes sit on supports).
    fn direct_weight(&self, x: f64, y: f64, node: usize, component: usize) -> f64 {
        let _ = (x, y, node, component);
        0.0
    }
    /// For a deck made of beam segments: the segment holding (x, y) and the raw weights ψ of a
    /// vertical force there on that segment's 12 nodal DOFs (ux, uy, uz, θx, θy, θz at each end,
    /// global), before constraints; `None` elsewhere or for other decks.
    fn element_weights(&self, x: f64, y: f64) -> Option<(usize, [f64; 12])> {
        let _ = (x, y);
        None
    }
    /// The deck's vertical displacement at (x, y) (m) as weights on model nodes' DOFs, before
    /// constraints: w(x, y) = Σ weight × u[node][dof] (dimensionless for translations, m for
    /// rotations). By virtual work a vertical force P (N, up positive) at (x, y) is the
    /// consistent nodal load P × weight on each (node, dof), so a static wheel load W (N,
    /// downward) is −W × weight. `None` off the deck. These weights, expanded through the DOF
    /// map, are [`Deck::distribution`].
    fn nodal_weights(&self, x: f64, y: f64) -> Option<Vec<(NodeId, Dof, f64)>>;
}

/// A beam bridge along global x: the deck is the beam axis with a rigid cross-section, so a
/// tyre at transverse offset e (m, +y to the left) sees w + e θx. Vertical deflection is
/// interpolated with the beam element's cubic Hermite functions (with dw/dx = −θy), twist
/// linearly, as in the element.
#[derive(Clone, Debug)]
pub struct BeamDeck {
    positions: Vec<f64>,
    /// Per axis node, per mode: uz, −θy (= dw/dx) and θx modal values; row-major by node.
    vertical: Vec<f64>,
    slope: Vec<f64>,
    twist: Vec<f64>,
    modes: usize,
    /// The y range (m) tyres may use, if given.
    carriageway: Option<(f64, f64)>,
    /// Per axis node: the expansions of uz, θy and θx into equations.
    expansions: Vec<[Vec<(usize, f64)>; 3]>,
    /// The axis nodes, ordered by x.
    axis_nodes: Vec<NodeId>,
}

impl BeamDeck {
    /// Builds the deck from the axis nodes (ordered by x), their x positions (m), the DOF map
    /// and the mass-normalised mode shapes (equations × modes).
    pub fn new(axis_nodes: &[NodeId], positions: &[f64], dofs: &DofMap, shapes: faer::MatRef<'_, f64>) -> BeamDeck {
        let modes = shapes.ncols();
        let modal = |node: NodeId, dof: Dof, mode: usize| -> f64 {
            dofs.expansion(node, dof)
                .iter()
                .map(|(equation, coefficient)| coefficient * shapes[(*equation, mode)])
                .sum()
        };
        let mut vertical = Vec::with_capacity(axis_nodes.len() * modes);
        let mut slope = Vec::with_capacity(axis_nodes.len() * modes);
        let mut twist = Vec::with_capacity(axis_nodes.len() * modes);
        for node in axis_nodes {
            for mode in 0..modes {
                vertical.push(modal(*node, Dof::TranslationZ, mode));
                slope.push(-modal(*node, Dof::RotationY, mode));
                twist.push(modal(*node, Dof::RotationX, mode));
            }
        }
        let expansions = axis_nodes
            .iter()
            .map(|node| {
                [Dof::TranslationZ, Dof::RotationY, Dof::RotationX].map(|dof| dofs.expansion(*node, dof).to_vec())
            })
            .collect();
        BeamDeck {
            positions: positions.to_vec(),
            vertical,
            slope,
            twist,
            modes,
            carriageway: None,
            expansions,
            axis_nodes: axis_nodes.to_vec(),
        }
    }

    /// Limits the y range (m, global) tyres may use to [lower, upper]: a tyre path outside it
    /// is rejected by the transit with [`super::TransitError::OffDeck`].
    pub fn with_carriageway(mut self, lower: f64, upper: f64) -> BeamDeck {
        self.carriageway = Some((lower, upper));
        self
    }

    /// Element index and local coordinate ξ ∈ [0, 1] of x, or `None` off the deck.
    fn locate(&self, x: f64) -> Option<(usize, f64, f64)> {
        let (first, last) = (self.positions[0], self.positions[self.positions.len() - 1]);
        if !(x >= first && x <= last) || self.positions.len() < 2 {
            return None;
        }
        let element = match self.positions.partition_point(|p| *p <= x) {
            0 => 0,
            k => (k - 1).min(self.positions.len() - 2),
        };
        let h = self.positions[element + 1] - self.positions[element];
        Some((element, (x - self.positions[element]) / h, h))
    }

    /// The distribution vector ψ at (x, y) (m) over the model's equations (the source's eq.
    /// 2.16): w(x, y) = Σ coefficient × D[equation]. `None` off the deck.
    fn beam_distribution(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>> {
        let (element, xi, h) = self.locate(x)?;
        let n = hermite(xi, h).0;
        let mut terms = Vec::new();
        let mut add = |node: usize, component: usize, weight: f64| {
            for (equation, coefficient) in &self.expansions[node][component] {
                terms.push((*equation, weight * coefficient));
            }
        };
        // w = N1 w_a + N2 w'_a + N3 w_b + N4 w'_b with w' = −θy; twist linear.
        add(element, 0, n[0]);
        add(element, 1, -n[1]);
        add(element + 1, 0, n[2]);
        add(element + 1, 1, -n[3]);
        add(element, 2, y * (1.0 - xi));
        add(element + 1, 2, y * xi);
        Some(terms)
    }
}

impl BeamDeck {
    /// The weight with which a force at (x, y) loads axis node `node` (index in the axis-node
    /// list) directly: component 0 is its uz (the Hermite function N₁ or N₃ of the element
    /// holding x), component 2 its twist θx (y times the linear twist function, m). Zero when x
    /// is not in an element next to that node. Used for the load a support takes directly.
    pub fn nodal_weight(&self, x: f64, y: f64, node: usize, component: usize) -> f64 {
        let Some((element, xi, h)) = self.locate(x) else {
            return 0.0;
        };
        let n = hermite(xi, h).0;
        match (component, node) {
            (0, k) if k == element => n[0],
            (0, k) if k == element + 1 => n[2],
            (2, k) if k == element => y * (1.0 - xi),
            (2, k) if k == element + 1 => y * xi,
            _ => 0.0,
        }
    }
}

/// Cubic Hermite shape functions on an element of length h at ξ, and their x-derivatives.
fn hermite(xi: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let (xi2, xi3) = (xi * xi, xi * xi * xi);
    (
        [1.0 - 3.0 * xi2 + 2.0 * xi3, h * (xi - 2.0 * xi2 + xi3), 3.0 * xi2 - 2.0 * xi3, h * (xi3 - xi2)],
        [(6.0 * xi2 - 6.0 * xi) / h, 1.0 - 4.0 * xi + 3.0 * xi2, (6.0 * xi - 6.0 * xi2) / h, 3.0 * xi2 - 2.0 * xi],
    )
}

impl Deck for BeamDeck {
    fn mode_count(&self) -> usize {
        self.modes
    }

    fn extent_x(&self) -> (f64, f64) {
        (self.positions[0], self.positions[self.positions.len() - 1])
    }

    fn extent_y(&self) -> Option<(f64, f64)> {
        self.carriageway
    }

    fn distribution(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>> {
        self.beam_distribution(x, y)
    }

    fn direct_weight(&self, x: f64, y: f64, node: usize, component: usize) -> f64 {
        self.nodal_weight(x, y, node, component)
    }

    fn element_weights(&self, x: f64, y: f64) -> Option<(usize, [f64; 12])> {
        let (element, xi, h) = self.locate(x)?;
        let n = hermite(xi, h).0;
        let mut weights = [0.0; 12];
        weights[2] = n[0];
        weights[3] = y * (1.0 - xi);
        weights[4] = -n[1];
        weights[8] = n[2];
        weights[9] = y * xi;
        weights[10] = -n[3];
        Some((element, weights))
    }

    fn nodal_weights(&self, x: f64, y: f64) -> Option<Vec<(NodeId, Dof, f64)>> {
        let (element, weights) = self.element_weights(x, y)?;
        let (a, b) = (self.axis_nodes[element], self.axis_nodes[element + 1]);
        Some(
            [(a, 2, Dof::TranslationZ), (a, 3, Dof::RotationX), (a, 4, Dof::RotationY)]
                .into_iter()
                .chain([(b, 8, Dof::TranslationZ), (b, 9, Dof::RotationX), (b, 10, Dof::RotationY)])
                .map(|(node, component, dof)| (node, dof, weights[component]))
                .collect(),
        )
    }

    fn modal_vectors(&self, x: f64, y: f64, phi: &mut [f64], slope: &mut [f64]) -> bool {
        let Some((element, xi, h)) = self.locate(x) else {
            return false;
        };
        let (n, dn) = hermite(xi, h);
        let a = element * self.modes;
        let b = (element + 1) * self.modes;
        for mode in 0..self.modes {
            let (wa, sa, ta) = (self.vertical[a + mode], self.slope[a + mode], self.twist[a + mode]);
            let (wb, sb, tb) = (self.vertical[b + mode], self.slope[b + mode], self.twist[b + mode]);
            let twist = (1.0 - xi) * ta + xi * tb;
            phi[mode] = n[0] * wa + n[1] * sa + n[2] * wb + n[3] * sb + y * twist;
            slope[mode] = dn[0] * wa + dn[1] * sa + dn[2] * wb + dn[3] * sb + y * (tb - ta) / h;
        }
        true
    }
}

/// A plate deck meshed on a rectangular grid of x and y stations (the deck shells of a girder
/// bridge): a tyre at (x, y) sees the vertical displacement interpolated bilinearly from the
/// four corner nodes' uz, as the MITC4 element's own w; its slope ∂w/∂x is that of the bilinear
/// field (continuous along x inside a cell, with a kink at cell edges).
#[derive(Clone, Debug)]
pub struct GridDeck {
    x_stations: Vec<f64>,
    y_stations: Vec<f64>,
    modes: usize,
    /// Per grid node (i × ny + j), per mode: uz.
    vertical: Vec<f64>,
    /// Per grid node: the expansion of uz into equations.
    expansions: Vec<Vec<(usize, f64)>>,
    /// Per grid node (i × ny + j): the model node.
    node_ids: Vec<NodeId>,
    carriageway: Option<(f64, f64)>,
}

impl GridDeck {
    /// Builds the deck from its stations (m, increasing), the grid nodes (`nodes[i][j]` at
    /// (x_i, y_j)), the DOF map and the mass-normalised mode shapes (equations × modes).
    pub fn new(
        x_stations: &[f64],
        y_stations: &[f64],
        nodes: &[Vec<NodeId>],
        dofs: &DofMap,
        shapes: faer::MatRef<'_, f64>,
    ) -> GridDeck {
        let modes = shapes.ncols();
        let mut vertical = Vec::with_capacity(x_stations.len() * y_stations.len() * modes);
        let mut expansions = Vec::with_capacity(x_stations.len() * y_stations.len());
        for row in nodes {
            for node in row {
                let expansion = dofs.expansion(*node, Dof::TranslationZ).to_vec();
                for mode in 0..modes {
                    vertical.push(expansion.iter().map(|(equation, c)| c * shapes[(*equation, mode)]).sum());
                }
                expansions.push(expansion);
            }
        }
        GridDeck {
            x_stations: x_stations.to_vec(),
            y_stations: y_stations.to_vec(),
            modes,
            vertical,
            expansions,
            node_ids: nodes.iter().flatten().copied().collect(),
            carriageway: None,
        }
    }

    /// Limits the y range (m) tyres may use (see [`BeamDeck::with_carriageway`]).
    pub fn with_carriageway(mut self, lower: f64, upper: f64) -> GridDeck {
        self.carriageway = Some((lower, upper));
        self
    }

    /// The four corner nodes (grid indices), their bilinear weights and x-derivatives at (x, y).
    fn locate(&self, x: f64, y: f64) -> Option<([usize; 4], [f64; 4], [f64; 4])> {
        let cell = |stations: &[f64], value: f64| -> Option<(usize, f64, f64)> {
            let (first, last) = (stations[0], stations[stations.len() - 1]);
            if stations.len() < 2 || !(value >= first && value <= last) {
                return None;
            }
            let index = match stations.partition_point(|s| *s <= value) {
                0 => 0,
                k => (k - 1).min(stations.len() - 2),
            };
            let h = stations[index + 1] - stations[index];
            Some((index, (value - stations[index]) / h, h))
        };
        let (i, xi, hx) = cell(&self.x_stations, x)?;
        let (j, eta, _) = cell(&self.y_stations, y)?;
        let ny = self.y_stations.len();
        let nodes = [i * ny + j, (i + 1) * ny + j, (i + 1) * ny + j + 1, i * ny + j + 1];
        let weights = [(1.0 - xi) * (1.0 - eta), xi * (1.0 - eta), xi * eta, (1.0 - xi) * eta];
        let slopes = [-(1.0 - eta) / hx, (1.0 - eta) / hx, eta / hx, -eta / hx];
        Some((nodes, weights, slopes))
    }
}

impl Deck for GridDeck {
    fn mode_count(&self) -> usize {
        self.modes
    }

    fn extent_x(&self) -> (f64, f64) {
        (self.x_stations[0], self.x_stations[self.x_stations.len() - 1])
    }

    fn extent_y(&self) -> Option<(f64, f64)> {
        Some(self.carriageway.unwrap_or((self.y_stations[0], self.y_stations[self.y_stations.len() - 1])))
    }

    fn modal_vectors(&self, x: f64, y: f64, phi: &mut [f64], slope: &mut [f64]) -> bool {
        let Some((nodes, weights, slopes)) = self.locate(x, y) else {
            return false;
        };
        for mode in 0..self.modes {
            let mut value = 0.0;
            let mut derivative = 0.0;
            for k in 0..4 {
                let w = self.vertical[nodes[k] * self.modes + mode];
                value += weights[k] * w;
                derivative += slopes[k] * w;
            }
            phi[mode] = value;
            slope[mode] = derivative;
        }
        true
    }

    /// `node` is a grid index (i × ny + j, as the grid's `nodes[i][j]`); component 0 (its uz)
    /// has the node's bilinear weight in the cell holding (x, y), any other component 0.
    fn direct_weight(&self, x: f64, y: f64, node: usize, component: usize) -> f64 {
        if component != 0 {
            return 0.0;
        }
        self.locate(x, y).map_or(0.0, |(nodes, weights, _)| {
            nodes.iter().zip(weights).filter(|(n, _)| **n == node).map(|(_, w)| w).sum()
        })
    }

    fn nodal_weights(&self, x: f64, y: f64) -> Option<Vec<(NodeId, Dof, f64)>> {
        let (nodes, weights, _) = self.locate(x, y)?;
        Some(
            nodes.iter().zip(weights).map(|(node, weight)| (self.node_ids[*node], Dof::TranslationZ, weight)).collect(),
        )
    }

    fn distribution(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>> {
        let (nodes, weights, _) = self.locate(x, y)?;
        let mut terms = Vec::new();
        for (node, weight) in nodes.iter().zip(weights) {
            for (equation, coefficient) in &self.expansions[*node] {
                terms.push((*equation, weight * coefficient));
            }
        }
        Some(terms)
    }
}
