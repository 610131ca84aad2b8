//! The exact problem on the workloads users bring, native against clarabel on the same wrenches:
//! the flask trajectory (the easiest: each point starts from the last), the flask grasp with
//! random wrenches, random mixed grasps of 2-6 contacts, the degenerate families (coplanar
//! contacts, antipodal pairs, rings, duplicated contacts, `mu = 1e-3`), wrenches that no force
//! balances, and m = 20, 50 and 200 contacts.
//!
//! Every answer is checked before anything is timed: `verify` on the forces, and
//! `sfc_core::certifies_infeasible` on every "infeasible". A wrench that either backend leaves
//! undecided is dropped from the timed set of both (and the count printed), so that both time
//! the same wrenches.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::Rng;
use sfc_core::{
    Contact, DistributeError, Distributor, Model, Tolerance, Vec3, Wrench, certifies_infeasible,
    verify,
};
use sfc_scenarios::flask;
use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape, unit_vector};

/// One workload: grasps, each with its wrenches.
struct Workload {
    name: &'static str,
    grasps: Vec<(Vec<Contact>, Vec<Wrench>)>,
}

fn flask_contacts() -> (Vec<Contact>, Vec<Wrench>) {
    let model = Model::soft_linear(0.2, 0.4).expect("valid");
    let s = flask::scenario(301, model).expect("the flask is valid");
    (s.contacts, s.wrenches)
}

/// Random wrenches on the scale of the flask trajectory's own (its largest force and moment).
fn flask_random() -> Workload {
    let (contacts, trajectory) = flask_contacts();
    Workload {
        name: "flask-random",
        grasps: vec![(contacts, sfc_benches::flask_random_wrenches(&trajectory))],
    }
}

fn random_grasps(
    name: &'static str,
    seed: u64,
    grasps: usize,
    mut contacts: impl FnMut(&mut generate::SeededRng) -> Vec<Contact>,
    per_grasp: usize,
    moments: f64,
) -> Workload {
    let mut rng = generate::rng(seed);
    let grasps = (0..grasps)
        .map(|_| {
            let c = contacts(&mut rng);
            let w = generate::wrenches(&mut rng, per_grasp, 10.0, moments);
            (c, w)
        })
        .collect();
    Workload { name, grasps }
}

fn mixed(rng: &mut generate::SeededRng, m: usize) -> Vec<Contact> {
    let mut spec = GraspSpec::new(Shape::Sphere { radius: 40.0 }, m, ModelKind::SoftElliptic);
    spec.models = ModelKind::ALL.to_vec();
    spec.sample(rng).expect("a grasp")
}

fn soft(rng: &mut generate::SeededRng) -> Model {
    let mu = rng.random_range(0.2..1.0);
    let mu_s = rng.random_range(0.2..2.0);
    if rng.random::<bool>() {
        Model::soft_linear(mu, mu_s).expect("valid")
    } else {
        Model::soft_elliptic(mu, mu_s).expect("valid")
    }
}

/// 3-6 contacts in the plane z = 0 with random normals.
fn coplanar(rng: &mut generate::SeededRng) -> Vec<Contact> {
    let m = rng.random_range(3..=6);
    (0..m)
        .map(|_| {
            let r = 40.0 * rng.random_range(0.0..1.0f64).sqrt();
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            let p = Vec3::new(r * a.cos(), r * a.sin(), 0.0);
            let n = unit_vector(rng);
            let model = soft(rng);
            Contact::new(p, n, None, model).expect("valid")
        })
        .collect()
}

/// Two soft fingers exactly opposed across a random diameter.
fn antipodal(rng: &mut generate::SeededRng) -> Vec<Contact> {
    let d = unit_vector(rng);
    let model = soft(rng);
    vec![
        Contact::new(d * 30.0, -d, None, model).expect("valid"),
        Contact::new(-d * 30.0, d, None, model).expect("valid"),
    ]
}

/// Exactly symmetric rings, a repeated contact, and friction of 1e-3, in turn.
fn degenerate(rng: &mut generate::SeededRng) -> Vec<Contact> {
    match rng.random_range(0..3) {
        0 => {
            let m = rng.random_range(3..=8);
            generate::ring(m, 30.0, 0.0, soft(rng)).expect("valid")
        }
        1 => {
            let m = rng.random_range(2..=5);
            let mut c = mixed(rng, m);
            c.push(c[0].clone());
            c
        }
        _ => {
            let mut spec = GraspSpec::new(Shape::Sphere { radius: 40.0 }, 3, ModelKind::SoftLinear);
            spec.models = vec![ModelKind::Point, ModelKind::SoftLinear];
            spec.mu = (1e-3, 1e-3);
            spec.mu_s = (1e-3, 1e-3);
            spec.sample(rng).expect("a grasp")
        }
    }
}

