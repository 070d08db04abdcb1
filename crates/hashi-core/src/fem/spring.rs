//! The six-direction spring link: [k, −k; −k, k] per direction (the standard two-node spring;
//! the source's eq. 2.3 is lost), rotated from its own axes to global ones.

use super::beam::{Matrix12, beam_rotation, expand_rotation};
use super::model::{SpringAxes, SpringLink};

/// Global stiffness (12 × 12, node A DOFs then node B DOFs) of a spring link. `None` if its
/// local axes are degenerate (ruled out by [`super::Model::validate`]).
pub fn spring_global_stiffness(spring: &SpringLink) -> Option<Matrix12> {
    let mut local = Matrix12::zeros();
    for (direction, stiffness) in spring.stiffness.iter().enumerate() {
        local[(direction, direction)] = *stiffness;
        local[(direction + 6, direction + 6)] = *stiffness;
        local[(direction, direction + 6)] = -*stiffness;
        local[(direction + 6, direction)] = -*stiffness;
    }
    match spring.axes {
        SpringAxes::Global => Some(local),
        SpringAxes::Local { x_axis, orientation } => {
            let rotation = beam_rotation(&[[0.0; 3], x_axis], orientation)?;
            let t = expand_rotation(&rotation);
            Some(t.transpose() * local * t)
        }
    }
}
