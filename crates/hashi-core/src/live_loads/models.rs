//! The code live-load models as typed data, with their documented values (SI: N, m, Pa) and
//! citations. [`Default`] gives each code's own values; the factors a national annex or an
//! owner sets (multiple presence, α) are fields.

use crate::stats::{DesignCode, LrfdComponent, aashto_lrfd_dynamic_load_allowance, code_impact_factor};

/// AASHTO LRFD Bridge Design Specifications (9th ed., 2020), §3.6.1.2: the HL-93 vehicular live
/// load, the design truck or the design tandem combined with the design lane load (§3.6.1.3.1),
/// per design lane.
///
/// - Design truck (§3.6.1.2.2, Figure 3.6.1.2.2-1): axles 35, 145, 145 kN (8, 32, 32 kip); the
///   front gap 4.3 m (14 ft); the rear gap varied between 4.3 and 9.0 m (14-30 ft) "to produce
///   extreme force effects"; wheels 1.8 m (6 ft) apart across.
/// - Design tandem (§3.6.1.2.3): two 110 kN (25 kip) axles 1.2 m (4 ft) apart; wheels 1.8 m
///   apart across.
/// - Design lane load (§3.6.1.2.4): 9.3 kN/m (0.64 klf) along, uniformly over 3.0 m (10 ft)
///   across; no dynamic load allowance on it.
/// - Design lanes (§3.6.1.1.1): INT(w / 3.6 m) lanes of 3.6 m (12 ft); a roadway of 6.0-7.2 m
///   (20-24 ft) has two lanes of half its width.
/// - The vehicle in its lane (§3.6.1.3.1): no wheel centre closer than 0.6 m (2 ft) to the
///   lane's edge; axles that do not contribute to the extreme are neglected.
/// - Multiple presence factors (§3.6.1.1.2, Table 3.6.1.1.2-1): 1.20, 1.00, 0.85 and 0.65 for
///   1, 2, 3 and more loaded lanes (an input: owners change them).
/// - Dynamic load allowance IM (§3.6.2.1, Table 3.6.2.1-1): 33 % on the truck or tandem for all
///   limit states but fatigue and deck joints ([`aashto_lrfd_dynamic_load_allowance`]).
///
/// Not modelled: the 90 % of two design trucks 15 m apart for negative moments between points
/// of contraflexure and interior pier reactions (§3.6.1.3.1), fatigue trucks, deck overhangs.
#[derive(Clone, Debug, PartialEq)]
pub struct Hl93 {
    /// Design truck axles, front first (N).
    pub truck_axles_n: [f64; 3],
    /// Front-to-middle gap (m).
    pub truck_front_gap_m: f64,
    /// Middle-to-rear gap: shortest and longest (m).
    pub truck_rear_gap_m: (f64, f64),
    /// Design tandem: the load of each of its two axles (N).
    pub tandem_axle_n: f64,
    /// Gap of the tandem's axles (m).
    pub tandem_gap_m: f64,
    /// Distance between the wheels of an axle (m).
    pub wheel_gauge_m: f64,
    /// Design lane load (N/m along the lane).
    pub lane_load_n_per_m: f64,
    /// Width over which the lane load is spread (m).
    pub lane_load_width_m: f64,
    /// Design lane width (m).
    pub design_lane_width_m: f64,
    /// Least distance of a wheel centre from the design lane's edge (m).
    pub wheel_to_lane_edge_m: f64,
    /// Dynamic load allowance on the truck and tandem (dimensionless increment).
    pub dynamic_load_allowance: f64,
    /// Multiple presence factor for 1, 2, 3, … loaded lanes; the last applies to more lanes.
    pub multiple_presence: Vec<f64>,
}

impl Default for Hl93 {
    fn default() -> Hl93 {
        Hl93 {
            truck_axles_n: [35.0e3, 145.0e3, 145.0e3],
            truck_front_gap_m: 4.3,
            truck_rear_gap_m: (4.3, 9.0),
            tandem_axle_n: 110.0e3,
            tandem_gap_m: 1.2,
            wheel_gauge_m: 1.8,
            lane_load_n_per_m: 9.3e3,
            lane_load_width_m: 3.0,
            design_lane_width_m: 3.6,
            wheel_to_lane_edge_m: 0.6,
            dynamic_load_allowance: aashto_lrfd_dynamic_load_allowance(LrfdComponent::Other),
            multiple_presence: vec![1.20, 1.00, 0.85, 0.65],
        }
    }
}

impl Hl93 {
    /// The multiple presence factor for `loaded` lanes (≥ 1).
    pub fn multiple_presence_factor(&self, loaded: usize) -> f64 {
        let index = loaded.max(1) - 1;
        self.multiple_presence.get(index).or(self.multiple_presence.last()).copied().unwrap_or(1.0)
    }

