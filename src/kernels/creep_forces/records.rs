//! The records of the `creep_forces` kernel (`shaders/shared/creep_records.wgsl`)
//! and the creep laws it shares with `integrate_pass`.

// bytemuck's derives expand to `unsafe impl Pod`: the one place the crate allows unsafe code.
#![allow(unsafe_code)]

use bytemuck::{Pod, Zeroable};

/// The WGSL records shared by the creep-force kernel and the host.
pub const CREEP_RECORDS_WGSL: &str = include_str!("../../../shaders/shared/creep_records.wgsl");
/// The creep-force kernel (needs [`PATCH_WGSL`] and [`CREEP_RECORDS_WGSL`] before it).
pub const CREEP_WGSL: &str = include_str!("../../../shaders/creep_forces.wgsl");

/// Creep forces on the wheel (WGSL `CreepOutput`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct CreepOutput {
    /// Longitudinal force [N].
    pub fx: f32,
    /// Lateral force [N].
    pub fy: f32,
    /// Spin moment [N m].
    pub mz: f32,
    /// Share of the patch in slip [-].
    pub slip_fraction: f32,
}

/// One dispatch of the creep-force kernel (WGSL `CreepParams`, a uniform).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct CreepParams {
    /// Patches in the dispatch.
    pub n_patches: u32,
    /// Law: a `kernels::code::CREEP_` code.
    pub method: u32,
    /// Polach's reduction factor in the adhesion area [-].
    pub ka: f32,
    /// Polach's reduction factor in the slip area [-].
    pub ks: f32,
}

/// The creep laws shared by the creep-force and pass kernels (needs
/// [`PATCH_WGSL`] and [`CREEP_RECORDS_WGSL`] before it).
pub const CREEP_LAWS_WGSL: &str = include_str!("../../../shaders/shared/creep_laws.wgsl");
