//! Pivot and pass counts of the polar method on the bench cases (a diagnostic, not a bench).
use sfc_benches::{SCALING, paper_flask, scaling_case};
use sfc_core::Distributor;
use sfc_polar::Polar;

fn main() {
    let (g, ws) = paper_flask();
    for warm in [false, true] {
        let mut p = Polar::new(g.clone()).warm_start(warm);
        let (mut piv, mut passes) = (0, 0);
        for w in &ws {
            piv += p.distribute(w).map(|d| d.counters.pivots).unwrap_or(0);
            passes += p.lp_mut().passes();
        }
        let n = ws.len() as f64;
        println!(
            "flask warm={warm}: pivots/point {:.2}, passes/point {:.2}",
            piv as f64 / n,
            passes as f64 / n
        );
    }
    for case in SCALING {
        let (g, ws) = scaling_case(case);
        let mut p = Polar::new(g).warm_start(false);
        let t = std::time::Instant::now();
        let (mut piv, mut passes) = (0, 0);
        for w in &ws {
            piv += p.distribute(w).map(|d| d.counters.pivots).unwrap_or(0);
            passes += p.lp_mut().passes();
        }
        let n = ws.len() as f64;
        println!(
            "{} cold: pivots/solve {:.1}, passes/solve {:.1}, fallbacks {}, time/solve {:?}",
            case.label(),
            piv as f64 / n,
            passes as f64 / n,
            p.lp_mut().fallbacks(),
            t.elapsed() / ws.len() as u32
        );
    }
}
