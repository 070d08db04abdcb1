//! Contact on the deck: where a tyre is, and the modal distribution vector there.
//!
//! For a point of the deck, φ = Φᵀ ψ is the vector of the retained modes' vertical
//! displacements at that point (the source's eq. 2.15, w = ψᵀ D = ψᵀ Φ a), and φ_x = ∂φ/∂x its
//! slope along the direction of travel (for the convective terms).

use crate::fem::{Dof, DofMap, NodeId};

/// A deck on which tyres run, seen through the retained modes.
pub trait Deck: Sync {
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
        BeamDeck { positions: positions.to_vec(), vertical, slope, twist, modes, carriageway: None, expansions }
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
    pub fn distribution(&self, x: f64, y: f64) -> Option<Vec<(usize, f64)>> {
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
