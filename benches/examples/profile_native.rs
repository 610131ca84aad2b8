//! Profile target: the elliptic flask through the native exact solver, cold, many times.
use sfc_benches::flask_case;
use sfc_core::{Distributor, Model};
fn main() {
    let (g, ws) = flask_case(Model::SoftElliptic { mu: 0.2, mu_s: 0.4 }, 10, 1);
    let mut p = sfc_socp::Native::new(g.contacts().to_vec()).warm_start(false);
    let mut total = 0.0;
    let t = std::time::Instant::now();
    for _ in 0..3000 {
        for w in &ws {
            total += p.distribute(w).map(|d| d.s).unwrap_or(0.0);
        }
    }
    println!("{total} {:?}/point", t.elapsed() / (3000 * ws.len() as u32));
}
