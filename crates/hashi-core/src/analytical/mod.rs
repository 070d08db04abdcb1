//! Closed-form reference problems, shared by tests, examples and users.
//!
//! Each function cites its source. Units: SI (m, kg, N, Pa, s, Hz).

use std::f64::consts::PI;

/// Roots of a scalar function by bisection then Newton-free refinement (bisection to machine
/// precision). `f` must change sign on [low, high].
fn bisect(f: impl Fn(f64) -> f64, mut low: f64, mut high: f64) -> f64 {
    let mut f_low = f(low);
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        let f_middle = f(middle);
        if f_middle == 0.0 || (high - low) < 1e-15 * middle.abs() {
            return middle;
        }
        if (f_middle < 0.0) == (f_low < 0.0) {
            low = middle;
            f_low = f_middle;
        } else {
            high = middle;
        }
    }
    0.5 * (low + high)
}

/// Natural frequency (Hz) of an Euler-Bernoulli beam whose mode has wavenumber-length product
/// `beta_l` = β L: f = (β L)² / (2 π L²) √(EI / m).
pub fn beam_frequency_hz(beta_l: f64, length: f64, flexural_rigidity: f64, mass_per_length: f64) -> f64 {
    beta_l * beta_l / (2.0 * PI * length * length) * (flexural_rigidity / mass_per_length).sqrt()
}

/// β L of the simply supported beam, mode `n` ≥ 1: n π (Blevins, *Formulas for Natural
/// Frequency and Mode Shape*, 1979, Table 8-1, case "pinned-pinned").
pub fn simply_supported_beta_l(n: usize) -> f64 {
    n as f64 * PI
}

/// β L of the cantilever, mode `n` ≥ 1: roots of cos βL cosh βL = −1 (Blevins 1979, Table 8-1,
/// "clamped-free"; 1.87510407, 4.69409113, 7.85475744, ...).
pub fn cantilever_beta_l(n: usize) -> f64 {
    let guess = (n as f64 - 0.5) * PI;
    // cos x cosh x + 1 = 0 ⇔ cos x + 1/cosh x = 0 (better scaled).
    bisect(|x| x.cos() + 1.0 / x.cosh(), guess - 0.5, guess + 0.5)
}

/// β L of the beam clamped at one end and pinned at the other, mode `n` ≥ 1: roots of
/// tan βL = tanh βL (Blevins 1979, Table 8-1, "clamped-pinned"; 3.92660231, 7.06858275, ...).
pub fn clamped_pinned_beta_l(n: usize) -> f64 {
    let guess = (n as f64 + 0.25) * PI;
    bisect(|x| x.sin() * x.cosh() - x.cos() * x.sinh(), guess - 0.3, guess + 0.3)
}

/// β L (per span) of the two-span continuous beam with equal spans L, pinned at the three
/// supports, mode `n` ≥ 1. The antisymmetric modes are the simply supported span modes
/// (β L = k π); the symmetric ones have zero slope over the middle support, i.e. each span is
/// clamped-pinned (tan β L = tanh β L). Sorted: π, 3.9266, 2π, 7.0686, ...
pub fn two_span_continuous_beta_l(n: usize) -> f64 {
    let k = n.div_ceil(2);
    if n % 2 == 1 { simply_supported_beta_l(k) } else { clamped_pinned_beta_l(k) }
}

/// Discrete frequency (Hz) of mode `n` of a simply supported beam meshed with `elements` equal
/// cubic Hermite elements and lumped translational mass (no rotary inertia). Condensing the
/// massless rotations turns the nodal deflections into a cubic spline; with nodal moments
/// M_{j−1} + 4 M_j + M_{j+1} = 6 EI (w_{j−1} − 2 w_j + w_{j+1}) / h² and the sine modes
/// w_j = sin(j θ), θ = n π h / L, the dispersion relation is
/// ω² = 12 EI (1 − cos θ)² / (m h⁴ (2 + cos θ)) = (EI/m) k⁴ (1 + O(θ⁴)) — a fourth-order
/// (superconvergent) approximation on uniform meshes (derived here; compare Strang & Fix,
/// *An Analysis of the Finite Element Method*, 1973, §6.3, on mass lumping).
pub fn hermite_lumped_simply_supported_frequency_hz(
    n: usize,
    length: f64,
    elements: usize,
    flexural_rigidity: f64,
    mass_per_length: f64,
) -> f64 {
    let h = length / elements as f64;
    let theta = n as f64 * PI * h / length;
    let omega_squared =
        12.0 * flexural_rigidity * (1.0 - theta.cos()).powi(2) / (mass_per_length * h.powi(4) * (2.0 + theta.cos()));
    omega_squared.sqrt() / (2.0 * PI)
}

/// Natural frequency (Hz) of torsional mode `n` of a shaft with both ends restrained against
/// twist: f = n / (2 L) √(G J / I_m), I_m the rotary inertia per length (kg m²/m)
/// (Blevins 1979, Table 8-19).
pub fn torsion_fixed_fixed_frequency_hz(
    n: usize,
    length: f64,
    torsional_rigidity: f64,
    rotary_inertia_per_length: f64,
) -> f64 {
    n as f64 / (2.0 * length) * (torsional_rigidity / rotary_inertia_per_length).sqrt()
}

