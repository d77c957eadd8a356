// Records of the creep-force kernel (with shared/patch.wgsl), shared with the host (src/kernels/creep_forces/records.rs
// mirrors each one field by field; tests/gpu.rs checks the layout).

// Creep forces on the wheel.
struct CreepOutput {
    fx: f32,            // longitudinal force [N]
    fy: f32,            // lateral force [N]
    mz: f32,            // spin moment [N m]
    slip_fraction: f32, // share of the patch in slip [-]
}

// The dispatch: how many patches and which law.
struct CreepParams {
    n_patches: u32,
    method: u32,  // 0: Kalker linear, 1: Shen–Hedrick–Elkins, 2: Polach, 3: root law (seed 000 eq. 1)
    ka: f32,      // Polach's reduction factor in the adhesion area [-]
    ks: f32,      // Polach's reduction factor in the slip area [-]
}
