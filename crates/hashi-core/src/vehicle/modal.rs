//! Natural modes of a vehicle on a rigid road: frequencies, mass-normalised shapes, damping
//! ratios and a label for each mode (bounce, pitch, roll, front axle hop, tramp, wind-up, ...).
//!
//! - Undamped modes: K_r phi = omega^2 M phi with K_r = K_v + sum k_j g_j g_j^T, solved through
//!   the Cholesky factor of M (M = L L^T, L^-1 K_r L^-T symmetric). Within a cluster of equal
//!   frequencies (the source's default inertias make bounce and roll of a symmetric truck
//!   coincide) the shapes are rotated to separate roll, then pitch, motion, so each shape is
//!   either symmetric or antisymmetric when the vehicle is.
//! - Damping ratios: the complex eigenvalues lambda of the first-order form with
//!   C_r = C_v + sum c_j g_j g_j^T; each is assigned to the undamped mode its eigenvector
//!   projects on most, and zeta = -Re(lambda) / |lambda| (an overdamped mode takes two real
//!   eigenvalues lambda_a, lambda_b: zeta = -(lambda_a + lambda_b) / (2 sqrt(lambda_a lambda_b))).
//!   A mode left without an eigenvalue gets the proportional-damping estimate
//!   phi^T C_r phi / (2 omega).
//! - Labels: the share of a mode's kinetic energy in each body DOF (full DOFs, before the joints
//!   are eliminated, so a trailer's bounce is named too).

use nalgebra::{Complex, DMatrix, DVector, SVD, Schur, SymmetricEigen};

use super::assemble::{AssembledVehicle, Motion};
use super::error::{VehicleError, VehicleResult};

/// Relative tolerance on omega^2 under which modes count as one cluster.
const CLUSTER_TOLERANCE: f64 = 1e-7;

/// A share of a mode's kinetic energy.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyShare {
    /// The motion's name (e.g. "bounce", "front axle hop").
    pub motion: String,
    /// Share of the kinetic energy, in [0, 1].
    pub share: f64,
}

/// The label of a vehicle mode: its motions by decreasing share of kinetic energy.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeLabel {
    /// Display text: the dominant motion, plus the second one (joined by " + ") when it holds
    /// at least [`ModeLabel::SECONDARY_SHARE`] of the energy.
    pub text: String,
    /// Every motion's share, largest first.
    pub shares: Vec<EnergyShare>,
}

impl ModeLabel {
    /// Share (of the kinetic energy) above which a second motion is named in the label.
    pub const SECONDARY_SHARE: f64 = 0.25;

    /// The dominant motion's name.
    pub fn dominant(&self) -> &str {
        self.shares.first().map_or("", |share| share.motion.as_str())
    }
}

impl std::fmt::Display for ModeLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// The modes of a vehicle on a rigid road, sorted by frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModes {
    /// Undamped natural frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Mass-normalised shapes (phi^T M phi = 1), one column per mode, over the vehicle's DOFs
    /// (m or rad per sqrt(kg)), largest component positive.
    pub shapes: DMatrix<f64>,
    /// Damping ratio of each mode (dimensionless).
    pub damping_ratios: Vec<f64>,
    /// Damped natural frequency |Im(lambda)| / (2 pi) of each mode, Hz (0 when overdamped).
    pub damped_frequencies_hz: Vec<f64>,
    /// Label of each mode.
    pub labels: Vec<ModeLabel>,
}

impl VehicleModes {
    /// Number of modes.
    pub fn count(&self) -> usize {
        self.frequencies_hz.len()
    }

    /// Logarithmic decrement 2 pi zeta / sqrt(1 - zeta^2) of each mode (infinite if zeta >= 1).
    pub fn logarithmic_decrements(&self) -> Vec<f64> {
        self.damping_ratios.iter().map(|zeta| logarithmic_decrement(*zeta)).collect()
    }

    /// Index of the first mode whose dominant motion is `motion` (e.g. "bounce").
    pub fn find(&self, motion: &str) -> Option<usize> {
        self.labels.iter().position(|label| label.dominant() == motion)
    }
}

/// Logarithmic decrement of a damping ratio: 2 pi zeta / sqrt(1 - zeta^2).
pub fn logarithmic_decrement(damping_ratio: f64) -> f64 {
    if damping_ratio >= 1.0 {
        f64::INFINITY
    } else {
        2.0 * std::f64::consts::PI * damping_ratio / (1.0 - damping_ratio * damping_ratio).sqrt()
    }
}

