//! What `--gradient` costs over the plain solve, as `benches/gradient.rs` measures it, but with
//! the two timed in alternating passes over the same wrenches (300 of each): on a shared machine
//! the noise between criterion's separate measurements is as large as the gradient itself on
//! the polar method's sub-microsecond warm solves. Prints per wrench the least and the median
//! pass of each, and their ratios.
//!
//! `cargo run --release -p sfc-benches --example gradient_interleaved`

use sfc_benches::{flask_random_wrenches, solve_all, solve_all_with_gradient};
use sfc_core::{Contact, Distributor, Grasp, Linearization, Model, Wrench};
use sfc_scenarios::flask;

const PASSES: usize = 300;

/// The least and the median of `times`.
fn least_and_median(mut times: Vec<f64>) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    (times[0], times[times.len() / 2])
}

/// Alternating passes of the plain solve and the solve with its gradient: the least and the
/// median pass of each, per wrench (us).
fn measure(method: &mut dyn Distributor, contacts: &[Contact], wrenches: &[Wrench]) -> [f64; 4] {
    let (mut plain, mut with) = (Vec::new(), Vec::new());
    let mut total = 0.0;
    let per = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e6 / wrenches.len() as f64;
    for _ in 0..PASSES {
        let t = std::time::Instant::now();
        total += solve_all(method, wrenches);
        plain.push(per(t));
        let t = std::time::Instant::now();
        total += solve_all_with_gradient(method, contacts, wrenches);
        with.push(per(t));
    }
    assert!(
        total.is_finite(),
        "a wrench without an optimum or a dual point"
    );
    let (a, b) = (least_and_median(plain), least_and_median(with));
    [a.0, a.1, b.0, b.1]
}

fn main() {
    let model = Model::soft_linear(0.2, 0.4).expect("valid");
    let s = flask::scenario(301, model).expect("the flask");
    let random = flask_random_wrenches(&s.wrenches);
    for (workload, wrenches) in [("flask-trajectory", &s.wrenches), ("flask-random", &random)] {
        let grasp = Grasp::new(
            s.contacts.clone(),
            Linearization::new(10, 1).expect("valid"),
        )
        .expect("the flask");
        let mut polar = sfc_polar::Polar::new(grasp);
        let mut exact = sfc_socp::Native::new(s.contacts.clone());
        for (name, method) in [
            ("polar", &mut polar as &mut dyn Distributor),
            ("exact", &mut exact as &mut dyn Distributor),
        ] {
            let [a_min, a_med, b_min, b_med] = measure(method, &s.contacts, wrenches);
            println!(
                "{name} {workload}: solve {a_min:.3} us (median {a_med:.3}), with the gradient \
                 {b_min:.3} us (median {b_med:.3}): {:.2}x (medians {:.2}x)",
                b_min / a_min,
                b_med / a_med
            );
        }
    }
}
