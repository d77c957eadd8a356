//! **railwear** — railway wheel and rail wear prediction for whole fleets.
//!
//! The layers, each importing only the ones below it (never back up):
//! - the command line (`src/cli`, the `railwear` binary);
//! - [`export`] (Parquet and CSV tables, a shard's partitions and their
//!   merge), [`plot`] (figures of the exports) and [`validate`] (every
//!   model against its published number);
//! - [`fleet`]: fleet inputs, routes, limits, the wear loop, the forecast,
//!   shards, checkpoints, scenarios;
//! - [`backend`]: the `Backend` trait, the CPU (rayon, f64, the reference)
//!   and GPU (wgpu) backends, the fallback between them;
//! - [`kernels`]: one folder per GPU kernel (its records, its CPU twin of
//!   the same name, its host side), the registry, the generated WGSL
//!   prelude, and the GPU context below them ([`kernels::context`]);
//! - the physics, which imports neither `backend` nor `kernels`:
//!   [`stability`] and [`pass`] (curving passes) on [`wear`] (wear laws,
//!   their distribution), [`contact`] (geometry, tables, Hertz, Kalker,
//!   creep laws, FASTSIM), [`vehicle`], [`track`] and [`profile`];
//! - the base: [`error`], [`files`] (atomic writes), [`csv`] and
//!   [`parquet_rows`] (the one Parquet reader).
//!
//! Units are SI inside the engine (m, N, s, rad, Pa); millimetres appear
//! only in profile files and reports. The source papers are cited by key
//! (`melnik-2020`, `lubricants-2022`, …); `docs/references.md` has the
//! full entries.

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
