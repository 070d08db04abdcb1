//! The design static effect of a code model on an influence surface: lanes placed across the
//! carriageway, concentrated axles and distributed loads placed along each lane for the worst
//! effect, separately for the maximum and the minimum.
//!
//! **The surface.** [`InfluenceSurface`]: lines along x at a grid of y, linear between them.
//! A wheel load at (x, y) reads the line interpolated at y; an axle is two equal wheels a gauge
//! apart; a distributed load over a strip of the carriageway loads, on every row, only the
//! adverse part of the row's line (max(s η, 0), s = ±1 the sense) and is integrated across
//! with the rows' trapezoidal weights ([`InfluenceSurface::strip_weights`]): the codes' "only
//! on the unfavourable parts of the influence surface, longitudinally and transversally",
//! pointwise on the grid.
//!
//! **Lanes across (the simplification).** The code's lanes are laid side by side across the
//! carriageway as a contiguous block, the block shifted from one edge to the other in steps of
//! at most `lateral_step_m` (so the part the lanes leave free, the remaining area, lies at the
//! edges, not between lanes). Within that:
//! - HL-93: each design lane takes the design truck (its rear gap searched) or the design tandem,
//!   whichever is worse, plus the lane load over 3.0 m centred on the vehicle; the vehicle
//!   moves across its lane in steps keeping every wheel 0.6 m inside the lane's edges. The
//!   number of loaded lanes k (the worst lanes first) is chosen for the largest
//!   m_k × Σ (1.33 vehicle + lane). Lanes are independent along x.
//! - LM1: each notional lane's tandem runs on the lane's axis, complete (both axles on the
//!   deck); the numbering of the lanes (which
//!   lane carries the 300 kN tandem and 9 kN/m²) is the best assignment of all (exact, by
//!   dynamic programming over subsets); the remaining area takes α_qr q_rk where adverse.
//! - JSHB: the 5.5 m main loading strip moves across the carriageway; p1 is one window of
//!   length D along the bridge, at the same x over the whole width (full intensity in the main
//!   strip, half outside), its position the worst; p2 loads the whole adverse area.
//!
//! Along each lane the searches of [`super::search`] are exact for the sampled (piecewise
//! linear) lines. Effects are in the output's unit; signed (a minimum is negative or zero).

use super::LiveLoadError;
use super::line::PiecewiseLinear;
use super::models::{CodeModel, Hl93, JshbLLoading, LoadModel1};
use super::search::{AxleCounting, AxleGroup, AxlePlacement, Gap, worst_axle_placement, worst_window};
use super::surface::InfluenceSurface;

/// The most LM1 notional lanes whose numbering is searched (2^n assignments).
pub const MAX_NOTIONAL_LANES: usize = 16;

/// Which extreme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    /// The largest (most positive) effect.
    Maximum,
    /// The smallest (most negative) effect.
    Minimum,
}

impl Sense {
    /// +1 or −1.
    pub fn sign(self) -> f64 {
        match self {
            Sense::Maximum => 1.0,
            Sense::Minimum => -1.0,
        }
    }

    /// `maximum` or `minimum`.
    pub fn name(self) -> &'static str {
        match self {
            Sense::Maximum => "maximum",
            Sense::Minimum => "minimum",
        }
    }
}

/// A vehicle's (axle group's) place in a lane.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleLoading {
    /// `design truck`, `design tandem`, `tandem system`.
    pub vehicle: &'static str,
    /// Axle loads (N), lead first (factored by α where the code says so).
    pub axle_loads_n: Vec<f64>,
    /// y of its two wheel lines (m).
    pub wheel_y_m: [f64; 2],
    /// Where along the bridge (positions, gaps, direction, which axles count).
    pub placement: AxlePlacement,
    /// Its signed static effect (output's unit), before any dynamic allowance or multiple
    /// presence factor.
    pub effect: f64,
}

