//! Closed forms of the quarter car (a sprung mass on a suspension, an unsprung mass on a tyre),
//! used to verify the general vehicle and by [`from_modal`](super::from_modal).
//!
//! Equations (z up, from static equilibrium, road elevation r under the tyre):
//! m_s z_s'' + c_s (z_s' - z_u') + k_s (z_s - z_u) = 0 and
//! m_u z_u'' + c_s (z_u' - z_s') + k_s (z_u - z_s) + c_t (z_u' - r') + k_t (z_u - r) = 0.
//! The characteristic polynomial is
//! (m_s s^2 + c_s s + k_s)(m_u s^2 + (c_s + c_t) s + k_s + k_t) - (c_s s + k_s)^2, whose four
//! roots are found from its companion matrix and polished by Newton's method; everything else
//! (frequencies, transmissibility, step response) is explicit in those roots.

use nalgebra::{Complex, DMatrix, Matrix4, Schur};

use super::error::{VehicleError, VehicleResult, require_non_negative, require_positive};

/// A quarter car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCarParameters {
    /// Sprung mass m_s, kg.
    pub sprung_mass_kg: f64,
    /// Unsprung mass m_u, kg.
    pub unsprung_mass_kg: f64,
    /// Suspension stiffness k_s, N/m.
    pub suspension_stiffness_n_per_m: f64,
    /// Suspension damping c_s, N s/m.
    pub suspension_damping_n_s_per_m: f64,
    /// Tyre stiffness k_t, N/m.
    pub tyre_stiffness_n_per_m: f64,
    /// Tyre damping c_t, N s/m.
    pub tyre_damping_n_s_per_m: f64,
}

impl QuarterCarParameters {
    /// Checks that masses and stiffnesses are positive and dampings non-negative.
    pub fn validate(&self) -> VehicleResult<()> {
        let entity = "quarter car";
        require_positive(entity, "sprung_mass_kg", self.sprung_mass_kg)?;
        require_positive(entity, "unsprung_mass_kg", self.unsprung_mass_kg)?;
        require_positive(entity, "suspension_stiffness_n_per_m", self.suspension_stiffness_n_per_m)?;
        require_positive(entity, "tyre_stiffness_n_per_m", self.tyre_stiffness_n_per_m)?;
        require_non_negative(entity, "suspension_damping_n_s_per_m", self.suspension_damping_n_s_per_m)?;
        require_non_negative(entity, "tyre_damping_n_s_per_m", self.tyre_damping_n_s_per_m)?;
        Ok(())
    }

    /// Coefficients of the characteristic polynomial, highest power first (s^4 ... s^0).
    fn polynomial(&self) -> [f64; 5] {
        let (ms, mu) = (self.sprung_mass_kg, self.unsprung_mass_kg);
        let (ks, cs) = (self.suspension_stiffness_n_per_m, self.suspension_damping_n_s_per_m);
        let (kt, ct) = (self.tyre_stiffness_n_per_m, self.tyre_damping_n_s_per_m);
        [ms * mu, ms * (cs + ct) + mu * cs, ms * (ks + kt) + cs * ct + mu * ks, cs * kt + ks * ct, ks * kt]
    }
}

/// Undamped natural frequencies (bounce, hop) of a quarter car, Hz: the roots omega^2 of
/// m_s m_u w^4 - [m_s (k_s + k_t) + m_u k_s] w^2 + k_s k_t = 0.
pub fn quarter_car_frequencies_hz(car: &QuarterCarParameters) -> [f64; 2] {
    let (ms, mu) = (car.sprung_mass_kg, car.unsprung_mass_kg);
    let (ks, kt) = (car.suspension_stiffness_n_per_m, car.tyre_stiffness_n_per_m);
    let a = ms * mu;
    let b = ms * (ks + kt) + mu * ks;
    let c = ks * kt;
    let root = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let low = 2.0 * c / (b + root);
    let high = (b + root) / (2.0 * a);
    let to_hz = |w2: f64| w2.sqrt() / (2.0 * std::f64::consts::PI);
    [to_hz(low), to_hz(high)]
}

/// The four roots s (1/s) of the characteristic polynomial, sorted by modulus.
pub fn quarter_car_eigenvalues(car: &QuarterCarParameters) -> VehicleResult<[Complex<f64>; 4]> {
    car.validate()?;
    let p = car.polynomial();
    let mut companion = Matrix4::zeros();
    for i in 0..4 {
        companion[(0, i)] = -p[i + 1] / p[0];
    }
    for i in 1..4 {
        companion[(i, i - 1)] = 1.0;
    }
    let schur = Schur::try_new(companion, 1e-15, 100_000)
        .ok_or(VehicleError::Numerical { what: "roots of the quarter-car polynomial" })?;
    let mut roots: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    for root in roots.iter_mut() {
        for _ in 0..4 {
            let (value, derivative) = evaluate(&p, *root);
            if derivative.norm() > 0.0 {
                *root -= value / derivative;
            }
        }
    }
    roots.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(a.im.total_cmp(&b.im)));
    Ok([roots[0], roots[1], roots[2], roots[3]])
}

fn evaluate(p: &[f64; 5], s: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    let mut value = Complex::new(0.0, 0.0);
    let mut derivative = Complex::new(0.0, 0.0);
    for coefficient in p {
        derivative = derivative * s + value;
        value = value * s + coefficient;
    }
    (value, derivative)
}

/// Damping ratio of the bounce (lower) mode of a quarter car: -Re(s)/|s| of the smaller root
/// pair, or -(s_a + s_b) / (2 sqrt(s_a s_b)) when that pair is real (overdamped).
pub fn quarter_car_bounce_damping_ratio(car: &QuarterCarParameters) -> VehicleResult<f64> {
    let roots = quarter_car_eigenvalues(car)?;
    Ok(pair_damping_ratio(roots[0], roots[1]))
}

