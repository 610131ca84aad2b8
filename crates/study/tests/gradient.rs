//! The gradient of `s` ([`sfc_core::gradient`]) against central finite differences of each
//! method's own `s`, on seeded grasps of 3 to 6 contacts of mixed models: polar and l1lp on
//! `J = 6, K = 2`, and the exact solver (certified to 1e-13, [`tight_exact`]). Each parameter is
//! a field of the scenario file as written (the wrench, each position, each normal with the
//! tangent held as given, `mu`, `mu_s`), moved by steps from [`STEP`] of its kind's size (the
//! wrench's size, the grasp's characteristic length, 1 for the unit normal, `mu` or `mu_s`)
//! down, as [`finite_difference`] chooses them. A component's error is `|g - fd|` over `|fd|`,
//! floored at [`FLOOR`] of the kind's scale (`s` over that size). Optima flagged degenerate
//! (`degenerate_linearized`, `degenerate_exact`, at [`TIGHT`]) or near the edge of force closure
//! ([`MAX_RATIO`]) give subgradients or are solved to round-off only, and are counted, not
//! compared.

use sfc_core::gradient::{Gradient, degenerate_exact, degenerate_linearized, gradient};
use sfc_core::{Contact, Distribution, Distributor, Grasp, Linearization, Model, Wrench};
use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape};

/// A load within this of 1, or a force within this of zero (relative to `s`), is degenerate:
/// a step of the finite differences could cross the kink.
const TIGHT: f64 = 1e-4;

/// The most `s` over the wrench's size (forces and moments over the grasp's length) of an
/// optimum compared.
const MAX_RATIO: f64 = 100.0;

/// The first step of the finite differences, relative to the kind's size.
const STEP: f64 = 1e-4;

/// How closely (relative to the kind's scale) two successive central differences must agree for
/// their extrapolation to stand: about the round-off of `s` (1e-13 of it) over the shorter step.
const AGREE: f64 = 1e-7;

/// The floor of a component's error, relative to the kind's scale: the finite differences'
/// round-off (`s` to about 1e-14 over a step of 1e-5 is 1e-9 of the scale) stays below it.
const FLOOR: f64 = 1e-4;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Method {
    Polar,
    L1lp,
    Exact,
}

fn lin() -> Linearization {
    Linearization::new(6, 2).expect("valid")
}

fn solve(method: Method, contacts: &[Contact], w: &Wrench) -> Option<Distribution> {
    match method {
        Method::Polar => {
            let g = Grasp::new(contacts.to_vec(), lin()).ok()?;
            sfc_polar::Polar::new(g).distribute(w).ok()
        }
        Method::L1lp => {
            let g = Grasp::new(contacts.to_vec(), lin()).ok()?;
            sfc_l1lp::MicroLp::new(g).ok()?.distribute(w).ok()
        }
        Method::Exact => sfc_socp::Native::with_settings(contacts.to_vec(), tight_exact())
            .ok()?
            .distribute(w)
            .ok(),
    }
}

/// The exact solver certified to `1e-13` in place of its default `GAP_TOL = 1e-9`, so that the
/// finite differences resolve components down to `1e-13 / step` of their scale.
fn tight_exact() -> sfc_socp::native::Settings {
    sfc_socp::native::Settings {
        gap_tol: 1e-13,
        feas_tol: 1e-13,
        projected_tol: 8e-13,
        ..sfc_socp::native::Settings::default()
    }
}

/// The dual point the gradient uses: the method's own, or for l1lp (whose backends give none)
/// the polar method's on the same cones, a maximizer of the same LP (24).
fn dual(method: Method, contacts: &[Contact], w: &Wrench, d: &Distribution) -> Option<Wrench> {
    match method {
        Method::L1lp => solve(Method::Polar, contacts, w)?.dual,
        _ => d.dual,
    }
}

/// One field of the scenario: which, and how to move it.
#[derive(Clone, Copy, Debug)]
enum Field {
    Wrench(usize),
    Position(usize, usize),
    Normal(usize, usize),
    Mu(usize),
    MuS(usize),
}

