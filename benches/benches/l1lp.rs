//! The direct 1-norm LP on every backend compiled in, on the same inputs as `polar.rs`, so that
//! one `cargo bench` gives the ratios.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sfc_benches::{SCALING, check_all, paper_flask, scaling_case, solve_all};
use sfc_core::{Distributor, Tolerance};
use sfc_l1lp::{BACKENDS, backend};
use std::hint::black_box;

fn method(name: &str, g: &sfc_core::Grasp) -> Box<dyn Distributor> {
    backend(name, g.clone())
        .expect("compiled in")
        .expect("backend builds")
}

fn flask(c: &mut Criterion) {
    let (g, wrenches) = paper_flask();
    let mut group = c.benchmark_group("flask-J10-K1");
    group.throughput(Throughput::Elements(wrenches.len() as u64));
    group.sample_size(10);
    for name in BACKENDS {
        let mut m = method(name, &g);
        // The expected answer: s(0) and verify() on every point.
        let s0 = m.distribute(&wrenches[0]).expect("force-closure").s;
        assert!((s0 - 15.693).abs() < 5e-4, "{name}: s(0) = {s0}");
        check_all(m.as_mut(), &g, &wrenches, Tolerance::uniform(1e-7));
        group.bench_function(format!("l1lp-{name}"), |b| {
            b.iter(|| black_box(solve_all(m.as_mut(), &wrenches)))
        });
    }
    group.finish();
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for case in SCALING {
        let (g, wrenches) = scaling_case(case);
        // The general solvers are slow at large ml: two wrenches per iteration there.
        let wrenches = if case.ml() > 20_000 {
            &wrenches[..2]
        } else {
            &wrenches[..]
        };
        group.throughput(Throughput::Elements(wrenches.len() as u64));
        for name in BACKENDS {
            let mut m = method(name, &g);
            check_all(m.as_mut(), &g, wrenches, Tolerance::uniform(1e-7));
            group.bench_with_input(
                BenchmarkId::new(format!("l1lp-{name}"), case.label()),
                &wrenches,
                |b, ws| b.iter(|| black_box(solve_all(m.as_mut(), ws))),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, flask, scaling);
criterion_main!(benches);
