//! A builder for the common case: trucks made of one sprung body on axle groups (single axles,
//! tandems, tridems), and tractor-semitrailers joined at a fifth wheel.
//!
//! Spring convention (the same as the presets and the vehicle files): a suspension value is for
//! one side of one axle group (one spring-damper per side), a tyre value is for one wheel
//! position (one side of one axle: a single tyre or a dual-tyre set). These are the
//! coefficients of the individual terms of the source's energy sums (2.6)-(2.7).

use super::error::{VehicleError, VehicleResult};
use super::model::{Attachment, Body, Extent, FifthWheel, JointRoll, Rotation, Suspension, Tyre, Vehicle};

/// An axle group under a sprung body: one axle (hop, tramp) or several rigidly linked axles
/// (a tandem or tridem: hop, tramp, wind-up). Its suspension acts at the group's centre.
#[derive(Debug, Clone, PartialEq)]
pub struct AxleGroup {
    /// Name (e.g. "front axle", "rear tandem").
    pub name: String,
    /// Unsprung mass of the whole group, kg.
    pub mass_kg: f64,
    /// Longitudinal position of each axle, m (vehicle frame, forward positive).
    pub axle_x_m: Vec<f64>,
    /// Half the track width of the tyres (centre of a dual set), m.
    pub half_tread_m: f64,
    /// Half the lateral spacing of the suspension springs at the sprung body, m (the source's
    /// ly1). At the axle the spring acts above the tyres (the source's eq. 2.8).
    pub suspension_half_spacing_m: f64,
    /// Suspension stiffness per side, N/m.
    pub suspension_stiffness_n_per_m: f64,
    /// Suspension damping of the left and right sides, N s/m.
    pub suspension_damping_n_s_per_m: [f64; 2],
    /// Tyre stiffness per wheel position (one side of one axle), N/m.
    pub tyre_stiffness_n_per_m: f64,
    /// Tyre damping per wheel position, N s/m.
    pub tyre_damping_n_s_per_m: f64,
    /// Tramp (roll) inertia, kg m^2; `None`: the default (mass lumped at the tyres).
    pub roll_inertia_kg_m2: Option<f64>,
    /// Wind-up (pitch) inertia of a group of several axles, kg m^2; `None`: the default.
    pub pitch_inertia_kg_m2: Option<f64>,
    /// Tyre contact length, m; `None`: point contact.
    pub footprint_length_m: Option<f64>,
}

impl AxleGroup {
    /// Longitudinal position of the group's centre (mean axle position), m.
    pub fn centre_x_m(&self) -> f64 {
        self.axle_x_m.iter().sum::<f64>() / self.axle_x_m.len().max(1) as f64
    }
}

/// A sprung body on axle groups.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidUnit {
    /// Name of the sprung body (e.g. "body", "tractor", "trailer").
    pub body_name: String,
    /// Sprung mass, kg.
    pub mass_kg: f64,
    /// Longitudinal position of its centre of gravity, m.
    pub x_m: f64,
    /// Roll inertia, kg m^2; `None`: the source's default (m ly1^2 for symmetric supports).
    pub roll_inertia_kg_m2: Option<f64>,
    /// Pitch inertia, kg m^2; `None`: the source's default (m lx1 lx2 on two supports).
    pub pitch_inertia_kg_m2: Option<f64>,
    /// The axle groups, front first.
    pub axle_groups: Vec<AxleGroup>,
}

fn rotation(inertia: Option<f64>) -> Rotation {
    inertia.map_or(Rotation::DefaultInertia, Rotation::Inertia)
}

