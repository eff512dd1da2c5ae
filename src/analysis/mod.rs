//! Analyses of an assembled model: modes, frequency response with refined peaks, and the
//! thesis's decoupled estimates; time-domain runs (transient, integrate, road) and the
//! identification of transfer mobilities from records (spectra, identify); equivalent linear damper
//! rates and ride-comfort criteria.
//!
//! Layer: above [`crate::model`] (which it reads, never changes) and [`crate::linalg`],
//! below `optimise`. It knows no study files: whatever a study adds (its cases, its
//! runs) is assembled by `study` or `commands` and handed down.

pub mod band_edge;
pub mod comfort;
pub mod decoupled;
pub mod den_hartog;
pub mod frf;
pub mod identify;
pub mod integrate;
pub mod linearise;
pub mod modes;
pub mod peak_damping;
pub mod peaks;
pub mod powertrain;
pub mod road;
pub mod sag;
pub mod shake;
pub mod spectra;
pub mod transient;
