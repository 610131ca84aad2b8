//! The shared inputs of the criterion benches: the flask trajectory and the scaling family, each
//! with its expected answers checked before anything is timed (a fast wrong engine fails).

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Throughput};
use sfc_core::gradient::{TIGHT, degenerate_exact, gradient};
use sfc_core::{Contact, Distributor, Grasp, Linearization, Model, Tolerance, Wrench, verify};
use sfc_scenarios::{flask, generate};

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

pub use sfc_scenarios::scaling::{BENCH as SCALING, ScalingCase};

/// The grasp and 16 random wrenches of a scaling case ([`sfc_scenarios::scaling::random_wrenches`]).
pub fn scaling_case(case: ScalingCase) -> (Grasp, Vec<Wrench>) {
    let (contacts, wrenches) =
        sfc_scenarios::scaling::random_wrenches(case, 16).expect("valid scaling case");
    let g = Grasp::new(contacts, case.linearization().expect("valid")).expect("valid grasp");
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

/// 301 random wrenches (seed 11) on the scale of the flask trajectory `trajectory`'s own: its
/// largest force and its largest moment.
pub fn flask_random_wrenches(trajectory: &[Wrench]) -> Vec<Wrench> {
    let largest = |row: usize| {
        trajectory
            .iter()
            .map(|w| w.fixed_rows::<3>(row).norm())
            .fold(0.0, f64::max)
    };
    generate::wrenches(&mut generate::rng(11), 301, largest(0), largest(3))
}

/// [`solve_all`] with what `sfc solve --gradient` adds to each optimum: the gradient of `s`, and
/// the verdict on degeneracy (the method's own where it gives one, else
/// [`degenerate_exact`]'s). Returns a sum of them all, so that none is optimized away.
pub fn solve_all_with_gradient(
    method: &mut dyn Distributor,
    contacts: &[Contact],
    wrenches: &[Wrench],
) -> f64 {
    let mut total = 0.0;
    for w in wrenches {
        match method.distribute(std::hint::black_box(w)) {
            Ok(d) => {
                let Some(u) = d.dual else {
                    return f64::NAN;
                };
                let g = gradient(contacts, &d.forces, &u);
                let flag = d
                    .degenerate
                    .unwrap_or_else(|| degenerate_exact(contacts, &d.forces, &u, TIGHT));
                total += d.s + g.wrench[0] + f64::from(u8::from(flag));
            }
            Err(_) => return f64::NAN,
        }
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
