//! Rigid bodies in three dimensions on mounts with a 3×3 local stiffness: the powertrain
//! model of issue 13.
//!
//! A [`SpatialSystem`] holds rigid bodies with six DOFs each (x, y, z, roll, pitch, yaw of the
//! c.g., small rotations) and mounts, each with a position, an orientation of its principal
//! axes and three principal rates with viscous damping and a loss factor, from a body to
//! ground or to another body. Assembly gives M, K, C and H in the same form as the
//! pitch-plane [`crate::model::Model`], so the same generalised symmetric eigen-solve
//! ([`crate::linalg::generalised_symmetric_eigen`]) serves both.
//!
//! Why a separate room and not a generalised [`crate::model::Network`]: the pitch-plane network
//! is shared by every shipped study and by the load-case work going on beside this; keeping
//! the six-DOF bodies here leaves its numbers bit for bit as they were, and the pitch plane
//! stays a special case by test (`tests/powertrain_pitch_plane.rs`: the spatial model restricted
//! to z and pitch gives A.2.3's engine frequencies).
//!
//! # Conventions
//!
//! * Axes: right-handed, x forward, y left, z up (ISO 8855). Rotations are small, about the
//!   global axes through the body's c.g.: roll about x, pitch about y, yaw about z.
//! * Inertia tensor about the c.g. with **positive products**: I_xy = ∫ x y dm and so on, and
//!   the tensor is `[[I_xx, −I_xy, −I_xz], [−I_xy, I_yy, −I_yz], [−I_xz, −I_yz, I_zz]]`
//!   (a point mass m at (a, b, 0) gives I_xy = m a b and tensor entry (x, y) = −m a b; see
//!   [`Inertia::tensor`] and its test).
//! * A mount's orientation is a rotation R whose columns are its principal axes u, v, w in
//!   global coordinates; its stiffness in global axes is R diag(k_u, k_v, k_w) Rᵀ. From Euler
//!   angles R = R_z(yaw) R_y(pitch) R_x(roll) (intrinsic z–y′–x″).

mod assembly;
mod body;
mod mount;

pub use assembly::{SpatialModel, SpatialSystem};
pub use body::{Direction, Inertia, RigidBody};
pub use mount::{Mount, MountEnd, Orientation, OrientationError};