fn rebuild(
    contacts: &[Contact],
    i: usize,
    f: impl Fn(&mut [f64; 3], &mut [f64; 3], &mut Model),
) -> Option<Vec<Contact>> {
    let mut out = contacts.to_vec();
    let c = &contacts[i];
    let (mut p, mut n) = ((*c.position()).into(), (*c.normal()).into());
    let mut model = *c.model();
    f(&mut p, &mut n, &mut model);
    out[i] = Contact::new(p.into(), n.into(), Some(*c.o()), model).ok()?;
    Some(out)
}

fn moved(contacts: &[Contact], w: &Wrench, field: Field, h: f64) -> Option<(Vec<Contact>, Wrench)> {
    let mut w = *w;
    let contacts = match field {
        Field::Wrench(k) => {
            w[k] += h;
            contacts.to_vec()
        }
        Field::Position(i, k) => rebuild(contacts, i, |p, _, _| p[k] += h)?,
        Field::Normal(i, k) => rebuild(contacts, i, |_, n, _| n[k] += h)?,
        Field::Mu(i) => rebuild(contacts, i, |_, _, m| {
            *m = match *m {
                Model::Point { mu } => Model::Point { mu: mu + h },
                Model::SoftLinear { mu, mu_s } => Model::SoftLinear { mu: mu + h, mu_s },
                Model::SoftElliptic { mu, mu_s } => Model::SoftElliptic { mu: mu + h, mu_s },
                other => other,
            }
        })?,
        Field::MuS(i) => rebuild(contacts, i, |_, _, m| {
            *m = match *m {
                Model::SoftLinear { mu, mu_s } => Model::SoftLinear { mu, mu_s: mu_s + h },
                Model::SoftElliptic { mu, mu_s } => Model::SoftElliptic { mu, mu_s: mu_s + h },
                other => other,
            }
        })?,
    };
    Some((contacts, w))
}

/// Every field of the grasp, its analytic derivative, its step and its scale.
fn fields(
    contacts: &[Contact],
    w: &Wrench,
    s: f64,
    g: &Gradient,
    step: f64,
) -> Vec<(Field, f64, f64, f64)> {
    let size = w.norm();
    let l = sfc_core::characteristic_length(contacts);
    let mut out = Vec::new();
    for k in 0..6 {
        out.push((Field::Wrench(k), g.wrench[k], step * size, s / size));
    }
    for i in 0..contacts.len() {
        for k in 0..3 {
            out.push((
                Field::Position(i, k),
                g.contacts[i].position[k],
                step * l,
                s / l,
            ));
            out.push((Field::Normal(i, k), g.contacts[i].normal[k], step, s));
        }
        if let (
            Some(d),
            Model::Point { mu } | Model::SoftLinear { mu, .. } | Model::SoftElliptic { mu, .. },
        ) = (g.contacts[i].mu, *contacts[i].model())
        {
            out.push((Field::Mu(i), d, step * mu, s / mu));
        }
        if let (Some(d), Model::SoftLinear { mu_s, .. } | Model::SoftElliptic { mu_s, .. }) =
            (g.contacts[i].mu_s, *contacts[i].model())
        {
            out.push((Field::MuS(i), d, step * mu_s, s / mu_s));
        }
    }
    out
}

#[derive(Default, Debug)]
struct Tally {
    grasps: usize,
    /// Of `grasps`, those flagged degenerate or near the edge of force closure.
    degenerate: usize,
    /// Of `degenerate`, those near the edge of force closure.
    near_edge: usize,
    components: usize,
    /// Components whose finite differences could not be formed (a moved grasp's solve ended
    /// without an optimum), not compared.
    skipped: usize,
    within_1e6: usize,
    beyond_1e4: usize,
    worst: f64,
}

/// Richardson's extrapolation `d(h / 10) + (d(h / 10) - d(h)) / 99` of the central differences
/// `d` at the first pair of the steps `h`, `h / 10`, `h / 100`, `h / 1000` that agree to
/// `agree` of `scale`, else of the pair that agrees best. A central difference errs by
/// `O(h^2)`, which the extrapolation removes: where `s` bends sharply (an exact optimum whose
/// dual point is nearly free) two steps can agree to `agree` while the longer one is still off
/// by their difference, and a fixed step short enough for the bend is too short for the solve's
/// round-off.
fn finite_difference(
    at: impl Fn(f64) -> Option<f64>,
    h: f64,
    scale: f64,
    agree: f64,
) -> Option<f64> {
    let central = |h: f64| Some((at(h)? - at(-h)?) / (2.0 * h));
    let mut last = central(h)?;
    let mut best = (f64::INFINITY, last);
    let mut h = h;
    for _ in 0..3 {
        h /= 10.0;
        let next = central(h)?;
        let change = (next - last).abs();
        let extrapolated = next + (next - last) / 99.0;
        if change <= agree * scale {
            return Some(extrapolated);
        }
        if change < best.0 {
            best = (change, extrapolated);
        }
        last = next;
    }
    Some(best.1)
}

