//! The shared inputs of the criterion benches: the flask trajectory and the scaling family, each
//! with its expected answers checked before anything is timed (a fast wrong engine fails).

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Throughput};
use sfc_core::{Distributor, Grasp, Linearization, Model, Tolerance, Wrench, verify};
use sfc_scenarios::flask;
use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape};

/// The flask grasp with `(J, K)` and its 301-point trajectory.
pub fn flask_case(model: Model, j: usize, k: usize) -> (Grasp, Vec<Wrench>) {
    let s = flask::scenario(301, model).expect("the flask is valid");
    let g = Grasp::new(s.contacts, Linearization::new(j, k).expect("valid (J, K)"))
        .expect("valid grasp");
    (g, s.wrenches)
}

/// The paper's example: soft-linear, `mu = 0.2`, `mu_s = 0.4`, `J = 10`, `K = 1` (36 columns).
pub fn paper_flask() -> (Grasp, Vec<Wrench>) {
    flask_case(Model::soft_linear(0.2, 0.4).expect("valid"), 10, 1)
}

/// One member of the scaling family.
#[derive(Debug, Clone, Copy)]
pub struct ScalingCase {
    /// Contacts.
    pub m: usize,
    /// Points per ring.
    pub j: usize,
    /// Rings (soft-elliptic contacts).
    pub k: usize,
}

impl ScalingCase {
    /// Edges per contact, `l = 2JK - J + 2`.
    pub fn l(&self) -> usize {
        2 * self.j * self.k - self.j + 2
    }
    /// `ml`.
    pub fn ml(&self) -> usize {
        self.m * self.l()
    }
    /// A label `m=.. l=.. ml=..`.
    pub fn label(&self) -> String {
        format!("m{}-l{}-ml{}", self.m, self.l(), self.ml())
    }
}

/// The scaling family: soft-elliptic contacts on a sphere, `ml` from 36 to about 10^5, varying `m`
/// at fixed `l` and `l` at fixed `m`.
pub const SCALING: [ScalingCase; 9] = [
    ScalingCase { m: 3, j: 10, k: 1 },
    ScalingCase { m: 8, j: 10, k: 1 },
    ScalingCase { m: 32, j: 10, k: 1 },
    ScalingCase { m: 8, j: 16, k: 4 },
    ScalingCase { m: 8, j: 32, k: 8 },
    ScalingCase { m: 8, j: 64, k: 16 },
    ScalingCase { m: 64, j: 16, k: 4 },
    ScalingCase {
        m: 50,
        j: 105,
        k: 10,
    },
    ScalingCase {
        m: 64,
        j: 64,
        k: 12,
    },
];

/// The grasp and 16 random wrenches of a scaling case (seeded; soft-elliptic on a sphere of
/// radius 40 mm, `mu` in 0.3..1, `mu_s` in 1..5 mm). Panics if the grasp is not force-closure
/// for these wrenches or an answer fails `verify`.
pub fn scaling_case(case: ScalingCase) -> (Grasp, Vec<Wrench>) {
    let spec = GraspSpec {
        mu: (0.3, 1.0),
        mu_s: (1.0, 5.0),
        ..GraspSpec::new(
            Shape::Sphere { radius: 40.0 },
            case.m,
            ModelKind::SoftElliptic,
        )
    };
    let mut rng = generate::rng(case.ml() as u64);
    let contacts = spec.sample(&mut rng).expect("valid spec");
    let g = Grasp::new(contacts, Linearization::new(case.j, case.k).expect("valid"))
        .expect("valid grasp");
    let wrenches = generate::wrenches(&mut rng, 16, 1.0, 20.0);
    (g, wrenches)
}

/// Solves every wrench once and checks each answer with `verify`; returns the sum of `s`.
pub fn check_all(
    method: &mut dyn Distributor,
    g: &Grasp,
    wrenches: &[Wrench],
    tol: Tolerance,
) -> f64 {
    let mut total = 0.0;
    for (i, w) in wrenches.iter().enumerate() {
        let d = method
            .distribute(w)
            .unwrap_or_else(|e| panic!("{}: wrench {i}: {e}", method.name()));
        if let Err(e) = verify(g.contacts(), w, &d, tol) {
            panic!("{}: wrench {i}: {e}", method.name());
        }
        total += d.s;
    }
    total
}

/// The timed body of every bench: solve each wrench once, return the sum of `s` (NaN on any
/// error, so that a failing engine cannot look fast).
pub fn solve_all(method: &mut dyn Distributor, wrenches: &[Wrench]) -> f64 {
    let mut total = 0.0;
    for w in wrenches {
        total += method
            .distribute(std::hint::black_box(w))
            .map(|d| d.s)
            .unwrap_or(f64::NAN);
    }
    total
}

/// One benchmark of every bench file: checks every answer with [`check_all`] first (a fast wrong
/// engine fails), then times [`solve_all`] over `wrenches`, reported per wrench.
pub fn bench_checked(
    group: &mut BenchmarkGroup<'_, WallTime>,
    id: BenchmarkId,
    method: &mut dyn Distributor,
    grasp: &Grasp,
    wrenches: &[Wrench],
    tol: Tolerance,
) {
    check_all(method, grasp, wrenches, tol);
    group.throughput(Throughput::Elements(wrenches.len() as u64));
    group.bench_function(id, |b| {
        b.iter(|| std::hint::black_box(solve_all(method, wrenches)))
    });
}
