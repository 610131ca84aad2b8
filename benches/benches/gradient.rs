//! What `--gradient` costs over the plain solve, on the flask trajectory (soft-linear, polar at
//! `J = 10, K = 1`, and the exact solver), and on random wrenches of the flask grasp: each
//! wrench solved, then with the gradient of `s` ([`sfc_core::gradient::gradient`]) and the check
//! of degeneracy that `sfc solve --gradient` adds.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sfc_core::gradient::{TIGHT, degenerate_exact, gradient};
use sfc_core::{Distributor, Grasp, Linearization, Model, Wrench};
use sfc_scenarios::{flask, generate};

fn workloads() -> Vec<(&'static str, Vec<sfc_core::Contact>, Vec<Wrench>)> {
    let model = Model::soft_linear(0.2, 0.4).expect("valid");
    let s = flask::scenario(301, model).expect("the flask");
    let f = s
        .wrenches
        .iter()
        .map(|w| w.fixed_rows::<3>(0).norm())
        .fold(0.0, f64::max);
    let m = s
        .wrenches
        .iter()
        .map(|w| w.fixed_rows::<3>(3).norm())
        .fold(0.0, f64::max);
    let random = generate::wrenches(&mut generate::rng(11), 301, f, m);
    vec![
        ("flask-trajectory", s.contacts.clone(), s.wrenches.clone()),
        ("flask-random", s.contacts, random),
    ]
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("gradient");
    for (name, contacts, wrenches) in workloads() {
        group.throughput(Throughput::Elements(wrenches.len() as u64));
        let grasp = Grasp::new(contacts.clone(), Linearization::new(10, 1).expect("valid"))
            .expect("the flask");
        let mut polar = sfc_polar::Polar::new(grasp);
        let mut exact = sfc_socp::Native::new(contacts.clone());
        // Every answer checked once: the gradient exists on every point.
        for w in &wrenches {
            for d in [polar.distribute(w), exact.distribute(w)] {
                let d = d.expect("the flask is force closure");
                assert!(d.dual.is_some(), "{name}: no dual point");
            }
        }
        group.bench_function(format!("polar/{name}/solve"), |b| {
            b.iter(|| {
                wrenches
                    .iter()
                    .map(|w| polar.distribute(w).map_or(0.0, |d| d.s))
                    .sum::<f64>()
            })
        });
        group.bench_function(format!("polar/{name}/solve+gradient"), |b| {
            b.iter(|| {
                let mut total = 0.0;
                for w in &wrenches {
                    if let Ok(d) = polar.distribute(w)
                        && let Some(u) = d.dual
                    {
                        // The polar method's own verdict, as `sfc solve --gradient` reads it.
                        let g = gradient(&contacts, &d.forces, &u);
                        let flag = d.degenerate.unwrap_or(true);
                        total += g.wrench[0] + f64::from(u8::from(flag));
                    }
                }
                total
            })
        });
        group.bench_function(format!("exact/{name}/solve"), |b| {
            b.iter(|| {
                wrenches
                    .iter()
                    .map(|w| exact.distribute(w).map_or(0.0, |d| d.s))
                    .sum::<f64>()
            })
        });
        group.bench_function(format!("exact/{name}/solve+gradient"), |b| {
            b.iter(|| {
                let mut total = 0.0;
                for w in &wrenches {
                    if let Ok(d) = exact.distribute(w)
                        && let Some(u) = d.dual
                    {
                        let g = gradient(&contacts, &d.forces, &u);
                        let flag = degenerate_exact(&contacts, &d.forces, &u, TIGHT);
                        total += g.wrench[0] + f64::from(u8::from(flag));
                    }
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
