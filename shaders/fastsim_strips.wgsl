// FASTSIM (Kalker 1982) on a batch of Hertzian patches, one invocation per
// patch: the same algorithm as `contact::fastsim::fastsim_visit` (see its
// doc for the theory), in f32, strip by strip from y = −b, element by
// element from the leading edge. Its CPU twin is `kernels::fastsim_strips::cpu::fastsim_strips`
// (each patch by `wear::strips::strip_wear`).
// Writes the patch's forces, frictional power and slip share to `totals`
// and each strip's frictional power [W] to `strip_power` (ny per patch).
// The sums run in two levels, each strip's elements, then the strips (those
// with Kahan's compensation, though llvmpipe's compiler reassociates it
// away): with at most a few hundred terms a level, a patch's power keeps
// ~1e-6 of itself in f32.

@group(0) @binding(0) var<uniform> params: FastsimParams;
@group(0) @binding(1) var<storage, read> patches: array<Patch>;
@group(0) @binding(2) var<storage, read_write> totals: array<FastsimTotals>;
@group(0) @binding(3) var<storage, read_write> strip_power: array<f32>;
@group(0) @binding(4) var<storage, read_write> strip_mass: array<f32>;

// The records, PI, STEEL_DENSITY, the wear laws' regimes (wear::law::regimes)
// and the codes come from the generated prelude (railwear::kernels::prelude).

// Mass worn per metre rolled by one element [kg/m] by a local law (USFD or
// Archard; 0 for BRR, which acts on the patch): `power_density` [W/m²],
// Hertzian `pressure` [Pa], `slip_speed` [m/s], `area` [m²], rolling `speed` [m/s].
fn element_mass_rate(power_density: f32, pressure: f32, slip_speed: f32, area: f32, speed: f32) -> f32 {
    if params.law == LAW_USFD {
        // USFD: K [µg/m/mm²] on Tγ/A [N/mm²], the plateau kept until the line overtakes it.
        let x = power_density / speed * N_MM2_PER_PA;
        var k = USFD_SEVERE;
        if x < USFD_MILD_END {
            k = USFD_MILD_SLOPE * x;
        } else if x >= USFD_CATASTROPHIC_FROM {
            k = max(USFD_CATASTROPHIC_SLOPE * x - USFD_CATASTROPHIC_OFFSET, USFD_SEVERE);
        }
        return k * UG_PER_M_MM2 * area;
    }
    if params.law == LAW_ARCHARD {
        var k = params.k_high;
        if pressure > ARCHARD_SEIZURE_PRESSURE * params.hardness {
            k = params.k_seizure;
        } else if slip_speed < ARCHARD_SLIDING_LOW {
            k = params.k_low;
        } else if slip_speed < ARCHARD_SLIDING_HIGH {
            k = params.k_mid;
        }
        return STEEL_DENSITY * k * pressure * slip_speed * area / (params.hardness * speed);
    }
    return 0.0;
}

// BRR: mass worn per metre rolled by a patch of T-gamma `t` [N] [kg/m].
fn patch_mass_rate(t_gamma: f32) -> f32 {
    let t = max(t_gamma, 0.0);
    var ug_per_m = BRR_CATASTROPHIC_SLOPE * t - BRR_CATASTROPHIC_OFFSET;
    if t < BRR_MILD_END {
        ug_per_m = BRR_MILD_SLOPE * t;
    } else if t < BRR_CATASTROPHIC_FROM {
        ug_per_m = BRR_SEVERE;
    }
    return ug_per_m * KG_PER_UG;
}

// The flexibilities of one solve: the reciprocal flexibilities [Pa/m] of
// the stick traction's gradient, ∂px/∂x = ξ·kx.x − φy·kx.y,
// ∂py/∂x = η·ky.x + φx·ky.y, and the range [m/Pa] an element's own
// flexibility is kept in (as `contact::fastsim::flexibilities`); `valid`
// false when all creepages vanish.
struct Flexibilities {
    kx: vec2<f32>,
    ky: vec2<f32>,
    range: vec2<f32>,
    valid: bool,
}

