//! The records of the `creep_forces` kernel (their WGSL generated into the prelude).

// bytemuck's derives expand to `unsafe impl Pod`: the one place the crate allows unsafe code.
#![allow(unsafe_code)]

crate::gpu_record! {
    /// Creep forces on the wheel.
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
}

crate::gpu_record! {
    /// One dispatch of the creep-force kernel (a uniform).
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
}
