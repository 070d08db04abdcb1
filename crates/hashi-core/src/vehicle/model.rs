//! The general linear multibody vehicle: rigid bodies, spring-damper suspensions between body
//! points, tyres (contact elements with the road) and fifth-wheel joints.
//!
//! Positions are in the vehicle frame: x forward (direction of travel), y to the left, both in m,
//! from the vehicle's reference point (the presets put it at the front axle, on the centre line),
//! so a tyre at `x_m` is at road position `X_reference(t) + x_m`.

use super::error::{VehicleError, VehicleResult, require_finite, require_non_negative, require_positive};

/// Standard gravity, m/s^2 (used by the presets and by [`Vehicle::new`]).
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.80665;

/// Tolerance on point positions (m) in the "point on body" checks.
pub const POSITION_TOLERANCE_M: f64 = 1e-6;

/// A rotational freedom (roll or pitch) of a body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Rotation {
    /// The body does not rotate this way (no DOF): its points must then lie on the line of its
    /// centre of gravity in that direction (same y for roll, same x for pitch).
    #[default]
    Absent,
    /// A DOF with the default inertia: the body's mass lumped at its supports (suspensions
    /// under it, its tyres, the kingpin it rests on) in proportion to the static load each
    /// carries. This is the source's convention: J_x = m11 ly1^2, J_y = m11 lx1 lx2 for the body,
    /// m ly^2 for an axle's tramp and m lx3^2 for a tandem's wind-up (eqs. 2.5, 2.21-2.25).
    DefaultInertia,
    /// A DOF with this mass moment of inertia about the centre of gravity, kg m^2 (> 0).
    Inertia(f64),
}

impl Rotation {
    /// Whether the body has this DOF.
    pub fn is_free(self) -> bool {
        !matches!(self, Rotation::Absent)
    }
}

/// The rectangle occupied by a body in plan, m (vehicle frame). Points attached to the body
/// must lie inside it (within [`POSITION_TOLERANCE_M`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    /// Rearmost x, m.
    pub rear_x_m: f64,
    /// Foremost x, m (>= `rear_x_m`).
    pub front_x_m: f64,
    /// Rightmost y, m.
    pub right_y_m: f64,
    /// Leftmost y, m (>= `right_y_m`).
    pub left_y_m: f64,
}

impl Extent {
    /// Whether (x, y) (m) is inside, with [`POSITION_TOLERANCE_M`].
    pub fn contains(&self, x_m: f64, y_m: f64) -> bool {
        let tolerance = POSITION_TOLERANCE_M;
        x_m >= self.rear_x_m - tolerance
            && x_m <= self.front_x_m + tolerance
            && y_m >= self.right_y_m - tolerance
            && y_m <= self.left_y_m + tolerance
    }
}

/// A rigid body: a sprung mass (bounce, roll, pitch), an axle (hop, tramp) or a rigid axle
/// group (hop, tramp, wind-up). A body with tyres is an axle; its motions are named hop, tramp
/// and wind-up instead of bounce, roll and pitch.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name, unique in the vehicle (e.g. "body", "front axle", "rear tandem").
    pub name: String,
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// Longitudinal position of the centre of gravity, m (vehicle frame, forward positive).
    pub x_m: f64,
    /// Lateral position of the centre of gravity, m (left positive).
    pub y_m: f64,
    /// Roll (rotation about x; positive lifts the left side).
    pub roll: Rotation,
    /// Pitch (rotation about y; positive lowers the front).
    pub pitch: Rotation,
    /// Plan extent for the "point on body" check; `None` skips that check.
    pub extent: Option<Extent>,
}

/// A point on a body, m (vehicle frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    /// Index of the body in [`Vehicle::bodies`].
    pub body: usize,
    /// Longitudinal position, m.
    pub x_m: f64,
    /// Lateral position, m.
    pub y_m: f64,
}

/// A vertical linear spring and viscous dashpot in parallel between a point of an upper body
/// and a point of a lower body (e.g. one side of a suspension). Its compression is the upper
/// point's downward displacement relative to the lower point's.
#[derive(Debug, Clone, PartialEq)]
pub struct Suspension {
    /// Name, unique in the vehicle (e.g. "front left").
    pub name: String,
    /// The point on the supported (upper) body.
    pub upper: Attachment,
    /// The point on the supporting (lower) body.
    pub lower: Attachment,
    /// Spring stiffness, N/m (>= 0).
    pub stiffness_n_per_m: f64,
    /// Dashpot coefficient, N s/m (>= 0).
    pub damping_n_s_per_m: f64,
}

