//! The direct 1-norm LP on every backend compiled in, on the same inputs as `polar.rs`, so that
//! one `cargo bench` gives the ratios.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sfc_benches::{SCALING, bench_checked, paper_flask, scaling_case};
use sfc_core::{Distributor, Tolerance};
use sfc_l1lp::{BACKENDS, backend};

fn method(name: &str, g: &sfc_core::Grasp) -> Box<dyn Distributor> {
    backend(name, g.clone())
        .expect("compiled in")
        .expect("backend builds")
}

fn flask(c: &mut Criterion) {
    let (g, wrenches) = paper_flask();
    let mut group = c.benchmark_group("flask-J10-K1");
    group.sample_size(10);
    for name in BACKENDS {
        let mut m = method(name, &g);
        // The expected answer: s(0), and verify() on every point in bench_checked.
        let s0 = m.distribute(&wrenches[0]).expect("force-closure").s;
        assert!((s0 - 15.693).abs() < 5e-4, "{name}: s(0) = {s0}");
        let id = BenchmarkId::from_parameter(format!("l1lp-{name}"));
        bench_checked(
            &mut group,
            id,
            m.as_mut(),
            &g,
            &wrenches,
            Tolerance::uniform(1e-7),
        );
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
        for name in BACKENDS {
            let mut m = method(name, &g);
            let id = BenchmarkId::new(format!("l1lp-{name}"), case.label());
            bench_checked(
                &mut group,
                id,
                m.as_mut(),
                &g,
                wrenches,
                Tolerance::uniform(1e-7),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, flask, scaling);
criterion_main!(benches);