fn flexibilities(p: Patch) -> Flexibilities {
    let sq = sqrt(p.a * p.b);
    let l1 = 8.0 * p.a / (3.0 * p.g * p.c11);
    let l2 = 8.0 * p.a / (3.0 * p.g * p.c22);
    let l3 = PI * p.a * p.a / (4.0 * p.g * sq * p.c23);
    let norm = sqrt(p.cksi * p.cksi + p.ceta * p.ceta + (sq * p.cphi) * (sq * p.cphi));
    if norm <= 0.0 {
        return Flexibilities(vec2<f32>(0.0), vec2<f32>(0.0), vec2<f32>(0.0), false);
    }
    let w = (abs(p.cksi) * l1 + abs(p.ceta) * l2 + abs(sq * p.cphi) * l3) / norm;
    let lo = min(min(min(l1, l2), l3), w);
    let hi = max(max(max(l1, l2), l3), w);
    if params.flexibility == FLEX_SEPARATE {
        let l4 = 8.0 * p.b / (15.0 * p.g * p.c33);
        return Flexibilities(
            vec2<f32>(1.0 / l1, 1.0 / l4),
            vec2<f32>(1.0 / l2, 1.0 / l3),
            vec2<f32>(min(lo, l4), max(hi, l4)),
            true,
        );
    }
    if params.flexibility == FLEX_KALKER {
        return Flexibilities(vec2<f32>(1.0 / l1, 1.0 / l3), vec2<f32>(1.0 / l2, 1.0 / l3), vec2<f32>(lo, hi), true);
    }
    return Flexibilities(vec2<f32>(1.0 / w), vec2<f32>(1.0 / w), vec2<f32>(w), true);
}

// Half-length of strip j [m].
fn strip_half(p: Patch, j: u32, dy: f32) -> f32 {
    let y = -p.b + (f32(j) + 0.5) * dy;
    return p.a * sqrt(max(1.0 - (y / p.b) * (y / p.b), 0.0));
}

