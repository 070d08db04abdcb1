//! Hand calculations of code live loads on a simply supported span: the mid-span bending moment
//! from the triangular influence line η(a) = a / 2 for a ≤ L/2, (L − a) / 2 beyond (peak L/4,
//! slopes ±1/2), with concentrated loads at their critical positions and distributed loads
//! over the whole (or the critical part of the) span. These are the textbook evaluations
//! (e.g. Barker & Puckett, *Design of Highway Bridges*, 3rd ed., Wiley 2013, §4.4 on HL-93 by
//! influence lines), written here independently of the placement search.
//!
//! Units: N, m, Pa; moments sagging positive (N m); loads downward.

/// The mid-span moments (N m) of one HL-93 lane on a simple span `span_m` ≥ 8.6 m (AASHTO LRFD
/// 3.6.1.2), before the dynamic load allowance and the multiple presence factor:
/// (design truck, design tandem, lane load).
///
/// - Truck: the middle 145 kN axle at mid-span, the others 4.3 m away (the shortest rear gap is
///   the worst; a 35 kN axle at mid-span instead loses 35 × 2.15): 145 L/4 + (145 + 35)
///   (L/4 − 2.15) kN m.
/// - Tandem: one 110 kN axle at mid-span, the other 1.2 m away: 110 L/4 + 110 (L/4 − 0.6) kN m.
/// - Lane load: 9.3 kN/m over the span: 9.3 L²/8 kN m.
pub fn hl93_simple_span_midspan_moments(span_m: f64) -> (f64, f64, f64) {
    let l = span_m;
    let truck = 145.0e3 * l / 4.0 + (145.0e3 + 35.0e3) * (l / 4.0 - 2.15);
    let tandem = 110.0e3 * l / 4.0 + 110.0e3 * (l / 4.0 - 0.6);
    let lane = 9.3e3 * l * l / 8.0;
    (truck, tandem, lane)
}

/// The mid-span moments (N m) of one EN 1991-2 LM1 lane of width `lane_width_m` on a simple
/// span `span_m` ≥ 1.2 m: (tandem of two `axle_n` axles 1.2 m apart, one at mid-span:
/// Q L/4 + Q (L/4 − 0.6); UDL `udl_pa` over the lane and the span: q b L²/8).
pub fn lm1_simple_span_midspan_moments(span_m: f64, axle_n: f64, udl_pa: f64, lane_width_m: f64) -> (f64, f64) {
    let l = span_m;
    (axle_n * l / 4.0 + axle_n * (l / 4.0 - 0.6), udl_pa * lane_width_m * l * l / 8.0)
}

/// The mid-span moments (N m) of the JSHB L loading at full intensity over a width `width_m`
/// on a simple span `span_m` ≥ `loaded_length_m` = D: (p1 over D centred on mid-span:
/// p1 b (D L/4 − D²/8); p2 over the span: p2 b L²/8).
pub fn jshb_simple_span_midspan_moments(
    span_m: f64,
    width_m: f64,
    p1_pa: f64,
    loaded_length_m: f64,
    p2_pa: f64,
) -> (f64, f64) {
    let (l, d) = (span_m, loaded_length_m);
    (p1_pa * width_m * (d * l / 4.0 - d * d / 8.0), p2_pa * width_m * l * l / 8.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand values in kN m: a 20 m span gives truck 725 + 180 × 2.85 = 1238, tandem 1034,
    /// lane 465.
    #[test]
    fn twenty_metre_span_by_hand() {
        let (truck, tandem, lane) = hl93_simple_span_midspan_moments(20.0);
        assert!((truck - 1238.0e3).abs() < 1e-6);
        assert!((tandem - 1034.0e3).abs() < 1e-6);
        assert!((lane - 465.0e3).abs() < 1e-6);
    }
}
