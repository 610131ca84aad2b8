//! The exact SOCP on clarabel's interior-point method, in its form `A x + z = b`, `z` in a
//! product of cones:
//! - soft-elliptic (6): `(f_n, f_o / mu, f_t / mu, f_s / mu_s')` in a 4-D second-order cone;
//! - soft-linear (5): two auxiliaries `a, b` with `f_n - a - b >= 0`, `(a, f_o / mu, f_t / mu)` in a
//!   3-D second-order cone and `b +- f_s / mu_s >= 0`;
//! - hard finger: `(mu f_n, f_o, f_t)` in a 3-D second-order cone;
//! - frictionless: `f_n >= 0`.
//!
//! The problem data and the solver (with its symbolic factorization) are built once per grasp;
//! per wrench only `b` changes, replaced in place (`update_b`, which needs presolve off).
//! The equality rows are scaled by the grasp's characteristic length and rotated onto their row
//! space, so a rank-deficient grasp (frictionless fingers on a sphere) poses no redundant rows.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{NonnegativeConeT, SecondOrderConeT, SupportedConeT, ZeroConeT};
use sfc_clarabel::Solver;
use sfc_core::{
    Contact, ContactForce, Counters, DistributeError, Distribution, Distributor, Model, RowSpace,
    Wrench,
};

/// The gap and feasibility tolerances handed to clarabel. The relative accuracy of `s` that this
/// method promises, and that its tests check, is `100 * SOCP_TOL`.
pub const SOCP_TOL: f64 = 1e-10;

/// The exact SOCP of one grasp on clarabel, as a [`Distributor`] (`socp --backend clarabel`).
#[derive(Debug)]
pub struct Clarabel {
    contacts: Vec<Contact>,
    /// The correction of clarabel's forces onto equilibrium.
    balance: sfc_core::Balance,
    /// Offset of contact `i`'s force in `x`; its dimension is the model's.
    offsets: Vec<usize>,
    space: RowSpace,
    solver: Option<Solver>,
    b: Vec<f64>,
}

/// A sparse matrix built row block by row block: `(row, column, value)` triplets.
#[derive(Default)]
struct Triplets {
    entries: Vec<(usize, usize, f64)>,
    rows: usize,
}

impl Triplets {
    fn push(&mut self, row: usize, col: usize, v: f64) {
        if v != 0.0 {
            self.entries.push((row, col, v));
        }
    }
    fn to_csc(&self, ncols: usize) -> CscMatrix<f64> {
        let mut sorted = self.entries.clone();
        sorted.sort_by_key(|&(r, c, _)| (c, r));
        let mut colptr = vec![0usize; ncols + 1];
        for &(_, c, _) in &sorted {
            colptr[c + 1] += 1;
        }
        for c in 0..ncols {
            colptr[c + 1] += colptr[c];
        }
        let rowval = sorted.iter().map(|e| e.0).collect();
        let nzval = sorted.iter().map(|e| e.2).collect();
        CscMatrix::new(self.rows, ncols, colptr, rowval, nzval)
    }
}

impl Clarabel {
    /// The SOCP for a grasp of `contacts`; builds the solver once, with [`SOCP_TOL`].
    pub fn new(contacts: Vec<Contact>) -> Result<Self, DistributeError> {
        Self::with_tolerance(contacts, SOCP_TOL)
    }

