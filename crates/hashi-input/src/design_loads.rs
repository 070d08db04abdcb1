//! `[design_loads]` of a scenario: where and how `hashi influence --code` and a study file's
//! `[design_loads]` (`crate::study_file`) place the code live loads (`hashi_core::live_loads`).
//! Every key is optional; other commands ignore the table.
//!
//! ```toml
//! [design_loads]
//! carriageway_y_m = [-3.8, 3.8]     # the y range lanes may use (m); default: the bridge's
//!                                   # carriageway (a beam bridge: its assumed |y| <= 10 m deck)
//! lateral_step_m = 0.1              # lanes and vehicles move across in steps of at most this (m);
//!                                   # also the y spacing of the influence surface's rows
//! span_m = 40.4                     # JSHB: the span L of p2 and of i = 20 / (50 + L) (m);
//!                                   # default: the bridge's longest span
//! hl93 = { multiple_presence = [1.2, 1.0, 0.85, 0.65], dynamic_load_allowance = 0.33 }
//! lm1 = { alpha_tandem = [1.0, 1.0, 1.0], alpha_udl = [1.0, 1.0], alpha_remaining = 1.0 }
//! #                                 # alpha_udl: α_q1, α_q2, ...; the last applies to further lanes
//! jshb = { live_load = "B" }        # or "A" (p1 over 6 m instead of 10 m)
//! ```
//!
//! Defaults are each code's own values (AASHTO LRFD Table 3.6.1.1.2-1 and 3.6.2.1-1; EN 1991-2's
//! recommended α = 1; JSHB's B live load).

use serde::Deserialize;

use crate::error::InputError;
use crate::model_file::{Context, GeneratedBridge};
use hashi_core::live_loads::{Hl93, LiveLoadClass, LoadModel1};

/// `[design_loads]` as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignLoadsInput {
    /// [y_min, y_max] (m) of the carriageway.
    pub carriageway_y_m: Option<[f64; 2]>,
    /// The lateral step (m).
    pub lateral_step_m: Option<f64>,
    /// JSHB's span L (m).
    pub span_m: Option<f64>,
    /// HL-93 factors.
    #[serde(default)]
    pub hl93: Hl93Input,
    /// LM1 factors.
    #[serde(default)]
    pub lm1: Lm1Input,
    /// JSHB options.
    #[serde(default)]
    pub jshb: JshbInput,
}

/// `hl93 = { ... }` as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hl93Input {
    /// Multiple presence factors for 1, 2, 3, … loaded lanes.
    pub multiple_presence: Option<Vec<f64>>,
    /// IM on the truck and tandem (0.33 = +33 %).
    pub dynamic_load_allowance: Option<f64>,
}

/// `lm1 = { ... }` as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lm1Input {
    /// α_Q1, α_Q2, α_Q3.
    pub alpha_tandem: Option<[f64; 3]>,
    /// α_q1, α_q2, …
    pub alpha_udl: Option<Vec<f64>>,
    /// α_qr.
    pub alpha_remaining: Option<f64>,
}

/// `jshb = { ... }` as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JshbInput {
    /// `A` or `B`.
    pub live_load: Option<LiveLoadClassInput>,
}

/// JSHB's live-load class as written.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum LiveLoadClassInput {
    /// A live load.
    A,
    /// B live load.
    B,
}

/// A code live-load model (`hashi influence --code`, a study's `[design_loads] codes`), written
/// `hl93`, `lm1` or `jshb`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignCodeChoice {
    /// AASHTO LRFD HL-93.
    Hl93,
    /// EN 1991-2 Load Model 1.
    Lm1,
    /// JSHB L loading (A or B live load from `[design_loads]`).
    Jshb,
}

impl DesignCodeChoice {
    /// Its name in files (`hl93`, `lm1`, `jshb`).
    pub fn name(self) -> &'static str {
        match self {
            DesignCodeChoice::Hl93 => "hl93",
            DesignCodeChoice::Lm1 => "lm1",
            DesignCodeChoice::Jshb => "jshb",
        }
    }
}

