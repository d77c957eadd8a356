// One Hertzian patch and its tangential problem (SI units, f32), the input
// record of every per-patch kernel; src/kernels/patch.rs `Patch` mirrors
// it field by field and tests/gpu.rs checks the layout.
struct Patch {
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
    speed: f32,  // rolling speed [m/s] (FASTSIM's slip velocities and power)
    pad0: f32,
    pad1: f32,
    pad2: f32,
}
