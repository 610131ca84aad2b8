//! The one trait every method implements, and what it returns.

use crate::ContactForce;
use nalgebra::Vector6;
use thiserror::Error;

/// A wrench `[fx, fy, fz, mx, my, mz]` in the object frame: N and N mm.
pub type Wrench = Vector6<f64>;

/// Work counters of one solve, the same for every method so that the study can compare them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    /// Simplex pivots (basis or active-set changes).
    pub pivots: u64,
    /// Interior-point iterations.
    pub iterations: u64,
    /// Times the paper's Step 4 (eq. 20) gave a negative coefficient and was corrected.
    pub step4_corrections: u64,
}

/// The least-`s` contact forces that balance one external wrench.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    /// `s = sum_i f_in` (eq. 17), in N.
    pub s: f64,
    /// One force `[f_n, f_o, f_t, f_s]` per contact, in the contact's frame, zeros where the model
    /// has no such component.
    pub forces: Vec<ContactForce>,
    /// What the solve cost.
    pub counters: Counters,
    /// The evidence of optimality, where the method gives it: a point `u` of the polar set of
    /// the cones it solved in (N^-1, (N mm)^-1) whose objective `-w_ext^T u` bounds the least
    /// `s` from below (weak duality, LP (24)). For the exact cones,
    /// [`crate::exact_lower_bound`] turns it into a bound with its round-off bounded. `None`
    /// where the method gives none.
    pub dual: Option<Wrench>,
    /// Whether the optimum is degenerate at [`crate::gradient::TIGHT`] (its forces or its dual
    /// point not unique, or not strictly complementary), so that [`crate::gradient::gradient`]
    /// gives one subgradient of `s`: the method's own verdict, read off its optimal vertex,
    /// where it gives one (the polar method). `None` elsewhere:
    /// [`crate::gradient::degenerate_linearized`] and [`crate::gradient::degenerate_exact`]
    /// decide it from the answer.
    pub degenerate: Option<bool>,
}

/// Why a method returned no forces.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DistributeError {
    /// No forces in the (linearized or exact) cones balance the wrench: principle (i) fails.
    /// The verdict carries its proof: a point `u` of the polar set of the cones the method uses
    /// whose objective `-w_ext^T u` reaches [`crate::MAX_AMPLIFICATION`] times the wrench's size,
    /// which [`crate::certifies_infeasible`] (exact cones) or
    /// [`crate::certifies_infeasible_linearized`] (the linearized ones) accepts. A method that
    /// holds no such point says [`DistributeError::Unproven`] instead.
    #[error("the wrench cannot be balanced by this grasp")]
    Infeasible {
        /// The point of the polar set that proves it (N^-1 in the force rows, (N mm)^-1 in the
        /// moment rows).
        certificate: Wrench,
    },
    /// The wrench has a NaN or infinite component.
    #[error("the wrench has a non-finite component")]
    NonFiniteWrench,
    /// The method stopped before converging.
    #[error("{method}: no convergence: {detail}")]
    NotConverged {
        /// The method's name.
        method: String,
        /// What limit was hit.
        detail: String,
    },
    /// The method finds that the wrench cannot be balanced, but none of its evidence makes a
    /// certificate that [`crate::certifies_infeasible`] (exact cones) or
    /// [`crate::certifies_infeasible_linearized`] accepts: the verdict is not proven, so it is not
    /// given (nearly degenerate grasps, where the only certificates are as short as their own
    /// round-off).
    #[error("{method}: the wrench looks impossible to balance, but no certificate of it holds")]
    Unproven {
        /// The method's name.
        method: String,
    },
    /// The method failed for numerical reasons or its backend reported an error.
    #[error("{method}: {detail}")]
    Failed {
        /// The method's name.
        method: String,
        /// The backend's message.
        detail: String,
    },
}

impl DistributeError {
    /// [`DistributeError::Failed`] for the method named `method`.
    pub fn failed(method: &str, detail: impl Into<String>) -> Self {
        DistributeError::Failed {
            method: method.to_string(),
            detail: detail.into(),
        }
    }
}

/// A method of force distribution, built once per grasp and asked for many wrenches.
///
/// Work that depends only on the grasp (and linearization) is done at construction; `&mut self`
/// lets a method keep a warm start between consecutive wrenches of a trajectory.
pub trait Distributor {
    /// The method's name as reports print it.
    fn name(&self) -> &str;
    /// Least-`s` contact forces that balance `w_ext`, or why there are none (a verdict of
    /// "cannot be balanced" with the certificate that proves it).
    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError>;
}

