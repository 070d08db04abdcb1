//! Modal damping and mode labelling.
//!
//! Rayleigh damping C = p M + q K from two modes (the source's eqs. 2.11–2.13):
//! p = 2 ω₁ ω₂ (h₁ ω₂ − h₂ ω₁) / (ω₂² − ω₁²), q = 2 (h₂ ω₂ − h₁ ω₁) / (ω₂² − ω₁²), which gives
//! each mode the damping ratio hᵢ = p / (2 ωᵢ) + q ωᵢ / 2.

use crate::fem::{AssembledSystem, Dof};

/// Why a damping model cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DampingError {
    /// The two reference frequencies coincide or are not positive.
    #[error("Rayleigh damping needs two distinct positive reference frequencies, got {first} and {second} rad/s")]
    DegenerateFrequencies {
        /// ω₁ (rad/s).
        first: f64,
        /// ω₂ (rad/s).
        second: f64,
    },
    /// A damping ratio is negative or not finite.
    #[error("damping ratio {value} is negative or not finite")]
    InvalidRatio {
        /// The ratio.
        value: f64,
    },
    /// A referenced mode does not exist.
    #[error("damping refers to mode {mode} but only {count} modes were computed")]
    MissingMode {
        /// Mode number (1-based).
        mode: usize,
        /// Modes available.
        count: usize,
    },
}

/// Rayleigh damping C = p M + q K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayleighDamping {
    /// Mass-proportional coefficient p (1/s).
    pub mass_coefficient: f64,
    /// Stiffness-proportional coefficient q (s).
    pub stiffness_coefficient: f64,
}

impl RayleighDamping {
    /// From two circular frequencies ω₁, ω₂ (rad/s) and their damping ratios h₁, h₂ (eqs. 2.12, 2.13).
    pub fn from_two_modes(
        first_frequency: f64,
        first_ratio: f64,
        second_frequency: f64,
        second_ratio: f64,
    ) -> Result<RayleighDamping, DampingError> {
        let (w1, w2) = (first_frequency, second_frequency);
        if !(w1 > 0.0 && w2 > 0.0 && w1.is_finite() && w2.is_finite()) || (w2 - w1).abs() <= 1e-12 * w2.abs() {
            return Err(DampingError::DegenerateFrequencies { first: w1, second: w2 });
        }
        for value in [first_ratio, second_ratio] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(DampingError::InvalidRatio { value });
            }
        }
        let (h1, h2) = (first_ratio, second_ratio);
        let denominator = w2 * w2 - w1 * w1;
        Ok(RayleighDamping {
            mass_coefficient: 2.0 * w1 * w2 * (h1 * w2 - h2 * w1) / denominator,
            stiffness_coefficient: 2.0 * (h2 * w2 - h1 * w1) / denominator,
        })
    }

    /// Damping ratio of a mode of circular frequency ω (rad/s): p / (2 ω) + q ω / 2.
    pub fn ratio_at(&self, circular_frequency: f64) -> f64 {
        self.mass_coefficient / (2.0 * circular_frequency) + self.stiffness_coefficient * circular_frequency / 2.0
    }
}

/// Damping of the retained modes.
#[derive(Clone, Debug, PartialEq)]
pub enum ModalDamping {
    /// Rayleigh damping from modes `modes` (1-based) with ratios `ratios` (the source's default:
    /// modes 1 and 2 with h₂ = h₁).
    Rayleigh {
        /// The two reference modes (1-based).
        modes: [usize; 2],
        /// Their damping ratios.
        ratios: [f64; 2],
    },
    /// The same ratio for every mode.
    Uniform(f64),
    /// One ratio per mode, in mode order.
    PerMode(Vec<f64>),
}

