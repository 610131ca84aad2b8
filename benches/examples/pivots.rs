//! Pivot and pass counts of the polar method on the bench cases (a diagnostic, not a bench).
use sfc_benches::{SCALING, paper_flask, scaling_case};
use sfc_core::Distributor;
use sfc_polar::Polar;

/// Solves every wrench once; pivots and passes over W per wrench.
fn counts(p: &mut Polar, ws: &[sfc_core::Wrench]) -> (f64, f64) {
    let (mut piv, mut passes) = (0, 0);
    for w in ws {
        piv += p.distribute(w).map(|d| d.counters.pivots).unwrap_or(0);
        passes += p.lp_mut().passes();
    }
    let n = ws.len() as f64;
    (piv as f64 / n, passes as f64 / n)
}

fn main() {
    let (g, ws) = paper_flask();
    for warm in [false, true] {
        let (piv, passes) = counts(&mut Polar::new(g.clone()).warm_start(warm), &ws);
        println!("flask warm={warm}: pivots/point {piv:.2}, passes/point {passes:.2}");
    }
    for case in SCALING {
        let (g, ws) = scaling_case(case);
        let mut p = Polar::new(g).warm_start(false);
        let t = std::time::Instant::now();
        let (piv, passes) = counts(&mut p, &ws);
        println!(
            "{} cold: pivots/solve {piv:.1}, passes/solve {passes:.1}, fallbacks {}, time/solve {:?}",
            case.label(),
            p.lp_mut().fallbacks(),
            t.elapsed() / ws.len() as u32
        );
    }
}
