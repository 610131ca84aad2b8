//! Profile target: the flask, cold, many times.
use sfc_benches::paper_flask;
use sfc_core::Distributor;
use sfc_polar::Polar;
fn main() {
    let (g, ws) = paper_flask();
    let mut p = Polar::new(g).warm_start(false);
    let mut total = 0.0;
    let t = std::time::Instant::now();
    for _ in 0..300 {
        for w in &ws {
            total += p.distribute(w).map(|d| d.s).unwrap_or(0.0);
        }
    }
    println!("{total} {:?}/point", t.elapsed() / (300 * ws.len() as u32));
}
