//! Ferrari and Canny's Q1 per grasp: the flask linearized (J = 10, 32, 64; K = 1) and its exact
//! cones bracketed to 1e-3, both soft models. `scripts/quality_speed.py` times scipy's
//! ConvexHull (qhull) on the same primitive wrenches, the peer every grasp library calls, and
//! reads this bench's medians from the same session.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sfc_core::{Grasp, Linearization, Model};
use std::hint::black_box;

fn flask(model: Model) -> Vec<sfc_core::Contact> {
    sfc_scenarios::flask::scenario(1, model)
        .expect("the flask")
        .contacts
}

fn q1(c: &mut Criterion) {
    let soft_linear = Model::SoftLinear { mu: 0.2, mu_s: 0.4 };
    let mut group = c.benchmark_group("quality-flask");
    for j in [10usize, 32, 64] {
        let g = Grasp::new(flask(soft_linear), Linearization::new(j, 1).expect("valid"))
            .expect("valid");
        // The expected answers (tests/test_quality.py holds them against qhull to 1e-9).
        let expected = match j {
            10 => 0.012_184_036_166,
            32 => 0.012_277_451_200,
            _ => 0.012_284_947_659,
        };
        let q = sfc_quality::linearized(&g, None).expect("answers").q1;
        assert!((q - expected).abs() < 1e-11, "J = {j}: {q}");
        group.bench_function(BenchmarkId::new("linearized", format!("J{j}-K1")), |b| {
            b.iter(|| sfc_quality::linearized(black_box(&g), None).expect("answers"))
        });
    }
    for model in [soft_linear, Model::SoftElliptic { mu: 0.2, mu_s: 0.4 }] {
        let contacts = flask(model);
        let e = sfc_quality::exact(&contacts, None, 1e-3).expect("brackets");
        assert!(e.q1_upper <= e.q1_lower * (1.0 + 1e-3));
        group.bench_function(BenchmarkId::new("exact-1e-3", model.name()), |b| {
            b.iter(|| sfc_quality::exact(black_box(&contacts), None, 1e-3).expect("brackets"))
        });
    }
    group.finish();
}

criterion_group!(benches, q1);
criterion_main!(benches);
