//! Impact factors of design codes as functions of span, each with its citation. Spans in m;
//! the factors are dimensionless increments (0.3 means +30 %).
//!
//! The four of the source's Table 4-6:
//! - AASHTO Standard Specifications for Highway Bridges (17th ed., 2002, §3.8.2.1):
//!   I = 50 / (L_ft + 125) ≤ 0.3 with L in feet. The source writes 50 / (3.3 L + 125) with L in
//!   metres (a rounded conversion); Hashi converts exactly (L_ft = L / 0.3048), which differs
//!   from the source's form by less than 0.3 % of I for spans up to 100 m.
//! - DIN 1072 (1985), Schwingbeiwert φ = 1.4 − 0.008 L ≥ 1: i = 0.4 − 0.008 L ≥ 0.
//! - Japanese Specifications for Highway Bridges (JSHB, Japan Road Association, 2002), steel
//!   bridges: i = 20 / (50 + L).
//! - Ontario Highway Bridge Design Code (OHBDC, 1983 / 1991): dynamic load allowance 0.4 for deck
//!   components loaded by one axle (the value the source compares against), independent of span.

/// A design code of the source's Table 4-6.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DesignCode {
    /// AASHTO Standard Specifications (2002).
    AashtoStandard,
    /// DIN 1072 (1985).
    Din1072,
    /// Japanese Specifications for Highway Bridges (2002), steel bridges.
    Jshb,
    /// Ontario Highway Bridge Design Code, one-axle deck loading.
    Ohbdc,
}

impl DesignCode {
    /// All four, in the source's order.
    pub const ALL: [DesignCode; 4] =
        [DesignCode::AashtoStandard, DesignCode::Din1072, DesignCode::Jshb, DesignCode::Ohbdc];

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            DesignCode::AashtoStandard => "AASHTO",
            DesignCode::Din1072 => "DIN 1072",
            DesignCode::Jshb => "JSHB",
            DesignCode::Ohbdc => "OHBDC",
        }
    }
}

/// The impact factor of `code` for a loaded length `span_m` (m, ≥ 0).
pub fn code_impact_factor(code: DesignCode, span_m: f64) -> f64 {
    let span = span_m.max(0.0);
    match code {
        DesignCode::AashtoStandard => (50.0 / (span / 0.3048 + 125.0)).min(0.3),
        DesignCode::Din1072 => (0.4 - 0.008 * span).max(0.0),
        DesignCode::Jshb => 20.0 / (50.0 + span),
        DesignCode::Ohbdc => 0.4,
    }
}

/// Components of AASHTO LRFD's dynamic load allowance table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LrfdComponent {
    /// Deck joints, all limit states.
    DeckJoints,
    /// All other components, fatigue and fracture limit state.
    Fatigue,
    /// All other components, all other limit states.
    Other,
}

/// AASHTO LRFD Bridge Design Specifications (9th ed., 2020), Table 3.6.2.1-1: IM = 0.75 for deck
/// joints, 0.15 for fatigue and fracture, 0.33 otherwise (applied to the design truck or tandem).
pub fn aashto_lrfd_dynamic_load_allowance(component: LrfdComponent) -> f64 {
    match component {
        LrfdComponent::DeckJoints => 0.75,
        LrfdComponent::Fatigue => 0.15,
        LrfdComponent::Other => 0.33,
    }
}

/// EN 1991-2:2003, §4.6.1(6) (Figure 4.7): the additional amplification factor for
/// cross-sections within 6 m of an expansion joint, Δφ_fat = 1.30 (1 − D / 26) ≥ 1, with D (m)
/// the distance of the cross-section from the joint. A multiplier on the load, not an increment.
pub fn eurocode_expansion_joint_factor(distance_from_joint_m: f64) -> f64 {
    let distance = distance_from_joint_m.max(0.0);
    if distance > 6.0 { 1.0 } else { (1.30 * (1.0 - distance / 26.0)).max(1.0) }
}
