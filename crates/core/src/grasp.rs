//! A grasp: contacts plus a linearization, with the primitive wrenches (14) and `W` (15).

use crate::{Contact, ContactForce, CoreError, Linearization};

/// One primitive wrench `w_ij = G_i s_ij` (eq. 14): `[force; moment]` in N and N mm.
pub type Column = [f64; 6];

/// The contacts of a grasp, their linearization and the primitive wrenches `W = [w_11 ... w_ml]`.
///
/// `W` (6 x ml) is stored column by column, each column six contiguous numbers, so a solver streams
/// over it without gathering. Everything here depends on the grasp and the linearization only, and
/// is computed once at construction.
#[derive(Debug, Clone)]
pub struct Grasp {
    contacts: Vec<Contact>,
    lin: Linearization,
    /// `edges[i]`: the edges `s_ij` of contact `i` (eq. 10).
    edges: Vec<Vec<ContactForce>>,
    /// Columns of contact `i` are `offsets[i]..offsets[i + 1]`.
    offsets: Vec<usize>,
    /// The contact each column belongs to.
    owner: Vec<usize>,
    columns: Vec<Column>,
}

impl Grasp {
    /// Linearizes every contact (eq. 9-10) and computes the primitive wrenches (eq. 14).
    pub fn new(contacts: Vec<Contact>, lin: Linearization) -> Result<Self, CoreError> {
        if contacts.is_empty() {
            return Err(CoreError::NoContacts);
        }
        let edges: Vec<Vec<ContactForce>> = contacts.iter().map(|c| lin.edges(c.model())).collect();
        let total: usize = edges.iter().map(Vec::len).sum();
        let mut offsets = Vec::with_capacity(contacts.len() + 1);
        let mut owner = Vec::with_capacity(total);
        let mut columns = Vec::with_capacity(total);
        offsets.push(0);
        for (i, (c, e)) in contacts.iter().zip(&edges).enumerate() {
            for s in e {
                columns.push(c.wrench(s));
                owner.push(i);
            }
            offsets.push(columns.len());
        }
        Ok(Grasp {
            contacts,
            lin,
            edges,
            offsets,
            owner,
            columns,
        })
    }

    /// The contacts, in the order given.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The linearization.
    pub fn linearization(&self) -> &Linearization {
        &self.lin
    }

    /// The primitive wrenches, the columns of `W` (eq. 15), contact by contact.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// `ml`, the number of primitive wrenches.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Never true: a grasp has at least one contact and every contact one edge.
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// The edges `s_ij` of contact `i`.
    pub fn edges(&self, i: usize) -> &[ContactForce] {
        &self.edges[i]
    }

    /// The range of columns of contact `i`.
    pub fn columns_of(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i]..self.offsets[i + 1]
    }

    /// The contact and edge that column `col` comes from.
    pub fn edge_of(&self, col: usize) -> (usize, usize) {
        let i = self.owner[col];
        (i, col - self.offsets[i])
    }

    /// Eq. (11): `f_i = sum_j lambda_ij s_ij`, from the nonzero coefficients as `(column, lambda)`.
    pub fn forces_from_sparse(
        &self,
        lambda: impl IntoIterator<Item = (usize, f64)>,
    ) -> Vec<ContactForce> {
        let mut forces = vec![[0.0; 4]; self.contacts.len()];
        for (col, l) in lambda {
            let (i, j) = self.edge_of(col);
            let s = &self.edges[i][j];
            for (f, e) in forces[i].iter_mut().zip(s) {
                *f += l * e;
            }
        }
        forces
    }

    /// Eq. (11) for a dense `lambda` (one coefficient per column).
    pub fn forces_from_lambda(&self, lambda: &[f64]) -> Vec<ContactForce> {
        self.forces_from_sparse(
            lambda
                .iter()
                .copied()
                .enumerate()
                .filter(|(_, l)| *l != 0.0),
        )
    }
}
