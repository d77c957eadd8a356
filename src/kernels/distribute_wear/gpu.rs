//! Host side of the `distribute_wear` kernel (`shaders/distribute_wear.wgsl`):
//! one invocation per wear sample, the cells of every pass in one buffer
//! of 64-bit fixed-point counts, as many passes per dispatch as the
//! adapter's storage-binding size allows.

use super::records::{GridRecord, HeightTable, NO_HEIGHT, WearBatchParams, WearPlacement};
use super::{GAP_SEARCH, PassWearGrids, WearBatch, band_sources};
use crate::contact::Side;
use crate::error::{Error, Result};
use crate::kernels::context::{Binding, GpuContext};
use crate::pass::StripLayout;
use crate::wear::distribute::{
    BAND_REACH, BAND_STEP, GRID_STEP, Heights, LateralGrid, ProfileWear, VIRTUAL_PENETRATION,
};
use crate::wear::law::STEEL_DENSITY;

/// Cross-section area of one count of a cell [m²]: a strip's share of a
/// sample is ~1e-15 m², resolved to 1e-10 of itself; a cell holds up to
/// 2⁶⁴ counts, and a pass's whole rail wear may reach 2⁶³ of them, 9.2e-7
/// m² (the standard pass's, R 300 m, is 9.3e-8 m² on non-Hertzian patches).
const QUANTUM: f64 = 1e-25;

/// Appends `h`'s heights to `buffer` (no profile: above NO_HEIGHT) and returns its table.
fn table(h: &Heights, buffer: &mut Vec<f32>) -> HeightTable {
    let (y0, z) = h.samples();
    let offset = buffer.len() as u32;
    buffer.extend(z.iter().map(|&v| {
        if v.is_finite() {
            v as f32
        } else {
            (2.0 * NO_HEIGHT) as f32
        }
    }));
    HeightTable {
        offset,
        n: z.len() as u32,
        y0: y0 as f32,
        step: BAND_STEP as f32,
    }
}

fn grid(g: &LateralGrid, offset: usize) -> GridRecord {
    GridRecord {
        offset: offset as u32,
        n: g.n as u32,
        y0: g.y0 as f32,
        step: g.step as f32,
    }
}

