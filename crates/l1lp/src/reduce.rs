//! Per-grasp preprocessing shared by the backends: the reduced rows of `W`.

use sfc_core::{Grasp, ReducedRhs, RowSpace, Wrench};

/// The equality constraints `W lambda = -w_ext` of one grasp in the reduced rows of
/// [`RowSpace`] (moment rows scaled by the characteristic length, rotated onto the row space
/// when `W` has rank below 6), built once per grasp.
#[derive(Debug, Clone)]
pub struct Reduced {
    space: RowSpace,
    /// `U_r^T D W`, row-major: `rows[i][j]`.
    pub rows: Vec<Vec<f64>>,
}

impl Reduced {
    /// The reduced constraints of `grasp`.
    pub fn new(grasp: &Grasp) -> Self {
        let space = RowSpace::new(
            grasp.columns(),
            sfc_core::characteristic_length(grasp.contacts()),
        );
        let reduced: Vec<Vec<f64>> = grasp.columns().iter().map(|w| space.reduce(w)).collect();
        let rows = (0..space.rank())
            .map(|i| reduced.iter().map(|col| col[i]).collect())
            .collect();
        Reduced { space, rows }
    }

    /// See [`RowSpace::rhs`].
    pub fn rhs(&self, w_ext: &Wrench) -> Option<ReducedRhs> {
        self.space.rhs(w_ext)
    }

    /// See [`RowSpace::believable`].
    pub fn believable(&self, s_unit: f64) -> bool {
        self.space.believable(s_unit)
    }
}
