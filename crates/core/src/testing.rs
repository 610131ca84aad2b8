//! Grasps the unit tests of several modules share.

use crate::{Contact, Model, Vec3};

/// Two opposed fingers of `model` at `x = +-10` mm, pressing along `-+x`.
pub(crate) fn opposed(model: Model) -> Vec<Contact> {
    [1.0_f64, -1.0]
        .iter()
        .map(|&x| {
            Contact::new(
                Vec3::new(10.0 * x, 0.0, 0.0),
                Vec3::new(-x, 0.0, 0.0),
                None,
                model,
            )
            .expect("valid")
        })
        .collect()
}
