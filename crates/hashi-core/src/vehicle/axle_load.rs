//! Changing the static load of one axle (or rigid axle group) of a vehicle by a factor, as a
//! payload on the sprung body directly over that axle's suspension: the way a heavier or
//! lighter load on one axle arises in traffic, used by Monte Carlo studies of axle weights.
//!
//! The payload ΔW = (f − 1) W_a (N; W_a the axle's static load, tyres summed) is placed on the
//! body the axle's suspension hangs from, at the point of application of the axle's static
//! suspension forces. On a body that statics determines (two supports in pitch, two sides in
//! roll: every preset, and the tractor and trailer of a semitrailer) that load goes entirely to
//! the axle, so its tyres' static loads scale by f and every other tyre's is unchanged; the new
//! loads are checked after re-assembly and an [`VehicleError::AxleLoadNotAdjustable`] says when
//! they are not (a body on three or more suspended supports).
//!
//! Masses move with it: the body's mass grows by ΔW/g, its centre of gravity moves towards the
//! payload, and an explicit pitch or roll inertia gains the parallel-axis terms of both parts
//! (a default inertia is re-derived from the new loads by the assembly, as always). The axle's
//! own (unsprung) mass is unchanged. Optionally the axle's suspension and tyre springs scale by
//! f too, keeping its static deflections.

use super::assemble::assemble;
use super::error::{VehicleError, VehicleResult};
use super::model::{Rotation, Vehicle};

/// Relative tolerance (of the gross weight) on the check that only the chosen axle's loads
/// changed, and by the factor.
const LOAD_CHECK_TOLERANCE: f64 = 1e-9;

