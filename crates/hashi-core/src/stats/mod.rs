//! Statistics for the probabilistic assessment of impact factors. For now: the design codes'
//! impact factors.

mod code_impact;

pub use code_impact::{
    DesignCode, LrfdComponent, aashto_lrfd_dynamic_load_allowance, code_impact_factor, eurocode_expansion_joint_factor,
};
