//! The traffic of a transit: linear vehicles as the solver sees them, and how each one moves
//! (start position, direction, speed profile, lateral path).

use nalgebra::{DMatrix, DVector};

use crate::vehicle::AssembledVehicle;

/// A tyre as the transit sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitTyre {
    /// g_j: the upward displacement (m) of the axle point above the tyre is g_jᵀ q.
    pub displacement_map: DVector<f64>,
    /// k_j (N/m).
    pub stiffness: f64,
    /// c_j (N s/m).
    pub damping: f64,
    /// Static wheel load W_j (N, compression positive).
    pub static_load: f64,
    /// Position ahead of the vehicle's reference point, in the vehicle's direction of travel (m).
    pub longitudinal_position: f64,
    /// Offset to the left of the vehicle's centre line, seen in its direction of travel (m).
    pub lateral_position: f64,
    /// Road track (0 = left, 1 = right, of the vehicle).
    pub track: usize,
}

/// A linear vehicle: M_v, C_v, K_v (suspension only, DOFs from static equilibrium, up
/// positive) and its tyres. A vehicle with no DOFs and tyres of zero stiffness is a set of
/// moving constant forces W_j.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitVehicle {
    /// Mass matrix (kg, kg m²).
    pub mass: DMatrix<f64>,
    /// Damping matrix.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: DMatrix<f64>,
    /// Tyres.
    pub tyres: Vec<TransitTyre>,
}

impl TransitVehicle {
    /// A constant force `load` (N, downward) moving with no vehicle dynamics.
    pub fn moving_force(load: f64) -> TransitVehicle {
        TransitVehicle {
            mass: DMatrix::zeros(0, 0),
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            tyres: vec![TransitTyre {
                displacement_map: DVector::zeros(0),
                stiffness: 0.0,
                damping: 0.0,
                static_load: load,
                longitudinal_position: 0.0,
                lateral_position: 0.0,
                track: 0,
            }],
        }
    }

    /// One mass `mass` (kg) on a tyre of stiffness (N/m) and damping (N s/m), static load
    /// m g with g = 9.80665 m/s².
    pub fn sprung_mass(mass: f64, stiffness: f64, damping: f64) -> TransitVehicle {
        TransitVehicle {
            mass: DMatrix::from_element(1, 1, mass),
            damping: DMatrix::zeros(1, 1),
            stiffness: DMatrix::zeros(1, 1),
            tyres: vec![TransitTyre {
                displacement_map: DVector::from_element(1, 1.0),
                stiffness,
                damping,
                static_load: mass * crate::vehicle::STANDARD_GRAVITY_M_PER_S2,
                longitudinal_position: 0.0,
                lateral_position: 0.0,
                track: 0,
            }],
        }
    }

    /// The transit view of an assembled multibody vehicle (same DOFs, matrices and tyres;
    /// tyre positions relative to the vehicle's reference point). Footprint lengths are not
    /// used by the transit: tyres are point contacts on the deck.
    pub fn from_assembled(vehicle: &AssembledVehicle) -> TransitVehicle {
        TransitVehicle {
            mass: vehicle.mass.clone(),
            damping: vehicle.damping.clone(),
            stiffness: vehicle.stiffness.clone(),
            tyres: vehicle
                .tyres
                .iter()
                .map(|tyre| TransitTyre {
                    displacement_map: tyre.displacement_map.clone(),
                    stiffness: tyre.stiffness_n_per_m,
                    damping: tyre.damping_n_s_per_m,
                    static_load: tyre.static_load_n,
                    longitudinal_position: tyre.x_m,
                    lateral_position: tyre.y_m,
                    track: tyre.track,
                })
                .collect(),
        }
    }

    /// Number of DOFs.
    pub fn dof_count(&self) -> usize {
        self.mass.nrows()
    }

    /// Distance (m) from the foremost to the rearmost tyre, along the vehicle.
    pub fn length(&self) -> f64 {
        let (front, rear) = self.tyre_extent();
        front - rear
    }

