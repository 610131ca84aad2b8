//! Q1 and the friction margins against independent answers: the polar method's LP (24) and the
//! native exact solver for the same quantities, the nested linearizations, the exact support
//! functions. (The linearized Q1 against qhull is the Python package's test, `test_quality.py`.)

use sfc_core::{Contact, Distributor, Grasp, Linearization, Model, Wrench};
use sfc_quality::{Cones, Margin, Scale};
use sfc_scenarios::suite;

fn flask(model: Model) -> Vec<Contact> {
    sfc_scenarios::flask::scenario(1, model)
        .expect("the flask")
        .contacts
}

fn soft() -> [Model; 2] {
    [
        Model::SoftLinear { mu: 0.2, mu_s: 0.4 },
        Model::SoftElliptic { mu: 0.2, mu_s: 0.4 },
    ]
}

/// The agreement suite's grasps that are force closure at their own linearization.
fn closed_cases(random: u64) -> Vec<suite::Case> {
    let mut cases = suite::flask_cases();
    cases.truncate(2);
    cases.extend(suite::random_cases(random));
    cases.extend(suite::ring_cases());
    cases
        .into_iter()
        .filter(|c| {
            let g = Grasp::new(
                c.contacts.clone(),
                Linearization::new(c.j, c.k).expect("valid"),
            )
            .expect("valid");
            sfc_polar::force_closure(&g).is_ok_and(|f| f.force_closure)
        })
        .collect()
}

/// The worst wrench costs `1 / q1` to balance (the polar method, LP (24)), and no unit wrench
/// of a sample costs more; the vertex lies in the polar set (every `w_ij^T u <= 1`).
#[test]
fn linearized_q1_is_the_polar_method_s_worst_wrench() {
    let mut checked = 0;
    for c in closed_cases(60) {
        let g = Grasp::new(
            c.contacts.clone(),
            Linearization::new(c.j, c.k).expect("valid"),
        )
        .expect("valid");
        let q = sfc_quality::linearized(&g, None).expect("answers");
        assert!(q.force_closure && q.q1 > 0.0, "{}", c.label);
        let mut polar = sfc_polar::Polar::new(g.clone());
        let s = polar.distribute(&q.worst_wrench).expect("balanced").s;
        assert!(
            (s * q.q1 - 1.0).abs() < 1e-8,
            "{}: s {s} q1 {}",
            c.label,
            q.q1
        );
        let u = q.vertex.expect("a vertex");
        for w in g.columns() {
            let load: f64 = (0..6).map(|i| w[i] * u[i]).sum();
            assert!(load <= 1.0 + 1e-9, "{}: load {load}", c.label);
        }
        // Unit wrenches along the axes and their diagonals cost at most 1 / q1.
        let l = q.length;
        for i in 0..6 {
            for sign in [1.0, -1.0] {
                let mut w = Wrench::zeros();
                w[i] = sign * if i < 3 { 1.0 } else { l };
                let s = polar.distribute(&w).expect("force closure").s;
                assert!(s * q.q1 <= 1.0 + 1e-8, "{}: axis {i} s {s}", c.label);
            }
        }
        checked += 1;
    }
    assert!(checked >= 20, "{checked} grasps");
}

