// The wear distribution, one invocation per wear sample: its conformal
// band from the gaps beside the contact point (a sample on Hertz's
// ellipse; a non-Hertzian patch's strips are laid as they are), then its strips laid onto
// the wheel's and the rail's grid of its pass (src/wear/distribute.rs has
// the model: rigid-approach shares, the band's stretch, the cells' overlap).
// Its CPU twin is `kernels::distribute_wear::cpu::distribute_wear`. Deliberate
// differences: f32, and the cells are 64-bit fixed-point counts of
// `quantum` added atomically (two u32 words with a carry), so the sum of a
// pass's samples is exact and independent of the order they land in
// (WGSL has no floating-point atomics).

@group(0) @binding(0) var<uniform> params: WearBatchParams;
@group(0) @binding(1) var<storage, read> placements: array<WearPlacement>;
@group(0) @binding(2) var<storage, read> strip_mass: array<f32>;
@group(0) @binding(3) var<storage, read> heights: array<f32>;
@group(0) @binding(4) var<storage, read_write> cells: array<atomic<u32>>;

// PI, MAX_TAN_ANGLE (tan 80°: the steepest local contact angle of the
// rigid-approach shares) and NO_HEIGHT (heights above it mark no profile)
// come from the generated prelude (railwear::kernels::prelude).

// Heights::at: the height at y, or NO_HEIGHT outside the profile.
fn height(t: HeightTable, y: f32) -> f32 {
    let u = (y - t.y0) / t.step;
    if !(u >= 0.0) {
        return 2.0 * NO_HEIGHT;
    }
    let i = u32(floor(u));
    if i + 1u >= t.n {
        return 2.0 * NO_HEIGHT;
    }
    let a = heights[t.offset + i];
    let b = heights[t.offset + i + 1u];
    if a > NO_HEIGHT || b > NO_HEIGHT {
        return 2.0 * NO_HEIGHT;
    }
    return a + (b - a) * (u - f32(i));
}

// GapSearch and conformal_band: how far [m] on side `sign` the undeformed
// surfaces stay closer than ε times the approach.
// The search runs from the sample's band source: the point and angle of
// the pass's first sample at its contact point (to 0.01 mm), as the CPU's.
fn reach(wheel: HeightTable, rail: HeightTable, p: WearPlacement, sign: f32) -> f32 {
    let y_wheel = p.band_y_wheel;
    let y_rail = p.band_y_rail;
    let zw = height(wheel, y_wheel);
    let zr = height(rail, y_rail);
    if zw > NO_HEIGHT || zr > NO_HEIGHT {
        return 0.0;
    }
    let cosine = abs(cos(p.band_contact_angle));
    let limit = params.virtual_penetration * p.approach;
    let steps = u32(params.band_reach / params.band_step + 0.5);
    var count = 0u;
    for (var k = 1u; k <= steps; k++) {
        let d = sign * f32(k) * params.band_step;
        let w = height(wheel, y_wheel + d);
        let r = height(rail, y_rail + d);
        if w > NO_HEIGHT || r > NO_HEIGHT {
            break;
        }
        let gap = ((zw - w) + (zr - r)) * cosine;
        if gap >= limit {
            break;
        }
        count += 1u;
        if gap > params.gap_search {
            break;
        }
    }
    return f32(count) * params.band_step;
}

// Adds `amount` [m²] to cell i of grid g of the sample's pass, in counts of the quantum.
fn add_to_cell(base: u32, g: GridRecord, i: u32, amount: f32) {
    let q = max(amount / params.quantum, 0.0);
    let high = floor(q / 4294967296.0);
    let low = u32(q - high * 4294967296.0);
    let at = 2u * (base + g.offset + i);
    let old = atomicAdd(&cells[at], low);
    // The low word wrapped: carry one into the high word.
    let carry = select(0u, 1u, old > 0xffffffffu - low);
    let up = u32(high) + carry;
    if up > 0u {
        atomicAdd(&cells[at + 1u], up);
    }
}