    /// Design lanes of a roadway `width_m` wide (§3.6.1.1.1): (count, lane width). A roadway
    /// narrower than one lane has one lane of its own width.
    pub fn design_lanes(&self, width_m: f64) -> (usize, f64) {
        let lane = self.design_lane_width_m;
        if width_m < lane {
            (1, width_m)
        } else if (2.0 * 3.0..=2.0 * lane).contains(&width_m) {
            // §3.6.1.1.1: 20-24 ft roadways have two lanes of half the width.
            (2, 0.5 * width_m)
        } else {
            ((width_m / lane + 1e-9).floor() as usize, lane)
        }
    }
}

/// EN 1991-2:2003 (Eurocode 1, traffic loads on bridges), §4.3.2: Load Model 1 per notional
/// lane, a tandem system TS and a uniformly distributed load UDL (Table 4.2).
///
/// - Tandem axle loads Q_ik: 300, 200, 100 kN on lanes 1, 2, 3 (none on others); two axles
///   1.2 m apart, wheels 2.0 m apart across, travelling centrally along the lane's axis
///   (§4.3.2(1)a, Figure 4.2a); only complete tandems count.
/// - UDL q_ik: 9 kN/m² on lane 1, 2.5 kN/m² on the other lanes and on the remaining area,
///   applied only on the unfavourable parts of the influence surface, along and across
///   (§4.3.2(1)b).
/// - Adjustment factors α_Qi, α_qi, α_qr (§4.3.2(3)): inputs, given in the national annex (the
///   recommended value 1 is the default).
/// - Notional lanes (§4.2.3, Table 4.1): w < 5.4 m: one 3 m lane; 5.4 ≤ w < 6 m: two lanes of
///   w/2; otherwise INT(w / 3) lanes of 3 m; the rest is the remaining area.
/// - The characteristic values include the dynamic amplification (§4.3.1(2) and §4.6.1 for
///   fatigue): no allowance is added.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadModel1 {
    /// Q_ik per tandem axle on lanes 1, 2, 3 (N).
    pub tandem_axle_n: [f64; 3],
    /// Gap of the tandem's axles (m).
    pub tandem_gap_m: f64,
    /// Distance between the wheels of an axle (m).
    pub wheel_gauge_m: f64,
    /// q_1k on lane 1 (Pa).
    pub udl_lane_1_pa: f64,
    /// q_ik on the other lanes (Pa).
    pub udl_other_lanes_pa: f64,
    /// q_rk on the remaining area (Pa).
    pub udl_remaining_pa: f64,
    /// Notional lane width (m).
    pub lane_width_m: f64,
    /// α_Q1, α_Q2, α_Q3.
    pub alpha_tandem: [f64; 3],
    /// α_q1, α_q2, …; the last applies to further lanes.
    pub alpha_udl: Vec<f64>,
    /// α_qr.
    pub alpha_remaining: f64,
}

impl Default for LoadModel1 {
    fn default() -> LoadModel1 {
        LoadModel1 {
            tandem_axle_n: [300.0e3, 200.0e3, 100.0e3],
            tandem_gap_m: 1.2,
            wheel_gauge_m: 2.0,
            udl_lane_1_pa: 9.0e3,
            udl_other_lanes_pa: 2.5e3,
            udl_remaining_pa: 2.5e3,
            lane_width_m: 3.0,
            alpha_tandem: [1.0; 3],
            alpha_udl: vec![1.0],
            alpha_remaining: 1.0,
        }
    }
}

impl LoadModel1 {
    /// Notional lanes of a carriageway `width_m` wide (Table 4.1): (count, lane width).
    pub fn notional_lanes(&self, width_m: f64) -> (usize, f64) {
        if width_m < 5.4 {
            (1, self.lane_width_m)
        } else if width_m < 6.0 {
            (2, 0.5 * width_m)
        } else {
            ((width_m / self.lane_width_m + 1e-9).floor() as usize, self.lane_width_m)
        }
    }

    /// α_Qi Q_ik (N per axle) on lane `lane` (0-based).
    pub fn tandem_axle(&self, lane: usize) -> f64 {
        if lane < 3 { self.alpha_tandem[lane] * self.tandem_axle_n[lane] } else { 0.0 }
    }

    /// α_qi q_ik (Pa) on lane `lane` (0-based).
    pub fn udl(&self, lane: usize) -> f64 {
        let alpha = self.alpha_udl.get(lane).or(self.alpha_udl.last()).copied().unwrap_or(1.0);
        alpha * if lane == 0 { self.udl_lane_1_pa } else { self.udl_other_lanes_pa }
    }
}

/// JSHB's live-load class: B for expressways, national and prefectural roads; A otherwise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LiveLoadClass {
    /// A live load (p1 over 6 m).
    A,
    /// B live load (p1 over 10 m).
    B,
}

