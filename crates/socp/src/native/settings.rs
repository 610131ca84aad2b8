//! The native solver's tolerances and limits, validated once ([`Settings::validate`], called by
//! [`Native::with_settings`](super::Native::with_settings)).

use super::{FEAS_TOL, GAP_TOL, MAX_ITER, PROJECTED_TOL, RANK_TOL, SNAP};

/// Every tolerance and limit of the native solver, each relative to the problem's scale (loads
/// are 1 at the boundary of the polar set, `s` and the wrench's size measure forces). The
/// defaults are the ones the soaks and the suite hold the solver to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    // The certificates (`check.rs`).
    /// The relative duality gap at which a solve stops: `s - c^T u <= gap_tol * s`.
    pub gap_tol: f64,
    /// The equilibrium residual at which a solve may stop, relative to the terms it sums (see
    /// [`FEAS_TOL`]).
    pub feas_tol: f64,
    /// The most normal force, relative to `s`, that putting an answer's forces back into their
    /// cones may add.
    pub projected_tol: f64,
    /// Rounds of putting an answer's forces into their cones and balancing them again.
    pub projections: usize,

    // The interior point (`ipm.rs`, `lsq.rs`).
    /// Iterations before a solve gives up (`NotConverged`).
    pub max_iter: u32,
    /// How much tighter than `gap_tol` and `feas_tol` the interior point stops, so that its
    /// answer still holds them once balanced onto the original data and judged with its
    /// round-off bounded; the last iterations converge superlinearly, so the margin costs about
    /// one.
    pub stop_margin: f64,
    /// How often a step is halved when its point rounds onto a cone's boundary.
    pub backtracks: usize,
    /// The relative gaps, decreasing, at which the iterate is handed to the active-set path.
    pub crossover: [f64; 3],
    /// The fraction of the way to the cone's boundary that a step goes.
    pub step_fraction: f64,
    /// How far back into the interior a warm start pulls the last optimum (`y = theta y_last`).
    pub warm_theta: f64,
    /// A Householder diagonal below this fraction of its column's norm gets no step.
    pub diagonal_floor: f64,

    // The active set (`active.rs`, `newton.rs`, `seed.rs`).
    /// Newton steps of one active set before it is judged.
    pub max_newton: u32,
    /// Changes of the active set after the first guess.
    pub max_rounds: u32,
    /// A pivot of the Newton system below this fraction of the size of its entries (the largest
    /// gradient entry or curvature diagonal) is singular (a degenerate optimum, or dependent
    /// tight constraints): the step is then the least-norm one, which leaves out the singular
    /// values below this fraction too.
    pub pivot_tol: f64,
    /// Newton stops once its residuals are below this (equilibrium rows relative to the forces'
    /// terms, constraint rows absolutely).
    pub newton_tol: f64,
    /// A tight block of an interior point's iterate is at the apex when its slack is below this
    /// and its multiplier `apex_inside` (relative to `z_0`) inside the cone.
    pub apex_slack: f64,
    /// See `apex_slack`.
    pub apex_inside: f64,
    /// How often a step that enlarges the residual is halved before the guess is given up.
    pub max_halvings: u32,
    /// A residual this many times the first one (the first taken as at least 1e-3, and the
    /// residual above 0.5) means the guess is not this system's: Newton gives it up at once,
    /// before any halving.
    pub diverged: f64,
    /// Below this residual a step that does not shrink it by 4 is round-off.
    pub stall: f64,
    /// A load this far above 1 makes an inactive block tight at the next round.
    pub load_tol: f64,
    /// Whether the seed LPs keep start vertices, prepared when the grasp is built
    /// ([`sfc_polar::lp::PolarLp::prepare_starts`], some forty LP solves), so that every cold
    /// solve starts a few pivots from its optimum. Off, each cold solve runs the LP's first
    /// phase: cheaper for a grasp asked for a few wrenches only.
    pub lp_starts: bool,
    /// How far past the amplification limit a seed LP's ray is followed (its objective, at
    /// least 1), so that the point is still past it once scaled into the exact polar set by its
    /// loads' round-off.
    pub ray_reach: f64,

    // The working set (`working.rs`).
    /// Grasps of at least this many blocks run the interior point on a working set first.
    pub working_min: usize,
    /// The working set's first size.
    pub working_start: usize,
    /// How many of the most loaded blocks outside the working set join it per round (at least;
    /// half the set's size if that is more).
    pub working_grow: usize,
    /// A block outside the working set whose load exceeds 1 by this joins it.
    pub working_tol: f64,

    // The bounded problem (`bounded.rs`).
    /// The first box's half side, in units of the amplification limit (a point of `u`-space
    /// whose objective reaches the limit has length at least that, in the scaled rows).
    pub box_start: f64,
    /// How many boxes are tried.
    pub box_tries: usize,
    /// How much larger than the limit asks the next box is (at least 1).
    pub box_margin: f64,
    /// A box's optimum must exceed the last one's by this factor (above 1) for the search to go
    /// on.
    pub box_growth: f64,
    /// How much wider than the exact cones the bounded problem's cones are (friction and spin
    /// rows scaled by `1 + widen`).
    pub widen: f64,
    /// How far past the amplification limit the bounded problem climbs (at least 1): the
    /// margin by which a point scaled back onto the polar set (by its loads' round-off) still
    /// reaches the limit.
    pub box_reach: f64,

    // The grasp (`metric.rs`, `blocks.rs`).
    /// Singular values of the stacked rows below this fraction of the largest are round-off.
    pub rank_tol: f64,
    /// Contacts that agree to this are one contact twice.
    pub snap: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            gap_tol: GAP_TOL,
            feas_tol: FEAS_TOL,
            projected_tol: PROJECTED_TOL,
            projections: 3,
            max_iter: MAX_ITER,
            stop_margin: 0.125,
            backtracks: 8,
            crossover: [1e-2, 1e-3, 1e-6],
            step_fraction: 0.99,
            warm_theta: 0.9,
            diagonal_floor: 1e-14,
            max_newton: 20,
            max_rounds: 8,
            pivot_tol: 1e-12,
            newton_tol: 1e-12,
            apex_slack: 1e-6,
            apex_inside: 1e-3,
            max_halvings: 4,
            diverged: 10.0,
            stall: 1e-6,
            load_tol: 1e-12,
            lp_starts: true,
            ray_reach: 4.0,
            working_min: 48,
            working_start: 24,
            working_grow: 8,
            working_tol: 1e-12,
            box_start: 4.0,
            box_tries: 4,
            box_margin: 64.0,
            box_growth: 1.5,
            widen: 1e-6,
            box_reach: 2.0,
            rank_tol: RANK_TOL,
            snap: SNAP,
        }
    }
}

