//! The blocks of a grasp's exact cones, and where each contact's force is read from.

use super::V6;
use super::block::Block;
use sfc_core::{Contact, ContactForce, Model, Vec3};

/// The blocks of every dimension: 4 (soft-elliptic), 3 (point, soft-linear friction), 2
/// (soft-linear spin: `1 - g_n >= mu_s |g_s|` is the 2-D cone, two half-planes in one block) and
/// 1 (frictionless).
#[derive(Debug, Clone, Default)]
pub(super) struct Blocks {
    pub(super) b4: Vec<Block<4>>,
    pub(super) b3: Vec<Block<3>>,
    pub(super) b2: Vec<Block<2>>,
    pub(super) b1: Vec<Block<1>>,
}

impl Blocks {
    /// The cone degree `nu`: one per block.
    pub(super) fn degree(&self) -> f64 {
        self.len() as f64
    }

    /// The number of blocks.
    pub(super) fn len(&self) -> usize {
        self.b4.len() + self.b3.len() + self.b2.len() + self.b1.len()
    }

    /// The blocks whose index (in [`each_block`]'s order) is marked in `keep`.
    pub(super) fn subset(&self, keep: &[bool]) -> Blocks {
        let mut marks = keep.iter();
        let mut kept = || marks.next().copied().unwrap_or(false);
        Blocks {
            b4: self.b4.iter().filter(|_| kept()).copied().collect(),
            b3: self.b3.iter().filter(|_| kept()).copied().collect(),
            b2: self.b2.iter().filter(|_| kept()).copied().collect(),
            b1: self.b1.iter().filter(|_| kept()).copied().collect(),
        }
    }

    /// Every block's load `g_n + h(g)` at `y`, in [`each_block`]'s order.
    pub(super) fn loads(&self, y: &V6) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        each_block!(ref self, b => out.push(b.load(y)));
        out
    }

    /// Every block's multipliers (zero-padded to 4), in [`each_block`]'s order.
    pub(super) fn multipliers(&self) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(self.len());
        each_block!(ref self, b => out.push(padded(b.z())));
        out
    }

    /// Every block's slack `s = e - A u` (zero-padded to 4), in [`each_block`]'s order.
    pub(super) fn slacks(&self) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(self.len());
        each_block!(ref self, b => out.push(padded(b.s())));
        out
    }
}

/// A block's vector of dimension at most 4, zero-padded.
fn padded(v: &[f64]) -> [f64; 4] {
    let mut out = [0.0; 4];
    out[..v.len()].copy_from_slice(v);
    out
}

/// Where a contact's force is read from.
#[derive(Debug, Clone, Copy)]
pub(super) enum Layout {
    Frictionless {
        lin: usize,
    },
    Point {
        soc: usize,
        mu: f64,
    },
    SoftLinear {
        soc: usize,
        spin: usize,
        mu: f64,
        mu_s: f64,
    },
    SoftElliptic {
        soc: usize,
        mu: f64,
        mu_s: f64,
    },
}

/// `contacts` with every contact that repeats an earlier one to `snap` (positions relative to
/// `length`, frames and friction coefficients relative) replaced by that one.
/// Two copies a hair apart (1e-12 of the grasp's size) give the stacked rows a singular value
/// of that size, which the metric ([`Metric`]) would blow up to 1 and with it the round-off of
/// every row; exact copies give a zero singular value, which it drops. The forces found balance
/// the snapped grasp; [`Native::accepted`] balances them onto the original one and checks them
/// there (`check.rs`).
fn snapped(contacts: &[Contact], length: f64, snap: f64) -> Vec<Contact> {
    let close = |a: &Vec3, b: &Vec3, scale: f64| (a - b).norm() <= snap * scale;
    let same_model = |a: &Model, b: &Model| {
        let near = |x: f64, y: f64| (x - y).abs() <= snap * x.abs().max(y.abs());
        match (*a, *b) {
            (Model::Frictionless, Model::Frictionless) => true,
            (Model::Point { mu: x }, Model::Point { mu: y }) => near(x, y),
            (Model::SoftLinear { mu: x, mu_s: p }, Model::SoftLinear { mu: y, mu_s: q })
            | (Model::SoftElliptic { mu: x, mu_s: p }, Model::SoftElliptic { mu: y, mu_s: q }) => {
                near(x, y) && near(p, q)
            }
            _ => false,
        }
    };
    let mut out: Vec<Contact> = Vec::with_capacity(contacts.len());
    for c in contacts {
        let twin = out.iter().find(|d| {
            close(c.position(), d.position(), length)
                && close(c.normal(), d.normal(), 1.0)
                && close(c.o(), d.o(), 1.0)
                && same_model(c.model(), d.model())
        });
        out.push(twin.cloned().unwrap_or_else(|| c.clone()));
    }
    out
}

