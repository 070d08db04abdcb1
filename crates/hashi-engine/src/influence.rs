//! Influence lines of a transit output along the vehicles' paths (`hashi influence`): the
//! output under a unit downward force (1 N) moved along each tyre track, from the same exact
//! static solutions the DIF's static counterparts use (one solve per output by reciprocity:
//! [`crate::transit_run::static_response`]). The static counterpart of a transit is the sum of
//! the static wheel loads times this line at the tyres' positions.
//!
//! Units: x and y in m; values in the output's unit per N (m/N for a displacement, N/N for a
//! reaction, N m/N for a bending moment), with the output's sign convention (displacements up
//! positive, so a downward load gives negative values; reactions upward positive; moments
//! sagging positive).

use hashi_input::scenario::{Scenario, quantity_unit, sanitised_name};
use serde::Serialize;

use crate::transit_run::{PreparedBridge, RunError, static_response};

/// One tyre track: the line at a constant y.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Track {
    /// The column name (`VEHICLE_y_Y`, Y in m with `m` for a minus sign and `p` for a point).
    pub name: String,
    /// The vehicle whose tyres run here.
    pub vehicle: String,
    /// y of the track (m).
    pub y_m: f64,
    /// The output per N of downward force at each x (output's unit / N).
    pub values: Vec<f64>,
}

/// The influence lines of one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InfluenceLines {
    /// The output's name.
    pub output: String,
    /// Its quantity (`displacement`, `reaction`, ...).
    pub quantity: &'static str,
    /// The unit of the values: the output's unit per N (e.g. `m/N`).
    pub unit: String,
    /// The positions along the bridge (m), from its first to its last x.
    pub x_m: Vec<f64>,
    /// One line per distinct tyre track of the scenario's vehicles.
    pub tracks: Vec<Track>,
}

/// Why influence lines could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum InfluenceError {
    /// No output of that name.
    #[error("no output `{name}`; the outputs are: {known}")]
    UnknownOutput {
        /// The name asked for.
        name: String,
        /// The scenario's outputs.
        known: String,
    },
    /// The output has no static counterpart (a velocity or an acceleration).
    #[error("output `{0}` is a {1}: it has no static response, so no influence line")]
    NoStaticResponse(String, &'static str),
    /// The spacing is not a positive length.
    #[error("the spacing {0} m is not a positive length")]
    Spacing(f64),
    /// The static solution could not be formed.
    #[error(transparent)]
    Run(#[from] RunError),
}

/// The influence lines of output `output` of `scenario` on its prepared `bridge`, sampled every
/// `spacing_m` (m, at most; the bridge's length is divided evenly) along each distinct tyre
/// track of its vehicles (lateral offset ± each tyre's position, mirrored for vehicles along
/// −x).
pub fn influence_lines(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &str,
    spacing_m: f64,
) -> Result<InfluenceLines, InfluenceError> {
    if !(spacing_m.is_finite() && spacing_m > 0.0) {
        return Err(InfluenceError::Spacing(spacing_m));
    }
    let Some(definition) = scenario.outputs.iter().find(|candidate| candidate.name == output) else {
        let known = scenario.outputs.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ");
        return Err(InfluenceError::UnknownOutput { name: output.to_string(), known });
    };
    let quantity = definition.quantity.name();
    let response = static_response(bridge, scenario, definition)?
        .ok_or_else(|| InfluenceError::NoStaticResponse(output.to_string(), quantity))?;
    let (start, end) = bridge.deck.extent_x();
    let intervals = ((end - start) / spacing_m).ceil().max(1.0) as usize;
    let x_m: Vec<f64> = (0..=intervals).map(|i| start + (end - start) * i as f64 / intervals as f64).collect();
    let mut tracks: Vec<Track> = Vec::new();
    for vehicle in &scenario.vehicles {
        let sign = vehicle.direction.sign();
        for tyre in &vehicle.model.transit_vehicle().tyres {
            let y = vehicle.lateral_offset + sign * tyre.lateral_position;
            if tracks.iter().any(|track| (track.y_m - y).abs() < 1e-9) {
                continue;
            }
            let label = format!("{y}").replace('-', "m").replace('.', "p");
            tracks.push(Track {
                name: format!("{}_y_{label}", sanitised_name(&vehicle.name)),
                vehicle: vehicle.name.clone(),
                y_m: y,
                values: x_m.iter().map(|x| response.unit_load_response(bridge.deck.as_ref(), *x, y)).collect(),
            });
        }
    }
    Ok(InfluenceLines {
        output: output.to_string(),
        quantity,
        unit: format!("{}/N", quantity_unit(quantity)),
        x_m,
        tracks,
    })
}
