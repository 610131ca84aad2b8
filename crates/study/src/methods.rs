//! The methods the study compares, built by name for a grasp.

use sfc_core::{Contact, DistributeError, Distributor, Grasp, Linearization};
use sfc_polar::Polar;
use sfc_socp::ExactProof;

/// One method of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The polar LP, every solve cold (from the grasp's precomputed start vertices).
    PolarCold,
    /// The polar LP, each solve warm-started from the previous wrench's optimum.
    PolarWarm,
    /// The direct 1-norm LP on a general backend (`microlp`, `clarabel`, `highs`).
    L1lp(&'static str),
    /// The exact problem (no linearization) on a backend of `sfc-socp` (`native`, `clarabel`).
    Socp(&'static str),
}

impl Method {
    /// Every method compiled into this build: polar cold and warm, each l1lp backend, each socp
    /// backend.
    pub fn all() -> Vec<Method> {
        let mut out = vec![Method::PolarCold, Method::PolarWarm];
        out.extend(sfc_l1lp::BACKENDS.iter().map(|b| Method::L1lp(b)));
        out.extend(sfc_socp::BACKENDS.iter().map(|b| Method::Socp(b)));
        out
    }

    /// The method compiled into this build whose [`Method::name`] is `name`.
    pub fn named(name: &str) -> Option<Method> {
        Method::all().into_iter().find(|m| m.name() == name)
    }

    /// The name in the reports: `polar`, `polar-warm`, `l1lp-<backend>`, `socp` (the native
    /// backend, the study's reference) and `socp-<backend>` for the others.
    pub fn name(&self) -> String {
        match self {
            Method::PolarCold => "polar".to_string(),
            Method::PolarWarm => "polar-warm".to_string(),
            Method::L1lp(b) => format!("l1lp-{b}"),
            Method::Socp("native") => "socp".to_string(),
            Method::Socp(b) => format!("socp-{b}"),
        }
    }

    /// Whether the method reports its pivots or iterations (microlp does not expose them).
    pub fn counts_iterations(&self) -> bool {
        !matches!(self, Method::L1lp("microlp"))
    }

    /// Whether the method uses the linearization (all but the SOCP).
    pub fn linearized(&self) -> bool {
        !matches!(self, Method::Socp(_))
    }

    /// The method on `contacts` with `lin` (ignored by the SOCP), a linearized one lent the
    /// exact problem's proof as the command line lends it ([`ExactProof`]). Grasp-only work
    /// (primitive wrenches, start vertices, solver set-up) is done here, outside any timing.
    pub fn build(
        &self,
        contacts: &[Contact],
        lin: Linearization,
    ) -> Result<Box<dyn Distributor>, DistributeError> {
        let grasp = || {
            Grasp::new(contacts.to_vec(), lin).map_err(|e| DistributeError::Failed {
                method: self.name(),
                detail: e.to_string(),
            })
        };
        let proven = |m: Box<dyn Distributor>, g: Grasp| -> Box<dyn Distributor> {
            Box::new(ExactProof::new(m, g))
        };
        Ok(match self {
            Method::PolarCold => {
                let g = grasp()?;
                proven(Box::new(Polar::new(g.clone()).warm_start(false)), g)
            }
            Method::PolarWarm => {
                let g = grasp()?;
                proven(Box::new(Polar::new(g.clone()).warm_start(true)), g)
            }
            Method::L1lp(b) => match sfc_l1lp::backend(b, grasp()?) {
                Some(r) => {
                    let g = grasp()?;
                    proven(r?, g)
                }
                None => {
                    return Err(DistributeError::Failed {
                        method: self.name(),
                        detail: "backend not compiled in".to_string(),
                    });
                }
            },
            // Cold, as the `polar` rows it is compared with (the warm start is measured in the
            // benches).
            Method::Socp("native") => {
                Box::new(sfc_socp::Native::new(contacts.to_vec()).warm_start(false))
            }
            Method::Socp(b) => match sfc_socp::backend(b, contacts.to_vec(), true) {
                Some(r) => r?,
                None => {
                    return Err(DistributeError::Failed {
                        method: self.name(),
                        detail: "no such backend".to_string(),
                    });
                }
            },
        })
    }
}
