//! Which `(J, K)` for the user's own grasp, with a guarantee. The polar method on the
//! inscribed cones gives `s >= s_exact`, on the circumscribed ones `s_lower <= s_exact`
//! ([`sfc_polar::Bracket`]); their certified gap `s / s_lower - 1` bounds the true excess without
//! the SOCP. [`recommend`] takes the cells of the grid in order of cost (primitive wrenches of
//! the grasp, ties by the measured time of the polar method) and returns the first whose largest
//! gap over the wrenches is within the tolerance: no cheaper cell of the grid passes.

use sfc_core::{Contact, DistributeError, Distributor, Linearization, Model, Wrench};
use sfc_polar::{Bracket, Bracketed};
use thiserror::Error;

/// The grid searched: `3 <= J <= j_max`, `1 <= K <= k_max` (`K` only where a contact is
/// soft-elliptic), and no cell with more than `max_edges` edges on one contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest `J`.
    pub j_max: usize,
    /// Largest `K`.
    pub k_max: usize,
    /// Largest number of edges of one contact.
    pub max_edges: usize,
}

impl Default for Limits {
    /// `J <= 128`, `K <= 12`, at most 1024 edges per contact.
    fn default() -> Self {
        Limits {
            j_max: 128,
            k_max: 12,
            max_edges: 1024,
        }
    }
}

/// What one cell gives on the wrenches.
#[derive(Debug, Clone, PartialEq)]
pub struct CellResult {
    /// The linearization.
    pub lin: Linearization,
    /// Edges of the contact with the most.
    pub edges_per_contact: usize,
    /// `ml`, the primitive wrenches of the grasp.
    pub primitive_wrenches: usize,
    /// The largest certified gap `s / s_lower - 1` over the wrenches the circumscribed cones
    /// balance (`inf` if the inscribed ones cannot balance one of them; 0 if there is none).
    pub gap_max: f64,
    /// The largest true excess `s / s_exact - 1` (with the SOCP only).
    pub excess_max: Option<f64>,
    /// Median time of the polar method (inscribed cones, warm) per wrench, ns.
    pub time_median_ns: f64,
    /// Wrenches this cell could not judge (a method gave no verdict on them: the circumscribed
    /// cones' or the exact solver's unproven or failed), left out of `gap_max` and
    /// `excess_max`, and the first of them with its message.
    pub unanswered: Unanswered,
}

/// The wrenches a cell could not judge.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Unanswered {
    /// How many.
    pub count: usize,
    /// The first: its index and why.
    pub first: Option<(usize, String)>,
}

impl Unanswered {
    fn record(&mut self, i: usize, why: String) {
        self.count += 1;
        self.first.get_or_insert((i, why));
    }
}

/// The search's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Recommendation {
    /// The cheapest passing cell.
    pub cell: CellResult,
    /// Cells evaluated.
    pub cells_tried: usize,
}

/// Why no cell was recommended.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CertifyError {
    /// No cell within the limits reaches the tolerance.
    #[error(
        "no (J, K) with J <= {j_max}, K <= {k_max} and at most {max_edges} edges per contact has a {judge} of at most {tolerance:e} (best: {best:e} at J = {j}, K = {k})"
    )]
    NotReached {
        /// The tolerance asked for.
        tolerance: f64,
        /// `certified gap` or `true excess`.
        judge: &'static str,
        /// The best value found, and where.
        best: f64,
        /// Its `J`.
        j: usize,
        /// Its `K`.
        k: usize,
        /// The limits.
        j_max: usize,
        /// The limits.
        k_max: usize,
        /// The limits.
        max_edges: usize,
    },
    /// The grid is empty under the limits.
    #[error("the limits leave no (J, K) to try")]
    EmptyGrid,
    /// A solver failed.
    #[error("{0}")]
    Solve(String),
}

/// The cells of the grid for `contacts`, cheapest first (primitive wrenches, then `J`, `K`).
pub fn grid(contacts: &[Contact], limits: Limits) -> Vec<(usize, Linearization)> {
    let elliptic = contacts
        .iter()
        .any(|c| matches!(c.model(), Model::SoftElliptic { .. }));
    let k_max = if elliptic { limits.k_max.max(1) } else { 1 };
    let mut cells: Vec<(usize, Linearization)> = (3..=limits.j_max)
        .flat_map(|j| (1..=k_max).map(move |k| (j, k)))
        .filter_map(|(j, k)| Linearization::new(j, k).ok())
        .filter(|lin| {
            contacts
                .iter()
                .all(|c| lin.edges_per_contact(c.model()) <= limits.max_edges)
        })
        .map(|lin| {
            let ml = contacts
                .iter()
                .map(|c| lin.edges_per_contact(c.model()))
                .sum();
            (ml, lin)
        })
        .collect();
    cells.sort_by_key(|(ml, lin)| (*ml, lin.j(), lin.k()));
    cells
}