/// Lays `batch` onto its grids in dispatches that fit the adapter's limits.
pub fn run(gpu: &GpuContext, batch: &WearBatch) -> Result<Vec<PassWearGrids>> {
    let surfaces = batch.surfaces;
    let samples = batch.passes.iter().flat_map(|p| &p.0);
    let ny = samples
        .clone()
        .map(|s| s.strip_mass.len())
        .max()
        .unwrap_or(1);
    if samples.clone().any(|s| s.strip_mass.len() != ny) {
        return Err(Error::Gpu(
            "the wear samples of a batch must all be solved, on one FASTSIM grid".into(),
        ));
    }
    let mut heights = Vec::new();
    let wheel_heights = surfaces
        .wheel_heights
        .each_ref()
        .map(|h| table(h, &mut heights));
    let rail_heights = surfaces
        .rail_heights
        .each_ref()
        .map(|h| table(h, &mut heights));
    let nw = surfaces.wheel_grid.n;
    let (nr0, nr1) = (surfaces.rail_grids[0].n, surfaces.rail_grids[1].n);
    let cells_per_pass = 2 * nw + nr0 + nr1;
    let mut params = WearBatchParams {
        ny: ny as u32,
        cells_per_pass: cells_per_pass as u32,
        wheel_heights,
        rail_heights,
        wheel_grids: [
            grid(&surfaces.wheel_grid, 0),
            grid(&surfaces.wheel_grid, nw),
        ],
        rail_grids: [
            grid(&surfaces.rail_grids[0], 2 * nw),
            grid(&surfaces.rail_grids[1], 2 * nw + nr0),
        ],
        quantum: QUANTUM as f32,
        density: STEEL_DENSITY as f32,
        gap_search: GAP_SEARCH as f32,
        virtual_penetration: VIRTUAL_PENETRATION as f32,
        band_step: BAND_STEP as f32,
        band_reach: BAND_REACH as f32,
        slope_step: (0.5 * GRID_STEP) as f32,
        ..Default::default()
    };
    let binding = gpu.binding_limit();
    let cell_bytes = cells_per_pass * 2 * size_of::<u32>();
    let mut out = Vec::with_capacity(batch.passes.len());
    let mut start = 0;
    while start < batch.passes.len() {
        // As many passes as keep the cells, placements and strips within one binding each.
        let (mut n_samples, mut end) = (0, start);
        while end < batch.passes.len() {
            let more = n_samples + batch.passes[end].0.len();
            let fits = (end + 1 - start) * cell_bytes <= binding
                && more * size_of::<WearPlacement>() <= binding
                && more * ny * size_of::<f32>() <= binding;
            if end > start && !fits {
                break;
            }
            (n_samples, end) = (more, end + 1);
        }
        let mut placements = Vec::with_capacity(n_samples);
        let mut strips = Vec::with_capacity(n_samples * ny);
        for (k, (samples, dx)) in batch.passes[start..end].iter().enumerate() {
            // The rail takes the larger area of a mass (no 2πr): it bounds every cell.
            let rail_area: f64 =
                samples.iter().flat_map(|s| &s.strip_mass).sum::<f64>() * dx / STEEL_DENSITY;
            if rail_area > 2f64.powi(63) * QUANTUM {
                return Err(Error::Gpu(format!(
                    "a pass's wear ({rail_area:.2e} m² on a rail) exceeds the GPU cells' range of {:.1e} m² (use --backend cpu)",
                    2f64.powi(63) * QUANTUM
                )));
            }
            let sources = band_sources(samples);
            for (s, &source) in samples.iter().zip(&sources) {
                let band = samples[source];
                placements.push(WearPlacement {
                    pass_index: k as u32,
                    side: match s.side {
                        Side::Left => 0,
                        Side::Right => 1,
                    },
                    strips: strips.len() as u32,
                    strip_layout: crate::kernels::code::layout(s.layout),
                    offset: match s.layout {
                        StripLayout::Patch { offset } => offset as f32,
                        StripLayout::Ellipse => 0.0,
                    },
                    y_wheel: s.y_wheel as f32,
                    y_rail: s.y_rail as f32,
                    contact_angle: s.contact_angle as f32,
                    b: s.b as f32,
                    approach: s.approach as f32,
                    rolling_radius: s.rolling_radius as f32,
                    dx: *dx as f32,
                    band_y_wheel: band.y_wheel as f32,
                    band_y_rail: band.y_rail as f32,
                    band_contact_angle: band.contact_angle as f32,
                    ..Default::default()
                });
                strips.extend(s.strip_mass.iter().map(|&m| m as f32));
            }
        }
        if strips.is_empty() {
            strips.push(0.0);
        }
        params.n_samples = placements.len() as u32;
        let n_passes = end - start;
        let bytes = gpu.dispatch(
            super::NAME,
            bytemuck::bytes_of(&params),
            &[
                Binding::Input(bytemuck::cast_slice(&placements)),
                Binding::Input(bytemuck::cast_slice(&strips)),
                Binding::Input(bytemuck::cast_slice(&heights)),
                Binding::Output(n_passes * cell_bytes),
            ],
            placements.len(),
            1,
        )?;
        let counts: Vec<u32> = bytemuck::pod_collect_to_vec(&bytes[0]);
        for block in counts.chunks(2 * cells_per_pass).take(n_passes) {
            let area = |first: usize, n: usize| -> Vec<f64> {
                block[2 * first..2 * (first + n)]
                    .chunks(2)
                    .map(|w| (f64::from(w[1]) * 4_294_967_296.0 + f64::from(w[0])) * QUANTUM)
                    .collect()
            };
            let wear = |g: &LateralGrid, first: usize| ProfileWear {
                grid: g.clone(),
                area: area(first, g.n),
            };
            out.push(PassWearGrids {
                wheels: [
                    wear(&surfaces.wheel_grid, 0),
                    wear(&surfaces.wheel_grid, nw),
                ],
                rails: [
                    wear(&surfaces.rail_grids[0], 2 * nw),
                    wear(&surfaces.rail_grids[1], 2 * nw + nr0),
                ],
            });
        }
        start = end;
    }
    Ok(out)
}
