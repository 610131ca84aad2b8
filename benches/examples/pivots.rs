//! Pivot counts of the polar method on the bench cases.
use sfc_benches::{SCALING, paper_flask, scaling_case};
use sfc_core::Distributor;
use sfc_polar::Polar;
fn main() {
    let (g, ws) = paper_flask();
    let mut p = Polar::new(g.clone()).warm_start(false);
    let piv: u64 = ws
        .iter()
        .map(|w| p.distribute(w).map(|d| d.counters.pivots).unwrap_or(0))
        .sum();
    println!(
        "flask cold pivots/point {:.2}",
        piv as f64 / ws.len() as f64
    );
    let mut p = Polar::new(g).warm_start(true);
    let piv: u64 = ws
        .iter()
        .map(|w| p.distribute(w).map(|d| d.counters.pivots).unwrap_or(0))
        .sum();
    println!(
        "flask warm pivots/point {:.2}",
        piv as f64 / ws.len() as f64
    );
    for case in SCALING {
        let (g, ws) = scaling_case(case);
        let mut p = Polar::new(g).warm_start(false);
        let t = std::time::Instant::now();
        let piv: u64 = ws
            .iter()
            .map(|w| p.distribute(w).map(|d| d.counters.pivots).unwrap_or(0))
            .sum();
        println!(
            "{} cold pivots/solve {:.1} time/solve {:?}",
            case.label(),
            piv as f64 / ws.len() as f64,
            t.elapsed() / ws.len() as u32
        );
    }
}
