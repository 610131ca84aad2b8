//! Principle (ii): force closure, and what a grasp that is not force-closure can still do.

use sfc_core::{
    Contact, DistributeError, Distributor, Grasp, Linearization, Model, Tolerance, Vec3, Wrench,
    verify,
};
use sfc_polar::{Polar, force_closure};
use sfc_scenarios::flask;

fn opposed_frictionless() -> Grasp {
    let c = |x: f64| {
        Contact::new(
            Vec3::new(x, 0.0, 0.0),
            Vec3::new(-x, 0.0, 0.0),
            None,
            Model::Frictionless,
        )
        .expect("valid")
    };
    Grasp::new(
        vec![c(20.0), c(-20.0)],
        Linearization::new(10, 1).expect("valid"),
    )
    .expect("valid")
}

#[test]
fn the_flask_is_force_closure() {
    for model in [
        Model::soft_linear(0.2, 0.4).expect("valid"),
        Model::soft_elliptic(0.2, 0.4).expect("valid"),
    ] {
        let g = Grasp::new(
            flask::contacts(model).expect("valid"),
            Linearization::new(10, 1).expect("valid"),
        )
        .expect("valid");
        let c = force_closure(&g).expect("solves");
        assert!(c.force_closure, "{model:?}");
        assert_eq!(c.primitive_wrenches, 36);
        assert!(c.force_margin > 0.0 && c.force_margin.is_finite());
        assert!(c.moment_margin > 0.0 && c.moment_margin.is_finite());
        // The margin is 1 / p(z): check one direction against a solve.
        let mut p = Polar::new(g.clone());
        let d = p
            .distribute(&Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0))
            .expect("closure");
        let along_z = c.directions[4].1.expect("bounded");
        assert!((d.s - along_z).abs() < 1e-9 * d.s);
    }
}

#[test]
fn two_opposed_frictionless_fingers_are_not() {
    let g = opposed_frictionless();
    let c = force_closure(&g).expect("solves");
    assert!(!c.force_closure);
    assert_eq!(c.force_margin, 0.0);
}

#[test]
fn a_grasp_that_is_not_force_closure_balances_what_it_can() {
    let g = opposed_frictionless();
    let mut p = Polar::new(g.clone());
    // Along the fingers' axis: one finger pushes.
    let along = Wrench::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let d = p.distribute(&along).expect("balanceable");
    assert!((d.s - 3.0).abs() < 1e-12);
    verify(g.contacts(), &along, &d, Tolerance::default()).expect("valid");
    // No wrench at all: no force.
    let d = p.distribute(&Wrench::zeros()).expect("balanceable");
    assert_eq!(d.s, 0.0);
    // Sideways, or any moment: impossible without friction.
    for w in [
        Wrench::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0),
        Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
    ] {
        let Err(DistributeError::Infeasible { certificate }) = p.distribute(&w) else {
            panic!("{w:?} cannot be balanced without friction");
        };
        sfc_core::certifies_infeasible_linearized(p.grasp(), &w, &certificate)
            .expect("the certificate holds");
    }
}