/// The exact bracket holds, narrowed to 1e-3, on the flask (both soft models) and the suite's
/// force-closure grasps: its upper point passes every contact's exact support function (load
/// at most 1), its lower bound is at least the inscribed linearizations' Q1.
#[test]
fn the_exact_bracket_holds_and_its_upper_point_is_in_the_exact_polar_set() {
    let mut grasps: Vec<(String, Vec<Contact>)> = soft()
        .iter()
        .map(|m| (format!("flask {}", m.name()), flask(*m)))
        .collect();
    grasps.extend(closed_cases(40).into_iter().map(|c| (c.label, c.contacts)));
    for (label, contacts) in grasps {
        let e = sfc_quality::exact(&contacts, None, 1e-3).expect("brackets");
        if !e.force_closure {
            continue;
        }
        assert!(
            e.q1_lower > 0.0 && e.q1_lower <= e.q1_upper,
            "{label}: {e:?}"
        );
        assert!(e.q1_upper <= e.q1_lower * (1.0 + 1e-3), "{label}: {e:?}");
        let u = e.upper_point.expect("a point");
        let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
        for c in &contacts {
            let load = c.model().polar_load(&c.dual(&uv));
            assert!(load <= 1.0 + 1e-12, "{label}: exact load {load}");
        }
        let norm = (0..6)
            .map(|i| (u[i] * if i < 3 { 1.0 } else { e.length }).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            (1.0 / norm - e.q1_upper).abs() <= 1e-12 * e.q1_upper,
            "{label}"
        );
        for (j, k) in [(4, 1), (8, 2)] {
            let g = Grasp::new(contacts.clone(), Linearization::new(j, k).expect("valid"))
                .expect("valid");
            let q = sfc_quality::linearized(&g, None).expect("answers");
            assert!(
                q.q1 <= e.q1_upper * (1.0 + 1e-9),
                "{label} J={j}: {} {e:?}",
                q.q1
            );
        }
    }
}

/// The exact worst wrench, solved by clarabel (independent of the native solver whose dual
/// points steer the upper bound): every unit wrench costs at most `1 / Q1`, so `1 / s` of the
/// worst wrench lies in the bracket; on the flask the upper bound's direction is a fixed point of
/// the ascent, where `1 / s` is the upper bound itself.
#[test]
fn the_exact_worst_wrench_costs_what_the_bracket_says_by_clarabel() {
    let mut grasps: Vec<(String, Vec<Contact>, bool)> = soft()
        .iter()
        .map(|m| (format!("flask {}", m.name()), flask(*m), true))
        .collect();
    grasps.extend(
        closed_cases(12)
            .into_iter()
            .map(|c| (c.label, c.contacts, false)),
    );
    for (label, contacts, tight) in grasps {
        let e = sfc_quality::exact(&contacts, None, 1e-3).expect("brackets");
        if !e.force_closure {
            continue;
        }
        let mut clarabel = sfc_socp::Clarabel::new(contacts.clone()).expect("builds");
        let s = clarabel.distribute(&e.worst_wrench).expect("balanced").s;
        // clarabel's optimum to about 1e-8 of s.
        let q = 1.0 / s;
        assert!(
            e.q1_lower <= q * (1.0 + 1e-7) && q <= e.q1_upper * (1.0 + 1e-7),
            "{label}: 1 / s = {q}, {e:?}"
        );
        if tight {
            assert!(
                (q / e.q1_upper - 1.0).abs() <= 1e-5,
                "{label}: 1 / s = {q}, upper {}",
                e.q1_upper
            );
        }
    }
}

/// Along nested linearizations (each holding the last one's edges: `J` and `K` doubled), the
/// linearized Q1 never decreases, and never passes the exact upper bound.
#[test]
fn q1_grows_along_nested_linearizations_up_to_the_exact_bracket() {
    for model in soft() {
        let contacts = flask(model);
        let e = sfc_quality::exact(&contacts, None, 1e-4).expect("brackets");
        let mut last = 0.0;
        for (j, k) in [(4, 1), (8, 2), (16, 4), (32, 8)] {
            let g = Grasp::new(contacts.clone(), Linearization::new(j, k).expect("valid"))
                .expect("valid");
            let q = sfc_quality::linearized(&g, None).expect("answers").q1;
            assert!(
                q >= last * (1.0 - 1e-12),
                "{} J={j} K={k}: {q} < {last}",
                model.name()
            );
            assert!(
                q <= e.q1_upper * (1.0 + 1e-12),
                "{}: {q} > {}",
                model.name(),
                e.q1_upper
            );
            last = q;
        }
        // The finest is within the truncation of a 32-gon of the exact answer.
        assert!(last >= e.q1_lower * (1.0 - 1e-2), "{}", model.name());
    }
}

