//! The standard pass on the CPU (one thread): the workload every speed
//! comparison uses (`railwear::pass::standard`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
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
    g.finish();
}

criterion_group!(benches, standard_pass);
criterion_main!(benches);
