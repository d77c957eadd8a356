//! **railwear** — railway wheel and rail wear prediction for whole fleets.
//!
//! The pipeline, stage by stage (each a module):
//! - [`profile`]: wheel and rail profiles (S1002, 60E1/54E1, measured CSV),
//!   their splines and the workshop measurement Sd, Sh, qR;
//! - [`contact`]: contact geometry and tables, equivalent conicity, Hertz,
//!   Kalker, saturated creep-force laws and FASTSIM.
//!
//! Units are SI inside the engine (m, N, s, rad, Pa); millimetres appear
//! only in profile files and reports.

pub mod backend;
pub mod contact;
pub mod csv;
pub mod error;
pub mod export;
pub mod files;
pub mod fleet;
pub mod kernels;
pub mod parquet_rows;
pub mod pass;
pub mod plot;
pub mod profile;
pub mod stability;
pub mod track;
pub mod validate;
pub mod vehicle;
pub mod wear;

pub use error::{Error, Result};

/// Standard gravity [m/s²].
pub const GRAVITY: f64 = 9.81;