/// A distributed load's loaded area in a lane.
#[derive(Clone, Debug, PartialEq)]
pub struct DistributedLoading {
    /// `lane load`, `UDL`, `p1`, `p2`.
    pub load: &'static str,
    /// Intensity (Pa, downward).
    pub intensity_pa: f64,
    /// The strip across (m).
    pub y_m: (f64, f64),
    /// For a load of fixed length (JSHB p1): the window along x (m).
    pub window_x_m: Option<(f64, f64)>,
    /// Where it is loaded along the strip's centre line (m): the adverse parts (within the
    /// window). The loaded length is their total.
    pub loaded_x_m: Vec<(f64, f64)>,
    /// Its signed static effect (output's unit).
    pub effect: f64,
}

/// What one lane (or strip) carries in the governing placement.
#[derive(Clone, Debug, PartialEq)]
pub struct LaneLoading {
    /// `design lane 1`, `notional lane 2`, `remaining area`, `main loading`, `half intensity`.
    pub name: String,
    /// The strip across (m).
    pub y_m: (f64, f64),
    /// The vehicle, if one is placed.
    pub vehicle: Option<VehicleLoading>,
    /// The distributed loads.
    pub distributed: Vec<DistributedLoading>,
    /// The lane's signed static effect (vehicle plus distributed loads; output's unit).
    pub effect: f64,
}

/// The design effect of one sense.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignEffect {
    /// Which extreme.
    pub sense: Sense,
    /// The design static effect (output's unit, signed): the governing placement's loads, times
    /// the multiple presence factor, without a dynamic allowance.
    pub static_effect: f64,
    /// The same with the code's dynamic allowance as the code applies it (HL-93: 1 + IM on the
    /// truck or tandem only; LM1: none, it is included; JSHB: 1 + i on p1 and p2).
    pub with_allowance: f64,
    /// Loaded lanes (HL-93: the count the multiple presence factor is for).
    pub loaded_lanes: usize,
    /// The multiple presence factor applied (1 for LM1 and JSHB).
    pub multiple_presence_factor: f64,
    /// What each loaded lane carries.
    pub lanes: Vec<LaneLoading>,
}

impl DesignEffect {
    fn none(sense: Sense) -> DesignEffect {
        DesignEffect {
            sense,
            static_effect: 0.0,
            with_allowance: 0.0,
            loaded_lanes: 0,
            multiple_presence_factor: 1.0,
            lanes: Vec::new(),
        }
    }
}

/// The code's dynamic allowance, as it stands beside the design effect.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DynamicAllowance {
    /// An increment (0.33 = +33 %) on some of the loads.
    Increment {
        /// The increment.
        value: f64,
        /// Which loads it multiplies.
        applies_to: &'static str,
    },
    /// The model's characteristic values include the dynamic amplification.
    Included,
}

/// A code model's design effects on a surface.
#[derive(Clone, Debug, PartialEq)]
pub struct CodeDesign {
    /// The model (with the factors used).
    pub model: CodeModel,
    /// The largest effect.
    pub maximum: DesignEffect,
    /// The smallest effect.
    pub minimum: DesignEffect,
    /// The code's dynamic allowance.
    pub allowance: DynamicAllowance,
}