/// One cell on every wrench: the bracket per wrench, its largest gap, the excess over `exact`
/// (the SOCP's answer per wrench: `s`, `None` where it cannot balance it, or why it has no
/// verdict) if given, and the time. A wrench without a verdict is left out and counted.
pub fn evaluate(
    contacts: &[Contact],
    wrenches: &[Wrench],
    lin: Linearization,
    exact: Option<&[Exact]>,
) -> Result<CellResult, CertifyError> {
    let mut bracket =
        Bracket::new(contacts.to_vec(), lin).map_err(|e| CertifyError::Solve(e.to_string()))?;
    let mut gap_max = 0.0_f64;
    let mut excess_max: Option<f64> = exact.map(|_| 0.0);
    let mut times = Vec::with_capacity(wrenches.len());
    let mut unanswered = Unanswered::default();
    for (i, w) in wrenches.iter().enumerate() {
        let b = match bracket.bracket(w) {
            Ok(b) => b,
            Err(e) => {
                unanswered.record(i, e.to_string());
                continue;
            }
        };
        let reference = match exact.and_then(|ex| ex.get(i)) {
            Some(Err(e)) => {
                unanswered.record(i, format!("socp: {e}"));
                continue;
            }
            Some(Ok(s)) => Some(*s),
            None => None,
        };
        if let Some(g) = b.gap() {
            gap_max = gap_max.max(g);
        }
        if let (Some(reference), Some(x)) = (reference, excess_max.as_mut()) {
            let upper = match &b {
                Bracketed::Balanced { upper, .. } => Some(upper.s),
                _ => None,
            };
            let e = match (upper, reference) {
                (Some(s), Some(se)) if se > 0.0 => (s / se - 1.0).max(0.0),
                (Some(_), Some(_)) | (None, None) => 0.0,
                (None, Some(_)) => f64::INFINITY,
                // The exact cones cannot balance what the inscribed ones do: round-off at the
                // edge of balanceability; no excess to speak of.
                (Some(_), None) => 0.0,
            };
            *x = x.max(e);
        }
        // The time of the method itself (inscribed, warm), without the bound's solve.
        times.push(bracket.last_inner_ns());
    }
    times.sort_by(f64::total_cmp);
    let edges_per_contact = contacts
        .iter()
        .map(|c| lin.edges_per_contact(c.model()))
        .max()
        .unwrap_or(0);
    Ok(CellResult {
        lin,
        edges_per_contact,
        primitive_wrenches: contacts
            .iter()
            .map(|c| lin.edges_per_contact(c.model()))
            .sum(),
        gap_max,
        excess_max,
        time_median_ns: times.get(times.len() / 2).copied().unwrap_or(0.0),
        unanswered,
    })
}

/// The exact solver's answer for one wrench: its least `s`, `None` where the exact cones cannot
/// balance it (certified), or why it has no verdict.
pub type Exact = Result<Option<f64>, DistributeError>;

/// The SOCP's least `s` per wrench.
pub fn exact_s(contacts: &[Contact], wrenches: &[Wrench]) -> Vec<Exact> {
    let mut socp = sfc_socp::Native::new(contacts.to_vec());
    wrenches
        .iter()
        .map(|w| match socp.distribute(w) {
            Ok(d) => Ok(Some(d.s)),
            Err(DistributeError::Infeasible { .. }) => Ok(None),
            Err(e) => Err(e),
        })
        .collect()
}

/// The cheapest cell whose largest certified gap (with `exact`: true excess against the SOCP)
/// over `wrenches` is at most `tolerance`. Cells are taken in order of cost; among cells of the
/// same cost that pass, the fastest (measured) wins.
pub fn recommend(
    contacts: &[Contact],
    wrenches: &[Wrench],
    tolerance: f64,
    exact: bool,
    limits: Limits,
) -> Result<Recommendation, CertifyError> {
    let cells = grid(contacts, limits);
    if cells.is_empty() {
        return Err(CertifyError::EmptyGrid);
    }
    let reference = exact.then(|| exact_s(contacts, wrenches));
    let judge = |r: &CellResult| {
        if exact {
            r.excess_max.unwrap_or(f64::INFINITY)
        } else {
            r.gap_max
        }
    };
    let mut tried = 0;
    let mut best: Option<CellResult> = None;
    let mut i = 0;
    while i < cells.len() {
        let cost = cells[i].0;
        let mut passing: Vec<CellResult> = Vec::new();
        while i < cells.len() && cells[i].0 == cost {
            let r = evaluate(contacts, wrenches, cells[i].1, reference.as_deref())?;
            tried += 1;
            if judge(&r) <= tolerance {
                passing.push(r.clone());
            }
            if best.as_ref().is_none_or(|b| judge(&r) < judge(b)) {
                best = Some(r);
            }
            i += 1;
        }
        if let Some(cell) = passing
            .into_iter()
            .min_by(|a, b| a.time_median_ns.total_cmp(&b.time_median_ns))
        {
            return Ok(Recommendation {
                cell,
                cells_tried: tried,
            });
        }
    }
    let best = best.ok_or(CertifyError::EmptyGrid)?;
    Err(CertifyError::NotReached {
        tolerance,
        judge: if exact {
            "true excess"
        } else {
            "certified gap"
        },
        best: judge(&best),
        j: best.lin.j(),
        k: best.lin.k(),
        j_max: limits.j_max,
        k_max: limits.k_max,
        max_edges: limits.max_edges,
    })
}
