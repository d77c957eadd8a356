//! The records the GPU kernels read and write, `#[repr(C)]` and
//! `bytemuck::Pod`, each mirrored field by field by a WGSL struct in
//! `shaders/shared/` (f32 and u32 only, so WGSL's alignment is 4 bytes and
//! the sizes are multiples of 16 by explicit padding). `tests/gpu.rs`
//! checks every size and offset against naga's reflection of the shader.

// bytemuck's derives expand to `unsafe impl Pod`: the one place the crate allows unsafe code.
#![allow(unsafe_code)]

use crate::contact::creep::CreepInput;
use crate::contact::kalker::KalkerCoefficients;
use bytemuck::{Pod, Zeroable};

/// The patch record every per-patch kernel reads.
pub const PATCH_WGSL: &str = include_str!("../../shaders/shared/patch.wgsl");

/// The WGSL records shared by the FASTSIM kernel and the host.
pub const FASTSIM_RECORDS_WGSL: &str = include_str!("../../shaders/shared/fastsim_records.wgsl");
/// The FASTSIM kernel (needs [`PATCH_WGSL`] and [`FASTSIM_RECORDS_WGSL`] before it).
pub const FASTSIM_WGSL: &str = include_str!("../../shaders/fastsim.wgsl");

/// One Hertzian patch and its tangential problem (WGSL `Patch`), the
/// input of every per-patch kernel.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Patch {
    /// Semi-axis in the rolling direction [m].
    pub a: f32,
    /// Lateral semi-axis [m].
    pub b: f32,
    /// Normal force [N].
    pub fn_: f32,
    /// Coefficient of friction [-].
    pub mu: f32,
    /// Longitudinal creepage [-].
    pub cksi: f32,
    /// Lateral creepage [-].
    pub ceta: f32,
    /// Spin creepage [1/m].
    pub cphi: f32,
    /// Combined shear modulus [Pa].
    pub g: f32,
    /// Kalker's C11 of the patch [-].
    pub c11: f32,
    /// Kalker's C22 [-].
    pub c22: f32,
    /// Kalker's C23 [-].
    pub c23: f32,
    /// Kalker's C33 [-].
    pub c33: f32,
    /// Rolling speed [m/s].
    pub speed: f32,
    /// Padding to 64 bytes.
    pub pad0: f32,
    /// Padding.
    pub pad1: f32,
    /// Padding.
    pub pad2: f32,
}

impl Patch {
    /// The record of a problem, its Kalker coefficients and rolling speed [m/s] (f32).
    pub fn new(i: &CreepInput, k: &KalkerCoefficients, speed: f64) -> Self {
        Self {
            a: i.a as f32,
            b: i.b as f32,
            fn_: i.fn_ as f32,
            mu: i.mu as f32,
            cksi: i.cksi as f32,
            ceta: i.ceta as f32,
            cphi: i.cphi as f32,
            g: i.g as f32,
            c11: k.c11 as f32,
            c22: k.c22 as f32,
            c23: k.c23 as f32,
            c33: k.c33 as f32,
            speed: speed as f32,
            pad0: 0.0,
            pad1: 0.0,
            pad2: 0.0,
        }
    }
}

/// What the FASTSIM kernel returns per patch (WGSL `FastsimTotals`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct FastsimTotals {
    /// Longitudinal creep force on the wheel [N].
    pub fx: f32,
    /// Lateral creep force on the wheel [N].
    pub fy: f32,
    /// Spin moment [N m].
    pub mz: f32,
    /// Frictional power over the patch [W].
    pub power: f32,
    /// Share of the patch area in slip [-].
    pub slip_fraction: f32,
    /// Padding to 32 bytes.
    pub pad0: f32,
    /// Padding.
    pub pad1: f32,
    /// Padding.
    pub pad2: f32,
}

/// One dispatch of the FASTSIM kernel (WGSL `FastsimParams`, a uniform).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FastsimParams {
    /// Patches in the dispatch.
    pub n_patches: u32,
    /// Elements per strip.
    pub nx: u32,
    /// Strips across the patch.
    pub ny: u32,
    /// Traction bound: 0 parabolic, 1 elliptic (Hertzian).
    pub bound: u32,
    /// Wear law: 0 USFD, 1 BRR, 2 Archard.
    pub law: u32,
    /// Padding.
    pub pad0: u32,
    /// Padding.
    pub pad1: u32,
    /// Padding.
    pub pad2: u32,
    /// Archard map: hardness [Pa].
    pub hardness: f32,
    /// Archard map: k below 0.2 m/s of sliding [-].
    pub k_low: f32,
    /// Archard map: k at 0.2–0.7 m/s [-].
    pub k_mid: f32,
    /// Archard map: k above 0.7 m/s [-].
    pub k_high: f32,
    /// Archard map: k above 0.8 H of pressure [-].
    pub k_seizure: f32,
    /// Padding.
    pub pad3: f32,
    /// Padding.
    pub pad4: f32,
    /// Padding.
    pub pad5: f32,
}

/// The WGSL records shared by the creep-force kernel and the host.
pub const CREEP_RECORDS_WGSL: &str = include_str!("../../shaders/shared/creep_records.wgsl");
/// The creep-force kernel (needs [`PATCH_WGSL`] and [`CREEP_RECORDS_WGSL`] before it).
pub const CREEP_WGSL: &str = include_str!("../../shaders/creep_forces.wgsl");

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
    /// Law: 0 Kalker linear, 1 Shen–Hedrick–Elkins, 2 Polach, 3 root law (seed 000 eq. 1).
    pub method: u32,
    /// Polach's reduction factor in the adhesion area [-].
    pub ka: f32,
    /// Polach's reduction factor in the slip area [-].
    pub ks: f32,
}
