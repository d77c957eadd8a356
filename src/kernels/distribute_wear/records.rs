//! The records of the `distribute_wear` kernel (their WGSL generated into the prelude).

// bytemuck's derives expand to `unsafe impl Pod`: the one place the crate allows unsafe code.
#![allow(unsafe_code)]

/// Heights above this mark no profile in a height table [m].
pub const NO_HEIGHT: f64 = 1e29;

crate::gpu_record! {
    /// One wear sample to lay onto its pass's grids.
    pub struct WearPlacement {
        /// Its pass in the batch.
        pub pass_index: u32,
        /// 0 left, 1 right.
        pub side: u32,
        /// First of its strips in the strip-mass buffer.
        pub strips: u32,
        /// How its strips lie: a `kernels::code::LAYOUT_` code.
        pub strip_layout: u32,
        /// Contact point on the wheel profile [m].
        pub y_wheel: f32,
        /// Contact point on the rail profile [m].
        pub y_rail: f32,
        /// Contact angle [rad].
        pub contact_angle: f32,
        /// Half-width of the strips' span [m].
        pub b: f32,
        /// Elastic approach [m].
        pub approach: f32,
        /// Rolling radius [m].
        pub rolling_radius: f32,
        /// Distance the sample stands for [m].
        pub dx: f32,
        /// Band source (the pass's first sample at this contact point): on the wheel [m].
        pub band_y_wheel: f32,
        /// On the rail [m].
        pub band_y_rail: f32,
        /// Its contact angle [rad].
        pub band_contact_angle: f32,
        /// Centre of a patch's strips from the contact point, in the contact plane [m].
        pub offset: f32,
        /// Padding to 64 bytes.
        pub pad2: f32,
        /// Padding.
        pub pad3: f32,
        /// Padding.
        pub pad4: f32,
    }
}

crate::gpu_record! {
    /// A profile's heights every `step` from `y0`.
    pub struct HeightTable {
        /// First height in the heights buffer.
        pub offset: u32,
        /// Heights.
        pub n: u32,
        /// First position [m].
        pub y0: f32,
        /// Spacing [m].
        pub step: f32,
    }
}

crate::gpu_record! {
    /// A lateral grid and where its cells lie in a pass's block.
    pub struct GridRecord {
        /// First cell in a pass's block.
        pub offset: u32,
        /// Cells.
        pub n: u32,
        /// First node [m].
        pub y0: f32,
        /// Node spacing [m].
        pub step: f32,
    }
}

crate::gpu_record! {
    /// One dispatch of the wear-distribution kernel (a uniform).
    pub struct WearBatchParams {
        /// Samples in the dispatch.
        pub n_samples: u32,
        /// Strips per sample.
        pub ny: u32,
        /// Wheel and rail cells of one pass.
        pub cells_per_pass: u32,
        /// Padding.
        pub pad0: u32,
        /// Left and right wheel heights.
        pub wheel_heights: [HeightTable; 2],
        /// Left and right rail heights.
        pub rail_heights: [HeightTable; 2],
        /// Left and right wheel grids.
        pub wheel_grids: [GridRecord; 2],
        /// Left and right rail grids.
        pub rail_grids: [GridRecord; 2],
        /// Cross-section area of one count of a cell [m²].
        pub quantum: f32,
        /// Steel density [kg/m³].
        pub density: f32,
        /// Gap beyond which the band search stops [m].
        pub gap_search: f32,
        /// Share of the approach that bounds the band [-].
        pub virtual_penetration: f32,
        /// Step of the band search [m].
        pub band_step: f32,
        /// Widest band searched on each side [m].
        pub band_reach: f32,
        /// Half the span of the slope's difference [m].
        pub slope_step: f32,
        /// Padding.
        pub pad1: f32,
    }
}
