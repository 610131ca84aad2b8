//! The polar method: the flask trajectory cold and warm, and the scaling family.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sfc_benches::{SCALING, check_all, paper_flask, scaling_case, solve_all};
use sfc_core::{Distributor, Tolerance};
use sfc_polar::Polar;
use std::hint::black_box;

fn flask(c: &mut Criterion) {
    let (g, wrenches) = paper_flask();
    // The expected answer: the digest's check value at t = 0, and verify() on every point.
    let mut p = Polar::new(g.clone());
    let s0 = p.distribute(&wrenches[0]).expect("force-closure").s;
    assert!((s0 - 15.693).abs() < 5e-4, "s(0) = {s0}");
    check_all(&mut p, &g, &wrenches, Tolerance::default());

    let mut group = c.benchmark_group("flask-J10-K1");
    group.throughput(Throughput::Elements(wrenches.len() as u64));
    for (name, warm, starts) in [
        ("polar-cold", false, true),
        ("polar-cold-from-origin", false, false),
        ("polar-warm", true, true),
    ] {
        let mut p = Polar::new(g.clone()).warm_start(warm);
        if !starts {
            p = p.without_starts();
        }
        group.bench_function(name, |b| b.iter(|| black_box(solve_all(&mut p, &wrenches))));
    }
    group.finish();
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for case in SCALING {
        let (g, wrenches) = scaling_case(case);
        let mut check = Polar::new(g.clone()).warm_start(false);
        check_all(&mut check, &g, &wrenches, Tolerance::default());
        group.throughput(Throughput::Elements(wrenches.len() as u64));
        let mut p = Polar::new(g.clone()).warm_start(false);
        group.bench_with_input(
            BenchmarkId::new("polar-cold", case.label()),
            &wrenches,
            |b, ws| b.iter(|| black_box(solve_all(&mut p, ws))),
        );
    }
    group.finish();
}

criterion_group!(benches, flask, scaling);
criterion_main!(benches);
