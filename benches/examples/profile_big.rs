//! Profile target: ml = 10^5, cold.
use sfc_benches::{SCALING, scaling_case};
use sfc_core::Distributor;
use sfc_polar::Polar;
fn main() {
    let (g, ws) = scaling_case(SCALING[7]);
    let mut p = Polar::new(g).warm_start(false);
    let t = std::time::Instant::now();
    let mut total = 0.0;
    for _ in 0..5 {
        for w in &ws {
            total += p.distribute(w).map(|d| d.s).unwrap_or(0.0);
        }
    }
    println!("{total} {:?}/solve", t.elapsed() / (5 * ws.len() as u32));
}
