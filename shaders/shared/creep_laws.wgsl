// The saturated creep laws of `contact::creep` (see their docs for the
// sources) in f32, on one Patch: shared by the creep-force and the
// pass-integration kernels (the records Patch and CreepOutput and PI from the
// generated prelude, railwear::kernels::prelude).

// Kalker's linear theory: (Fx, Fy, Mz).
fn linear_forces(p: Patch) -> vec3<f32> {
    let ab = p.a * p.b;
    let c = sqrt(ab);
    return vec3<f32>(
        -p.g * ab * p.c11 * p.cksi,
        -p.g * ab * (p.c22 * p.ceta + c * p.c23 * p.cphi),
        p.g * ab * c * (p.c23 * p.ceta - c * p.c33 * p.cphi),
    );
}

// Shen, Hedrick & Elkins: the linear resultant saturated by u − u²/3 + u³/27 up to u = 3.
fn shen_hedrick_elkins(p: Patch) -> CreepOutput {
    let lin = linear_forces(p);
    let bound = p.mu * p.fn_;
    let f_lin = length(lin.xy);
    if f_lin == 0.0 {
        return CreepOutput(lin.x, lin.y, lin.z, 0.0);
    }
    let u = f_lin / bound;
    var f = bound;
    if u < 3.0 {
        f = bound * (u - u * u / 3.0 + u * u * u / 27.0);
    }
    let q = max(1.0 - u / 3.0, 0.0);
    let s = lin * (f / f_lin);
    return CreepOutput(s.x, s.y, s.z, 1.0 - q * q);
}

// The root law of friction-modifiers-mining, eq. (1): F = F'·[(F'/μN)² + 1]^(−1/2), with the
// Vermeulen–Johnson slip share at the resulting saturation.
fn root_law(p: Patch) -> CreepOutput {
    let lin = linear_forces(p);
    let bound = p.mu * p.fn_;
    let f_lin = length(lin.xy);
    if f_lin == 0.0 {
        return CreepOutput(lin.x, lin.y, lin.z, 0.0);
    }
    let factor = 1.0 / sqrt((f_lin / bound) * (f_lin / bound) + 1.0);
    let tau = clamp(f_lin * factor / bound, 0.0, 1.0);
    let q = pow(1.0 - tau, 1.0 / 3.0);
    let s = lin * factor;
    return CreepOutput(s.x, s.y, s.z, 1.0 - q * q);
}

// Polach (1999, reduction factors of 2005): the resultant of longitudinal
// and lateral creep, plus the spin's lateral force; Mz is the linear
// moment scaled by the resultant's saturation.
fn polach(p: Patch, ka_factor: f32, ks_factor: f32) -> CreepOutput {
    let bound = p.mu * p.fn_;
    let sx = p.cksi;
    let sy = p.ceta;
    let phi = p.cphi;
    // Spin counts towards the lateral creepage only where it adds to it.
    var sy_c = sy;
    if abs(sy + phi * p.a) > abs(sy) {
        sy_c = sy + phi * p.a;
    }
    let s_c = length(vec2<f32>(sx, sy_c));
    if s_c == 0.0 {
        return CreepOutput(0.0, 0.0, 0.0, 0.0);
    }
    let s = length(vec2<f32>(sx, sy));
    var c_jj = p.c22;
    if s > 0.0 {
        c_jj = length(vec2<f32>(p.c11 * sx / s, p.c22 * sy / s));
    }
    let eps = PI * p.g * p.a * p.b * c_jj * s_c / (4.0 * bound);
    let ka = ka_factor * eps;
    let ks = ks_factor * eps;
    let f = 2.0 * bound / PI * (ka / (1.0 + ka * ka) + atan(ks));
    let k_s = 1.0 + 6.3 * (1.0 - exp(-p.a / p.b));
    let eps_m = 8.0 * p.b * sqrt(p.a * p.b) * p.g * p.c23 * abs(sy_c) / (3.0 * k_s * bound);
    let delta = (eps_m * eps_m - 1.0) / (eps_m * eps_m + 1.0);
    let k_m = eps_m * (delta * delta * delta / 3.0 - delta * delta / 2.0 + 1.0 / 6.0)
        - pow(max(1.0 - delta * delta, 0.0), 1.5) / 3.0;
    let fy_spin = 9.0 / 16.0 * p.a * bound * k_m * k_s * phi / s_c;
    let fx = -f * sx / s_c;
    let fy = -f * sy / s_c + fy_spin;
    let lin = linear_forces(p);
    let f_lin = length(lin.xy);
    var mz = 0.0;
    if f_lin > 0.0 {
        mz = lin.z * min(length(vec2<f32>(fx, fy)) / f_lin, 1.0);
    }
    return CreepOutput(fx, fy, mz, eps * eps / (1.0 + eps * eps));
}
