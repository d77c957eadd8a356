//! The standard pass (`railwear::pass::standard`), the workload every
//! speed comparison uses: `cpu_standard_pass_1` (one pass, one thread) and
//! `{cpu|gpu}_standard_pass_{n}` (n passes through `Backend::passes` in
//! batches of up to 1000, FASTSIM wear samples included; the GPU's returns
//! after its readback, so each timed call includes the device's work). The batch sizes are 1 000
//! and 10 000, or those listed in `RAILWEAR_BENCH_PASSES` (e.g. `16,64`: a
//! batch of 10 000 takes a quarter of an hour per sample on two cores).
//! The GPU benches are left out, with a message, where no adapter exists.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use railwear::backend::gpu::GpuBackend;
use railwear::backend::{Backend, CpuBackend, PassBatch};
use railwear::pass::standard::StandardPass;

fn standard_pass(c: &mut Criterion) {
    let standard = StandardPass::new().unwrap();
    let setup = standard.setup().unwrap();
    let mut g = c.benchmark_group("pass");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1));
    g.bench_function("cpu_standard_pass_1", |b| {
        b.iter(|| setup.run(&standard.params).unwrap())
    });
    let sizes: Vec<usize> = std::env::var("RAILWEAR_BENCH_PASSES")
        .unwrap_or_else(|_| "1000,10000".into())
        .split(',')
        .map(|n| {
            n.trim()
                .parse()
                .expect("RAILWEAR_BENCH_PASSES lists batch sizes")
        })
        .collect();
    let gpu = GpuBackend::new().expect("the GPU backend starts or finds no adapter");
    if gpu.is_none() {
        eprintln!("no GPU adapter: the gpu_* benches are left out");
    }
    for n in sizes {
        // Batches of at most 1000 passes: a standard pass's wear samples take ~9 MB.
        let batches: Vec<PassBatch> = (0..n)
            .step_by(1000)
            .map(|first| PassBatch {
                passes: vec![(&setup, standard.params); 1000.min(n - first)],
            })
            .collect();
        let run = |backend: &dyn Backend| {
            for batch in &batches {
                drop(backend.integrate_pass(batch).unwrap());
            }
        };
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(format!("cpu_standard_pass_{n}"), |b| {
            b.iter(|| run(&CpuBackend))
        });
        if let Some(gpu) = &gpu {
            g.bench_function(format!("gpu_standard_pass_{n}"), |b| b.iter(|| run(gpu)));
        }
    }
    g.finish();
}

criterion_group!(benches, standard_pass);
criterion_main!(benches);
