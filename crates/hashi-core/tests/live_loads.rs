//! Code live-load models placed on influence surfaces (issue 20, item 3): the placement search
//! against hand calculations of a simple span, and its invariants.

use hashi_core::analytical::influence::{TwoSpanBeam, simply_supported_moment};
use hashi_core::analytical::live_loads::{
    hl93_simple_span_midspan_moments, jshb_simple_span_midspan_moments, lm1_simple_span_midspan_moments,
};
use hashi_core::live_loads::{
    AxleCounting, AxleGroup, CodeModel, DynamicAllowance, Gap, Hl93, InfluenceSurface, JshbEffect, JshbLLoading,
    LoadModel1, PiecewiseLinear, design_effects, worst_axle_placement,
};

/// Stations every `spacing` (m) over [0, `length`] (the length divided evenly).
fn stations(length: f64, spacing: f64) -> Vec<f64> {
    let n = (length / spacing).round() as usize;
    (0..=n).map(|i| length * i as f64 / n as f64).collect()
}

/// The surface of `line(x)` over the carriageway `y_range`, the same at every y.
fn uniform_surface(x: &[f64], y_range: (f64, f64), line: impl Fn(f64) -> f64) -> InfluenceSurface {
    InfluenceSurface::sample(x, y_range, 0.1, |x, _| line(x)).unwrap_or_else(|e| panic!("{e}"))
}