/// Which p1 intensity of the L loading applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JshbEffect {
    /// Bending moments (and, here, displacements and other effects): p1 = 10 kN/m².
    BendingMoment,
    /// Shear forces (and, here, reactions): p1 = 12 kN/m².
    ShearForce,
}

/// The L loading of the Japanese Specifications for Highway Bridges (Japan Road Association,
/// 道路橋示方書 Part I, 2002, §2.2.2), for main girders: a distributed load p1 over a loaded
/// length D at one place, a distributed load p2 over the whole bridge, full intensity over a
/// main loading width of 5.5 m and half intensity over the rest of the carriageway, both
/// placed where they are most unfavourable. The impact coefficient of steel bridges is
/// i = 20 / (50 + L) ([`code_impact_factor`]`(DesignCode::Jshb, L)`), on p1 and p2.
///
/// Values: p1 = 10 kN/m² for bending moments and 12 kN/m² for shear forces, D = 10 m for the B
/// live load (6 m for A); p2 = 3.5 kN/m² for L ≤ 80 m, 4.3 − 0.01 L for 80 < L ≤ 130 m and
/// 3.0 kN/m² beyond. **Source of these numbers**: the JRA text itself was not available here;
/// they are taken from two independent public restatements of the 2002 specification (design
/// tools that quote 道路橋示方書 H14 I 2.2.2: p1 10 / 12 kN/m², D = 10 m for B, p2 3.5 kN/m²
/// for L ≤ 80 m, main loading 5.5 m and the rest at half; one of them also the p2 for longer
/// spans, which the other limits itself to L ≤ 80 m) and a Japanese bridge-engineering page
/// (A and B differ in p1's loaded length). Which p1 a reaction or a displacement takes is not
/// stated in those sources: reactions take the shear value and displacements the moment
/// value here ([`JshbEffect`]).
#[derive(Clone, Debug, PartialEq)]
pub struct JshbLLoading {
    /// A or B live load.
    pub class: LiveLoadClass,
    /// Which p1.
    pub effect: JshbEffect,
    /// The span L (m) for p2 and the impact coefficient.
    pub span_m: f64,
    /// The main loading width (m).
    pub main_width_m: f64,
    /// The intensity factor outside the main loading width.
    pub remainder_factor: f64,
}

impl JshbLLoading {
    /// The B live load for `effect` on a span `span_m` (m).
    pub fn b_live_load(effect: JshbEffect, span_m: f64) -> JshbLLoading {
        JshbLLoading { class: LiveLoadClass::B, effect, span_m, main_width_m: 5.5, remainder_factor: 0.5 }
    }

    /// p1 (Pa).
    pub fn p1_pa(&self) -> f64 {
        match self.effect {
            JshbEffect::BendingMoment => 10.0e3,
            JshbEffect::ShearForce => 12.0e3,
        }
    }

    /// p1's loaded length D (m).
    pub fn loaded_length_m(&self) -> f64 {
        match self.class {
            LiveLoadClass::A => 6.0,
            LiveLoadClass::B => 10.0,
        }
    }

    /// p2 (Pa) for the span.
    pub fn p2_pa(&self) -> f64 {
        let span = self.span_m;
        1.0e3
            * if span <= 80.0 {
                3.5
            } else if span <= 130.0 {
                4.3 - 0.01 * span
            } else {
                3.0
            }
    }

    /// The impact coefficient i = 20 / (50 + L) of steel bridges.
    pub fn impact(&self) -> f64 {
        code_impact_factor(DesignCode::Jshb, self.span_m)
    }
}

/// One of the code models.
#[derive(Clone, Debug, PartialEq)]
pub enum CodeModel {
    /// AASHTO LRFD HL-93.
    Hl93(Hl93),
    /// EN 1991-2 Load Model 1.
    Lm1(LoadModel1),
    /// JSHB L loading.
    Jshb(JshbLLoading),
}

impl CodeModel {
    /// Short name.
    pub fn name(&self) -> &'static str {
        match self {
            CodeModel::Hl93(_) => "AASHTO LRFD HL-93",
            CodeModel::Lm1(_) => "EN 1991-2 LM1",
            CodeModel::Jshb(_) => "JSHB L loading",
        }
    }

    /// Where its values come from.
    pub fn citation(&self) -> &'static str {
        match self {
            CodeModel::Hl93(_) => {
                "AASHTO LRFD Bridge Design Specifications, 9th ed. (2020), 3.6.1.1-3.6.1.3 and 3.6.2.1"
            }
            CodeModel::Lm1(_) => "EN 1991-2:2003, 4.2.3-4.2.4 and 4.3.2 (Table 4.1, Table 4.2)",
            CodeModel::Jshb(_) => {
                "Japan Road Association, Specifications for Highway Bridges Part I (2002), 2.2.2 L loading \
                 (values from public restatements, see the documentation)"
            }
        }
    }
}
