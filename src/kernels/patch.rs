//! The patch record every per-patch kernel reads (its WGSL generated into the prelude).

// bytemuck's derives expand to `unsafe impl Pod`: the one place the crate allows unsafe code.
#![allow(unsafe_code)]

use crate::contact::CreepInput;
use crate::contact::kalker::KalkerCoefficients;

crate::gpu_record! {
    /// One Hertzian patch and its tangential problem, the
    /// input of every per-patch kernel.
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