/// The vehicle with the static load of axle body `axle` (index into [`Vehicle::bodies`], a body
/// with tyres) multiplied by `factor` (> 0), and its suspension and tyre stiffnesses too if
/// `scale_springs`. See the module documentation.
pub fn scale_axle_load(vehicle: &Vehicle, axle: usize, factor: f64, scale_springs: bool) -> VehicleResult<Vehicle> {
    let assembled = assemble(vehicle)?;
    let axle_name = |index: usize| vehicle.bodies.get(index).map_or_else(|| format!("{index}"), |b| b.name.clone());
    let refuse = |reason: String| VehicleError::AxleLoadNotAdjustable { axle: axle_name(axle), reason };
    if !(factor.is_finite() && factor > 0.0) {
        return Err(refuse(format!("the load factor must be positive, got {factor}")));
    }
    if !assembled.is_axle.get(axle).copied().unwrap_or(false) {
        return Err(refuse("not an axle (a body with tyres)".into()));
    }
    let load: f64 = assembled.tyres.iter().filter(|tyre| tyre.body == axle).map(|tyre| tyre.static_load_n).sum();
    // The axle's suspensions, their upper body and the point where their static forces act.
    let suspensions: Vec<usize> =
        vehicle.suspensions.iter().enumerate().filter(|(_, s)| s.lower.body == axle).map(|(i, _)| i).collect();
    let Some(first) = suspensions.first() else {
        return Err(refuse("it hangs from no suspension".into()));
    };
    let body = vehicle.suspensions[*first].upper.body;
    if suspensions.iter().any(|i| vehicle.suspensions[*i].upper.body != body) {
        return Err(refuse("its suspensions hang from more than one body".into()));
    }
    let forces: Vec<f64> = suspensions.iter().map(|i| assembled.suspension_static_forces_n[*i]).collect();
    let total: f64 = forces.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return Err(refuse("its suspensions carry no static load".into()));
    }
    let centre = |coordinate: &dyn Fn(usize) -> f64| -> f64 {
        suspensions.iter().zip(&forces).map(|(i, force)| force * coordinate(*i)).sum::<f64>() / total
    };
    let payload_x = centre(&|i| vehicle.suspensions[i].upper.x_m);
    let payload_y = centre(&|i| vehicle.suspensions[i].upper.y_m);
    let added_mass = (factor - 1.0) * load / vehicle.gravity_m_per_s2;

    let mut changed = vehicle.clone();
    let target = &mut changed.bodies[body];
    let mass = target.mass_kg + added_mass;
    if mass.is_nan() || mass <= 0.0 {
        return Err(refuse(format!(
            "removing {:.1} kg from body `{}` ({:.1} kg) leaves no mass",
            -added_mass, target.name, target.mass_kg
        )));
    }
    let x = (target.mass_kg * target.x_m + added_mass * payload_x) / mass;
    let y = (target.mass_kg * target.y_m + added_mass * payload_y) / mass;
    if let Rotation::Inertia(inertia) = &mut target.pitch {
        *inertia += target.mass_kg * (target.x_m - x).powi(2) + added_mass * (payload_x - x).powi(2);
    }
    if let Rotation::Inertia(inertia) = &mut target.roll {
        *inertia += target.mass_kg * (target.y_m - y).powi(2) + added_mass * (payload_y - y).powi(2);
    }
    target.mass_kg = mass;
    target.x_m = x;
    target.y_m = y;
    if scale_springs {
        for i in &suspensions {
            changed.suspensions[*i].stiffness_n_per_m *= factor;
        }
        for tyre in changed.tyres.iter_mut().filter(|tyre| tyre.attachment.body == axle) {
            tyre.stiffness_n_per_m *= factor;
        }
    }

    let reassembled = assemble(&changed)?;
    let tolerance = LOAD_CHECK_TOLERANCE * assembled.gross_weight_n;
    for (before, after) in assembled.tyres.iter().zip(&reassembled.tyres) {
        let expected = if before.body == axle { factor * before.static_load_n } else { before.static_load_n };
        if (after.static_load_n - expected).abs() > tolerance {
            return Err(refuse(format!(
                "body `{}` rests on more supports than statics determines: a payload over this axle also \
                 changes tyre `{}` ({:.1} N instead of {:.1} N)",
                vehicle.bodies[body].name, after.name, after.static_load_n, expected
            )));
        }
    }
    Ok(changed)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::vehicle::preset;

    /// Statics (lever rule): on every preset, each axle's factor 1.3 and 0.8 scales that axle's
    /// tyre loads exactly and leaves the others unchanged (checked by the function itself to
    /// 1e-9 of the gross weight, and here again), the gross weight changes by (f − 1) W_a, and
    /// f = 1 returns the vehicle unchanged.
    #[test]
    fn lever_rule_axle_load_factors_on_the_presets() {
        for info in crate::vehicle::PRESETS {
            let vehicle = preset(info.name).unwrap();
            let before = assemble(&vehicle).unwrap();
            let axles: Vec<usize> = (0..vehicle.bodies.len()).filter(|b| before.is_axle[*b]).collect();
            assert!(!axles.is_empty(), "{}", info.name);
            for axle in axles {
                let load: f64 = before.tyres.iter().filter(|t| t.body == axle).map(|t| t.static_load_n).sum();
                assert_eq!(scale_axle_load(&vehicle, axle, 1.0, false).unwrap(), vehicle);
                for factor in [1.3, 0.8] {
                    let changed = scale_axle_load(&vehicle, axle, factor, true).unwrap();
                    let after = assemble(&changed).unwrap();
                    for (b, a) in before.tyres.iter().zip(&after.tyres) {
                        let expected = if b.body == axle { factor * b.static_load_n } else { b.static_load_n };
                        assert!((a.static_load_n - expected).abs() < 1e-9 * before.gross_weight_n, "{}", info.name);
                    }
                    let gross = before.gross_weight_n + (factor - 1.0) * load;
                    assert!((after.gross_weight_n - gross).abs() < 1e-9 * gross, "{}", info.name);
                }
            }
        }
    }

    /// A body on three suspended axles is statically indeterminate: the function refuses.
    #[test]
    fn an_indeterminate_body_is_refused() {
        use crate::vehicle::{AxleGroup, RigidUnit};
        let group = |name: &str, x: f64| AxleGroup {
            name: name.into(),
            mass_kg: 500.0,
            axle_x_m: vec![x],
            half_tread_m: 0.9,
            suspension_half_spacing_m: 0.9,
            suspension_stiffness_n_per_m: 5e5,
            suspension_damping_n_s_per_m: [5e3, 5e3],
            tyre_stiffness_n_per_m: 1e6,
            tyre_damping_n_s_per_m: 1e3,
            roll_inertia_kg_m2: None,
            pitch_inertia_kg_m2: None,
            footprint_length_m: None,
        };
        let unit = RigidUnit {
            body_name: "body".into(),
            mass_kg: 10_000.0,
            x_m: -3.0,
            roll_inertia_kg_m2: Some(5_000.0),
            pitch_inertia_kg_m2: Some(40_000.0),
            axle_groups: vec![group("front", 0.0), group("middle", -3.0), group("rear", -6.0)],
        };
        let mut vehicle = Vehicle::new("three axles");
        unit.add_to(&mut vehicle).unwrap();
        let middle = vehicle.bodies.iter().position(|b| b.name == "middle").unwrap();
        let error = scale_axle_load(&vehicle, middle, 1.2, false).unwrap_err();
        assert!(error.to_string().contains("more supports than statics determines"), "{error}");
    }
}
