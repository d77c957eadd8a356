// Records shared by the creep-force kernel and the host (src/backend/records.rs
// mirrors each one field by field; tests/gpu.rs checks the layout).

// One Hertzian patch and its creepages (SI units, f32).
struct CreepPatch {
    a: f32,      // semi-axis in the rolling direction [m]
    b: f32,      // lateral semi-axis [m]
    fn_: f32,    // normal force [N]
    mu: f32,     // coefficient of friction [-]
    cksi: f32,   // longitudinal creepage [-]
    ceta: f32,   // lateral creepage [-]
    cphi: f32,   // spin creepage [1/m]
    g: f32,      // combined shear modulus [Pa]
    c11: f32,    // Kalker's coefficients of the patch [-]
    c22: f32,
    c23: f32,
    c33: f32,
}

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