/// Seeds from 0 on until `want` grasps with a non-degenerate optimum are compared.
fn check(method: Method, want: usize) -> Tally {
    let mut t = Tally::default();
    for seed in 0..20 * want as u64 {
        if t.grasps - t.degenerate >= want {
            break;
        }
        let mut rng = generate::rng(seed);
        let m = 3 + (seed % 4) as usize;
        let mut spec = GraspSpec::new(Shape::Sphere { radius: 40.0 }, m, ModelKind::SoftElliptic);
        spec.models = vec![
            ModelKind::Point,
            ModelKind::SoftLinear,
            ModelKind::SoftElliptic,
        ];
        let Ok(sampled) = spec.sample(&mut rng) else {
            continue;
        };
        // As a scenario file writes them: the unit normal and `o` as the tangent.
        let Ok(contacts) = sampled
            .iter()
            .map(|c| Contact::new(*c.position(), *c.normal(), Some(*c.o()), *c.model()))
            .collect::<Result<Vec<_>, _>>()
        else {
            continue;
        };
        let w = generate::wrenches(&mut rng, 1, 5.0, 100.0)[0];
        let Some(d) = solve(method, &contacts, &w) else {
            continue;
        };
        // Forces far above the wrench are near the edge of force closure, where `s` is solved
        // to round-off times that ratio: counted with the degenerate optima.
        let l = sfc_core::characteristic_length(&contacts);
        let size = (0..6)
            .map(|i| if i < 3 { w[i] } else { w[i] / l })
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        if d.s > MAX_RATIO * size {
            t.grasps += 1;
            t.degenerate += 1;
            t.near_edge += 1;
            continue;
        }
        let Some(u) = dual(method, &contacts, &w, &d) else {
            continue;
        };
        let degenerate = match method {
            Method::Exact => degenerate_exact(&contacts, &d.forces, &u, TIGHT),
            _ => match Grasp::new(contacts.clone(), lin()) {
                Ok(g) => degenerate_linearized(&g, &w, &u, TIGHT),
                Err(_) => continue,
            },
        };
        t.grasps += 1;
        if degenerate {
            t.degenerate += 1;
            continue;
        }
        let g = gradient(&contacts, &d.forces, &u);
        for (field, analytic, h, scale) in fields(&contacts, &w, d.s, &g, STEP) {
            let at = |h: f64| {
                let (c, w) = moved(&contacts, &w, field, h)?;
                Some(solve(method, &c, &w)?.s)
            };
            let Some(fd) = finite_difference(at, h, scale, AGREE) else {
                t.skipped += 1;
                continue;
            };
            let err = (analytic - fd).abs() / fd.abs().max(FLOOR * scale);
            t.components += 1;
            if err <= 1e-6 {
                t.within_1e6 += 1;
            }
            if err > 1e-4 {
                t.beyond_1e4 += 1;
            }
            if err > t.worst {
                t.worst = err;
                if err > 1e-4 {
                    eprintln!(
                        "{method:?} seed {seed} {field:?}: analytic {analytic:e}, fd {fd:e}, error {err:e}"
                    );
                }
            }
        }
    }
    t
}

fn holds(method: Method) {
    let t = check(method, 500);
    eprintln!("{method:?}: {t:?}");
    assert!(t.grasps - t.degenerate >= 500, "{t:?}");
    assert!(t.within_1e6 * 100 >= 95 * t.components, "{t:?}");
    assert_eq!(t.beyond_1e4, 0, "{t:?}");
    assert_eq!(t.skipped, 0, "{t:?}");
}

#[test]
fn the_polar_gradient_equals_finite_differences() {
    holds(Method::Polar);
}