/// A tyre: a vertical spring and dashpot between a point of an axle body and the road. One tyre
/// element stands for one wheel position (a single tyre or a dual-tyre set on one side of one
/// axle).
#[derive(Debug, Clone, PartialEq)]
pub struct Tyre {
    /// Name, unique in the vehicle (e.g. "rear left").
    pub name: String,
    /// The axle point above the contact.
    pub attachment: Attachment,
    /// Radial stiffness, N/m (> 0).
    pub stiffness_n_per_m: f64,
    /// Radial damping, N s/m (>= 0).
    pub damping_n_s_per_m: f64,
    /// Contact length along the road for footprint averaging, m (> 0); `None`: point contact.
    pub footprint_length_m: Option<f64>,
    /// Road track it runs on (0 = left, 1 = right on a two-track surface).
    pub track: usize,
}

/// How a fifth wheel couples roll.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointRoll {
    /// The trailer rolls freely about the kingpin.
    #[default]
    Free,
    /// The trailer's roll equals the tractor's (a fifth-wheel plate rigid in roll).
    Locked,
}

/// A fifth wheel: the trailer's kingpin point moves vertically with the tractor's fifth-wheel
/// point (a holonomic constraint; the trailer's bounce DOF is eliminated).
#[derive(Debug, Clone, PartialEq)]
pub struct FifthWheel {
    /// Name, unique in the vehicle.
    pub name: String,
    /// The fifth-wheel point on the tractor (or leading trailer).
    pub tractor: Attachment,
    /// The kingpin point on the trailer.
    pub trailer: Attachment,
    /// Roll coupling.
    pub roll: JointRoll,
}

/// A linear multibody vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Name (e.g. the preset name).
    pub name: String,
    /// Free text: what the vehicle is, its data source and conventions.
    pub description: String,
    /// The rigid bodies.
    pub bodies: Vec<Body>,
    /// The spring-damper elements between bodies.
    pub suspensions: Vec<Suspension>,
    /// The tyres.
    pub tyres: Vec<Tyre>,
    /// Fifth-wheel joints.
    pub joints: Vec<FifthWheel>,
    /// Gravitational acceleration, m/s^2 (> 0).
    pub gravity_m_per_s2: f64,
}

impl Vehicle {
    /// An empty vehicle with standard gravity.
    pub fn new(name: impl Into<String>) -> Vehicle {
        Vehicle {
            name: name.into(),
            description: String::new(),
            bodies: Vec::new(),
            suspensions: Vec::new(),
            tyres: Vec::new(),
            joints: Vec::new(),
            gravity_m_per_s2: STANDARD_GRAVITY_M_PER_S2,
        }
    }