/// Pure moments on 2-4 point or soft contacts: the wrenches kept are the ones no force balances.
fn infeasible() -> Workload {
    let mut rng = generate::rng(17);
    let mut grasps = Vec::new();
    while grasps.len() < 40 {
        let m = rng.random_range(2..=4);
        let mut spec = GraspSpec::new(Shape::Sphere { radius: 40.0 }, m, ModelKind::Point);
        spec.models = vec![
            ModelKind::Point,
            ModelKind::SoftLinear,
            ModelKind::SoftElliptic,
        ];
        let contacts = spec.sample(&mut rng).expect("a grasp");
        let mut clarabel = sfc_socp::Clarabel::new(contacts.clone()).expect("builds");
        let wrenches: Vec<Wrench> = (0..16)
            .map(|_| {
                let m = unit_vector(&mut rng) * rng.random_range(10.0..500.0);
                Wrench::new(0.0, 0.0, 0.0, m[0], m[1], m[2])
            })
            .filter(|w| {
                matches!(
                    clarabel.distribute(w),
                    Err(DistributeError::Infeasible { .. })
                )
            })
            .collect();
        if !wrenches.is_empty() {
            grasps.push((contacts, wrenches));
        }
    }
    Workload {
        name: "infeasible",
        grasps,
    }
}

fn workloads() -> Vec<Workload> {
    let (contacts, trajectory) = flask_contacts();
    vec![
        Workload {
            name: "flask-trajectory",
            grasps: vec![(contacts, trajectory)],
        },
        flask_random(),
        random_grasps(
            "mixed-2-6",
            3,
            40,
            |r| {
                let m = r.random_range(2..=6);
                mixed(r, m)
            },
            16,
            400.0,
        ),
        random_grasps("coplanar", 5, 40, coplanar, 16, 400.0),
        random_grasps("antipodal", 7, 40, antipodal, 16, 400.0),
        random_grasps("rings-duplicated-mu1e-3", 9, 40, degenerate, 16, 400.0),
        infeasible(),
        random_grasps("m20", 13, 8, |r| mixed(r, 20), 16, 400.0),
        random_grasps("m50", 19, 4, |r| mixed(r, 50), 16, 400.0),
        random_grasps("m200", 23, 2, |r| mixed(r, 200), 16, 400.0),
    ]
}

/// The answer of one backend on one wrench, checked: `Some(true)` balanced, `Some(false)`
/// proven infeasible, `None` undecided.
fn checked(method: &mut dyn Distributor, contacts: &[Contact], w: &Wrench) -> Option<bool> {
    match method.distribute(w) {
        Ok(d) => {
            if let Err(e) = verify(contacts, w, &d, Tolerance::uniform(1e-7)) {
                panic!("{}: {e}", method.name());
            }
            Some(true)
        }
        Err(DistributeError::Infeasible { certificate }) => {
            if let Err(e) = certifies_infeasible(contacts, w, &certificate) {
                panic!("{}: certificate: {e}", method.name());
            }
            Some(false)
        }
        Err(_) => None,
    }
}

type Backend = fn(&[Contact]) -> Box<dyn Distributor>;

const BACKENDS: [(&str, Backend); 2] = [
    ("native", |c| Box::new(sfc_socp::Native::new(c.to_vec()))),
    ("clarabel", |c| {
        Box::new(sfc_socp::Clarabel::new(c.to_vec()).expect("builds"))
    }),
];

fn exact_workloads(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact-workloads");
    group.sample_size(10);
    for workload in workloads() {
        // The wrenches both backends decide, in the same verdict.
        let mut kept = Vec::new();
        let (mut dropped, mut infeasible) = (0, 0);
        for (contacts, wrenches) in &workload.grasps {
            let mut native = BACKENDS[0].1(contacts);
            let mut clarabel = BACKENDS[1].1(contacts);
            let mut keep = Vec::new();
            for w in wrenches {
                let n = checked(native.as_mut(), contacts, w);
                let c = checked(clarabel.as_mut(), contacts, w);
                match (n, c) {
                    (Some(a), Some(b)) => {
                        assert_eq!(a, b, "{}: native {a}, clarabel {b}", workload.name);
                        infeasible += usize::from(!a);
                        keep.push(*w);
                    }
                    _ => dropped += 1,
                }
            }
            kept.push((contacts.clone(), keep));
        }
        let total: usize = kept.iter().map(|(_, w)| w.len()).sum();
        eprintln!(
            "{}: {total} wrenches ({infeasible} infeasible), {dropped} undecided by a backend and dropped",
            workload.name
        );
        group.throughput(Throughput::Elements(total as u64));
        for (name, make) in BACKENDS {
            let mut methods: Vec<(Box<dyn Distributor>, &[Wrench])> =
                kept.iter().map(|(c, w)| (make(c), w.as_slice())).collect();
            group.bench_function(BenchmarkId::new(name, workload.name), |b| {
                b.iter(|| {
                    let mut total = 0.0;
                    for (m, wrenches) in methods.iter_mut() {
                        for w in wrenches.iter() {
                            total += match m.distribute(std::hint::black_box(w)) {
                                Ok(d) => d.s,
                                Err(DistributeError::Infeasible { .. }) => 0.0,
                                Err(_) => f64::NAN,
                            };
                        }
                    }
                    std::hint::black_box(total)
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, exact_workloads);
criterion_main!(benches);