#[test]
fn the_l1lp_gradient_equals_finite_differences() {
    holds(Method::L1lp);
}

#[test]
fn the_exact_gradient_equals_finite_differences() {
    holds(Method::Exact);
}

/// Q1 of the linearized cones (`J = 4, K = 1`), moments over `length` (`None`: the grasp's
/// characteristic length, which moves with the positions).
fn q1_of(contacts: &[Contact], length: Option<f64>) -> Option<f64> {
    let g = Grasp::new(contacts.to_vec(), Linearization::new(4, 1).ok()?).ok()?;
    let q = sfc_quality::linearized(&g, length).ok()?;
    q.force_closure.then_some(q.q1)
}

/// Q1's gradient ([`sfc_core::gradient::q1_gradient`]) against central finite differences of
/// Q1 itself, on seeded force-closure grasps, both with the characteristic length and with a
/// fixed one: the polar method's optimum at the worst unit wrench, its `s` there `1 / Q1`.
/// Optima the polar method flags degenerate, and grasps whose worst wrench ties with another, are
/// counted, not compared.
#[test]
fn the_q1_gradient_equals_finite_differences() {
    let mut t = Tally::default();
    for seed in 0..400u64 {
        if t.grasps - t.degenerate >= 120 {
            break;
        }
        let mut rng = generate::rng(seed);
        let mut spec = GraspSpec::new(
            Shape::Sphere { radius: 40.0 },
            3 + (seed % 3) as usize,
            ModelKind::SoftElliptic,
        );
        spec.models = vec![
            ModelKind::Point,
            ModelKind::SoftLinear,
            ModelKind::SoftElliptic,
        ];
        let Ok(contacts) = spec.sample(&mut rng).map(|sampled| {
            sampled
                .iter()
                .filter_map(|c| {
                    Contact::new(*c.position(), *c.normal(), Some(*c.o()), *c.model()).ok()
                })
                .collect::<Vec<_>>()
        }) else {
            continue;
        };
        let length = (seed % 2 == 1).then_some(55.0);
        let Ok(g) = Grasp::new(contacts.clone(), Linearization::new(4, 1).expect("valid")) else {
            continue;
        };
        let Ok(q) = sfc_quality::linearized(&g, length) else {
            continue;
        };
        if !q.force_closure {
            continue;
        }
        let Ok(d) = sfc_polar::Polar::new(g).distribute(&q.worst_wrench) else {
            continue;
        };
        let Some(u) = d.dual else { continue };
        t.grasps += 1;
        if d.degenerate != Some(false) || q.tied {
            t.degenerate += 1;
            continue;
        }
        assert!(
            (d.s * q.q1 - 1.0).abs() < 1e-9,
            "seed {seed}: s {} q1 {}",
            d.s,
            q.q1
        );
        let grad = sfc_core::gradient::q1_gradient(
            &contacts,
            &d.forces,
            &u,
            &q.worst_wrench,
            q.q1,
            q.length,
            length.is_none(),
        );
        let w = Wrench::zeros();
        for (field, analytic, h, scale) in fields(&contacts, &q.worst_wrench, q.q1, &grad, STEP) {
            if matches!(field, Field::Wrench(_)) {
                continue;
            }
            let at = |h: f64| q1_of(&moved(&contacts, &w, field, h)?.0, length);
            let Some(fd) = finite_difference(at, h, scale, AGREE) else {
                t.skipped += 1;
                continue;
            };
            let err = (analytic - fd).abs() / fd.abs().max(FLOOR * scale);
            t.components += 1;
            t.within_1e6 += usize::from(err <= 1e-6);
            t.beyond_1e4 += usize::from(err > 1e-4);
            if err > t.worst {
                t.worst = err;
                if err > 1e-4 {
                    eprintln!(
                        "Q1 seed {seed} {field:?}: analytic {analytic:e}, fd {fd:e}, error {err:e}"
                    );
                }
            }
        }
    }
    eprintln!("Q1: {t:?}");
    assert!(t.grasps - t.degenerate >= 120, "{t:?}");
    assert!(t.within_1e6 * 100 >= 95 * t.components, "{t:?}");
    assert_eq!(t.beyond_1e4, 0, "{t:?}");
    assert_eq!(t.skipped, 0, "{t:?}");
}
