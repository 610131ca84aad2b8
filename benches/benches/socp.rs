//! The exact SOCP on clarabel, on the same inputs as `polar.rs` (the flask and the scaling
//! family's grasps; the SOCP has no `J` or `K`, so its cost depends on `m` only).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sfc_benches::{SCALING, check_all, paper_flask, scaling_case, solve_all};
use sfc_core::{Distributor, Tolerance};
use sfc_socp::Socp;
use std::hint::black_box;

fn flask(c: &mut Criterion) {
    let (g, wrenches) = paper_flask();
    let mut m = Socp::new(g.contacts().to_vec()).expect("builds");
    // The expected answer: below the linearized 15.693 at t = 0, and verify() on every point.
    let s0 = m.distribute(&wrenches[0]).expect("force-closure").s;
    assert!(s0 < 15.693 && s0 > 14.0, "s(0) = {s0}");
    check_all(&mut m, &g, &wrenches, Tolerance::uniform(1e-7));
    let mut group = c.benchmark_group("flask-J10-K1");
    group.throughput(Throughput::Elements(wrenches.len() as u64));
    group.sample_size(10);
    group.bench_function("socp", |b| {
        b.iter(|| black_box(solve_all(&mut m, &wrenches)))
    });
    group.finish();
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for case in SCALING {
        let (g, wrenches) = scaling_case(case);
        let mut m = Socp::new(g.contacts().to_vec()).expect("builds");
        check_all(&mut m, &g, &wrenches, Tolerance::uniform(1e-7));
        group.throughput(Throughput::Elements(wrenches.len() as u64));
        group.bench_with_input(
            BenchmarkId::new("socp", case.label()),
            &wrenches,
            |b, ws| b.iter(|| black_box(solve_all(&mut m, ws))),
        );
    }
    group.finish();
}

criterion_group!(benches, flask, scaling);
criterion_main!(benches);