// LateralGrid::deposit: `amount` spread evenly over lo…hi, cell by overlap;
// what falls beyond the grid goes to the end cells.
fn deposit(base: u32, g: GridRecord, lo_in: f32, hi_in: f32, amount: f32) {
    let lo = min(lo_in, hi_in);
    let hi = max(lo_in, hi_in);
    let last = f32(g.n - 1u);
    let i0 = u32(clamp(floor((lo - g.y0) / g.step + 0.5), 0.0, last));
    let i1 = u32(clamp(floor((hi - g.y0) / g.step + 0.5), 0.0, last));
    if i0 == i1 || hi - lo < 1e-12 {
        add_to_cell(base, g, i0, amount);
        return;
    }
    let width = hi - lo;
    for (var i = i0; i <= i1; i++) {
        let y = g.y0 + f32(i) * g.step;
        var c_lo = y - 0.5 * g.step;
        var c_hi = y + 0.5 * g.step;
        if i == 0u {
            c_lo = -3e38;
        }
        if i == g.n - 1u {
            c_hi = 3e38;
        }
        let overlap = min(hi, c_hi) - max(lo, c_lo);
        if overlap > 0.0 {
            add_to_cell(base, g, i, amount * overlap / width);
        }
    }
}

// One strip on the profile: centre [m], width [m] and rigid-approach share [-].
struct Strip {
    y: f32,
    width: f32,
    share: f32,
}

// Where strip j of the sample lies on a profile (ProfileWear::add_patch).
fn strip(p: WearPlacement, centre: f32, band: vec2<f32>, direction: f32, surface: HeightTable, sign: f32, j: u32) -> Strip {
    let n = f32(params.ny);
    let cosine = abs(cos(p.contact_angle));
    let half = p.b * cosine;
    let below = max(-band.x, half) / half;
    let above = max(band.y, half) / half;
    let t = -p.b + (f32(j) + 0.5) * 2.0 * p.b / n;
    let u = direction * t * cosine;
    var stretch = above;
    if u < 0.0 {
        stretch = below;
    }
    let y = centre + direction * p.offset * cosine + u * stretch;
    // The local contact angle from the surface's slope, or the centre's where the profile ends.
    var tangent = tan(p.contact_angle);
    let up = height(surface, y + params.slope_step);
    let down = height(surface, y - params.slope_step);
    if up < NO_HEIGHT && down < NO_HEIGHT {
        let slope = (up - down) / (2.0 * params.slope_step);
        tangent = clamp(sign * slope, -MAX_TAN_ANGLE, MAX_TAN_ANGLE);
    }
    let share = max(cos(p.contact_angle) + sin(p.contact_angle) * tangent, 0.0);
    return Strip(y, 2.0 * half / n * stretch, share);
}

// ProfileWear::add_patch: the strips on one profile, each its area, the
// shares normalised so that the patch's total is kept.
fn add_patch(p: WearPlacement, base: u32, g: GridRecord, centre: f32, band: vec2<f32>, direction: f32, surface: HeightTable, sign: f32, per_mass: f32) {
    var total = 0.0;
    var weighted = 0.0;
    for (var j = 0u; j < params.ny; j++) {
        let m = strip_mass[p.strips + j];
        if m > 0.0 {
            total += m;
            weighted += m * strip(p, centre, band, direction, surface, sign, j).share;
        }
    }
    for (var j = 0u; j < params.ny; j++) {
        var m = strip_mass[p.strips + j];
        if m > 0.0 {
            let s = strip(p, centre, band, direction, surface, sign, j);
            // Without any positive share (or on a patch's own strips) the strips keep their own masses.
            if weighted > 0.0 && p.strip_layout == LAYOUT_ELLIPSE {
                m = m * s.share * total / weighted;
            }
            deposit(base, g, s.y - 0.5 * s.width, s.y + 0.5 * s.width, m * per_mass);
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn distribute_wear(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.n_samples {
        return;
    }
    let p = placements[id.x];
    let side = p.side;
    let wheel = params.wheel_heights[side];
    let rail = params.rail_heights[side];
    // A non-Hertzian patch's strips have no band (nor stretch): a zero band keeps them.
    var band = vec2<f32>(0.0, 0.0);
    if p.strip_layout == LAYOUT_ELLIPSE {
        band = vec2<f32>(-reach(wheel, rail, p, -1.0), reach(wheel, rail, p, 1.0));
    }
    // The strips run towards +y of the profile on the left wheel, −y on the right.
    let direction = select(-1.0, 1.0, side == 0u);
    let base = p.pass_index * params.cells_per_pass;
    // Wheel: area per metre travelled, over the circumference; rail: per wheel passing.
    let wheel_per_mass = p.dx / (params.density * 2.0 * PI * p.rolling_radius);
    add_patch(p, base, params.wheel_grids[side], p.y_wheel, band, direction, wheel, -1.0, wheel_per_mass);
    add_patch(p, base, params.rail_grids[side], p.y_rail, band, direction, rail, 1.0, p.dx / params.density);
}