/// The design effects (maximum and minimum) of `model` on `surface`, whose y range is the
/// carriageway; lanes and vehicles move across in steps of at most `lateral_step_m` (m).
pub fn design_effects(
    surface: &InfluenceSurface,
    model: &CodeModel,
    lateral_step_m: f64,
) -> Result<CodeDesign, LiveLoadError> {
    if !(lateral_step_m.is_finite() && lateral_step_m > 0.0) {
        return Err(LiveLoadError::LateralStep(lateral_step_m));
    }
    let mut effects = Vec::with_capacity(2);
    for sense in [Sense::Maximum, Sense::Minimum] {
        let rows = AdverseRows::new(surface, sense.sign());
        let effect = match model {
            CodeModel::Hl93(hl93) => hl93_effect(surface, &rows, hl93, sense, lateral_step_m)?,
            CodeModel::Lm1(lm1) => lm1_effect(surface, &rows, lm1, sense, lateral_step_m)?,
            CodeModel::Jshb(jshb) => jshb_effect(surface, &rows, jshb, sense, lateral_step_m)?,
        };
        effects.push(effect);
    }
    let minimum = effects.pop().unwrap_or_else(|| DesignEffect::none(Sense::Minimum));
    let maximum = effects.pop().unwrap_or_else(|| DesignEffect::none(Sense::Maximum));
    let allowance = match model {
        CodeModel::Hl93(hl93) => {
            DynamicAllowance::Increment { value: hl93.dynamic_load_allowance, applies_to: "the design truck or tandem" }
        }
        CodeModel::Lm1(_) => DynamicAllowance::Included,
        CodeModel::Jshb(jshb) => DynamicAllowance::Increment { value: jshb.impact(), applies_to: "p1 and p2" },
    };
    Ok(CodeDesign { model: model.clone(), maximum, minimum, allowance })
}

/// The adverse parts of a surface's rows for one sense, and their integrals along x.
struct AdverseRows {
    sign: f64,
    lines: Vec<PiecewiseLinear>,
    areas: Vec<f64>,
}

impl AdverseRows {
    fn new(surface: &InfluenceSurface, sign: f64) -> AdverseRows {
        let lines: Vec<PiecewiseLinear> = surface.rows().iter().map(|row| row.adverse(sign)).collect();
        let areas = lines.iter().map(PiecewiseLinear::integral).collect();
        AdverseRows { sign, lines, areas }
    }

    /// ∫∫ max(s η, 0) dx dy over the strip [a, b] (per Pa of pressure).
    fn strip_area(&self, surface: &InfluenceSurface, a: f64, b: f64) -> f64 {
        surface.strip_weights(a, b).iter().map(|(j, w)| w * self.areas[*j]).sum()
    }

    /// The adverse parts along the strip's centre line.
    fn loaded_x(&self, surface: &InfluenceSurface, a: f64, b: f64) -> Vec<(f64, f64)> {
        surface.line_at(0.5 * (a + b)).adverse(self.sign).positive_intervals()
    }

    /// A distributed load of `intensity_pa` over the strip [a, b].
    fn distributed(
        &self,
        surface: &InfluenceSurface,
        load: &'static str,
        intensity_pa: f64,
        (a, b): (f64, f64),
    ) -> Option<DistributedLoading> {
        let magnitude = intensity_pa * self.strip_area(surface, a, b);
        (magnitude > 0.0).then(|| DistributedLoading {
            load,
            intensity_pa,
            y_m: (a, b),
            window_x_m: None,
            loaded_x_m: self.loaded_x(surface, a, b),
            effect: self.sign * magnitude,
        })
    }
}

/// Positions from 0 to `span` (m) in even steps of at most `step` (both ends included).
fn steps(span: f64, step: f64) -> Vec<f64> {
    if span <= 1e-12 {
        return vec![0.0];
    }
    let count = (span / step - 1e-9).ceil().max(1.0) as usize;
    (0..=count).map(|k| span * k as f64 / count as f64).collect()
}

/// The line under an axle whose two wheels (half the axle load each) run at `centre` ± `gauge`/2.
fn axle_line(surface: &InfluenceSurface, centre: f64, gauge: f64) -> PiecewiseLinear {
    let (left, right) = (surface.line_at(centre - 0.5 * gauge), surface.line_at(centre + 0.5 * gauge));
    PiecewiseLinear::combine_same_stations(0.5, &left, 0.5, &right)
}

