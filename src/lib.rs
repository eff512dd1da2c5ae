//! `shake`: pitch-plane vehicle vibration models, natural frequencies, transfer mobilities and
//! engine-mount optimisation, after the 1968 Hillman Minx thesis (Girling / University of Aston).
//!
//! # Layers
//!
//! Data flows one way. Each layer may use the ones below it and never one above; a test
//! (`tests/architecture.rs`) reads every `crate::…` path in `src/` and fails on an upward
//! import or a circle between files:
//!
//! ```text
//! main.rs      the binary: parse arguments (clap), call a command, map errors to exit codes
//!    │
//! commands     one job per command: run → typed result → render (CSV, SVG, report.md)
//!    │
//! study        the file format: TOML → validated Study; builds the inputs of the layers below
//!    │
//! optimise     design space, measures, solvers (SLP, Nelder–Mead, swarm, grid), sweeps, fronts
//!    │
//! analysis     modes, frequency response, peaks, decoupled estimates, transients, comfort
//!    │
//! model        lumped network → M, K, C(ω), H; loads and probes
//!    │
//! ground       units, linalg, record (CSV records), report (CSV, SVG, markdown primitives)
//! ```
//!
//! In words: ground (`units`, `linalg`, `record`, `report`) ← `model` ← `analysis` ← `optimise` ← `study` ← `commands` ← `main.rs`.
//!
//! # A first run
//!
//! A study from text, its undamped modes and one transfer mobility:
//!
//! ```
//! use std::path::Path;
//! use shake::analysis::frf::FrfEngine;
//! use shake::analysis::modes::undamped_modes;
//! use shake::study::Study;
//!
//! let study = Study::from_str(Path::new("corner.toml"), r#"
//!     [study]
//!     name = "one corner (A.3)"
//!     units = "imperial"
//!     [[bodies]]
//!     name = "body"
//!     kind = "point"
//!     mass = 1.01
//!     [[bodies]]
//!     name = "axle"
//!     kind = "point"
//!     mass = 0.133
//!     [[connectors]]
//!     name = "suspension"
//!     from = "body"
//!     to = "axle"
//!     stiffness = 100
//!     damping = 5
//!     [[connectors]]
//!     name = "tyre"
//!     from = "axle"
//!     to = "ground"
//!     stiffness = 1000
//!     [excitation]
//!     force = 1000
//!     body = "axle"
//!     [[outputs]]
//!     name = "body_z"
//!     body = "body"
//!     quantity = "acceleration"
//!     [frequency]
//!     grid = "thesis"
//! "#)?;
//! let model = study.model();
//! let modes = undamped_modes(&model).ok_or("a free DOF")?;
//! assert_eq!(modes.len(), 2);
//! assert!(modes[0].frequency_hz < modes[1].frequency_hz);
//!
//! let load = model.unit_load_vector(&study.network, study.load.at);
//! let engine = FrfEngine::new(&model, &study.network, &study.cases[0], &load, &study.outputs);
//! let body = engine.sweep(&[1.0, 10.0])?; // (in/s²)/lbf at 1 and 10 Hz
//! assert!(body[0][0].norm() > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod analysis;
pub mod commands;
pub mod linalg;
pub mod model;
pub mod optimise;
pub mod record;
pub mod report;
pub mod study;
pub mod units;