/// A method object that may move between threads is a method object.
impl From<Box<dyn Distributor + Send>> for Box<dyn Distributor> {
    fn from(method: Box<dyn Distributor + Send>) -> Self {
        method
    }
}

/// A boxed method is a method: wrappers such as a proof lent from another method take either.
impl<D: Distributor + ?Sized> Distributor for Box<D> {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        (**self).distribute(w_ext)
    }
}

/// How often [`StartChoice`] tries the way it currently judges the slower, at first.
pub const EXPLORE: u32 = 16;

/// The longest interval between [`StartChoice`]'s tries of the slower way.
pub const EXPLORE_MAX: u32 = 128;

/// The choice between a warm start (from the last optimum) and a cold one, by what each has cost:
/// running means of a method's own work measure (iterations, columns visited). The slower way is
/// tried after [`EXPLORE`] solves, so that a change of regime (a trajectory after unrelated
/// wrenches, or a grasp where the warm walk wanders) is seen: a try that costs less than the
/// chosen way's mean makes it the chosen way at once; one that costs more doubles the interval
/// before the next try (up to [`EXPLORE_MAX`]), so that a way that keeps losing costs less and
/// less. Deterministic: the same wrenches in the same order make the same choices.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StartChoice {
    cold_mean: Option<f64>,
    warm_mean: Option<f64>,
    since_other: u32,
    /// Solves between tries of the slower way (0 before the first: [`EXPLORE`]).
    interval: u32,
    /// The way the last solve was started, if it was such a try.
    trying: Option<bool>,
}

impl StartChoice {
    /// Whether the next solve starts warm, where a warm start is `possible` at all.
    pub fn warm(&mut self, possible: bool) -> bool {
        self.trying = None;
        if !possible {
            return false;
        }
        let better = match (self.warm_mean, self.cold_mean) {
            (Some(w), Some(c)) => w <= c,
            (None, _) => true,
            (Some(_), None) => false,
        };
        self.since_other += 1;
        if self.since_other >= self.interval.max(EXPLORE) {
            self.since_other = 0;
            self.trying = Some(!better);
            return !better;
        }
        better
    }

    /// Records what a finished solve cost, started warm or not.
    pub fn record(&mut self, warm: bool, cost: f64) {
        let tried = self.trying.take() == Some(warm);
        let (mean, chosen) = if warm {
            (&mut self.warm_mean, self.cold_mean)
        } else {
            (&mut self.cold_mean, self.warm_mean)
        };
        if tried {
            if chosen.is_some_and(|c| cost < c) {
                *mean = Some(cost);
                self.interval = EXPLORE;
                return;
            }
            self.interval = (self.interval.max(EXPLORE) * 2).min(EXPLORE_MAX);
        }
        *mean = Some(mean.map_or(cost, |m| 0.8 * m + 0.2 * cost));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cheaper_start_is_kept_and_the_other_tried_now_and_then() {
        let mut c = StartChoice::default();
        assert!(!c.warm(false));
        // Nothing measured: warm first, then cold until cold is measured.
        assert!(c.warm(true));
        c.record(true, 10.0);
        assert!(!c.warm(true));
        c.record(false, 4.0);
        // Cold is the cheaper now; warm again only on the EXPLORE-th solve.
        let warm_solves = (0..2 * EXPLORE).filter(|_| c.warm(true)).count();
        assert_eq!(warm_solves, 2);
        // Warm solves that become cheap win back the choice once their mean passes cold's
        // (10, 8.2, 6.76, 5.6, 4.7, 3.96).
        for _ in 0..5 {
            c.record(true, 1.0);
        }
        assert!(c.warm(true));
    }

    #[test]
    fn a_way_that_keeps_losing_is_tried_less_often_and_one_that_wins_is_chosen_at_once() {
        let mut c = StartChoice::default();
        assert!(c.warm(true));
        c.record(true, 10.0);
        assert!(!c.warm(true));
        c.record(false, 4.0);
        // Each losing try of warm doubles the interval: 16, 32, 64, 128, 128.
        let mut tries = Vec::new();
        for i in 1..=500u32 {
            let warm = c.warm(true);
            if warm {
                tries.push(i);
            }
            c.record(warm, if warm { 10.0 } else { 4.0 });
        }
        let gaps: Vec<u32> = tries.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(tries[0] <= EXPLORE);
        assert_eq!(&gaps[..4], &[32, 64, 128, 128]);
        // A try that costs less than cold's mean is chosen from the next solve on.
        while !c.warm(true) {
            c.record(false, 4.0);
        }
        c.record(true, 1.0);
        assert!(c.warm(true));
        c.record(true, 1.0);
        assert!(c.warm(true));
    }
}