fn scaled_column(g: &nalgebra::Matrix6x4<f64>, k: usize, d: &V6, factor: f64) -> V6 {
    std::array::from_fn(|r| g[(r, k)] * d[r] * factor)
}

/// The blocks of `contacts` (their rows scaled by `scale`: moment rows over the characteristic
/// `length`) and each contact's layout. A contact that repeats an earlier one to `snap`
/// ([`snapped`]) gets that one's rows.
pub(super) fn build(
    contacts: &[Contact],
    scale: &V6,
    length: f64,
    snap: f64,
) -> (Blocks, Vec<Layout>) {
    let mut blocks = Blocks::default();
    let mut layout = Vec::with_capacity(contacts.len());
    for c in &snapped(contacts, length, snap) {
        let g = c.grasp_matrix();
        let col = |k: usize, f: f64| scaled_column(&g, k, scale, f);
        layout.push(match *c.model() {
            Model::Frictionless => {
                blocks.b1.push(Block::new([col(0, 1.0)]));
                Layout::Frictionless {
                    lin: blocks.b1.len() - 1,
                }
            }
            Model::Point { mu } => {
                blocks
                    .b3
                    .push(Block::new([col(0, 1.0), col(1, mu), col(2, mu)]));
                Layout::Point {
                    soc: blocks.b3.len() - 1,
                    mu,
                }
            }
            Model::SoftLinear { mu, mu_s } => {
                blocks
                    .b3
                    .push(Block::new([col(0, 1.0), col(1, mu), col(2, mu)]));
                blocks.b2.push(Block::new([col(0, 1.0), col(3, mu_s)]));
                Layout::SoftLinear {
                    soc: blocks.b3.len() - 1,
                    spin: blocks.b2.len() - 1,
                    mu,
                    mu_s,
                }
            }
            Model::SoftElliptic { mu, mu_s } => {
                blocks.b4.push(Block::new([
                    col(0, 1.0),
                    col(1, mu),
                    col(2, mu),
                    col(3, mu_s),
                ]));
                Layout::SoftElliptic {
                    soc: blocks.b4.len() - 1,
                    mu,
                    mu_s,
                }
            }
        });
    }
    (blocks, layout)
}

/// The forces `z` of each contact, in its `{n, o, t}` frame, read off the blocks' multipliers
/// (the normalized problem's).
pub(super) fn forces(layout: &[Layout], b: &Blocks) -> Vec<ContactForce> {
    layout
        .iter()
        .map(|l| match *l {
            Layout::Frictionless { lin } => [b.b1[lin].z()[0], 0.0, 0.0, 0.0],
            Layout::Point { soc, mu } => {
                let z = b.b3[soc].z();
                [z[0], mu * z[1], mu * z[2], 0.0]
            }
            Layout::SoftLinear {
                soc,
                spin,
                mu,
                mu_s,
            } => {
                let z = b.b3[soc].z();
                let y = b.b2[spin].z();
                [(z[0] + y[0]), mu * z[1], mu * z[2], mu_s * y[1]]
            }
            Layout::SoftElliptic { soc, mu, mu_s } => {
                let z = b.b4[soc].z();
                [z[0], mu * z[1], mu * z[2], mu_s * z[3]]
            }
        })
        .collect()
}