impl RigidUnit {
    /// Adds the unit's bodies, suspensions and tyres to `vehicle`; returns the sprung body's index.
    pub fn add_to(&self, vehicle: &mut Vehicle) -> VehicleResult<usize> {
        let body = vehicle.bodies.len();
        vehicle.bodies.push(Body {
            name: self.body_name.clone(),
            mass_kg: self.mass_kg,
            x_m: self.x_m,
            y_m: 0.0,
            roll: rotation(self.roll_inertia_kg_m2),
            pitch: rotation(self.pitch_inertia_kg_m2),
            extent: None,
        });
        for group in &self.axle_groups {
            if group.axle_x_m.is_empty() {
                return Err(VehicleError::InvalidValue {
                    entity: format!("axle group `{}`", group.name),
                    field: "axle_x_m",
                    value: 0.0,
                    reason: "needs at least one axle",
                });
            }
            let axle = vehicle.bodies.len();
            let centre = group.centre_x_m();
            let front = group.axle_x_m.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b));
            let rear = group.axle_x_m.iter().fold(f64::INFINITY, |a, b| a.min(*b));
            let several = group.axle_x_m.len() > 1;
            vehicle.bodies.push(Body {
                name: group.name.clone(),
                mass_kg: group.mass_kg,
                x_m: centre,
                y_m: 0.0,
                roll: rotation(group.roll_inertia_kg_m2),
                pitch: if several { rotation(group.pitch_inertia_kg_m2) } else { Rotation::Absent },
                extent: Some(Extent {
                    rear_x_m: rear,
                    front_x_m: front,
                    right_y_m: -group.half_tread_m,
                    left_y_m: group.half_tread_m,
                }),
            });
            for (side, sign, label) in [(0, 1.0, "left"), (1, -1.0, "right")] {
                vehicle.suspensions.push(Suspension {
                    name: format!("{} {label}", group.name),
                    upper: Attachment { body, x_m: centre, y_m: sign * group.suspension_half_spacing_m },
                    lower: Attachment { body: axle, x_m: centre, y_m: sign * group.half_tread_m },
                    stiffness_n_per_m: group.suspension_stiffness_n_per_m,
                    damping_n_s_per_m: group.suspension_damping_n_s_per_m[side],
                });
            }
            for (index, x_m) in group.axle_x_m.iter().enumerate() {
                for (track, sign, label) in [(0, 1.0, "left"), (1, -1.0, "right")] {
                    let name = if several {
                        format!("{} axle {} {label}", group.name, index + 1)
                    } else {
                        format!("{} {label}", group.name)
                    };
                    vehicle.tyres.push(Tyre {
                        name,
                        attachment: Attachment { body: axle, x_m: *x_m, y_m: sign * group.half_tread_m },
                        stiffness_n_per_m: group.tyre_stiffness_n_per_m,
                        damping_n_s_per_m: group.tyre_damping_n_s_per_m,
                        footprint_length_m: group.footprint_length_m,
                        track,
                    });
                }
            }
        }
        Ok(body)
    }

    /// A vehicle made of this unit alone.
    pub fn build(&self, name: &str, description: &str) -> VehicleResult<Vehicle> {
        let mut vehicle = Vehicle::new(name);
        vehicle.description = description.to_string();
        self.add_to(&mut vehicle)?;
        vehicle.validate()?;
        Ok(vehicle)
    }
}

/// A tractor and a semitrailer joined at a fifth wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct TractorSemitrailer {
    /// The tractor (its axle groups carry it and the kingpin load).
    pub tractor: RigidUnit,
    /// The semitrailer (its axle groups are the rear ones; its front rests on the kingpin).
    pub trailer: RigidUnit,
    /// Longitudinal position of the fifth wheel (kingpin), m.
    pub fifth_wheel_x_m: f64,
    /// Roll coupling at the fifth wheel.
    pub roll: JointRoll,
}

impl TractorSemitrailer {
    /// Builds the vehicle.
    pub fn build(&self, name: &str, description: &str) -> VehicleResult<Vehicle> {
        let mut vehicle = Vehicle::new(name);
        vehicle.description = description.to_string();
        let tractor = self.tractor.add_to(&mut vehicle)?;
        let trailer = self.trailer.add_to(&mut vehicle)?;
        vehicle.joints.push(FifthWheel {
            name: "fifth wheel".to_string(),
            tractor: Attachment { body: tractor, x_m: self.fifth_wheel_x_m, y_m: 0.0 },
            trailer: Attachment { body: trailer, x_m: self.fifth_wheel_x_m, y_m: 0.0 },
            roll: self.roll,
        });
        vehicle.validate()?;
        Ok(vehicle)
    }
}
