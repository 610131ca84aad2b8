//! Profile target: the flask, cold, many times, through the polar method (the default) or,
//! with the argument `native`, the native exact solver on the soft-elliptic flask.
use sfc_benches::{flask_case, paper_flask};
use sfc_core::{Distributor, Model};
use sfc_polar::Polar;
fn main() {
    let (mut method, ws, rounds): (Box<dyn Distributor>, _, u32) =
        if std::env::args().nth(1).as_deref() == Some("native") {
            let (g, ws) = flask_case(Model::SoftElliptic { mu: 0.2, mu_s: 0.4 }, 10, 1);
            let native = sfc_socp::Native::new(g.contacts().to_vec()).warm_start(false);
            (Box::new(native), ws, 3000)
        } else {
            let (g, ws) = paper_flask();
            (Box::new(Polar::new(g).warm_start(false)), ws, 300)
        };
    let mut total = 0.0;
    let t = std::time::Instant::now();
    for _ in 0..rounds {
        for w in &ws {
            total += method.distribute(w).map(|d| d.s).unwrap_or(0.0);
        }
    }
    println!(
        "{total} {:?}/point",
        t.elapsed() / (rounds * ws.len() as u32)
    );
}