    /// The same with clarabel's gap and feasibility tolerances set to `tol` (the agreement tests
    /// run it at `1e-12`, as tight as it goes).
    pub fn with_tolerance(contacts: Vec<Contact>, tol: f64) -> Result<Self, DistributeError> {
        // Variables: each contact's force, then the soft-linear auxiliaries (a, b).
        let mut offsets = Vec::with_capacity(contacts.len());
        let mut nvar = 0;
        for c in &contacts {
            offsets.push(nvar);
            nvar += c.model().dim();
        }
        let mut aux = Vec::with_capacity(contacts.len());
        for c in &contacts {
            if matches!(c.model(), Model::SoftLinear { .. }) {
                aux.push(Some(nvar));
                nvar += 2;
            } else {
                aux.push(None);
            }
        }
        // The equality rows D [G_1 ... G_m], rotated onto their row space if rank-deficient.
        let mut gcols: Vec<(usize, [f64; 6])> = Vec::new();
        for (c, &off) in contacts.iter().zip(&offsets) {
            let g = c.grasp_matrix();
            for k in 0..c.model().dim() {
                gcols.push((off + k, std::array::from_fn(|r| g[(r, k)])));
            }
        }
        let space = RowSpace::new(
            gcols.iter().map(|(_, col)| col),
            sfc_core::characteristic_length(&contacts),
        );
        let r = space.rank();
        let mut a = Triplets::default();
        for (var, col) in &gcols {
            for (i, v) in space.reduce(col).into_iter().enumerate() {
                a.push(i, *var, v);
            }
        }
        a.rows = r;
        // Cones: z = b - A x; with b = 0 on cone rows, z = -A x, so A holds the negated entries.
        let mut cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(r)];
        let mut nonneg = 0;
        // Linear inequalities first (one nonnegative cone).
        for ((c, &off), aux) in contacts.iter().zip(&offsets).zip(&aux) {
            match (*c.model(), aux) {
                (Model::Frictionless, _) => {
                    a.push(a.rows, off, -1.0);
                    a.rows += 1;
                    nonneg += 1;
                }
                (Model::SoftLinear { mu_s, .. }, Some(ab)) => {
                    // f_n - a - b >= 0
                    a.push(a.rows, off, -1.0);
                    a.push(a.rows, *ab, 1.0);
                    a.push(a.rows, ab + 1, 1.0);
                    // b - f_s / mu_s >= 0 and b + f_s / mu_s >= 0
                    a.push(a.rows + 1, ab + 1, -1.0);
                    a.push(a.rows + 1, off + 3, 1.0 / mu_s);
                    a.push(a.rows + 2, ab + 1, -1.0);
                    a.push(a.rows + 2, off + 3, -1.0 / mu_s);
                    a.rows += 3;
                    nonneg += 3;
                }
                _ => {}
            }
        }
        if nonneg > 0 {
            cones.push(NonnegativeConeT(nonneg));
        }
        for ((c, &off), aux) in contacts.iter().zip(&offsets).zip(&aux) {
            match (*c.model(), aux) {
                (Model::Point { mu }, _) => {
                    a.push(a.rows, off, -mu);
                    a.push(a.rows + 1, off + 1, -1.0);
                    a.push(a.rows + 2, off + 2, -1.0);
                    a.rows += 3;
                    cones.push(SecondOrderConeT(3));
                }
                (Model::SoftLinear { mu, .. }, Some(ab)) => {
                    a.push(a.rows, *ab, -1.0);
                    a.push(a.rows + 1, off + 1, -1.0 / mu);
                    a.push(a.rows + 2, off + 2, -1.0 / mu);
                    a.rows += 3;
                    cones.push(SecondOrderConeT(3));
                }
                (Model::SoftElliptic { mu, mu_s }, _) => {
                    a.push(a.rows, off, -1.0);
                    a.push(a.rows + 1, off + 1, -1.0 / mu);
                    a.push(a.rows + 2, off + 2, -1.0 / mu);
                    a.push(a.rows + 3, off + 3, -1.0 / mu_s);
                    a.rows += 4;
                    cones.push(SecondOrderConeT(4));
                }
                _ => {}
            }
        }
        let amat = a.to_csc(nvar);
        let mut q = vec![0.0; nvar];
        for &off in &offsets {
            q[off] = 1.0;
        }
        let p = CscMatrix::<f64>::zeros((nvar, nvar));
        let b = vec![0.0; a.rows];
        let solver = if r > 0 {
            Some(Solver::new(
                (&p, &q),
                (&amat, &b),
                &cones,
                tol,
                "socp-clarabel",
            )?)
        } else {
            None
        };
        Ok(Clarabel {
            balance: sfc_core::Balance::new(&contacts),
            contacts,
            offsets,
            space,
            solver,
            b,
        })
    }

    /// The contacts.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
}