impl ModalDamping {
    /// Damping ratio of every mode, given the circular frequencies (rad/s) of the retained modes.
    pub fn ratios(&self, circular_frequencies: &[f64]) -> Result<Vec<f64>, DampingError> {
        match self {
            ModalDamping::Rayleigh { modes, ratios } => {
                let frequency = |mode: usize| {
                    circular_frequencies
                        .get(mode.wrapping_sub(1))
                        .copied()
                        .ok_or(DampingError::MissingMode { mode, count: circular_frequencies.len() })
                };
                let rayleigh =
                    RayleighDamping::from_two_modes(frequency(modes[0])?, ratios[0], frequency(modes[1])?, ratios[1])?;
                Ok(circular_frequencies.iter().map(|w| rayleigh.ratio_at(*w)).collect())
            }
            ModalDamping::Uniform(ratio) => {
                if !(*ratio >= 0.0 && ratio.is_finite()) {
                    return Err(DampingError::InvalidRatio { value: *ratio });
                }
                Ok(vec![*ratio; circular_frequencies.len()])
            }
            ModalDamping::PerMode(ratios) => {
                if ratios.len() < circular_frequencies.len() {
                    return Err(DampingError::MissingMode { mode: ratios.len() + 1, count: ratios.len() });
                }
                if let Some(bad) = ratios.iter().find(|r| !(**r >= 0.0 && r.is_finite())) {
                    return Err(DampingError::InvalidRatio { value: *bad });
                }
                Ok(ratios[..circular_frequencies.len()].to_vec())
            }
        }
    }
}

/// The dominant motion of a mode, from the share of its kinetic energy (φᵢ (M φ)ᵢ summed per
/// global DOF direction).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeLabel {
    /// Mostly uz: vertical bending.
    VerticalBending,
    /// Mostly uy: lateral (transverse) bending.
    LateralBending,
    /// Mostly ux: longitudinal (axial) motion.
    Longitudinal,
    /// Mostly rx: torsion about the bridge axis.
    Torsion,
    /// Mostly ry or rz: rotary motion of lumped inertias.
    Rotary,
    /// No direction holds half of the energy.
    Coupled,
}

impl ModeLabel {
    /// Human-readable name.
    pub fn name(self) -> &'static str {
        match self {
            ModeLabel::VerticalBending => "vertical bending",
            ModeLabel::LateralBending => "lateral bending",
            ModeLabel::Longitudinal => "longitudinal",
            ModeLabel::Torsion => "torsion",
            ModeLabel::Rotary => "rotary",
            ModeLabel::Coupled => "coupled",
        }
    }
}

impl std::fmt::Display for ModeLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Kinetic-energy shares of a mode per global DOF direction (ux, uy, uz, rx, ry, rz), summing
/// to 1 (for an M-normalised shape the sum before scaling is 1).
pub fn energy_shares(system: &AssembledSystem, shape: &[f64]) -> [f64; 6] {
    let n = shape.len();
    let column = faer::Mat::<f64>::from_fn(n, 1, |i, _| shape[i]);
    let m_phi = crate::linalg::symmetric_product(system.mass.as_ref(), column.as_ref());
    let mut shares = [0.0; 6];
    for equation in 0..n {
        let (_, dof) = system.dofs.owner(equation);
        shares[dof.index()] += shape[equation] * m_phi[(equation, 0)];
    }
    let total: f64 = shares.iter().sum();
    if total > 0.0 {
        for share in &mut shares {
            *share /= total;
        }
    }
    shares
}

/// Labels of the first `count` columns of `shapes` (mode shapes over the free equations of
/// `system`), by [`label_mode`].
pub fn label_modes(system: &AssembledSystem, shapes: faer::MatRef<'_, f64>, count: usize) -> Vec<ModeLabel> {
    (0..count.min(shapes.ncols()))
        .map(|mode| {
            let shape: Vec<f64> = (0..shapes.nrows()).map(|row| shapes[(row, mode)]).collect();
            label_mode(system, &shape)
        })
        .collect()
}

/// Label of the dominant motion of a mode shape (over the free equations of `system`).
pub fn label_mode(system: &AssembledSystem, shape: &[f64]) -> ModeLabel {
    let shares = energy_shares(system, shape);
    let (index, share) =
        shares.iter().enumerate().fold((0, f64::NEG_INFINITY), |best, (i, s)| if *s > best.1 { (i, *s) } else { best });
    if share < 0.5 {
        return ModeLabel::Coupled;
    }
    match Dof::ALL[index] {
        Dof::TranslationZ => ModeLabel::VerticalBending,
        Dof::TranslationY => ModeLabel::LateralBending,
        Dof::TranslationX => ModeLabel::Longitudinal,
        Dof::RotationX => ModeLabel::Torsion,
        Dof::RotationY | Dof::RotationZ => ModeLabel::Rotary,
    }
}
