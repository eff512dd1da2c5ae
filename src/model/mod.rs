//! The lumped network and its assembly into M, K, H, C(ω).
//!
//! A [`Network`] is what a study describes (bodies, connectors, damping cases); a [`Model`]
//! is its assembled matrix form with named DOFs. Analyses take a `Model`; the optimiser
//! changes a `Network` and re-assembles.
//!
//! Layer: above the ground ([`crate::units`], [`crate::linalg`]); everything else builds on
//! it, and it imports none of them.

pub mod assembly;
pub mod check;
pub mod flexible;
pub mod network;
pub mod nonlinear;
pub mod probe;
pub mod spatial;

pub use assembly::{CaseDamping, Dof, DofKind, Model, SeriesDamper};
pub use check::{check_restrained, SingularModel};
pub use flexible::{Beam, BeamElement, BendingMode, MassForm, ModalBody, ModeShape};
pub use network::{
    Attachment, Body, BodyKind, Connector, DampingCase, FlexibleBody, LowFrequencyRate, Network,
    RateSchedule,
};
pub use probe::{
    body_end, ground_sign, response_unit, response_unit_under, ConnectorSet, GroundInput, Load,
    LoadCase, LoadPoint, Probe, ProbeTarget, Quantity, RoadInput,
};
