//! The exact SOCP: closed-form optima, inscription (`s_socp <= s_polar(J, K)`), convergence of
//! the linearization to it, and exact-cone membership of every answer.

use sfc_core::{
    Contact, DistributeError, Distributor, Grasp, Linearization, Model, Tolerance, Vec3, Wrench,
    verify,
};
use sfc_polar::Polar;
use sfc_scenarios::suite;
use sfc_socp::{BACKENDS, Native, SOCP_TOL, backend};

/// Every backend of the exact method, built for `contacts`.
fn exact_methods(contacts: &[Contact]) -> Vec<Box<dyn Distributor + Send>> {
    BACKENDS
        .iter()
        .map(|name| {
            backend(name, contacts.to_vec(), true)
                .expect("a backend")
                .expect("builds")
        })
        .collect()
}

/// The relative accuracy this method promises.
const TOL: f64 = 100.0 * SOCP_TOL;

fn opposed(model: Model) -> Vec<Contact> {
    [20.0, -20.0]
        .iter()
        .map(|&x| {
            Contact::new(
                Vec3::new(x, 0.0, 0.0),
                Vec3::new(-x, 0.0, 0.0),
                Some(Vec3::z()),
                model,
            )
            .expect("valid")
        })
        .collect()
}

#[test]
fn two_hard_fingers_lifting_a_weight_need_weight_over_mu() {
    // Friction alone holds the weight: each finger carries W / 2 with f_t <= mu f_n, so the least
    // total squeeze is W / mu, whatever the linearization would say.
    for mu in [0.1, 0.5, 2.0] {
        let contacts = opposed(Model::point(mu).expect("valid"));
        for mut socp in exact_methods(&contacts) {
            let weight = 3.0;
            let w = Wrench::new(0.0, 0.0, -weight, 0.0, 0.0, 0.0);
            let d = socp.distribute(&w).expect("balanceable");
            let exact = weight / mu;
            assert!(
                (d.s - exact).abs() <= TOL * exact,
                "{} mu {mu}: s = {} vs {exact}",
                socp.name(),
                d.s
            );
            verify(&contacts, &w, &d, Tolerance::uniform(1e-7)).expect("valid");
        }
    }
}

#[test]
fn two_soft_fingers_resisting_a_twist_need_torque_over_mu_s() {
    // A moment about the fingers' common normal can only be resisted by spin: s = T / mu_s, for
    // both soft models (no tangential force is needed).
    for model in [
        Model::soft_linear(0.3, 1.5).expect("valid"),
        Model::soft_elliptic(0.3, 1.5).expect("valid"),
    ] {
        let contacts = opposed(model);
        for mut socp in exact_methods(&contacts) {
            let torque = 6.0;
            let w = Wrench::new(0.0, 0.0, 0.0, torque, 0.0, 0.0);
            let d = socp.distribute(&w).expect("balanceable");
            let exact = torque / 1.5;
            assert!(
                (d.s - exact).abs() <= TOL * exact,
                "{} {model:?}: s = {} vs {exact}",
                socp.name(),
                d.s
            );
            verify(&contacts, &w, &d, Tolerance::uniform(1e-7)).expect("valid");
        }
    }
}

#[test]
fn linearization_is_inscribed_and_converges_to_the_exact_optimum() {
    let grid = [(3, 1), (4, 2), (8, 2), (16, 4), (64, 8), (256, 32)];
    let cases = suite::random_cases(40);
    let (mut compared, mut at_largest) = (0, 0);
    for case in &cases {
        let mut socp = Native::new(case.contacts.clone());
        let exact: Vec<_> = case.wrenches.iter().map(|w| socp.distribute(w)).collect();
        for (i, (w, e)) in case.wrenches.iter().zip(&exact).enumerate() {
            if let Ok(d) = e {
                if let Err(err) = verify(&case.contacts, w, d, Tolerance::uniform(1e-7)) {
                    panic!("{} #{i}: socp: {err}", case.label);
                }
            }
        }
        for &(j, k) in &grid {
            let g = Grasp::new(
                case.contacts.clone(),
                Linearization::new(j, k).expect("valid"),
            )
            .expect("valid");
            let mut polar = Polar::new(g);
            for (i, (w, e)) in case.wrenches.iter().zip(&exact).enumerate() {
                let p = polar.distribute(w);
                match (e, &p) {
                    (Ok(e), Ok(p)) => {
                        // Inscribed: the linearized optimum is never below the exact one.
                        assert!(
                            e.s <= p.s * (1.0 + TOL) + 1e-12,
                            "{} #{i} J={j} K={k}: socp {} > polar {}",
                            case.label,
                            e.s,
                            p.s
                        );
                        compared += 1;
                        if (j, k) == (256, 32) && e.s > 0.0 {
                            let excess = p.s / e.s - 1.0;
                            assert!(excess < 1e-3, "{} #{i}: excess {excess:e}", case.label);
                            at_largest += 1;
                        }
                    }
                    // What the exact cones cannot balance, no inscribed polytope can.
                    (
                        Err(DistributeError::Infeasible { .. }),
                        Err(DistributeError::Infeasible { .. }),
                    ) => {}
                    (Ok(_), Err(DistributeError::Infeasible { .. })) => {}
                    _ => panic!("{} #{i} J={j} K={k}: socp {e:?}, polar {p:?}", case.label),
                }
            }
        }
    }
    assert!(compared > 500 && at_largest > 50, "{compared} {at_largest}");
}

#[test]
fn flask_exact_optimum_is_below_the_paper_linearization() {
    for case in suite::flask_cases().iter().filter(|c| c.k == 1) {
        let mut socp = Native::new(case.contacts.clone());
        let g = Grasp::new(
            case.contacts.clone(),
            Linearization::new(10, 1).expect("valid"),
        )
        .expect("valid");
        let mut polar = Polar::new(g);
        for (i, w) in case.wrenches.iter().enumerate().step_by(10) {
            let e = socp.distribute(w).expect("force-closure");
            verify(&case.contacts, w, &e, Tolerance::uniform(1e-7)).expect("valid");
            let p = polar.distribute(w).expect("force-closure");
            assert!(
                e.s <= p.s * (1.0 + TOL),
                "{} #{i}: {} > {}",
                case.label,
                e.s,
                p.s
            );
            assert!(
                p.s / e.s - 1.0 < 0.1,
                "{} #{i}: excess {}",
                case.label,
                p.s / e.s - 1.0
            );
        }
    }
}