    /// Longitudinal positions (m) of the foremost and rearmost tyres relative to the reference
    /// point; (0, 0) without tyres.
    pub fn tyre_extent(&self) -> (f64, f64) {
        if self.tyres.is_empty() {
            return (0.0, 0.0);
        }
        let front = self.tyres.iter().map(|t| t.longitudinal_position).fold(f64::NEG_INFINITY, f64::max);
        let rear = self.tyres.iter().map(|t| t.longitudinal_position).fold(f64::INFINITY, f64::min);
        (front, rear)
    }
}

/// How a vehicle's speed (m/s, never negative) varies with time from t = 0.
#[derive(Clone, Debug, PartialEq)]
pub enum SpeedProfile {
    /// A constant speed (m/s).
    Constant(f64),
    /// Speed v₀ + a t (m/s, m/s²), held at zero once the vehicle has stopped.
    ConstantAcceleration {
        /// v₀ (m/s).
        initial_speed: f64,
        /// a (m/s², negative for braking).
        acceleration: f64,
    },
    /// Speed interpolated linearly in a table of (time s, speed m/s), times increasing from
    /// t = 0; held at the first value before and at the last value after the table.
    Table(Vec<(f64, f64)>),
}

impl SpeedProfile {
    /// Speed (m/s) at time t (s).
    pub fn speed(&self, time: f64) -> f64 {
        match self {
            SpeedProfile::Constant(speed) => *speed,
            SpeedProfile::ConstantAcceleration { initial_speed, acceleration } => {
                (initial_speed + acceleration * time).max(0.0)
            }
            SpeedProfile::Table(table) => {
                let Some(&(first_time, first_speed)) = table.first() else {
                    return 0.0;
                };
                if time <= first_time {
                    return first_speed;
                }
                for pair in table.windows(2) {
                    let ((t0, v0), (t1, v1)) = (pair[0], pair[1]);
                    if time <= t1 {
                        return v0 + (v1 - v0) * (time - t0) / (t1 - t0);
                    }
                }
                table[table.len() - 1].1
            }
        }
    }

    /// Distance travelled (m) from t = 0 to t (s), exact for each profile.
    pub fn distance(&self, time: f64) -> f64 {
        match self {
            SpeedProfile::Constant(speed) => speed * time,
            SpeedProfile::ConstantAcceleration { initial_speed, acceleration } => {
                let stop = if *acceleration < 0.0 { -initial_speed / acceleration } else { f64::INFINITY };
                let t = time.min(stop);
                initial_speed * t + 0.5 * acceleration * t * t
            }
            SpeedProfile::Table(table) => {
                let Some(&(first_time, first_speed)) = table.first() else {
                    return 0.0;
                };
                let mut distance = first_speed * time.min(first_time).max(0.0);
                for pair in table.windows(2) {
                    let ((t0, v0), (t1, v1)) = (pair[0], pair[1]);
                    if time <= t0 {
                        return distance;
                    }
                    let end = time.min(t1);
                    let v_end = v0 + (v1 - v0) * (end - t0) / (t1 - t0);
                    distance += 0.5 * (v0 + v_end) * (end - t0);
                }
                let (last_time, last_speed) = table[table.len() - 1];
                distance + last_speed * (time - last_time).max(0.0)
            }
        }
    }

    /// The earliest time (s) at which the distance travelled reaches `distance` (m), or `None`
    /// if it never does (the vehicle stops first).
    pub fn time_to_travel(&self, distance: f64) -> Option<f64> {
        if distance <= 0.0 {
            return Some(0.0);
        }
        let mut upper = 1.0;
        while self.distance(upper) < distance {
            upper *= 2.0;
            if upper > 1e7 {
                return None;
            }
        }
        let mut lower = 0.0;
        for _ in 0..200 {
            let middle = 0.5 * (lower + upper);
            if self.distance(middle) < distance {
                lower = middle;
            } else {
                upper = middle;
            }
            if upper - lower <= 1e-12 * upper {
                break;
            }
        }
        Some(upper)
    }
}

