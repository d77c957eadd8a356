// Records of the FASTSIM kernel (with shared/patch.wgsl), shared with the host (src/kernels/fastsim_strips/records.rs
// mirrors each one field by field; tests/gpu.rs checks the layout).

// What the kernel returns per patch.
struct FastsimTotals {
    fx: f32,            // longitudinal creep force on the wheel [N]
    fy: f32,            // lateral creep force [N]
    mz: f32,            // spin moment [N m]
    power: f32,         // frictional power over the patch [W]
    slip_fraction: f32, // share of the patch area in slip [-]
    pad0: f32,
    pad1: f32,
    pad2: f32,
}

// The dispatch: how many patches, the grid, the traction bound and the
// wear law (src/wear/law.rs has the laws and their sources).
struct FastsimParams {
    n_patches: u32,
    nx: u32,         // elements per strip
    ny: u32,         // strips across the patch
    bound: u32,      // BOUND_PARABOLIC or BOUND_ELLIPTIC (Hertzian)
    law: u32,        // LAW_USFD (per element), LAW_BRR (on the patch) or LAW_ARCHARD
    flexibility: u32, // FLEX_SEPARATE, FLEX_KALKER or FLEX_WEIGHTED
    pad1: u32,
    pad2: u32,
    hardness: f32,   // Archard map: hardness [Pa]
    k_low: f32,      // k below 0.2 m/s of sliding [-]
    k_mid: f32,      // k at 0.2–0.7 m/s [-]
    k_high: f32,     // k above 0.7 m/s [-]
    k_seizure: f32,  // k above 0.8 H of pressure [-]
    pad3: f32,
    pad4: f32,
    pad5: f32,
}
