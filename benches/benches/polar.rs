//! The polar method: the flask trajectory cold and warm, and the scaling family.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sfc_benches::{SCALING, bench_checked, flask_case, paper_flask, scaling_case};
use sfc_core::{Distributor, Model, Tolerance};
use sfc_polar::Polar;

fn flask(c: &mut Criterion) {
    let (g, wrenches) = paper_flask();
    // The expected answer: docs/equations.md's check value at t = 0 (and verify() on every point,
    // in bench_checked, for every variant).
    let s0 = Polar::new(g.clone())
        .distribute(&wrenches[0])
        .expect("force-closure")
        .s;
    assert!((s0 - 15.693).abs() < 5e-4, "s(0) = {s0}");

    let mut group = c.benchmark_group("flask-J10-K1");
    for (name, warm, starts) in [
        ("polar-cold", false, true),
        ("polar-cold-from-origin", false, false),
        ("polar-warm", true, true),
    ] {
        let mut p = Polar::new(g.clone()).warm_start(warm);
        if !starts {
            p = p.without_starts();
        }
        let id = BenchmarkId::from_parameter(name);
        bench_checked(&mut group, id, &mut p, &g, &wrenches, Tolerance::default());
    }
    group.finish();
    // The elliptic flask at the paper's cell, beside the exact answer's bench (socp.rs).
    let (g, wrenches) = flask_case(Model::SoftElliptic { mu: 0.2, mu_s: 0.4 }, 10, 1);
    let mut group = c.benchmark_group("flask-elliptic");
    let mut p = Polar::new(g.clone()).warm_start(false);
    let id = BenchmarkId::from_parameter("polar-cold");
    bench_checked(&mut group, id, &mut p, &g, &wrenches, Tolerance::default());
    group.finish();
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for case in SCALING {
        let (g, wrenches) = scaling_case(case);
        let mut p = Polar::new(g.clone()).warm_start(false);
        let id = BenchmarkId::new("polar-cold", case.label());
        bench_checked(&mut group, id, &mut p, &g, &wrenches, Tolerance::default());
    }
    group.finish();
}

criterion_group!(benches, flask, scaling);
criterion_main!(benches);
