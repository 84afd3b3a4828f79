//! Contacts, grasps, tangent frames and primitive wrenches (paper Section II, eq. 1–9):
//! the core's [`graspforce_core::grasp`], and the grasp file reader ([`GraspFile`]).

pub use graspforce_core::grasp::*;

mod file;

pub use file::{GraspFile, MAX_GRASP_BYTES};

#[cfg(test)]
mod core_tests;
