//! The row space of `W` (`sfc_core::RowSpace`, once per grasp): nalgebra's SVD of the tall
//! `(D W)^T`, which the project uses, against faer (the stack's library for dense linear algebra
//! at size) on the same matrix, at `ml` from 1 200 to 100 800 (the scaling family's `m` series).
//! faer is measured here only; the measurement is why `RowSpace` does not use it (README.md).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sfc_scenarios::scaling::ScalingCase;

/// `(D W)^T` of the scaling case, row-major `ml x 6`, moment rows divided by the characteristic
/// length, as `RowSpace::new` builds it.
fn tall(case: ScalingCase) -> (Vec<f64>, Vec<[f64; 6]>, f64) {
    let (g, _) = sfc_benches::scaling_case(case);
    let length = sfc_core::characteristic_length(g.contacts());
    let columns: Vec<[f64; 6]> = g.columns().to_vec();
    let scale = [1.0, 1.0, 1.0, 1.0 / length, 1.0 / length, 1.0 / length];
    let flat = columns
        .iter()
        .flat_map(|w| (0..6).map(move |r| w[r] * scale[r]))
        .collect();
    (flat, columns, length)
}

fn nalgebra_singular_values(flat: &[f64]) -> Vec<f64> {
    let wt = nalgebra::DMatrix::from_row_slice(flat.len() / 6, 6, flat);
    let svd = wt.svd(false, true);
    let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

fn faer_singular_values(flat: &[f64]) -> Vec<f64> {
    let m = faer::Mat::<f64>::from_fn(flat.len() / 6, 6, |i, j| flat[i * 6 + j]);
    let svd = m.thin_svd().expect("faer's SVD converges");
    let mut s: Vec<f64> = (0..6).map(|i| svd.S().column_vector()[i]).collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

fn rowspace(c: &mut Criterion) {
    let mut group = c.benchmark_group("rowspace");
    group.sample_size(20);
    for m in [100, 1536, 8400] {
        let case = ScalingCase { m, j: 10, k: 1 };
        let (flat, columns, length) = tall(case);
        // The expected answer: both libraries give the same singular values (1e-12 of the
        // largest), and RowSpace sees full rank.
        let (a, b) = (nalgebra_singular_values(&flat), faer_singular_values(&flat));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-12 * a[0], "{a:?} {b:?}");
        }
        assert_eq!(sfc_core::RowSpace::new(columns.iter(), length).rank(), 6);
        let ml = case.ml();
        group.bench_function(BenchmarkId::new("RowSpace::new (nalgebra)", ml), |bench| {
            bench.iter(|| sfc_core::RowSpace::new(columns.iter(), length))
        });
        group.bench_function(BenchmarkId::new("nalgebra svd", ml), |bench| {
            bench.iter(|| nalgebra_singular_values(&flat))
        });
        group.bench_function(BenchmarkId::new("faer thin_svd", ml), |bench| {
            bench.iter(|| faer_singular_values(&flat))
        });
    }
    group.finish();
}

criterion_group!(benches, rowspace);
criterion_main!(benches);
