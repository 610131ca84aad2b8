//! The exact SOCP on clarabel, on the same inputs as `polar.rs` (the flask and the scaling
//! family's grasps; the SOCP has no `J` or `K`, so its cost depends on `m` only).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sfc_benches::{SCALING, bench_checked, paper_flask, scaling_case};
use sfc_core::{Distributor, Tolerance};
use sfc_socp::Socp;

fn flask(c: &mut Criterion) {
    let (g, wrenches) = paper_flask();
    let mut m = Socp::new(g.contacts().to_vec()).expect("builds");
    // The expected answer: below the linearized 15.693 at t = 0, and verify() on every point
    // in bench_checked.
    let s0 = m.distribute(&wrenches[0]).expect("force-closure").s;
    assert!(s0 < 15.693 && s0 > 14.0, "s(0) = {s0}");
    let mut group = c.benchmark_group("flask-J10-K1");
    group.sample_size(10);
    let id = BenchmarkId::from_parameter("socp");
    bench_checked(
        &mut group,
        id,
        &mut m,
        &g,
        &wrenches,
        Tolerance::uniform(1e-7),
    );
    group.finish();
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for case in SCALING {
        let (g, wrenches) = scaling_case(case);
        let mut m = Socp::new(g.contacts().to_vec()).expect("builds");
        let id = BenchmarkId::new("socp", case.label());
        bench_checked(
            &mut group,
            id,
            &mut m,
            &g,
            &wrenches,
            Tolerance::uniform(1e-7),
        );
    }
    group.finish();
}

criterion_group!(benches, flask, scaling);
criterion_main!(benches);
