// Records of the wear-distribution kernel, shared with the host
// (src/kernels/distribute_wear/records.rs mirrors each one field by field; tests/gpu.rs checks the layout).

// One wear sample to lay onto its pass's grids (its strips' worn mass in `strip_mass`).
struct WearPlacement {
    pass_index: u32,      // its pass in the batch
    side: u32,            // 0 left, 1 right
    strips: u32,          // first of its strips in strip_mass
    pad0: u32,
    y_wheel: f32,         // patch centre on the wheel profile [m]
    y_rail: f32,          // patch centre on the rail profile [m]
    contact_angle: f32,   // [rad]
    b: f32,               // lateral semi-axis [m]
    approach: f32,        // elastic approach [m]
    rolling_radius: f32,  // [m]
    dx: f32,              // distance the sample stands for [m]
    band_y_wheel: f32,    // band source: the first sample at this point, on the wheel [m]
    band_y_rail: f32,     // on the rail [m]
    band_contact_angle: f32, // its contact angle [rad]
    pad1: f32,
    pad2: f32,
    pad3: f32,
    pad4: f32,
}

// A profile's heights every `step` from `y0` (z in the heights buffer from
// `offset`; above 1e29 where the profile has none).
struct HeightTable {
    offset: u32,
    n: u32,
    y0: f32,      // [m]
    step: f32,    // [m]
}

// A lateral grid: nodes y0 + i·step, its cells in a pass's block from `offset`.
struct GridRecord {
    offset: u32,
    n: u32,
    y0: f32,      // [m]
    step: f32,    // [m]
}

// The dispatch: the surfaces (left and right wheel and rail) and grids all
// its samples are laid onto, and the fixed-point quantum of the cells.
struct WearBatchParams {
    n_samples: u32,
    ny: u32,                  // strips per sample
    cells_per_pass: u32,      // wheel and rail cells of one pass
    pad0: u32,
    wheel_heights: array<HeightTable, 2>,
    rail_heights: array<HeightTable, 2>,
    wheel_grids: array<GridRecord, 2>,
    rail_grids: array<GridRecord, 2>,
    quantum: f32,             // cross-section area of one count of a cell [m²]
    density: f32,             // steel [kg/m³]
    gap_search: f32,          // gap beyond which the band search stops [m]
    virtual_penetration: f32, // share of the approach that bounds the band [-]
    band_step: f32,           // step of the band search [m]
    band_reach: f32,          // widest band searched on each side [m]
    slope_step: f32,          // half the span of the slope's difference [m]
    pad1: f32,
}