/// The least factor at which `contacts` are force closure by the polar method's test (the test
/// `sfc closure` runs), by bisection: (not closed, closed) to `rel`.
fn closure_bisection(contacts: &[Contact], lin: Linearization, rel: f64) -> Option<(f64, f64)> {
    let closed = |c: f64| {
        let scaled: Vec<Contact> = contacts
            .iter()
            .map(|k| {
                k.with_model(k.model().scaled(c, c).expect("valid"))
                    .expect("valid")
            })
            .collect();
        let g = Grasp::new(scaled, lin).expect("valid");
        // `None` where the LP cannot decide: a case the comparison skips.
        sfc_polar::force_closure(&g).ok().map(|f| f.force_closure)
    };
    if !closed(1.0)? || closed(1e-6)? {
        return None;
    }
    let (mut lo, mut hi) = (1e-6, 1.0);
    while hi / lo - 1.0 > rel {
        let mid = (lo * hi).sqrt();
        if closed(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some((lo, hi))
}

/// The linearized friction margin equals the bisection on the polar method's force-closure test
/// to 1e-6 on the suite's grasps that need some of their friction.
#[test]
fn the_friction_margin_equals_a_bisection_on_the_closure_test() {
    let mut compared = 0;
    for c in closed_cases(120) {
        let lin = Linearization::new(c.j, c.k).expect("valid");
        let Some((lo, hi)) = closure_bisection(&c.contacts, lin, 1e-8) else {
            continue;
        };
        let m = sfc_quality::friction_margin(&c.contacts, Cones::Linearized(lin), Scale::Friction)
            .expect("answers");
        let Margin::Factor { upper, .. } = m else {
            panic!("{}: {m:?}, the closure test says ({lo}, {hi})", c.label);
        };
        assert!(
            (upper / hi - 1.0).abs() <= 1e-6,
            "{}: {upper} vs {hi}",
            c.label
        );
        compared += 1;
    }
    assert!(compared >= 5, "{compared} grasps need their friction");
}

/// Whether the native exact solver balances every axis wrench (force and moment, both signs) of
/// `contacts` with friction scaled by `c`.
fn native_closed(contacts: &[Contact], c: f64) -> bool {
    let scaled: Vec<Contact> = contacts
        .iter()
        .map(|k| {
            k.with_model(k.model().scaled(c, c).expect("valid"))
                .expect("valid")
        })
        .collect();
    let l = sfc_core::characteristic_length(&scaled);
    let mut native = sfc_socp::Native::new(scaled);
    (0..12).all(|a| {
        let mut w = Wrench::zeros();
        w[a / 2] = if a % 2 == 0 { 1.0 } else { -1.0 } * if a < 6 { 1.0 } else { l };
        native.distribute(&w).is_ok()
    })
}

/// The exact friction margin's bracket holds the threshold of the native exact solver (every
/// axis wrench balanced, by bisection).
#[test]
fn the_exact_margin_brackets_the_native_solver_s_threshold() {
    let mut compared = 0;
    for c in closed_cases(120) {
        if compared == 6 {
            break;
        }
        let m = sfc_quality::friction_margin(&c.contacts, Cones::Exact, Scale::Friction)
            .expect("answers");
        let Margin::Factor { lower, upper } = m else {
            continue;
        };
        // The native threshold, bisected to 1e-4 around the bracket.
        let (mut lo, mut hi) = (lower * 0.5, upper * 2.0);
        if native_closed(&c.contacts, lo) || !native_closed(&c.contacts, hi) {
            panic!(
                "{}: the native solver disagrees outside ({lower}, {upper})",
                c.label
            );
        }
        while hi / lo - 1.0 > 1e-4 {
            let mid = (lo * hi).sqrt();
            if native_closed(&c.contacts, mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        assert!(
            lo <= upper * (1.0 + 1e-4) && hi >= lower * (1.0 - 1e-4),
            "{}: native ({lo}, {hi}) outside ({lower}, {upper})",
            c.label
        );
        compared += 1;
    }
    assert!(compared >= 5, "{compared} grasps need their friction");
}
