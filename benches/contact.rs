//! Contact-mechanics benches (CPU, one thread): a contact table of 201
//! shifts, FASTSIM at 20 × 20 and 50 × 50, and the saturated laws.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use railwear::contact::CreepInput;
use railwear::contact::creep::{PolachParameters, polach, shen_hedrick_elkins};
use railwear::contact::fastsim::{FastsimParameters, TractionBound, fastsim};
use railwear::contact::geometry::{SearchParameters, Track, Wheelset};
use railwear::contact::table::ContactTable;
use railwear::profile::{rail::RailHead, s1002};
use std::hint::black_box;

/// A mid-saturation case with spin: 80 kN, a/b = 1.5, μ = 0.3.
fn case() -> CreepInput {
    CreepInput {
        a: 6e-3,
        b: 4e-3,
        fn_: 80e3,
        mu: 0.3,
        cksi: 1e-3,
        ceta: 1.5e-3,
        cphi: 0.5,
        g: 8.08e10,
        nu: 0.28,
    }
}

fn contact_table(c: &mut Criterion) {
    let w = s1002::s1002();
    let r = RailHead::Uic60.inclined(Some(40.0)).unwrap();
    let ws = Wheelset::symmetric(w, 1.36, 0.46);
    let tr = Track::symmetric(r, 1.435);
    let mut g = c.benchmark_group("contact");
    g.throughput(Throughput::Elements(201));
    g.bench_function("cpu_contact_table_201", |b| {
        b.iter(|| {
            ContactTable::build(
                black_box(&ws),
                &tr,
                -0.010,
                0.010,
                1e-4,
                SearchParameters::default(),
            )
            .unwrap()
        })
    });
    g.finish();
}

fn creep(c: &mut Criterion) {
    let inp = case();
    let mut g = c.benchmark_group("creep");
    g.throughput(Throughput::Elements(1));
    for n in [20, 50] {
        let p = FastsimParameters {
            nx: n,
            ny: n,
            bound: TractionBound::Parabolic,
            ..FastsimParameters::default()
        };
        g.bench_function(format!("cpu_fastsim_{n}x{n}"), |b| {
            b.iter(|| fastsim(black_box(&inp), &p))
        });
    }
    g.bench_function("cpu_shen_hedrick_elkins", |b| {
        b.iter(|| shen_hedrick_elkins(black_box(&inp)))
    });
    g.bench_function("cpu_polach", |b| {
        b.iter(|| polach(black_box(&inp), PolachParameters::default()))
    });
    g.finish();
}

criterion_group!(benches, contact_table, creep);
criterion_main!(benches);