/// An invalid [`Settings`] value: the field, its value and what it must be.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingsError {
    /// The setting's name.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub expected: &'static str,
}

impl std::fmt::Display for SettingsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "invalid native solver setting `{}`: {} (must be {})",
            self.field, self.value, self.expected
        )
    }
}

impl std::error::Error for SettingsError {}

/// `Err` naming `field` unless `ok`.
fn require(
    ok: bool,
    field: &'static str,
    value: f64,
    expected: &'static str,
) -> Result<(), SettingsError> {
    if ok {
        Ok(())
    } else {
        Err(SettingsError {
            field,
            value,
            expected,
        })
    }
}

impl Settings {
    /// Checks every setting once: tolerances and fractions finite and in `(0, 1)` (`stop_margin`
    /// and `step_fraction` in `(0, 1]`), the crossover gaps decreasing, factors at least 1
    /// (`box_growth` above 1, `box_start` positive), limits at least 1 (`projections`,
    /// `max_rounds` and `max_halvings` may be 0).
    pub fn validate(&self) -> Result<(), SettingsError> {
        const TOL: &str = "finite and in (0, 1)";
        let tols = [
            ("gap_tol", self.gap_tol),
            ("feas_tol", self.feas_tol),
            ("projected_tol", self.projected_tol),
            ("warm_theta", self.warm_theta),
            ("diagonal_floor", self.diagonal_floor),
            ("pivot_tol", self.pivot_tol),
            ("newton_tol", self.newton_tol),
            ("apex_slack", self.apex_slack),
            ("apex_inside", self.apex_inside),
            ("stall", self.stall),
            ("load_tol", self.load_tol),
            ("working_tol", self.working_tol),
            ("widen", self.widen),
            ("rank_tol", self.rank_tol),
            ("snap", self.snap),
        ];
        for (field, v) in tols {
            require(v.is_finite() && v > 0.0 && v < 1.0, field, v, TOL)?;
        }
        for (field, v) in [
            ("stop_margin", self.stop_margin),
            ("step_fraction", self.step_fraction),
        ] {
            require(v.is_finite() && v > 0.0 && v <= 1.0, field, v, "in (0, 1]")?;
        }
        let mut last = 1.0;
        for v in self.crossover {
            require(
                v.is_finite() && v > 0.0 && v < last,
                "crossover",
                v,
                "gaps in (0, 1), decreasing",
            )?;
            last = v;
        }
        for (field, v) in [
            ("ray_reach", self.ray_reach),
            ("diverged", self.diverged),
            ("box_margin", self.box_margin),
            ("box_reach", self.box_reach),
        ] {
            require(v.is_finite() && v >= 1.0, field, v, "finite and at least 1")?;
        }
        let growth = self.box_growth;
        require(
            growth.is_finite() && growth > 1.0,
            "box_growth",
            growth,
            "finite and above 1",
        )?;
        let start = self.box_start;
        require(
            start.is_finite() && start > 0.0,
            "box_start",
            start,
            "finite and positive",
        )?;
        for (field, v) in [
            ("max_iter", f64::from(self.max_iter)),
            ("backtracks", self.backtracks as f64),
            ("max_newton", f64::from(self.max_newton)),
            ("working_min", self.working_min as f64),
            ("working_start", self.working_start as f64),
            ("working_grow", self.working_grow as f64),
            ("box_tries", self.box_tries as f64),
        ] {
            require(v >= 1.0, field, v, "at least 1")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_valid() {
        assert_eq!(Settings::default().validate(), Ok(()));
    }

    #[test]
    fn a_bad_value_is_named() {
        type Spoil = fn(&mut Settings);
        let cases: [(&str, Spoil); 7] = [
            ("gap_tol", |s| s.gap_tol = 0.0),
            ("feas_tol", |s| s.feas_tol = f64::NAN),
            ("crossover", |s| s.crossover = [1e-3, 1e-2, 1e-6]),
            ("box_growth", |s| s.box_growth = 1.0),
            ("max_iter", |s| s.max_iter = 0),
            ("step_fraction", |s| s.step_fraction = 1.5),
            ("diverged", |s| s.diverged = 0.5),
        ];
        for (field, spoil) in cases {
            let mut s = Settings::default();
            spoil(&mut s);
            let e = s.validate().expect_err(field);
            assert_eq!(e.field, field);
            assert!(e.to_string().contains(field), "{e}");
        }
    }
}