fn relative(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// AASHTO LRFD 3.6.1.2-3.6.1.3 and 3.6.2.1: the HL-93 maximum mid-span moment of one lane on a
/// simple span against the hand calculation (`analytical::live_loads`).
///
/// ```text
///        35    145   145 kN          (or 110 110 kN, 1.2 m)
///   4.3 m ↓ 4.3 ↓  ↓  +  9.3 kN/m over the span
///   ▲━━━━━━━━━━━┷━━━━━━━━━━━━━━△     moment at L/2
///   0          L/2            L
/// ```
///
/// Goal: the search over every vertex of the placement (both directions, the rear gap from 4.3
/// to 9.0 m) finds the truck with its middle axle at mid-span and the 4.3 m rear gap, or the
/// tandem (which governs at 10 m), and adds the lane load w L²/8 and IM = 33 % on the vehicle.
/// Parameters: spans 10, 20, 40 m; one 3.6 m design lane (multiple presence factor set to 1);
/// the closed-form influence line M(L/2) sampled every 0.1 m (mid-span a station).
/// Tolerance: 1e-9 relative. The sampled line is the exact one (piecewise linear with its kink
/// on a station) and the search is exact for it, so only round-off remains.
#[test]
fn aashto_lrfd_hl93_simple_span_midspan_moment_equals_the_hand_calculation() {
    for span in [10.0, 20.0, 40.0] {
        let x = stations(span, 0.1);
        let surface = uniform_surface(&x, (0.0, 3.6), |a| simply_supported_moment(span, a, 0.5 * span));
        let model = Hl93 { multiple_presence: vec![1.0], ..Hl93::default() };
        let design = design_effects(&surface, &CodeModel::Hl93(model), 0.1).unwrap_or_else(|e| panic!("{e}"));
        let (truck, tandem, lane) = hl93_simple_span_midspan_moments(span);
        let vehicle = truck.max(tandem);
        let maximum = &design.maximum;
        assert!(relative(maximum.static_effect, vehicle + lane) < 1e-9, "L = {span}: {maximum:?}");
        assert!(relative(maximum.with_allowance, 1.33 * vehicle + lane) < 1e-9, "L = {span}");
        assert_eq!(maximum.loaded_lanes, 1);
        let placed = maximum.lanes[0].vehicle.as_ref().unwrap_or_else(|| panic!("a vehicle"));
        if span == 10.0 {
            assert_eq!(placed.vehicle, "design tandem", "the tandem governs short spans");
        } else {
            assert_eq!(placed.vehicle, "design truck");
            assert!((placed.placement.axle_x_m[1] - 0.5 * span).abs() < 1e-9, "{:?}", placed.placement);
            assert!((placed.placement.gaps_m[1] - 4.3).abs() < 1e-12);
        }
        assert!(relative(maximum.lanes[0].distributed[0].effect, lane) < 1e-9);
        // A sagging line has no adverse part for the minimum.
        assert_eq!(design.minimum.static_effect, 0.0);
        assert_eq!(
            design.allowance,
            DynamicAllowance::Increment { value: 0.33, applies_to: "the design truck or tandem" }
        );
    }
}

/// EN 1991-2:2003, 4.3.2 (Table 4.2): LM1 on one notional lane of a simple span, the mid-span
/// moment against the hand calculation.
///
/// ```text
///          300 300 kN (1.2 m)  +  9 kN/m² × 3 m
///   ▲━━━━━━━━━━━━━↓↓━━━━━━━━━━━━△
///   0            L/2            L
/// ```
///
/// Goal: the complete tandem with one axle at mid-span, the UDL over the whole lane; α = 1; no
/// dynamic allowance (included in LM1).
/// Parameters: a 3.0 m carriageway (one notional lane, no remaining area: Table 4.1); spans 10,
/// 20, 40 m; the line sampled every 0.1 m.
/// Tolerance: 1e-9 relative (exact search on the exact line; round-off).
#[test]
fn en_1991_2_lm1_one_lane_simple_span_midspan_moment_equals_the_hand_calculation() {
    for span in [10.0, 20.0, 40.0] {
        let x = stations(span, 0.1);
        let surface = uniform_surface(&x, (-1.5, 1.5), |a| simply_supported_moment(span, a, 0.5 * span));
        let design =
            design_effects(&surface, &CodeModel::Lm1(LoadModel1::default()), 0.1).unwrap_or_else(|e| panic!("{e}"));
        let (tandem, udl) = lm1_simple_span_midspan_moments(span, 300.0e3, 9.0e3, 3.0);
        assert!(relative(design.maximum.static_effect, tandem + udl) < 1e-9, "L = {span}: {:?}", design.maximum);
        assert_eq!(design.maximum.with_allowance, design.maximum.static_effect);
        assert_eq!(design.allowance, DynamicAllowance::Included);
        assert_eq!(design.maximum.lanes.len(), 1, "one lane, no remaining area");
    }
}

/// Japan Road Association, Specifications for Highway Bridges Part I (2002), 2.2.2: the L
/// loading (B live load) of a simple span 5.5 m wide (all main loading), the mid-span moment
/// against the hand calculation, with the steel bridges' impact i = 20 / (50 + L).
///
/// ```text
///            p1 = 10 kN/m² over D = 10 m
///   ▲━━━━━━━━[━━━━━↓━━━━━]━━━━━━△   + p2 = 3.5 kN/m² over the span
///   0            L/2            L
/// ```
///
/// Parameters: spans 20, 40 m (≥ D); width 5.5 m; the line every 0.1 m.
/// Tolerance: 1e-9 relative (the window's stationary point is found in closed form).
#[test]
fn jshb_l_loading_simple_span_midspan_moment_equals_the_hand_calculation() {
    for span in [20.0, 40.0] {
        let x = stations(span, 0.1);
        let surface = uniform_surface(&x, (0.0, 5.5), |a| simply_supported_moment(span, a, 0.5 * span));
        let model = JshbLLoading::b_live_load(JshbEffect::BendingMoment, span);
        let design = design_effects(&surface, &CodeModel::Jshb(model), 0.1).unwrap_or_else(|e| panic!("{e}"));
        let (p1, p2) = jshb_simple_span_midspan_moments(span, 5.5, 10.0e3, 10.0, 3.5e3);
        let impact = 20.0 / (50.0 + span);
        assert!(relative(design.maximum.static_effect, p1 + p2) < 1e-9, "L = {span}: {:?}", design.maximum);
        assert!(relative(design.maximum.with_allowance, (1.0 + impact) * (p1 + p2)) < 1e-9);
        let window = design.maximum.lanes[0].distributed[0].window_x_m.unwrap_or_else(|| panic!("p1 window"));
        assert!((window.0 - (0.5 * span - 5.0)).abs() < 1e-9, "{window:?}");
    }
}

/// EN 1991-2 4.2.4 and 4.3.2: the numbering of two notional lanes on a surface that grows
/// across (a beam with twist: η = M(x) (1 + 0.1 y)): lane 1 (300 kN, 9 kN/m²) goes where the
/// surface is larger; effects integrated across exactly (the surface is linear in y).
///
/// Parameters: span 20 m, carriageway y = 0 to 6 m (two lanes of 3 m, no remaining area).
/// Tolerance: 1e-9 relative (exact; round-off).
#[test]
fn lm1_lane_numbering_puts_lane_1_where_the_surface_is_largest() {
    let span = 20.0;
    let x = stations(span, 0.1);
    let surface = InfluenceSurface::sample(&x, (0.0, 6.0), 0.1, |a, y| {
        simply_supported_moment(span, a, 0.5 * span) * (1.0 + 0.1 * y)
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let design =
        design_effects(&surface, &CodeModel::Lm1(LoadModel1::default()), 0.1).unwrap_or_else(|e| panic!("{e}"));
    // Per unit axle load, the tandem on the triangle: L/4 + (L/4 − 0.6); per Pa, ∫ M dx = L²/8.
    let tandem = span / 2.0 - 0.6;
    let area = |y0: f64, y1: f64| span * span / 8.0 * ((y1 - y0) + 0.05 * (y1 * y1 - y0 * y0));
    let expected = 300.0e3 * tandem * 1.45 + 9.0e3 * area(3.0, 6.0) + 200.0e3 * tandem * 1.15 + 2.5e3 * area(0.0, 3.0);
    assert!(relative(design.maximum.static_effect, expected) < 1e-9, "{:?}", design.maximum);
    let lane_1 = &design.maximum.lanes[0];
    assert_eq!(lane_1.name, "notional lane 1");
    assert_eq!(lane_1.y_m, (3.0, 6.0));
}

/// Invariants on the influence lines of a two-span continuous beam (10 + 10 m, the force
/// method of `analytical::influence`): the search's HL-93 truck effect is never below the
/// effect of any hand-chosen placement (lead position, rear gap, direction), for the sagging
/// moment at 4 m and the hogging moment over the pier; and mirror-image sections of the
/// symmetric beam give the same design effects.
///
/// ```text
///   ▲━━━━━━━━━━━━━━━━━━△━━━━━━━━━━━━━━━━━━△
///   0     4 m (M)     10 m (M over pier)   20 m      mirror: 16 m
/// ```
///
/// Tolerance: hand placements may equal the search (1e-9 relative slack for the summation
/// order); the mirror images agree to 1e-9 relative (the sampled lines are mirror images to
/// round-off).
#[test]
fn the_search_beats_every_hand_placement_and_mirror_sections_agree() {
    let beam = TwoSpanBeam { first_span: 10.0, second_span: 10.0, ei: 1.0 };
    let x = stations(20.0, 0.1);
    let truck = AxleGroup {
        loads_n: vec![35.0e3, 145.0e3, 145.0e3],
        gaps: vec![Gap::fixed(4.3), Gap { min_m: 4.3, max_m: 9.0 }],
    };
    for (section, sign) in [(4.0, 1.0), (10.0, -1.0), (4.0, -1.0)] {
        let values: Vec<f64> = x.iter().map(|a| beam.moment(*a, section)).collect();
        let line = PiecewiseLinear::new(x.clone(), values).unwrap_or_else(|e| panic!("{e}"));
        let best = worst_axle_placement(&line, &truck, AxleCounting::AdverseAxlesOnly, sign)
            .unwrap_or_else(|e| panic!("{e}"))
            .unwrap_or_else(|| panic!("adverse"));
        let adverse = |x: f64| (sign * line.value_at(x)).max(0.0);
        for lead in (0..=300).map(|i| -3.0 + 0.0913 * i as f64) {
            for rear in [4.3, 5.17, 6.6, 7.77, 9.0] {
                for direction in [1.0, -1.0] {
                    let positions = [lead, lead - direction * 4.3, lead - direction * (4.3 + rear)];
                    let hand: f64 = positions.iter().zip(&truck.loads_n).map(|(p, load)| load * adverse(*p)).sum();
                    assert!(hand <= best.effect * (1.0 + 1e-9), "M({section}) {sign}: {hand} > {}", best.effect);
                }
            }
        }
    }
    // Mirror sections 4 m and 16 m of the symmetric beam: the same design effects.
    let design_at = |section: f64| {
        let surface = uniform_surface(&x, (0.0, 3.6), |a| beam.moment(a, section));
        design_effects(&surface, &CodeModel::Hl93(Hl93::default()), 0.1).unwrap_or_else(|e| panic!("{e}"))
    };
    let (left, right) = (design_at(4.0), design_at(16.0));
    for (a, b) in [(&left.maximum, &right.maximum), (&left.minimum, &right.minimum)] {
        assert!(relative(a.with_allowance, b.with_allowance) < 1e-9, "{} {}", a.with_allowance, b.with_allowance);
        assert!(relative(a.static_effect, b.static_effect) < 1e-9);
    }
    assert!(left.minimum.static_effect < 0.0, "the far span's load hogs the section");
}