/// The worst placement of `group` (axle loads in N) on the axle line at `centre`.
fn vehicle(
    surface: &InfluenceSurface,
    (name, group, counting): (&'static str, &AxleGroup, AxleCounting),
    centre: f64,
    gauge: f64,
    sign: f64,
) -> Result<Option<VehicleLoading>, LiveLoadError> {
    let line = axle_line(surface, centre, gauge);
    Ok(worst_axle_placement(&line, group, counting, sign)?.map(|placement| VehicleLoading {
        vehicle: name,
        axle_loads_n: group.loads_n.clone(),
        wheel_y_m: [centre - 0.5 * gauge, centre + 0.5 * gauge],
        effect: sign * placement.effect,
        placement,
    }))
}

/// One HL-93 lane's governing loading: (value with IM, loading).
fn hl93_lane(
    surface: &InfluenceSurface,
    rows: &AdverseRows,
    model: &Hl93,
    (low, high): (f64, f64),
    name: String,
    step: f64,
) -> Result<(f64, LaneLoading), LiveLoadError> {
    let sign = rows.sign;
    let truck = AxleGroup {
        loads_n: model.truck_axles_n.to_vec(),
        gaps: vec![
            Gap::fixed(model.truck_front_gap_m),
            Gap { min_m: model.truck_rear_gap_m.0, max_m: model.truck_rear_gap_m.1 },
        ],
    };
    let tandem = AxleGroup { loads_n: vec![model.tandem_axle_n; 2], gaps: vec![Gap::fixed(model.tandem_gap_m)] };
    let margin = model.wheel_to_lane_edge_m + 0.5 * model.wheel_gauge_m;
    let (first, last) = if high - low >= 2.0 * margin {
        (low + margin, high - margin)
    } else {
        (0.5 * (low + high), 0.5 * (low + high))
    };
    let mut best: Option<(f64, LaneLoading)> = None;
    for shift in steps(last - first, step) {
        let centre = first + shift;
        let candidates = [
            vehicle(
                surface,
                ("design truck", &truck, AxleCounting::AdverseAxlesOnly),
                centre,
                model.wheel_gauge_m,
                sign,
            )?,
            vehicle(
                surface,
                ("design tandem", &tandem, AxleCounting::AdverseAxlesOnly),
                centre,
                model.wheel_gauge_m,
                sign,
            )?,
        ];
        let chosen = candidates.into_iter().flatten().fold(None::<VehicleLoading>, |worst, next| match worst {
            Some(current) if current.effect.abs() >= next.effect.abs() => Some(current),
            _ => Some(next),
        });
        let strip =
            ((centre - 0.5 * model.lane_load_width_m).max(low), (centre + 0.5 * model.lane_load_width_m).min(high));
        let lane_load =
            rows.distributed(surface, "lane load", model.lane_load_n_per_m / model.lane_load_width_m, strip);
        let vehicle_effect = chosen.as_ref().map_or(0.0, |v| v.effect.abs());
        let lane_effect = lane_load.as_ref().map_or(0.0, |l| l.effect.abs());
        let value = (1.0 + model.dynamic_load_allowance) * vehicle_effect + lane_effect;
        if best.as_ref().is_none_or(|(current, _)| value > *current) {
            let loading = LaneLoading {
                name: name.clone(),
                y_m: (low, high),
                effect: sign * (vehicle_effect + lane_effect),
                vehicle: chosen,
                distributed: lane_load.into_iter().collect(),
            };
            best = Some((value, loading));
        }
    }
    Ok(best.unwrap_or_else(|| {
        (0.0, LaneLoading { name, y_m: (low, high), vehicle: None, distributed: Vec::new(), effect: 0.0 })
    }))
}

fn hl93_effect(
    surface: &InfluenceSurface,
    rows: &AdverseRows,
    model: &Hl93,
    sense: Sense,
    step: f64,
) -> Result<DesignEffect, LiveLoadError> {
    let (low, high) = surface.extent_y();
    let width = high - low;
    let minimum = 2.0 * model.wheel_to_lane_edge_m + model.wheel_gauge_m;
    if width < minimum {
        return Err(LiveLoadError::CarriagewayNarrowerThanLane { code: "HL-93", width_m: width, lane_m: minimum });
    }
    let (count, lane) = model.design_lanes(width);
    let mut best: Option<(f64, DesignEffect)> = None;
    for offset in steps(width - count as f64 * lane, step) {
        let mut lanes = Vec::with_capacity(count);
        for k in 0..count {
            let from = low + offset + k as f64 * lane;
            lanes.push(hl93_lane(surface, rows, model, (from, from + lane), format!("design lane {}", k + 1), step)?);
        }
        // The worst lanes first; k loaded lanes take the factor m_k.
        lanes.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut sum = 0.0;
        for loaded in 1..=count {
            sum += lanes[loaded - 1].0;
            let factor = model.multiple_presence_factor(loaded);
            let value = factor * sum;
            if value > 0.0 && best.as_ref().is_none_or(|(current, _)| value > *current) {
                let chosen: Vec<LaneLoading> = lanes[..loaded].iter().map(|(_, l)| l.clone()).collect();
                let static_sum: f64 = chosen.iter().map(|l| l.effect).sum();
                let effect = DesignEffect {
                    sense,
                    static_effect: factor * static_sum,
                    with_allowance: sense.sign() * value,
                    loaded_lanes: loaded,
                    multiple_presence_factor: factor,
                    lanes: chosen,
                };
                best = Some((value, effect));
            }
        }
    }
    Ok(best.map_or_else(|| DesignEffect::none(sense), |(_, effect)| effect))
}

/// The best assignment of lane classes 0..n to slots 0..n maximising Σ value(class, slot):
/// dynamic programming over the subsets of slots (classes taken in order). Returns the slot of
/// each class.
fn best_assignment(n: usize, value: &dyn Fn(usize, usize) -> f64) -> Vec<usize> {
    let states = 1usize << n;
    let mut best = vec![f64::NEG_INFINITY; states];
    let mut choice = vec![usize::MAX; states];
    best[0] = 0.0;
    for mask in 0..states {
        if best[mask] == f64::NEG_INFINITY {
            continue;
        }
        let class = mask.count_ones() as usize;
        if class == n {
            continue;
        }
        for slot in 0..n {
            if mask & (1 << slot) == 0 {
                let next = mask | (1 << slot);
                let total = best[mask] + value(class, slot);
                if total > best[next] {
                    best[next] = total;
                    choice[next] = slot;
                }
            }
        }
    }
    let mut slots = vec![0; n];
    let mut mask = states - 1;
    for class in (0..n).rev() {
        let slot = choice[mask];
        slots[class] = slot;
        mask &= !(1 << slot);
    }
    slots
}

fn lm1_effect(
    surface: &InfluenceSurface,
    rows: &AdverseRows,
    model: &LoadModel1,
    sense: Sense,
    step: f64,
) -> Result<DesignEffect, LiveLoadError> {
    let sign = rows.sign;
    let (low, high) = surface.extent_y();
    let width = high - low;
    let (count, lane) = model.notional_lanes(width);
    if width < lane - 1e-9 {
        return Err(LiveLoadError::CarriagewayNarrowerThanLane { code: "LM1", width_m: width, lane_m: lane });
    }
    if count > MAX_NOTIONAL_LANES {
        return Err(LiveLoadError::TooManyLanes { lanes: count, limit: MAX_NOTIONAL_LANES });
    }
    let unit_tandem = AxleGroup { loads_n: vec![1.0, 1.0], gaps: vec![Gap::fixed(model.tandem_gap_m)] };
    let mut best: Option<(f64, DesignEffect)> = None;
    for offset in steps((width - count as f64 * lane).max(0.0), step) {
        let slots: Vec<(f64, f64)> =
            (0..count).map(|k| (low + offset + k as f64 * lane, low + offset + (k + 1) as f64 * lane)).collect();
        let mut tandems = Vec::with_capacity(count);
        let mut areas = Vec::with_capacity(count);
        for (a, b) in &slots {
            let line = axle_line(surface, 0.5 * (a + b), model.wheel_gauge_m);
            tandems.push(worst_axle_placement(&line, &unit_tandem, AxleCounting::WholeGroup, sign)?);
            areas.push(rows.strip_area(surface, *a, *b));
        }
        let tandem_effect = |slot: usize| tandems[slot].as_ref().map_or(0.0, |p| p.effect);
        let value =
            |class: usize, slot: usize| model.tandem_axle(class) * tandem_effect(slot) + model.udl(class) * areas[slot];
        let assignment = best_assignment(count, &value);
        let remaining = [(low, low + offset), (low + offset + count as f64 * lane, high)];
        let remaining_value: f64 = remaining
            .iter()
            .map(|(a, b)| model.alpha_remaining * model.udl_remaining_pa * rows.strip_area(surface, *a, *b))
            .sum();
        let total: f64 = (0..count).map(|class| value(class, assignment[class])).sum::<f64>() + remaining_value;
        if !(total > 0.0 && best.as_ref().is_none_or(|(current, _)| total > *current)) {
            continue;
        }
        let mut lanes = Vec::new();
        for class in 0..count {
            let slot = assignment[class];
            let (a, b) = slots[slot];
            let centre = 0.5 * (a + b);
            let axle = model.tandem_axle(class);
            let vehicle = tandems[slot].as_ref().filter(|_| axle > 0.0).map(|placement| VehicleLoading {
                vehicle: "tandem system",
                axle_loads_n: vec![axle; 2],
                wheel_y_m: [centre - 0.5 * model.wheel_gauge_m, centre + 0.5 * model.wheel_gauge_m],
                placement: placement.clone(),
                effect: sign * axle * placement.effect,
            });
            let udl = rows.distributed(surface, "UDL", model.udl(class), (a, b));
            let effect = vehicle.as_ref().map_or(0.0, |v| v.effect) + udl.as_ref().map_or(0.0, |u| u.effect);
            if vehicle.is_some() || udl.is_some() {
                lanes.push(LaneLoading {
                    name: format!("notional lane {}", class + 1),
                    y_m: (a, b),
                    vehicle,
                    distributed: udl.into_iter().collect(),
                    effect,
                });
            }
        }
        for strip in remaining {
            if let Some(udl) = rows.distributed(surface, "UDL", model.alpha_remaining * model.udl_remaining_pa, strip) {
                lanes.push(LaneLoading {
                    name: "remaining area".into(),
                    y_m: strip,
                    vehicle: None,
                    effect: udl.effect,
                    distributed: vec![udl],
                });
            }
        }
        let effect = DesignEffect {
            sense,
            static_effect: sign * total,
            with_allowance: sign * total,
            loaded_lanes: lanes.iter().filter(|l| l.name != "remaining area").count(),
            multiple_presence_factor: 1.0,
            lanes,
        };
        best = Some((total, effect));
    }
    Ok(best.map_or_else(|| DesignEffect::none(sense), |(_, effect)| effect))
}

fn jshb_effect(
    surface: &InfluenceSurface,
    rows: &AdverseRows,
    model: &JshbLLoading,
    sense: Sense,
    step: f64,
) -> Result<DesignEffect, LiveLoadError> {
    let sign = rows.sign;
    let (low, high) = surface.extent_y();
    let width = high - low;
    let main = model.main_width_m.min(width);
    let (first_x, last_x) = rows.lines.first().map_or((0.0, 0.0), PiecewiseLinear::extent);
    let length = model.loaded_length_m().min(last_x - first_x);
    let (p1, p2) = (model.p1_pa(), model.p2_pa());
    let total_weights = surface.strip_weights(low, high);
    let mut best: Option<(f64, DesignEffect)> = None;
    for offset in steps(width - main, step) {
        let main_strip = (low + offset, low + offset + main);
        let main_weights = surface.strip_weights(main_strip.0, main_strip.1);
        // Per row: the main strip's weight plus the remainder factor times the rest.
        let mut weights = vec![0.0; surface.rows().len()];
        for (j, w) in &total_weights {
            weights[*j] += model.remainder_factor * w;
        }
        for (j, w) in &main_weights {
            weights[*j] += (1.0 - model.remainder_factor) * w;
        }
        let terms: Vec<(f64, &PiecewiseLinear)> =
            weights.iter().zip(&rows.lines).filter(|(w, _)| **w > 0.0).map(|(w, l)| (*w, l)).collect();
        let Some(combined) = PiecewiseLinear::weighted_sum(&terms) else {
            continue;
        };
        let (start, window) = worst_window(&combined, length);
        let p2_value: f64 = weights.iter().zip(&rows.areas).map(|(w, a)| w * a).sum::<f64>() * p2;
        let total = p1 * window + p2_value;
        if !(total > 0.0 && best.as_ref().is_none_or(|(current, _)| total > *current)) {
            continue;
        }
        // The strips as reported: the main loading and the half-intensity remainder on each side.
        let window_x = (start, start + length);
        let strips = [
            ("half intensity", (low, main_strip.0), model.remainder_factor),
            ("main loading", main_strip, 1.0),
            ("half intensity", (main_strip.1, high), model.remainder_factor),
        ];
        let mut lanes = Vec::new();
        for (name, (a, b), factor) in strips {
            let strip_weights = surface.strip_weights(a, b);
            if strip_weights.is_empty() {
                continue;
            }
            let p1_part: f64 = strip_weights
                .iter()
                .map(|(j, w)| w * rows.lines[*j].integral_between(window_x.0, window_x.1))
                .sum::<f64>()
                * factor
                * p1;
            let p2_part = strip_weights.iter().map(|(j, w)| w * rows.areas[*j]).sum::<f64>() * factor * p2;
            let centre_line = rows.loaded_x(surface, a, b);
            let within: Vec<(f64, f64)> = centre_line
                .iter()
                .map(|(x0, x1)| (x0.max(window_x.0), x1.min(window_x.1)))
                .filter(|(x0, x1)| x1 > x0)
                .collect();
            let mut distributed = Vec::new();
            if p1_part > 0.0 {
                distributed.push(DistributedLoading {
                    load: "p1",
                    intensity_pa: factor * p1,
                    y_m: (a, b),
                    window_x_m: Some(window_x),
                    loaded_x_m: within,
                    effect: sign * p1_part,
                });
            }
            if p2_part > 0.0 {
                distributed.push(DistributedLoading {
                    load: "p2",
                    intensity_pa: factor * p2,
                    y_m: (a, b),
                    window_x_m: None,
                    loaded_x_m: centre_line,
                    effect: sign * p2_part,
                });
            }
            if !distributed.is_empty() {
                lanes.push(LaneLoading {
                    name: name.into(),
                    y_m: (a, b),
                    vehicle: None,
                    effect: sign * (p1_part + p2_part),
                    distributed,
                });
            }
        }
        let effect = DesignEffect {
            sense,
            static_effect: sign * total,
            with_allowance: sign * total * (1.0 + model.impact()),
            loaded_lanes: 1,
            multiple_presence_factor: 1.0,
            lanes,
        };
        best = Some((total, effect));
    }
    Ok(best.map_or_else(|| DesignEffect::none(sense), |(_, effect)| effect))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The subset dynamic programme finds the best of all n! assignments.
    #[test]
    fn assignment_is_the_best_permutation() {
        let table = [[3.0, 1.0, 2.0], [2.0, 4.0, 1.0], [5.0, 2.0, 2.5]];
        let slots = best_assignment(3, &|class, slot| table[class][slot]);
        // Brute force over the 6 permutations.
        let permutations = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
        let best =
            permutations.iter().map(|p| (0..3).map(|c| table[c][p[c]]).sum::<f64>()).fold(f64::NEG_INFINITY, f64::max);
        let found: f64 = (0..3).map(|c| table[c][slots[c]]).sum();
        assert_eq!(found, best);
    }
}