// The integral of the bound's shape over the discrete patch [m²], so that
// the discrete pressure carries exactly N.
fn shape_integral(p: Patch, nx: u32, ny: u32, dy: f32) -> f32 {
    var sum = 0.0;
    for (var j = 0u; j < ny; j++) {
        let h = strip_half(p, j, dy);
        if params.bound == BOUND_PARABOLIC {
            // Midpoint rule of 1 − x²/a² − y²/b² along the strip, in closed form.
            sum += h * h * h * 2.0 / (p.a * p.a)
                * (2.0 / 3.0 + 1.0 / (3.0 * f32(nx * nx))) * dy;
        } else {
            let y = -p.b + (f32(j) + 0.5) * dy;
            let dx = 2.0 * h / f32(nx);
            var s = 0.0;
            for (var i = 0u; i < nx; i++) {
                let x = h - (f32(i) + 0.5) * dx;
                s += sqrt(max(1.0 - (x / p.a) * (x / p.a) - (y / p.b) * (y / p.b), 0.0));
            }
            sum += s * dx * dy;
        }
    }
    return sum;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn fastsim_strips(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if k >= params.n_patches {
        return;
    }
    let p = patches[k];
    let nx = max(params.nx, 1u);
    let ny = max(params.ny, 1u);
    let first_strip = k * ny;
    let flex = flexibilities(p);
    if !flex.valid {
        for (var j = 0u; j < ny; j++) {
            strip_power[first_strip + j] = 0.0;
            strip_mass[first_strip + j] = 0.0;
        }
        totals[k] = FastsimTotals(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        return;
    }
    let dy = 2.0 * p.b / f32(ny);
    let peak = p.mu * p.fn_ / shape_integral(p, nx, ny, dy);
    let p0 = 1.5 * p.fn_ / (PI * p.a * p.b);
    // Running sums over the strips, each with its Kahan compensation.
    var fx = vec2<f32>(0.0);
    var fy = vec2<f32>(0.0);
    var mz = vec2<f32>(0.0);
    var power = vec2<f32>(0.0);
    var slip_area = 0.0;
    var total_area = 0.0;
    for (var j = 0u; j < ny; j++) {
        let y = -p.b + (f32(j) + 0.5) * dy;
        let half = strip_half(p, j, dy);
        let dx = 2.0 * half / f32(nx);
        let area = dx * dy;
        // The rigid slip's longitudinal part, and the stick traction's gradient.
        let wx = p.cksi - p.cphi * y;
        let gx = p.cksi * flex.kx.x - p.cphi * y * flex.kx.y;
        total_area += area * f32(nx);
        var px = 0.0;
        var py = 0.0;
        var x_prev = half;
        var strip = vec4<f32>(0.0); // fx, fy, mz, power of this strip
        var mass = 0.0;
        for (var i = 0u; i < nx; i++) {
            let x = half - (f32(i) + 0.5) * dx;
            let step = x_prev - x;
            // The first step from the leading edge is half an element.
            var per_step = 1.0 / dx;
            if i == 0u {
                per_step = 2.0 / dx;
            }
            let x_mid = 0.5 * (x + x_prev);
            let wy = p.ceta + p.cphi * x_mid;
            let gy = p.ceta * flex.ky.x + p.cphi * x_mid * flex.ky.y;
            let hx = px - step * gx;
            let hy = py - step * gy;
            let rho = max(1.0 - (x / p.a) * (x / p.a) - (y / p.b) * (y / p.b), 0.0);
            var bound = peak * rho;
            if params.bound != 0u {
                bound = peak * sqrt(rho);
            }
            let h2 = hx * hx + hy * hy;
            var nxt = hx;
            var nyt = hy;
            var dissipation = 0.0;
            var slip = vec2<f32>(0.0);
            let slipping = h2 > bound * bound;
            // The element's flexibility where it slips or releases its
            // energy: |w|/|∂p/∂x|, within the flexibilities' range.
            var l_per_step = 0.0;
            if slipping || i + 1u == nx {
                let g2 = gx * gx + gy * gy;
                let w2 = wx * wx + wy * wy;
                var le = flex.range.y;
                if w2 <= flex.range.x * flex.range.x * g2 {
                    le = flex.range.x;
                } else if w2 < flex.range.y * flex.range.y * g2 {
                    le = sqrt(w2 / g2);
                }
                l_per_step = le * per_step;
            }
            if slipping {
                // Cut back along the traction to the bound; the energy
                // released is the traction averaged over the step times the slip.
                let h = sqrt(h2);
                let scale = bound / h;
                nxt = hx * scale;
                nyt = hy * scale;
                let p_old = sqrt(px * px + py * py);
                dissipation = 0.5 * (p_old + bound) * l_per_step * (h - bound);
                slip = l_per_step * vec2<f32>(nxt - hx, nyt - hy);
                slip_area += area;
            }
            if i + 1u == nx {
                // The traction left at the last centre drops to zero at the trailing edge.
                dissipation += 0.5 * l_per_step * (nxt * nxt + nyt * nyt);
            }
            px = nxt;
            py = nyt;
            x_prev = x;
            strip += vec4<f32>(nxt, nyt, x * nyt - y * nxt, dissipation * p.speed) * area;
            mass += element_mass_rate(
                dissipation * p.speed,
                p0 * sqrt(rho),
                length(slip) * p.speed,
                area,
                p.speed,
            );
        }
        strip_power[first_strip + j] = strip.w;
        strip_mass[first_strip + j] = mass;
        fx = kahan_add(fx, strip.x);
        fy = kahan_add(fy, strip.y);
        mz = kahan_add(mz, strip.z);
        power = kahan_add(power, strip.w);
    }
    if params.law == LAW_BRR && power.x > 0.0 {
        // BRR on the patch's T-gamma (power / speed), shared by the strips' power.
        let m = patch_mass_rate(power.x / p.speed);
        for (var j = 0u; j < ny; j++) {
            strip_mass[first_strip + j] = m * strip_power[first_strip + j] / power.x;
        }
    }
    totals[k] = FastsimTotals(fx.x, fy.x, mz.x, power.x, slip_area / total_area, 0.0, 0.0, 0.0);
}

// Kahan's compensated sum: (sum, compensation) plus v.
fn kahan_add(acc: vec2<f32>, v: f32) -> vec2<f32> {
    let y = v - acc.y;
    let t = acc.x + y;
    return vec2<f32>(t, (t - acc.x) - y);
}
