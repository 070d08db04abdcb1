//! Special functions needed by the coherence models (private to the road module).

/// Gamma function for x > 0 (Lanczos approximation, g = 7, 9 terms; relative error ~1e-15).
pub(crate) fn gamma(x: f64) -> f64 {
    const COEFFICIENTS: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection formula.
        std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x))
    } else {
        let z = x - 1.0;
        let mut sum = COEFFICIENTS[0];
        for (i, coefficient) in COEFFICIENTS.iter().enumerate().skip(1) {
            sum += coefficient / (z + i as f64);
        }
        let t = z + 7.5;
        (2.0 * std::f64::consts::PI).sqrt() * t.powf(z + 0.5) * (-t).exp() * sum
    }
}

/// Modified Bessel function of the second kind K_nu(x) for x > 0 and real order nu, from
/// K_nu(x) = integral from 0 to infinity of exp(-x cosh t) cosh(nu t) dt (Abramowitz & Stegun
/// 9.6.24), by the trapezoidal rule with step 0.05, which converges exponentially for this
/// analytic, doubly exponentially decaying integrand (relative error far below 1e-14).
pub(crate) fn bessel_k(order: f64, x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::INFINITY;
    }
    let step = 0.05;
    // Beyond t_max, exp(-x cosh t) < exp(-745) relative to the leading term: negligible.
    let t_max = ((745.0 + x) / x).acosh() + 1.0;
    let mut sum = 0.5 * (-x).exp();
    let mut t = step;
    while t <= t_max {
        sum += (-x * t.cosh()).exp() * (order * t).cosh();
        t += step;
    }
    sum * step
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-14);
        assert!((gamma(5.0) - 24.0).abs() < 1e-12);
        assert!((gamma(1.25) - 0.906_402_477_055_477).abs() < 1e-14);
        // K_1(1) = 0.6019072301972346 (A&S Table 9.8); K_1/2(x) = sqrt(pi/(2x)) e^-x.
        assert!((bessel_k(1.0, 1.0) - 0.601_907_230_197_234_6).abs() < 1e-14);
        let x: f64 = 2.5;
        let half = (std::f64::consts::PI / (2.0 * x)).sqrt() * (-x).exp();
        assert!(((bessel_k(0.5, x) - half) / half).abs() < 1e-13);
        // Small argument: K_1(x) ~ 1/x.
        assert!((bessel_k(1.0, 1e-4) * 1e-4 - 1.0).abs() < 1e-6);
    }
}