/// Damping ratio of a logarithmic decrement delta: delta / sqrt(4 pi^2 + delta^2).
pub fn damping_ratio_from_decrement(logarithmic_decrement: f64) -> f64 {
    logarithmic_decrement / (4.0 * std::f64::consts::PI.powi(2) + logarithmic_decrement.powi(2)).sqrt()
}

/// Undamped natural modes of M and K (generalized symmetric eigen by the Cholesky factor of M):
/// eigenvalues omega^2 (rad^2/s^2) ascending and mass-normalised shapes.
pub fn generalized_eigen(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> VehicleResult<(Vec<f64>, DMatrix<f64>)> {
    let cholesky = mass.clone().cholesky().ok_or(VehicleError::Numerical { what: "Cholesky factor of the mass" })?;
    let lower = cholesky.l();
    let inverse = lower
        .clone()
        .try_inverse()
        .ok_or(VehicleError::Numerical { what: "inverse of the Cholesky factor of the mass" })?;
    let mut standard = &inverse * stiffness * inverse.transpose();
    standard = (&standard + standard.transpose()) * 0.5;
    let eigen = SymmetricEigen::try_new(standard, 1e-15, 10_000)
        .ok_or(VehicleError::Numerical { what: "symmetric eigen-decomposition" })?;
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|a, b| eigen.eigenvalues[*a].total_cmp(&eigen.eigenvalues[*b]));
    let values = order.iter().map(|i| eigen.eigenvalues[*i]).collect();
    let vectors = inverse.transpose() * eigen.eigenvectors.select_columns(order.iter());
    Ok((values, vectors))
}

/// Modal analysis of a vehicle on a rigid road.
pub fn modal_analysis(vehicle: &AssembledVehicle) -> VehicleResult<VehicleModes> {
    let mass = &vehicle.mass;
    let stiffness = vehicle.rigid_road_stiffness();
    let damping = vehicle.rigid_road_damping();
    let n = vehicle.dof_count();
    let (eigenvalues, mut shapes) = generalized_eigen(mass, &stiffness)?;
    // Energy-weighting matrices of roll and of pitch motion (full DOFs projected).
    let weight = |motion: Motion| -> DMatrix<f64> {
        let diagonal = DVector::from_iterator(
            vehicle.full_dofs.len(),
            vehicle
                .full_dofs
                .iter()
                .zip(&vehicle.full_mass)
                .map(|(dof, m)| if dof.motion == motion { *m } else { 0.0 }),
        );
        vehicle.transformation.transpose() * DMatrix::from_diagonal(&diagonal) * &vehicle.transformation
    };
    let separators = [weight(Motion::Roll), weight(Motion::Pitch)];
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && eigenvalues[end] - eigenvalues[start] <= CLUSTER_TOLERANCE * eigenvalues[end].abs() {
            end += 1;
        }
        if end - start > 1 {
            separate_cluster(&mut shapes, start, end, &separators)?;
        }
        start = end;
    }
    for mode in 0..n {
        let mut column = shapes.column_mut(mode);
        let largest = (0..n).max_by(|a, b| column[*a].abs().total_cmp(&column[*b].abs())).unwrap_or(0);
        if column[largest] < 0.0 {
            column.neg_mut();
        }
    }
    let frequencies_hz: Vec<f64> =
        eigenvalues.iter().map(|value| value.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
    let labels = (0..n).map(|mode| label(vehicle, &shapes.column(mode).into_owned())).collect();
    let (damping_ratios, damped_frequencies_hz) = damping_of_modes(mass, &damping, &stiffness, &eigenvalues, &shapes)?;
    Ok(VehicleModes { frequencies_hz, shapes, damping_ratios, damped_frequencies_hz, labels })
}