impl Clarabel {
    /// "Cannot be balanced" with its certificate ([`sfc_core::exact_certificate`]: clarabel's
    /// multipliers of the equality rows, either sign, which at an optimum past the amplification
    /// limit are LP (24)'s optimal `u` with the exact cones and at a primal-infeasible stop its
    /// Farkas ray; and the ray of the wrench's component outside the row space). Where none
    /// holds, clarabel's decision is not proven: [`DistributeError::Unproven`].
    fn infeasible(&self, w_ext: &Wrench) -> DistributeError {
        let mut hints = vec![self.space.outside_ray(w_ext)];
        if let Some(solver) = &self.solver {
            let y: Vec<f64> = solver.solution().z[..self.space.rank()].to_vec();
            let u = self.space.lift(&y);
            hints.extend([-u, u]);
        }
        match sfc_core::exact_certificate(&self.contacts, w_ext, &hints) {
            Some(certificate) => DistributeError::Infeasible { certificate },
            None => DistributeError::Unproven {
                method: "socp-clarabel".to_string(),
            },
        }
    }
}

impl Distributor for Clarabel {
    fn name(&self) -> &str {
        "socp-clarabel"
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        match self.decide(w_ext)? {
            None => Err(self.infeasible(w_ext)),
            Some(mut d) => {
                // clarabel stops with its residual small against the forces; where they dwarf
                // the wrench, the residual is brought to round-off of the wrench as well.
                self.balance.apply(w_ext, &mut d.forces);
                d.s = d.forces.iter().map(|f| f[0]).sum();
                Ok(d)
            }
        }
    }
}

impl Clarabel {
    /// Clarabel's own decision: forces, or `None` for "cannot be balanced", whose certificate
    /// [`Distributor::distribute`] finds.
    fn decide(&mut self, w_ext: &Wrench) -> Result<Option<Distribution>, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        let m = self.contacts.len();
        let Some(rhs) = self.space.rhs(w_ext) else {
            return Ok(None);
        };
        let cn = rhs.norm;
        if cn == 0.0 {
            return Ok(Some(Distribution {
                s: 0.0,
                forces: vec![[0.0; 4]; m],
                counters: Counters::default(),
                dual: None,
                degenerate: None,
            }));
        }
        let rhs = rhs.values;
        let Some(solver) = self.solver.as_mut() else {
            return Ok(None);
        };
        self.b[..rhs.len()].copy_from_slice(&rhs);
        let (ended, counters) = solver.resolve(&self.b)?;
        if ended == sfc_clarabel::Ended::Infeasible {
            return Ok(None);
        }
        let sol = solver.solution();
        let forces: Vec<ContactForce> = self
            .contacts
            .iter()
            .zip(&self.offsets)
            .map(|(c, &off)| {
                let mut f = [0.0; 4];
                for (k, x) in f.iter_mut().enumerate().take(c.model().dim()) {
                    *x = sol.x[off + k] * cn;
                }
                f
            })
            .collect();
        let s: f64 = forces.iter().map(|f| f[0]).sum();
        if !self.space.believable(s / cn) {
            return Ok(None);
        }
        // The multipliers of the equality rows, a point of LP (24)'s `u`-space (either sign, by
        // clarabel's convention): the one whose objective is the larger is the evidence.
        let u = self.space.lift(&sol.z[..self.space.rank()]);
        let dual = if -w_ext.dot(&u) >= w_ext.dot(&u) {
            u
        } else {
            -u
        };
        Ok(Some(Distribution {
            s,
            forces,
            counters,
            dual: Some(dual),
            degenerate: None,
        }))
    }
}
