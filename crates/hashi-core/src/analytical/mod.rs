//! Closed-form reference problems, shared by tests, examples and users.
//!
//! Each function cites its source. Units: SI (m, kg, N, Pa, s, Hz).

pub mod influence;
pub mod levels;
pub mod live_loads;
pub mod statics;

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

/// Natural frequency (Hz) of mode (m, n) of a simply supported rectangular Kirchhoff plate
/// a × b (m) with flexural rigidity D = E t³ / (12 (1 − ν²)) (N m) and mass per area ρ t
/// (kg/m²): f = (π / 2) ((m/a)² + (n/b)²) √(D / ρt) (Leissa, *Vibration of Plates*, NASA SP-160,
/// 1969, eq. 4.20, the Navier solution).
pub fn simply_supported_plate_frequency_hz(
    m: usize,
    n: usize,
    side_a: f64,
    side_b: f64,
    flexural_rigidity: f64,
    mass_per_area: f64,
) -> f64 {
    let (m, n) = (m as f64, n as f64);
    0.5 * PI * ((m / side_a).powi(2) + (n / side_b).powi(2)) * (flexural_rigidity / mass_per_area).sqrt()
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

/// The share of the exact static mid-span deflection of a simply supported Euler-Bernoulli
/// beam under a point load at mid-span that its lowest `modes` bending modes give. By the
/// modal series of the static deflection (mass-normalised sine modes φ_k = √(2/(m L))
/// sin(kπx/L), ω_k² = (kπ/L)⁴ EI/m), w(L/2) = (2 P L³/(π⁴ E I)) Σ_k sin²(kπ/2)/k⁴, whose
/// terms vanish for even k; against the exact P L³/(48 E I) the ratio is
/// (96/π⁴) Σ_{k odd ≤ modes} 1/k⁴ (1 mode: 0.985534; 3 modes: 0.997701; → 1 as modes → ∞,
/// since Σ_{k odd} 1/k⁴ = π⁴/96).
pub fn simply_supported_midspan_modal_static_ratio(modes: usize) -> f64 {
    let sum: f64 = (1..=modes).filter(|k| k % 2 == 1).map(|k| 1.0 / (k as f64).powi(4)).sum();
    96.0 / PI.powi(4) * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The modal static series of the mid-span deflection: 96/π⁴ with one mode, the next odd
    /// term 1/81 with three, and the whole series sums to 1 (Σ_{k odd} 1/k⁴ = π⁴/96).
    #[test]
    fn midspan_modal_static_series() {
        assert!((simply_supported_midspan_modal_static_ratio(1) - 0.985_534).abs() < 1e-6);
        assert_eq!(simply_supported_midspan_modal_static_ratio(2), simply_supported_midspan_modal_static_ratio(1));
        assert!((simply_supported_midspan_modal_static_ratio(3) - 0.997_701).abs() < 1e-6);
        assert!((simply_supported_midspan_modal_static_ratio(2001) - 1.0).abs() < 1e-9);
    }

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

/// Response of one damped modal oscillator q'' + 2 h ω q' + ω² q = F sin(Ω t) from rest,
/// in closed form (particular solution plus the free vibration that cancels q(0) and q'(0);
/// at undamped resonance, Ω = ω, the limit F/(2ω²)(sin ωt − ωt cos ωt)). Returns (q, q').
/// h < 1; a damped oscillator needs no special case.
pub fn damped_oscillator_sine_response(omega: f64, ratio: f64, amplitude: f64, forcing: f64, time: f64) -> (f64, f64) {
    let (w, h, big) = (omega, ratio, forcing);
    if h == 0.0 && (w - big).abs() <= 1e-12 * w {
        // Undamped resonance: q = F / (2 ω²) (sin ω t − ω t cos ω t).
        let (s, c) = (w * time).sin_cos();
        let scale = amplitude / (2.0 * w * w);
        return (scale * (s - w * time * c), scale * w * w * time * s);
    }
    let denominator = (w * w - big * big).powi(2) + (2.0 * h * w * big).powi(2);
    let a = amplitude * (w * w - big * big) / denominator;
    let b = -amplitude * 2.0 * h * w * big / denominator;
    let wd = w * (1.0 - h * h).sqrt();
    let c1 = -b;
    let c2 = (h * w * c1 - a * big) / wd;
    let decay = (-h * w * time).exp();
    let (sd, cd) = (wd * time).sin_cos();
    let q = a * (big * time).sin() + b * (big * time).cos() + decay * (c1 * cd + c2 * sd);
    let dq = a * big * (big * time).cos() - b * big * (big * time).sin()
        + decay * (-h * w * (c1 * cd + c2 * sd) + wd * (-c1 * sd + c2 * cd));
    (q, dq)
}

/// A simply supported Euler-Bernoulli beam: span L (m), flexural rigidity EI (N m²), mass per
/// length m (kg/m), the same damping ratio h in every mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimplySupportedBeam {
    /// Span L (m).
    pub length: f64,
    /// EI (N m²).
    pub flexural_rigidity: f64,
    /// m (kg/m).
    pub mass_per_length: f64,
    /// Modal damping ratio h.
    pub damping_ratio: f64,
}

impl SimplySupportedBeam {
    /// ω_n (rad/s) of mode n: (n π / L)² √(EI/m).
    pub fn circular_frequency(&self, n: usize) -> f64 {
        (n as f64 * PI / self.length).powi(2) * (self.flexural_rigidity / self.mass_per_length).sqrt()
    }

    /// Downward deflection (m) at `x` and time `time` (s) under a constant downward force
    /// `load` (N) entering at x = 0 at t = 0 with speed `speed` (m/s), while it is on the span
    /// (t ≤ L / v), from the first `modes` modes: the modal series of Frýba, *Vibration of
    /// Solids and Structures under Moving Loads* (1972, 3rd ed. 1999), §1.3, with each mode's
    /// damped response in closed form (`damped_oscillator_sine_response`): modal force
    /// 2 P / (m L) sin(n π v t / L).
    pub fn moving_force_deflection(&self, load: f64, speed: f64, x: f64, time: f64, modes: usize) -> f64 {
        (1..=modes)
            .map(|n| {
                let k = n as f64 * PI / self.length;
                let amplitude = 2.0 * load / (self.mass_per_length * self.length);
                let (q, _) = damped_oscillator_sine_response(
                    self.circular_frequency(n),
                    self.damping_ratio,
                    amplitude,
                    k * speed,
                    time,
                );
                q * (k * x).sin()
            })
            .sum()
    }
}

/// A sprung mass (one DOF) crossing a simply supported beam: the reference solution computed
/// here independently of the finite elements, the Newmark scheme and the Woodbury solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SprungMassCrossing {
    /// The beam.
    pub beam: SimplySupportedBeam,
    /// Sprung mass M (kg); its static load is M g.
    pub mass: f64,
    /// Spring k (N/m) between the mass and the contact point.
    pub stiffness: f64,
    /// Dashpot c (N s/m).
    pub damping: f64,
    /// Speed v (m/s); the contact enters at x = 0 at t = 0, the mass in static equilibrium.
    pub speed: f64,
    /// Gravity (m/s²).
    pub gravity: f64,
}