/// Rotates the shapes of a cluster of equal frequencies to diagonalise roll, then pitch, energy.
fn separate_cluster(
    shapes: &mut DMatrix<f64>,
    start: usize,
    end: usize,
    separators: &[DMatrix<f64>],
) -> VehicleResult<()> {
    let mut groups = vec![(start, end)];
    for separator in separators {
        let mut next = Vec::new();
        for (first, last) in groups {
            if last - first < 2 {
                next.push((first, last));
                continue;
            }
            let block = shapes.columns(first, last - first).into_owned();
            let mut projected = block.transpose() * separator * &block;
            projected = (&projected + projected.transpose()) * 0.5;
            let eigen = SymmetricEigen::try_new(projected, 1e-15, 10_000)
                .ok_or(VehicleError::Numerical { what: "eigen-decomposition inside a cluster" })?;
            let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
            order.sort_by(|a, b| eigen.eigenvalues[*a].total_cmp(&eigen.eigenvalues[*b]));
            let rotation = eigen.eigenvectors.select_columns(order.iter());
            let rotated = &block * rotation;
            shapes.columns_mut(first, last - first).copy_from(&rotated);
            // Sub-clusters of equal separator energy are separated by the next separator.
            let values: Vec<f64> = order.iter().map(|i| eigen.eigenvalues[*i]).collect();
            let scale = values.iter().fold(1e-300_f64, |a, b| a.max(b.abs()));
            let mut sub_start = 0;
            for index in 1..=values.len() {
                if index == values.len() || values[index] - values[sub_start] > 1e-6 * scale.max(1.0) {
                    next.push((first + sub_start, first + index));
                    sub_start = index;
                }
            }
        }
        groups = next;
    }
    Ok(())
}

/// The energy-share label of a mode shape.
fn label(vehicle: &AssembledVehicle, shape: &DVector<f64>) -> ModeLabel {
    let full = &vehicle.transformation * shape;
    let energies: Vec<f64> = full.iter().zip(&vehicle.full_mass).map(|(phi, m)| m * phi * phi).collect();
    let total: f64 = energies.iter().sum::<f64>().max(1e-300);
    let sprung_bodies = vehicle.is_axle.iter().filter(|axle| !**axle).count();
    let mut shares: Vec<EnergyShare> = vehicle
        .full_dofs
        .iter()
        .zip(&energies)
        .map(|(dof, energy)| {
            let on_axle = vehicle.is_axle[dof.body];
            let motion = dof.motion.name(on_axle);
            let name = if !on_axle && sprung_bodies == 1 {
                motion.to_string()
            } else {
                format!("{} {motion}", vehicle.body_names[dof.body])
            };
            EnergyShare { motion: name, share: energy / total }
        })
        .collect();
    shares.sort_by(|a, b| b.share.total_cmp(&a.share));
    let text = match shares.as_slice() {
        [] => String::new(),
        [first] => first.motion.clone(),
        [first, second, ..] if second.share >= ModeLabel::SECONDARY_SHARE => {
            format!("{} + {}", first.motion, second.motion)
        }
        [first, ..] => first.motion.clone(),
    };
    ModeLabel { text, shares }
}

