//! What every backend shares: the reduced rows, the zero wrench, the wrench outside the row
//! space, and the proof of "cannot be balanced". A backend only solves the 1-norm LP.

use crate::reduce::Reduced;
use sfc_core::{Counters, DistributeError, Distribution, Distributor, Grasp, ReducedRhs, Wrench};

/// A backend's decision on one wrench whose right-hand side lies in the row space of `W` and is
/// not zero.
#[derive(Debug, Clone, PartialEq)]
pub enum Decision {
    /// The least-`s` forces.
    Balanced(Distribution),
    /// The wrench cannot be balanced, by the backend's own evidence: its solver's infeasibility,
    /// or an optimum past the amplification limit, whose `lambda` (`past_limit`) gives the
    /// certificate's first candidate (its dual point, [`sfc_core::support_dual`]).
    Unbalanced {
        /// The optimal `lambda` past the limit, if that is what decided.
        past_limit: Option<Vec<f64>>,
    },
}

impl Decision {
    /// The forces of the optimal `lambda` by eq. (11), and their `s`.
    pub fn balanced(grasp: &Grasp, lambda: &[f64], counters: Counters) -> Self {
        let forces = grasp.forces_from_lambda(lambda);
        let s = forces.iter().map(|f| f[0]).sum();
        Decision::Balanced(Distribution {
            s,
            forces,
            counters,
            dual: None,
            degenerate: None,
        })
    }
}

/// A general LP solver behind the l1lp method: the per-grasp model it builds once and solves
/// once per wrench.
pub trait Backend: Sized {
    /// The method's name (`l1lp-microlp`, ...), as reports print it.
    const NAME: &'static str;
    /// The model of `grasp`, built once from its reduced rows.
    fn build(grasp: &Grasp, reduced: &Reduced) -> Result<Self, DistributeError>;
    /// `min 1^T lambda, rows lambda = rhs, lambda >= 0` for the unit right-hand side `q.rhs` of
    /// a wrench (`rhs.norm` its length), `lambda` scaled back by it, forces by eq. (11).
    fn decide(&mut self, q: Query<'_>) -> Result<Decision, DistributeError>;
}

/// What a backend decides on: the linearized grasp, its reduced rows, and one wrench's unit
/// right-hand side in them.
#[derive(Debug, Clone, Copy)]
pub struct Query<'a> {
    /// The linearized grasp.
    pub grasp: &'a Grasp,
    /// Its reduced rows.
    pub reduced: &'a Reduced,
    /// The wrench's right-hand side.
    pub rhs: &'a ReducedRhs,
}

/// The direct 1-norm LP on the backend `B` (the dual of LP (24)): a [`Distributor`] that hands
/// `B` only the wrenches it has to solve, and proves every "cannot be balanced"
/// ([`sfc_core::linearized_certificate`]) before it says so.
#[derive(Debug, Clone)]
pub struct L1lp<B> {
    grasp: Grasp,
    reduced: Reduced,
    backend: B,
}

impl<B: Backend> L1lp<B> {
    /// The method on `grasp`, with its reduced rows and the backend built from them once.
    pub fn new(grasp: Grasp) -> Result<Self, DistributeError> {
        let reduced = Reduced::new(&grasp);
        let backend = B::build(&grasp, &reduced)?;
        Ok(L1lp {
            grasp,
            reduced,
            backend,
        })
    }
}

impl<B> L1lp<B> {
    /// The linearized grasp.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// "Cannot be balanced", with the certificate that proves it: from the dual point of the
    /// optimal `lambda` when the optimum is past the amplification limit, the ray of the
    /// wrench's component outside the row space, or the wrench's least distance from the cone
    /// of `W`. Where none holds the verdict is not proven: [`DistributeError::Unproven`].
    fn unbalanced(
        &self,
        w_ext: &Wrench,
        past_limit: Option<&[f64]>,
        name: &str,
    ) -> DistributeError {
        let mut hints: Vec<Wrench> = past_limit
            .and_then(|l| sfc_core::support_dual(&self.grasp, l))
            .into_iter()
            .collect();
        hints.push(self.reduced.space().outside_ray(w_ext));
        match sfc_core::linearized_certificate(&self.grasp, w_ext, &hints) {
            Some(certificate) => DistributeError::Infeasible { certificate },
            None => DistributeError::Unproven {
                method: name.to_string(),
            },
        }
    }
}

impl<B: Backend> Distributor for L1lp<B> {
    fn name(&self) -> &str {
        B::NAME
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        let Some(rhs) = self.reduced.rhs(w_ext) else {
            return Err(self.unbalanced(w_ext, None, B::NAME));
        };
        if rhs.norm == 0.0 || self.reduced.rows.is_empty() {
            return Ok(Distribution {
                s: 0.0,
                forces: vec![[0.0; 4]; self.grasp.contacts().len()],
                counters: Counters::default(),
                dual: None,
                degenerate: None,
            });
        }
        let q = Query {
            grasp: &self.grasp,
            reduced: &self.reduced,
            rhs: &rhs,
        };
        match self.backend.decide(q)? {
            Decision::Balanced(d)
                if d.s.is_finite() && d.forces.iter().flatten().all(|x| x.is_finite()) =>
            {
                Ok(d)
            }
            Decision::Balanced(_) => Err(DistributeError::failed(
                B::NAME,
                "the solver returned a non-finite number",
            )),
            Decision::Unbalanced { past_limit } => {
                Err(self.unbalanced(w_ext, past_limit.as_deref(), B::NAME))
            }
        }
    }
}