/// Histories of a [`SprungMassCrossing`], sampled every `output_every` RK4 steps.
#[derive(Clone, Debug, PartialEq)]
pub struct SprungMassHistory {
    /// Times (s).
    pub times: Vec<f64>,
    /// Downward beam deflection at mid-span (m).
    pub midspan_deflection: Vec<f64>,
    /// Contact force (N, compression positive).
    pub contact_force: Vec<f64>,
    /// Upward displacement of the mass from static equilibrium (m).
    pub mass_displacement: Vec<f64>,
}

impl SprungMassCrossing {
    /// Integrates the beam's first `modes` sine modes and the mass with classical fourth-order
    /// Runge-Kutta at step `step` (s) while the contact is on the span, with a road elevation
    /// `road(x)` (m, up positive) and its slope `road_slope(x)` under the contact. Equations (z up; w positive down is converted):
    /// q_n'' + 2 h ω_n q_n' + ω_n² q_n = (2 / (m L)) sin(n π x_c / L) P,
    /// M z'' = k δ + c δ', δ = −w_c + r − z, P = M g + k δ + c δ', where w_c (down) = Σ q_n sin(n π x_c/L)
    /// and δ' includes the convective terms v ∂w/∂x and v dr/dx.
    pub fn integrate(
        &self,
        modes: usize,
        step: f64,
        output_every: usize,
        road: &dyn Fn(f64) -> f64,
        road_slope: &dyn Fn(f64) -> f64,
    ) -> SprungMassHistory {
        let beam = self.beam;
        let n_states = 2 * modes + 2;
        let length = beam.length;
        let weight = self.mass * self.gravity;
        let contact = |state: &[f64], time: f64| -> (f64, f64, f64) {
            // Returns (δ, δ', P).
            let x = self.speed * time;
            let (mut w, mut w_rate) = (0.0, 0.0);
            for n in 0..modes {
                let k = (n + 1) as f64 * PI / length;
                w += state[n] * (k * x).sin();
                w_rate += state[modes + n] * (k * x).sin() + state[n] * k * self.speed * (k * x).cos();
            }
            let (z, z_rate) = (state[2 * modes], state[2 * modes + 1]);
            let delta = -w + road(x) - z;
            let delta_rate = -w_rate + self.speed * road_slope(x) - z_rate;
            (delta, delta_rate, weight + self.stiffness * delta + self.damping * delta_rate)
        };
        let derivative = |state: &[f64], time: f64| -> Vec<f64> {
            let (delta, delta_rate, force) = contact(state, time);
            let x = self.speed * time;
            let mut rate = vec![0.0; n_states];
            for n in 0..modes {
                let k = (n + 1) as f64 * PI / length;
                let omega = beam.circular_frequency(n + 1);
                rate[n] = state[modes + n];
                rate[modes + n] = 2.0 / (beam.mass_per_length * length) * (k * x).sin() * force
                    - 2.0 * beam.damping_ratio * omega * state[modes + n]
                    - omega * omega * state[n];
            }
            rate[2 * modes] = state[2 * modes + 1];
            rate[2 * modes + 1] = (self.stiffness * delta + self.damping * delta_rate) / self.mass;
            rate
        };
        // Static equilibrium on the road at x = 0: z = r(0).
        let mut state = vec![0.0; n_states];
        state[2 * modes] = road(0.0);
        let total_steps = (length / self.speed / step).floor() as usize;
        let mut history = SprungMassHistory {
            times: Vec::new(),
            midspan_deflection: Vec::new(),
            contact_force: Vec::new(),
            mass_displacement: Vec::new(),
        };
        let mut time = 0.0;
        for index in 0..=total_steps {
            if index % output_every.max(1) == 0 {
                let midspan: f64 = (0..modes).map(|n| state[n] * ((n + 1) as f64 * PI / 2.0).sin()).sum();
                history.times.push(time);
                history.midspan_deflection.push(midspan);
                history.contact_force.push(contact(&state, time).2);
                history.mass_displacement.push(state[2 * modes]);
            }
            if index == total_steps {
                break;
            }
            let k1 = derivative(&state, time);
            let s2: Vec<f64> = state.iter().zip(&k1).map(|(s, k)| s + 0.5 * step * k).collect();
            let k2 = derivative(&s2, time + 0.5 * step);
            let s3: Vec<f64> = state.iter().zip(&k2).map(|(s, k)| s + 0.5 * step * k).collect();
            let k3 = derivative(&s3, time + 0.5 * step);
            let s4: Vec<f64> = state.iter().zip(&k3).map(|(s, k)| s + step * k).collect();
            let k4 = derivative(&s4, time + step);
            for i in 0..n_states {
                state[i] += step / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            time = (index + 1) as f64 * step;
        }
        history
    }
}

/// A simply supported rectangular Kirchhoff plate under a uniform load, by Navier's double
/// series (Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959, §30,
/// eqs. 131-134): w = Σ W_mn sin(αx) sin(βy) over odd m, n, α = mπ/a, β = nπ/b,
/// W_mn = 16 q / (π⁶ D m n (m²/a² + n²/b²)²).
///
/// Signs are Timoshenko's: the deflection w (m) is positive along the load, the bending
/// moments M_x = −D (w,xx + ν w,yy) (N m/m) are positive when sagging, the twisting moment is
/// returned as D (1 − ν) w,xy (N m/m) and the shear forces Q_x = −D ∂(∇²w)/∂x (N/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavierPlate {
    /// Side a along x (m).
    pub length_x: f64,
    /// Side b along y (m).
    pub length_y: f64,
    /// Flexural rigidity D = E t³ / (12 (1 − ν²)) (N m).
    pub rigidity: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Uniform load q (Pa).
    pub load: f64,
}

