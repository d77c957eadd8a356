//! The records of the `fastsim_strips` kernel (their WGSL generated into the prelude).

// bytemuck's derives expand to `unsafe impl Pod`: the one place the crate allows unsafe code.
#![allow(unsafe_code)]

crate::gpu_record! {
    /// What the FASTSIM kernel returns per patch.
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
}

crate::gpu_record! {
    /// One dispatch of the FASTSIM kernel (a uniform).
    pub struct FastsimParams {
        /// Patches in the dispatch.
        pub n_patches: u32,
        /// Elements per strip.
        pub nx: u32,
        /// Strips across the patch.
        pub ny: u32,
        /// Traction bound: a `kernels::code::BOUND_` code.
        pub bound: u32,
        /// Wear law: a `kernels::code::LAW_` code.
        pub law: u32,
        /// Flexibility: a `kernels::code::FLEX_` code.
        pub flexibility: u32,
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
}