/// Natural frequency (Hz) of axial mode `n` of a bar fixed at one end and free at the other:
/// f = (2 n − 1) / (4 L) √(E A / m) (Blevins 1979, Table 8-16).
pub fn axial_fixed_free_frequency_hz(n: usize, length: f64, axial_rigidity: f64, mass_per_length: f64) -> f64 {
    (2 * n - 1) as f64 / (4.0 * length) * (axial_rigidity / mass_per_length).sqrt()
}

/// Mid-span deflection (m) of a simply supported beam under a central point load P (N):
/// P L³ / (48 EI) (Roark's *Formulas for Stress and Strain*, 8th ed., Table 8.1 case 1e).
pub fn simply_supported_central_load_deflection(load: f64, length: f64, flexural_rigidity: f64) -> f64 {
    load * length.powi(3) / (48.0 * flexural_rigidity)
}

/// Mid-span deflection (m) of a simply supported beam under a uniform load q (N/m):
/// 5 q L⁴ / (384 EI) (Roark, Table 8.1 case 2e).
pub fn simply_supported_uniform_load_deflection(load_per_length: f64, length: f64, flexural_rigidity: f64) -> f64 {
    5.0 * load_per_length * length.powi(4) / (384.0 * flexural_rigidity)
}

/// Tip deflection (m) and rotation (rad) of a cantilever under a tip load P (N):
/// P L³ / (3 EI) and P L² / (2 EI) (Roark, Table 8.1 case 1a).
pub fn cantilever_tip_load(load: f64, length: f64, flexural_rigidity: f64) -> (f64, f64) {
    (load * length.powi(3) / (3.0 * flexural_rigidity), load * length.powi(2) / (2.0 * flexural_rigidity))
}

/// Tip twist (rad) of a shaft fixed at one end under a tip torque T (N m): T L / (G J).
pub fn cantilever_tip_torque_twist(torque: f64, length: f64, torsional_rigidity: f64) -> f64 {
    torque * length / torsional_rigidity
}

/// Frequencies (Hz) of a rigid bar of mass m (kg) and pitch inertia J (kg m²) about its centre
/// of mass, on two vertical springs k1, k2 (N/m) at distances a (behind) and b (ahead) of the
/// centre of mass: the two roots of
/// det([k1 + k2 − m ω², k2 b − k1 a; k2 b − k1 a, k1 a² + k2 b² − J ω²]) = 0,
/// ascending (Thomson, *Theory of Vibration with Applications*, §6.1, the car on springs).
pub fn rigid_bar_on_springs_hz(mass: f64, pitch_inertia: f64, springs: [f64; 2], distances: [f64; 2]) -> [f64; 2] {
    let [k1, k2] = springs;
    let [a, b] = distances;
    let k11 = k1 + k2;
    let k12 = k2 * b - k1 * a;
    let k22 = k1 * a * a + k2 * b * b;
    // m J x² − (k11 J + k22 m) x + (k11 k22 − k12²) = 0, x = ω².
    let qa = mass * pitch_inertia;
    let qb = -(k11 * pitch_inertia + k22 * mass);
    let qc = k11 * k22 - k12 * k12;
    let discriminant = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
    let low = (-qb - discriminant) / (2.0 * qa);
    let high = (-qb + discriminant) / (2.0 * qa);
    [low.sqrt() / (2.0 * PI), high.sqrt() / (2.0 * PI)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Blevins (1979), Table 8-1: tabulated λ = β L to 8 digits.
    #[test]
    fn tabulated_roots_of_blevins_table_8_1() {
        assert!((cantilever_beta_l(1) - 1.875_104_07).abs() < 1e-8);
        assert!((cantilever_beta_l(2) - 4.694_091_13).abs() < 1e-8);
        assert!((cantilever_beta_l(3) - 7.854_757_44).abs() < 1e-8);
        assert!((clamped_pinned_beta_l(1) - 3.926_602_31).abs() < 1e-8);
        assert!((clamped_pinned_beta_l(2) - 7.068_582_75).abs() < 1e-8);
        assert!((two_span_continuous_beta_l(2) - 3.926_602_31).abs() < 1e-8);
        assert!((two_span_continuous_beta_l(3) - 2.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn symmetric_rigid_bar_decouples_into_bounce_and_pitch() {
        // k1 = k2 = k, a = b = l/2: bounce ω² = 2k/m, pitch ω² = k l²/(2J).
        let [bounce, pitch] = rigid_bar_on_springs_hz(1000.0, 500.0, [1e5, 1e5], [1.0, 1.0]);
        let expected_bounce = (2e5_f64 / 1000.0).sqrt() / (2.0 * PI);
        let expected_pitch = (2e5_f64 / 500.0).sqrt() / (2.0 * PI);
        let (low, high) = if expected_bounce < expected_pitch {
            (expected_bounce, expected_pitch)
        } else {
            (expected_pitch, expected_bounce)
        };
        assert!((bounce - low).abs() < 1e-12 * low);
        assert!((pitch - high).abs() < 1e-12 * high);
    }
}
