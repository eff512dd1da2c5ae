//! The powertrain on its mounts in three dimensions (issue 13): rigid-body modes with their
//! kinetic-energy distribution (KED) at the c.g. and in the torque-roll-axis frame, the
//! torque-roll axis, elastic centre and elastic axes of the mount set, static deflection and
//! mount loads, and the forced response to firing-order torque and secondary out-of-balance
//! force (transmitted force per mount, motion at a point).
//!
//! Layer: above [`crate::model::spatial`] and [`crate::linalg`]; `study::powertrain` builds
//! its inputs and `commands::powertrain` renders its results.

pub mod axes;
pub mod excitation;
pub mod modes;
pub mod restraint;
pub mod statics;

pub use axes::{elastic_axes, torque_roll_axis, ElasticAxes, ElasticAxis, TorqueRollAxis};
pub use excitation::{response_sweep, Excitation, ForcedResponse, PointMotion, RpmPoint};
pub use modes::{ked_in_frame, powertrain_modes, PowertrainMode};
pub use restraint::{check_restrained, Unrestrained};
pub use statics::{static_loads, MountLoad, StaticCase};