/// Navier's series values at a point: deflection (m), (M_x, M_y, D (1 − ν) w,xy) in N m/m and
/// (Q_x, Q_y) in N/m, with the signs of [`NavierPlate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavierPlateResponse {
    /// Deflection along the load (m).
    pub deflection: f64,
    /// (M_x, M_y, D (1 − ν) w,xy) (N m/m).
    pub moments: [f64; 3],
    /// (Q_x, Q_y) (N/m).
    pub shear_forces: [f64; 2],
}

impl NavierPlate {
    /// The series summed over odd m, n ≤ `highest_term` at (x, y) (m). The deflection and the
    /// moments converge fast (truncation ~ highest_term⁻² for the moments); the shear forces
    /// slowly (~ highest_term⁻¹): compare two term counts to bound the truncation.
    pub fn response(&self, x: f64, y: f64, highest_term: usize) -> NavierPlateResponse {
        let (a, b, d, nu) = (self.length_x, self.length_y, self.rigidity, self.poisson_ratio);
        let mut out = NavierPlateResponse { deflection: 0.0, moments: [0.0; 3], shear_forces: [0.0; 2] };
        for m in (1..=highest_term).step_by(2) {
            let alpha = m as f64 * PI / a;
            let (sx, cx) = (alpha * x).sin_cos();
            for n in (1..=highest_term).step_by(2) {
                let beta = n as f64 * PI / b;
                let (sy, cy) = (beta * y).sin_cos();
                let k2 = alpha * alpha + beta * beta;
                // W_mn = 16 q / (π⁶ D m n (m²/a² + n²/b²)²) = 16 q / (π² D m n k2²).
                let w = 16.0 * self.load / (PI * PI * d * (m * n) as f64 * k2 * k2);
                out.deflection += w * sx * sy;
                out.moments[0] += d * w * (alpha * alpha + nu * beta * beta) * sx * sy;
                out.moments[1] += d * w * (nu * alpha * alpha + beta * beta) * sx * sy;
                out.moments[2] += d * (1.0 - nu) * w * alpha * beta * cx * cy;
                out.shear_forces[0] += d * w * alpha * k2 * cx * sy;
                out.shear_forces[1] += d * w * beta * k2 * sx * cy;
            }
        }
        out
    }
}
