//! Backends on the same batches of typical patches:
//! `{cpu|gpu}_fastsim_20x20_{1000|10000}` and `{cpu|gpu}_she_{1000|10000}`
//! (the Shen–Hedrick–Elkins creep-force kernel). The GPU's `fastsim` returns
//! after its readback, so each timed call includes the device's work; the
//! GPU benches are left out, with a message, where no adapter exists.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use railwear::backend::gpu::GpuBackend;
use railwear::backend::{Backend, CpuBackend, CreepBatch, FastsimBatch};
use railwear::contact::creep::CreepMethod;

fn fastsim(c: &mut Criterion) {
    let gpu = GpuBackend::new().expect("the GPU backend starts or finds no adapter");
    if gpu.is_none() {
        eprintln!("no GPU adapter: the gpu_* benches are left out");
    }
    let mut g = c.benchmark_group("backend");
    g.sample_size(10);
    for n in [1000usize, 10_000] {
        let batch = FastsimBatch::typical(n, 1).expect("a valid batch");
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(format!("cpu_fastsim_20x20_{n}"), |b| {
            b.iter(|| CpuBackend.fastsim_strips(&batch).expect("solves"))
        });
        let creep = CreepBatch {
            problems: batch.problems.iter().map(|p| (p.input, p.kalker)).collect(),
            method: CreepMethod::ShenHedrickElkins,
        };
        g.bench_function(format!("cpu_she_{n}"), |b| {
            b.iter(|| CpuBackend.creep_forces(&creep).expect("solves"))
        });
        if let Some(gpu) = &gpu {
            g.bench_function(format!("gpu_fastsim_20x20_{n}"), |b| {
                b.iter(|| gpu.fastsim_strips(&batch).expect("solves"))
            });
            g.bench_function(format!("gpu_she_{n}"), |b| {
                b.iter(|| gpu.creep_forces(&creep).expect("solves"))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, fastsim);
criterion_main!(benches);