/// Damping ratios and damped frequencies (Hz) of the undamped modes from the complex modes.
fn damping_of_modes(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    eigenvalues: &[f64],
    shapes: &DMatrix<f64>,
) -> VehicleResult<(Vec<f64>, Vec<f64>)> {
    let n = mass.nrows();
    let omegas: Vec<f64> = eigenvalues.iter().map(|v| v.max(0.0).sqrt()).collect();
    let estimate = |mode: usize| -> f64 {
        let phi = shapes.column(mode);
        if omegas[mode] > 0.0 { (phi.transpose() * damping * phi)[(0, 0)] / (2.0 * omegas[mode]) } else { 0.0 }
    };
    if damping.iter().all(|value| *value == 0.0) {
        let damped = omegas.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect();
        return Ok((vec![0.0; n], damped));
    }
    let inverse_mass = mass.clone().try_inverse().ok_or(VehicleError::Numerical { what: "inverse of the mass" })?;
    let mut state = DMatrix::zeros(2 * n, 2 * n);
    state.view_mut((0, n), (n, n)).fill_with_identity();
    state.view_mut((n, 0), (n, n)).copy_from(&(-&inverse_mass * stiffness));
    state.view_mut((n, n), (n, n)).copy_from(&(-&inverse_mass * damping));
    let schur = Schur::try_new(state, 1e-15, 100_000)
        .ok_or(VehicleError::Numerical { what: "Schur decomposition of the state matrix" })?;
    let lambdas = schur.complex_eigenvalues();
    // Candidates: one per conjugate pair (Im > 0) and one per real eigenvalue.
    let scale = omegas.iter().fold(1.0_f64, |a, b| a.max(*b));
    let mut kept: Vec<Complex<f64>> = Vec::new();
    for lambda in lambdas.iter() {
        if lambda.im < -1e-9 * scale {
            continue;
        }
        kept.push(if lambda.im.abs() <= 1e-9 * scale { Complex::new(lambda.re, 0.0) } else { *lambda });
    }
    // Repeated eigenvalues (identical sub-systems) share one SVD: their eigenvectors are the
    // right singular vectors of the `multiplicity` smallest singular values.
    let mut candidates: Vec<(Complex<f64>, Vec<f64>)> = Vec::new();
    let mut done = vec![false; kept.len()];
    for first in 0..kept.len() {
        if done[first] {
            continue;
        }
        let lambda = kept[first];
        let group: Vec<usize> =
            (first..kept.len()).filter(|j| !done[*j] && (kept[*j] - lambda).norm() <= 1e-7 * lambda.norm()).collect();
        for j in &group {
            done[*j] = true;
        }
        let pencil = DMatrix::from_fn(n, n, |i, j| {
            lambda * lambda * mass[(i, j)] + lambda * damping[(i, j)] + Complex::new(stiffness[(i, j)], 0.0)
        });
        let svd = SVD::try_new(pencil, false, true, 1e-15, 10_000)
            .ok_or(VehicleError::Numerical { what: "SVD of the quadratic pencil" })?;
        let Some(v_t) = svd.v_t else { continue };
        let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
        order.sort_by(|a, b| svd.singular_values[*a].total_cmp(&svd.singular_values[*b]));
        for (copy, index) in group.iter().enumerate() {
            let Some(row) = order.get(copy) else { continue };
            let vector: Vec<Complex<f64>> = (0..n).map(|i| v_t[(*row, i)].conj()).collect();
            let projections: Vec<f64> = (0..n)
                .map(|mode| {
                    let weighted: Complex<f64> = (0..n)
                        .map(|i| {
                            let m_phi: f64 = (0..n).map(|j| mass[(i, j)] * shapes[(j, mode)]).sum();
                            vector[i] * m_phi
                        })
                        .sum();
                    weighted.norm()
                })
                .collect();
            let total: f64 = projections.iter().map(|p| p * p).sum::<f64>().max(1e-300);
            // Prefer modes of similar frequency: divide by 1 + |ln(|lambda| / omega)|.
            let scores = projections
                .iter()
                .zip(&omegas)
                .map(|(p, omega)| {
                    let distance = if *omega > 0.0 { (kept[*index].norm() / omega).ln().abs() } else { 0.0 };
                    p * p / total / (1.0 + distance)
                })
                .collect();
            candidates.push((kept[*index], scores));
        }
    }
    // Greedy assignment by projection: a complex pair fills a mode, a real eigenvalue half of one.
    let mut slots = vec![2_usize; n];
    let mut assigned: Vec<Vec<Complex<f64>>> = vec![Vec::new(); n];
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (index, (_, projections)) in candidates.iter().enumerate() {
        for (mode, share) in projections.iter().enumerate() {
            pairs.push((*share, index, mode));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut used = vec![false; candidates.len()];
    for (_, index, mode) in pairs {
        if used[index] {
            continue;
        }
        let lambda = candidates[index].0;
        let need = if lambda.im != 0.0 { 2 } else { 1 };
        if slots[mode] >= need {
            slots[mode] -= need;
            assigned[mode].push(lambda);
            used[index] = true;
        }
    }
    let mut ratios = Vec::with_capacity(n);
    let mut damped = Vec::with_capacity(n);
    for mode in 0..n {
        match assigned[mode].as_slice() {
            [lambda] if lambda.im != 0.0 => {
                ratios.push(-lambda.re / lambda.norm());
                damped.push(lambda.im.abs() / (2.0 * std::f64::consts::PI));
            }
            [a, b] if a.im == 0.0 && b.im == 0.0 && a.re * b.re > 0.0 => {
                ratios.push(-(a.re + b.re) / (2.0 * (a.re * b.re).sqrt()));
                damped.push(0.0);
            }
            _ => {
                let zeta = estimate(mode);
                ratios.push(zeta);
                let omega_d = if zeta < 1.0 { omegas[mode] * (1.0 - zeta * zeta).sqrt() } else { 0.0 };
                damped.push(omega_d / (2.0 * std::f64::consts::PI));
            }
        }
    }
    Ok((ratios, damped))
}
