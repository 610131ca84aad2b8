//! What `--gradient` costs over the plain solve, on the flask trajectory (soft-linear, polar at
//! `J = 10, K = 1`, and the exact solver), and on random wrenches of the flask grasp: each
//! wrench solved ([`sfc_benches::solve_all`]), then with the gradient of `s` and the verdict on
//! degeneracy that `sfc solve --gradient` adds ([`sfc_benches::solve_all_with_gradient`]).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sfc_benches::{flask_random_wrenches, solve_all, solve_all_with_gradient};
use sfc_core::{Distributor, Grasp, Linearization, Model};
use sfc_scenarios::flask;

fn bench(c: &mut Criterion) {
    let model = Model::soft_linear(0.2, 0.4).expect("valid");
    let s = flask::scenario(301, model).expect("the flask");
    let random = flask_random_wrenches(&s.wrenches);
    let grasp = Grasp::new(
        s.contacts.clone(),
        Linearization::new(10, 1).expect("valid"),
    )
    .expect("the flask");
    let mut group = c.benchmark_group("gradient");
    for (name, wrenches) in [("flask-trajectory", &s.wrenches), ("flask-random", &random)] {
        group.throughput(Throughput::Elements(wrenches.len() as u64));
        let mut polar = sfc_polar::Polar::new(grasp.clone());
        let mut exact = sfc_socp::Native::new(s.contacts.clone());
        for (method, m) in [
            ("polar", &mut polar as &mut dyn Distributor),
            ("exact", &mut exact as &mut dyn Distributor),
        ] {
            // Every answer checked once: each wrench is optimal with a dual point.
            assert!(
                solve_all_with_gradient(m, &s.contacts, wrenches).is_finite(),
                "{method} {name}: a wrench without an optimum or a dual point"
            );
            group.bench_function(format!("{method}/{name}/solve"), |b| {
                b.iter(|| solve_all(m, wrenches))
            });
            group.bench_function(format!("{method}/{name}/solve+gradient"), |b| {
                b.iter(|| solve_all_with_gradient(m, &s.contacts, wrenches))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