/// The validated `[design_loads]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignLoads {
    /// The carriageway (m), y_min < y_max, on the deck.
    pub carriageway: (f64, f64),
    /// The lateral step (m), > 0.
    pub lateral_step_m: f64,
    /// JSHB's span L (m), > 0: as given, else the bridge's longest span (`None` for a bridge
    /// with fewer than two support lines).
    pub span_m: Option<f64>,
    /// HL-93 with the factors used.
    pub hl93: Hl93,
    /// LM1 with the factors used.
    pub lm1: LoadModel1,
    /// JSHB's live-load class.
    pub jshb_class: LiveLoadClass,
}

/// The default lateral step (m).
pub const DEFAULT_LATERAL_STEP_M: f64 = 0.1;

/// Validates `[design_loads]` (absent: every default) for `bridge`; errors name the field.
pub fn validate_design_loads(
    context: &Context<'_>,
    input: Option<&DesignLoadsInput>,
    bridge: &GeneratedBridge,
) -> Result<DesignLoads, InputError> {
    let default = DesignLoadsInput::default();
    let input = input.unwrap_or(&default);
    let width = crate::scenario::deck_width(bridge);
    let carriageway = match input.carriageway_y_m {
        None => width.carriageway,
        Some([low, high]) => {
            let field = "design_loads.carriageway_y_m";
            if !(low.is_finite() && high.is_finite() && low < high) {
                return Err(context.error(field, "give [y_min, y_max] (m) with y_min < y_max"));
            }
            let (deck_low, deck_high) = width.deck;
            if low < deck_low - 1e-9 || high > deck_high + 1e-9 {
                return Err(context.error(
                    field,
                    format!("the carriageway must lie on the deck, y = {deck_low} to {deck_high} m ({})", width.rule),
                ));
            }
            (low, high)
        }
    };
    let positive = |field: &str, value: f64| -> Result<f64, InputError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(context.error(field, "must be a positive number"))
        }
    };
    let not_negative = |field: &str, value: f64| -> Result<f64, InputError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(context.error(field, "must be a finite number, zero or more"))
        }
    };
    let lateral_step_m =
        positive("design_loads.lateral_step_m", input.lateral_step_m.unwrap_or(DEFAULT_LATERAL_STEP_M))?;
    let span_m = match input.span_m {
        Some(span) => Some(positive("design_loads.span_m", span)?),
        None => {
            let longest = bridge.support_positions().windows(2).map(|pair| pair[1] - pair[0]).fold(0.0, f64::max);
            (longest > 0.0).then_some(longest)
        }
    };
    // A list of factors: not empty, each checked by `rule`.
    let factors = |field: &str, values: &[f64], rule: &dyn Fn(&str, f64) -> Result<f64, InputError>| {
        if values.is_empty() {
            return Err(context.error(field, "give at least one factor"));
        }
        values.iter().enumerate().map(|(index, value)| rule(&format!("{field}[{index}]"), *value)).collect()
    };
    let mut hl93 = Hl93::default();
    if let Some(values) = &input.hl93.multiple_presence {
        hl93.multiple_presence = factors("design_loads.hl93.multiple_presence", values, &positive)?;
    }
    if let Some(allowance) = input.hl93.dynamic_load_allowance {
        hl93.dynamic_load_allowance = not_negative("design_loads.hl93.dynamic_load_allowance", allowance)?;
    }
    let mut lm1 = LoadModel1::default();
    if let Some(alpha) = input.lm1.alpha_tandem {
        factors("design_loads.lm1.alpha_tandem", &alpha, &not_negative)?;
        lm1.alpha_tandem = alpha;
    }
    if let Some(alpha) = &input.lm1.alpha_udl {
        lm1.alpha_udl = factors("design_loads.lm1.alpha_udl", alpha, &not_negative)?;
    }
    if let Some(alpha) = input.lm1.alpha_remaining {
        lm1.alpha_remaining = not_negative("design_loads.lm1.alpha_remaining", alpha)?;
    }
    let jshb_class = match input.jshb.live_load {
        Some(LiveLoadClassInput::A) => LiveLoadClass::A,
        None | Some(LiveLoadClassInput::B) => LiveLoadClass::B,
    };
    Ok(DesignLoads { carriageway, lateral_step_m, span_m, hl93, lm1, jshb_class })
}
