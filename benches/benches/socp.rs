//! The exact problem on both backends, native and clarabel, on the same inputs as `polar.rs`
//! (the flask in both soft models, and the scaling family's grasps; the exact problem has no `J`
//! or `K`, so its cost depends on `m` only).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sfc_benches::{SCALING, bench_checked, flask_case, scaling_case};
use sfc_core::{Distributor, Model, Tolerance};

/// The exact methods by name: the native backend cold (`socp`, as the study names it), with
/// its default warm start along the trajectory (`socp-warm`), and its interior point alone,
/// cold (`socp-ipm`: what the active set buys), and clarabel.
fn methods(contacts: &[sfc_core::Contact]) -> Vec<(&'static str, Box<dyn Distributor>)> {
    let c = contacts.to_vec();
    vec![
        (
            "socp",
            Box::new(sfc_socp::Native::new(c.clone()).warm_start(false)),
        ),
        ("socp-warm", Box::new(sfc_socp::Native::new(c.clone()))),
        (
            "socp-ipm",
            Box::new(
                sfc_socp::Native::new(c.clone())
                    .warm_start(false)
                    .interior_point_only(),
            ),
        ),
        (
            "socp-clarabel",
            Box::new(sfc_socp::Clarabel::new(c).expect("builds")),
        ),
    ]
}

fn flask(c: &mut Criterion) {
    for (model, group) in [
        (Model::SoftLinear { mu: 0.2, mu_s: 0.4 }, "flask-J10-K1"),
        (Model::SoftElliptic { mu: 0.2, mu_s: 0.4 }, "flask-elliptic"),
    ] {
        let (g, wrenches) = flask_case(model, 10, 1);
        let mut group = c.benchmark_group(group);
        group.sample_size(10);
        for (name, mut m) in methods(g.contacts()) {
            // The expected answer: below the linearized 15.693 at t = 0 (soft-linear), and
            // verify() on every point in bench_checked.
            let s0 = m.distribute(&wrenches[0]).expect("force-closure").s;
            assert!(s0 < 15.693 && s0 > 14.0, "{name}: s(0) = {s0}");
            let id = BenchmarkId::from_parameter(name);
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
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for case in SCALING {
        let (g, wrenches) = scaling_case(case);
        for (name, mut m) in methods(g.contacts()) {
            let id = BenchmarkId::new(name, case.label());
            bench_checked(
                &mut group,
                id,
                m.as_mut(),
                &g,
                &wrenches,
                Tolerance::uniform(1e-7),
            );
        }
    }
    group.finish();
}

/// The native solver's cost in the number of contacts, m = 10 .. 1000 soft-elliptic fingers on
/// a sphere (16 random wrenches each, cold): the exact problem has no `l`, so this is its whole
/// scaling; the slope of log time against log m is what the O(m) claim predicts to be 1.
fn contacts(c: &mut Criterion) {
    use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape};
    let mut group = c.benchmark_group("exact-m");
    group.sample_size(10);
    for m in [10usize, 30, 100, 300, 1000] {
        let spec = GraspSpec::new(Shape::Sphere { radius: 40.0 }, m, ModelKind::SoftElliptic);
        let mut rng = generate::rng(7);
        let contacts = spec.sample(&mut rng).expect("a grasp");
        let wrenches = generate::wrenches(&mut rng, 16, 2.0, 80.0);
        let g = sfc_core::Grasp::new(
            contacts.clone(),
            sfc_core::Linearization::new(3, 1).expect("valid"),
        )
        .expect("valid");
        let mut native = sfc_socp::Native::new(contacts).warm_start(false);
        let id = BenchmarkId::new("socp", m);
        bench_checked(
            &mut group,
            id,
            &mut native,
            &g,
            &wrenches,
            Tolerance::uniform(1e-7),
        );
    }
    group.finish();
}

criterion_group!(benches, flask, scaling, contacts);
criterion_main!(benches);