/// Damping ratio of the hop (upper) mode of a quarter car (as for the bounce mode).
pub fn quarter_car_hop_damping_ratio(car: &QuarterCarParameters) -> VehicleResult<f64> {
    let roots = quarter_car_eigenvalues(car)?;
    Ok(pair_damping_ratio(roots[2], roots[3]))
}

fn pair_damping_ratio(a: Complex<f64>, b: Complex<f64>) -> f64 {
    if a.im.abs() > 0.0 && b.im.abs() > 0.0 {
        -a.re / a.norm()
    } else {
        -(a.re + b.re) / (2.0 * (a.re * b.re).abs().sqrt())
    }
}

/// Steady-state complex amplitudes (z_s / r, z_u / r) under a road r = Re(R e^(i w t)) at
/// `frequency_hz` (Hz). |z_s / r| is the sprung-mass displacement transmissibility.
pub fn quarter_car_transmissibility(car: &QuarterCarParameters, frequency_hz: f64) -> (Complex<f64>, Complex<f64>) {
    let w = 2.0 * std::f64::consts::PI * frequency_hz;
    let i = Complex::new(0.0, 1.0);
    let (ms, mu) = (car.sprung_mass_kg, car.unsprung_mass_kg);
    let (ks, cs) = (car.suspension_stiffness_n_per_m, car.suspension_damping_n_s_per_m);
    let (kt, ct) = (car.tyre_stiffness_n_per_m, car.tyre_damping_n_s_per_m);
    let a11 = Complex::new(ks - w * w * ms, 0.0) + i * w * cs;
    let a12 = -(Complex::new(ks, 0.0) + i * w * cs);
    let a22 = Complex::new(ks + kt - w * w * mu, 0.0) + i * w * (cs + ct);
    let force = Complex::new(kt, 0.0) + i * w * ct;
    let determinant = a11 * a22 - a12 * a12;
    let sprung = -a12 * force / determinant;
    let unsprung = a11 * force / determinant;
    (sprung, unsprung)
}

/// Response (z_s, z_u) in m at `time_s` (s, >= 0) of a quarter car at rest in static
/// equilibrium when the road under the tyre steps up by `step_m` (m) at t = 0 (the tyre
/// dashpot gives the unsprung mass the velocity c_t h / m_u at t = 0+):
/// x(t) = x_final + sum_i a_i v_i e^(s_i t), v_i = (c_s s_i + k_s, m_s s_i^2 + c_s s_i + k_s, s_i .., s_i ..).
pub fn quarter_car_step_response(car: &QuarterCarParameters, step_m: f64, time_s: f64) -> VehicleResult<(f64, f64)> {
    let roots = quarter_car_eigenvalues(car)?;
    let (ms, cs, ks) = (car.sprung_mass_kg, car.suspension_damping_n_s_per_m, car.suspension_stiffness_n_per_m);
    let vectors = DMatrix::from_fn(4, 4, |row, column| {
        let s = roots[column];
        let sprung = s * cs + ks;
        let unsprung = s * s * ms + s * cs + ks;
        match row {
            0 => sprung,
            1 => unsprung,
            2 => s * sprung,
            _ => s * unsprung,
        }
    });
    let initial = nalgebra::DVector::from_vec(vec![
        Complex::new(-step_m, 0.0),
        Complex::new(-step_m, 0.0),
        Complex::new(0.0, 0.0),
        Complex::new(car.tyre_damping_n_s_per_m * step_m / car.unsprung_mass_kg, 0.0),
    ]);
    let coefficients =
        vectors.clone().lu().solve(&initial).ok_or(VehicleError::Numerical { what: "quarter-car modal expansion" })?;
    let mut sprung = Complex::new(step_m, 0.0);
    let mut unsprung = Complex::new(step_m, 0.0);
    for i in 0..4 {
        let term = coefficients[i] * (roots[i] * time_s).exp();
        sprung += term * vectors[(0, i)];
        unsprung += term * vectors[(1, i)];
    }
    Ok((sprung.re, unsprung.re))
}

/// Suspension and tyre stiffness (k_s, k_t), N/m, that give a quarter car of masses m_s, m_u
/// (kg) the undamped frequencies `bounce_hz` < `hop_hz` (Hz): with S = w1^2 + w2^2 and
/// P = w1^2 w2^2, k_s solves (1/m_s + 1/m_u) k_s^2 - S k_s + P m_s = 0 (the softer root) and
/// k_t = P m_s m_u / k_s.
pub fn quarter_car_stiffnesses(
    sprung_mass_kg: f64,
    unsprung_mass_kg: f64,
    bounce_hz: f64,
    hop_hz: f64,
) -> Option<(f64, f64)> {
    let w1 = 2.0 * std::f64::consts::PI * bounce_hz;
    let w2 = 2.0 * std::f64::consts::PI * hop_hz;
    if !(sprung_mass_kg > 0.0 && unsprung_mass_kg > 0.0 && w1 > 0.0 && w2 > w1) {
        return None;
    }
    let sum = w1 * w1 + w2 * w2;
    let product = w1 * w1 * w2 * w2;
    let mu = 1.0 / sprung_mass_kg + 1.0 / unsprung_mass_kg;
    let discriminant = sum * sum - 4.0 * mu * product * sprung_mass_kg;
    if discriminant < 0.0 {
        return None;
    }
    let suspension = 2.0 * product * sprung_mass_kg / (sum + discriminant.sqrt());
    let tyre = product * sprung_mass_kg * unsprung_mass_kg / suspension;
    Some((suspension, tyre))
}