/// The direction in which a vehicle travels along the bridge axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Along +x (lane 1 in the project's axes).
    Increasing,
    /// Along −x: the vehicle's forward axis is −x and its left is −y.
    Decreasing,
}

impl Direction {
    /// +1 or −1.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Increasing => 1.0,
            Direction::Decreasing => -1.0,
        }
    }
}

/// A vehicle in the traffic: where it is at t = 0 and how it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Traveller {
    /// The vehicle.
    pub vehicle: TransitVehicle,
    /// x (m, global) of the vehicle's reference point at t = 0.
    pub start_position: f64,
    /// Its speed profile.
    pub speed: SpeedProfile,
    /// Its direction of travel.
    pub direction: Direction,
    /// y (m, global, left of +x positive) of the vehicle's centre line.
    pub lateral_offset: f64,
}

impl Traveller {
    /// A vehicle at constant `speed` (m/s) along +x, its reference point at `start_position`
    /// (m) at t = 0 and its centre line at y = `lateral_offset` (m).
    pub fn constant(vehicle: TransitVehicle, start_position: f64, speed: f64, lateral_offset: f64) -> Traveller {
        Traveller {
            vehicle,
            start_position,
            speed: SpeedProfile::Constant(speed),
            direction: Direction::Increasing,
            lateral_offset,
        }
    }

    /// x (m) of the reference point at time t (s).
    pub fn reference_position(&self, time: f64) -> f64 {
        self.start_position + self.direction.sign() * self.speed.distance(time)
    }

    /// dx/dt (m/s) of the vehicle at time t: its speed, signed by the direction.
    pub fn velocity(&self, time: f64) -> f64 {
        self.direction.sign() * self.speed.speed(time)
    }

    /// Global (x, y) (m) of tyre `tyre` at time t (s).
    pub fn tyre_position(&self, tyre: &TransitTyre, time: f64) -> (f64, f64) {
        self.point_position(tyre.longitudinal_position, tyre.lateral_position, time)
    }

    /// Global (x, y) (m) at time t (s) of the vehicle's point `longitudinal` ahead of its
    /// reference point and `lateral` left of its centre line (m, vehicle frame), e.g. a body's
    /// centre of gravity.
    pub fn point_position(&self, longitudinal: f64, lateral: f64, time: f64) -> (f64, f64) {
        let sign = self.direction.sign();
        (self.reference_position(time) + sign * longitudinal, self.lateral_offset + sign * lateral)
    }

    /// The time (s) at which the vehicle's foremost tyre reaches the near end of the x range
    /// `extent` (m) in its direction of travel (0 if it is there or past it at t = 0), or `None`
    /// if it stops before.
    pub fn time_to_enter(&self, extent: (f64, f64)) -> Option<f64> {
        let front = self.vehicle.tyre_extent().0;
        let distance = match self.direction {
            Direction::Increasing => extent.0 - (self.start_position + front),
            Direction::Decreasing => (self.start_position - front) - extent.1,
        };
        self.speed.time_to_travel(distance)
    }

    /// The time (s) at which the vehicle's rearmost tyre has passed the far end of the x range
    /// `extent` (m) in its direction of travel, or `None` if it stops before.
    pub fn time_to_clear(&self, extent: (f64, f64)) -> Option<f64> {
        let rear = self.vehicle.tyre_extent().1;
        let distance = match self.direction {
            Direction::Increasing => extent.1 - (self.start_position + rear),
            Direction::Decreasing => (self.start_position - rear) - extent.0,
        };
        self.speed.time_to_travel(distance)
    }
}

/// The source's critical headway L_cr = n v T_i (m): the spacing at which a following vehicle
/// at speed v (m/s) arrives n periods T_i (s) of bridge mode i after the leading one, so that
/// both excite that mode in phase.
pub fn critical_headway(periods: f64, speed: f64, period: f64) -> f64 {
    periods * speed * period
}