    /// Total mass of the bodies, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|body| body.mass_kg).sum()
    }

    /// Gross weight, N.
    pub fn gross_weight_n(&self) -> f64 {
        self.total_mass_kg() * self.gravity_m_per_s2
    }

    /// Whether body `body` carries tyres (then its motions are hop, tramp, wind-up).
    pub fn is_axle(&self, body: usize) -> bool {
        self.tyres.iter().any(|tyre| tyre.attachment.body == body)
    }

    /// Index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|body| body.name == name)
    }

    /// Checks every value, reference and position. Called by [`Vehicle::assemble`].
    pub fn validate(&self) -> VehicleResult<()> {
        if self.bodies.is_empty() {
            return Err(VehicleError::Empty { vehicle: self.name.clone(), what: "bodies" });
        }
        if self.tyres.is_empty() {
            return Err(VehicleError::Empty { vehicle: self.name.clone(), what: "tyres" });
        }
        require_positive("vehicle", "gravity_m_per_s2", self.gravity_m_per_s2)?;
        check_unique("bodies", self.bodies.iter().map(|b| b.name.as_str()))?;
        check_unique("suspensions", self.suspensions.iter().map(|s| s.name.as_str()))?;
        check_unique("tyres", self.tyres.iter().map(|t| t.name.as_str()))?;
        check_unique("joints", self.joints.iter().map(|j| j.name.as_str()))?;
        for body in &self.bodies {
            let entity = format!("body `{}`", body.name);
            require_positive(&entity, "mass_kg", body.mass_kg)?;
            require_finite(&entity, "x_m", body.x_m)?;
            require_finite(&entity, "y_m", body.y_m)?;
            for (rotation, field) in [(body.roll, "roll_inertia_kg_m2"), (body.pitch, "pitch_inertia_kg_m2")] {
                if let Rotation::Inertia(value) = rotation {
                    require_positive(&entity, field, value)?;
                }
            }
            if let Some(extent) = body.extent {
                for (field, value) in [
                    ("extent.rear_x_m", extent.rear_x_m),
                    ("extent.front_x_m", extent.front_x_m),
                    ("extent.right_y_m", extent.right_y_m),
                    ("extent.left_y_m", extent.left_y_m),
                ] {
                    require_finite(&entity, field, value)?;
                }
                if extent.front_x_m < extent.rear_x_m {
                    return Err(VehicleError::InvalidValue {
                        entity,
                        field: "extent.front_x_m",
                        value: extent.front_x_m,
                        reason: "must not be behind extent.rear_x_m",
                    });
                }
                if extent.left_y_m < extent.right_y_m {
                    return Err(VehicleError::InvalidValue {
                        entity,
                        field: "extent.left_y_m",
                        value: extent.left_y_m,
                        reason: "must not be right of extent.right_y_m",
                    });
                }
                if !extent.contains(body.x_m, body.y_m) {
                    return Err(VehicleError::PointOutsideBody {
                        entity: entity.clone(),
                        body: body.name.clone(),
                        x_m: body.x_m,
                        y_m: body.y_m,
                        reason: "the centre of gravity is outside the body's extent".to_string(),
                    });
                }
            }
        }
        for suspension in &self.suspensions {
            let entity = format!("suspension `{}`", suspension.name);
            require_non_negative(&entity, "stiffness_n_per_m", suspension.stiffness_n_per_m)?;
            require_non_negative(&entity, "damping_n_s_per_m", suspension.damping_n_s_per_m)?;
            self.check_attachment(&entity, "upper", &suspension.upper)?;
            self.check_attachment(&entity, "lower", &suspension.lower)?;
            if suspension.upper.body == suspension.lower.body {
                return Err(VehicleError::InvalidValue {
                    entity,
                    field: "lower.body",
                    value: suspension.lower.body as f64,
                    reason: "must differ from upper.body",
                });
            }
        }
        for tyre in &self.tyres {
            let entity = format!("tyre `{}`", tyre.name);
            require_positive(&entity, "stiffness_n_per_m", tyre.stiffness_n_per_m)?;
            require_non_negative(&entity, "damping_n_s_per_m", tyre.damping_n_s_per_m)?;
            if let Some(length) = tyre.footprint_length_m {
                require_positive(&entity, "footprint_length_m", length)?;
            }
            self.check_attachment(&entity, "attachment", &tyre.attachment)?;
        }
        let mut trailers = Vec::new();
        for joint in &self.joints {
            let entity = format!("joint `{}`", joint.name);
            self.check_attachment(&entity, "tractor", &joint.tractor)?;
            self.check_attachment(&entity, "trailer", &joint.trailer)?;
            if joint.tractor.body == joint.trailer.body {
                return Err(VehicleError::InvalidJoint {
                    joint: joint.name.clone(),
                    reason: "tractor and trailer are the same body".to_string(),
                });
            }
            if trailers.contains(&joint.trailer.body) {
                return Err(VehicleError::InvalidJoint {
                    joint: joint.name.clone(),
                    reason: format!("body `{}` already rests on another joint", self.bodies[joint.trailer.body].name),
                });
            }
            trailers.push(joint.trailer.body);
            if joint.roll == JointRoll::Locked
                && !(self.bodies[joint.tractor.body].roll.is_free() && self.bodies[joint.trailer.body].roll.is_free())
            {
                return Err(VehicleError::InvalidJoint {
                    joint: joint.name.clone(),
                    reason: "locked roll needs a roll freedom on both bodies".to_string(),
                });
            }
        }
        Ok(())
    }

    /// Checks that an attachment refers to an existing body and lies on it.
    fn check_attachment(&self, entity: &str, field: &'static str, attachment: &Attachment) -> VehicleResult<()> {
        let Some(body) = self.bodies.get(attachment.body) else {
            return Err(VehicleError::UnknownBody {
                entity: entity.to_string(),
                field,
                body: attachment.body,
                body_count: self.bodies.len(),
            });
        };
        require_finite(entity, "x_m", attachment.x_m)?;
        require_finite(entity, "y_m", attachment.y_m)?;
        let outside = |reason: String| VehicleError::PointOutsideBody {
            entity: entity.to_string(),
            body: body.name.clone(),
            x_m: attachment.x_m,
            y_m: attachment.y_m,
            reason,
        };
        if let Some(extent) = body.extent
            && !extent.contains(attachment.x_m, attachment.y_m)
        {
            return Err(outside(format!(
                "the body spans x in [{}, {}] m and y in [{}, {}] m",
                extent.rear_x_m, extent.front_x_m, extent.right_y_m, extent.left_y_m
            )));
        }
        if !body.pitch.is_free() && (attachment.x_m - body.x_m).abs() > POSITION_TOLERANCE_M {
            return Err(outside(format!(
                "the body has no pitch freedom, so its points must be at its x = {} m",
                body.x_m
            )));
        }
        if !body.roll.is_free() && (attachment.y_m - body.y_m).abs() > POSITION_TOLERANCE_M {
            return Err(outside(format!(
                "the body has no roll freedom, so its points must be at its y = {} m",
                body.y_m
            )));
        }
        Ok(())
    }
}

fn check_unique<'a>(kind: &'static str, names: impl Iterator<Item = &'a str>) -> VehicleResult<()> {
    let mut seen: Vec<&str> = Vec::new();
    for name in names {
        if seen.contains(&name) {
            return Err(VehicleError::DuplicateName { kind, name: name.to_string() });
        }
        seen.push(name);
    }
    Ok(())
}
