//! `sfc`: the command line; all of it is [`sfc_cli::run_to`].

use std::io::{IsTerminal, Write};
use std::process::ExitCode;

fn main() -> ExitCode {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let progress = std::io::stderr().is_terminal();
    let o = sfc_cli::run_to(
        std::env::args_os(),
        &mut std::io::stdin().lock(),
        &mut out,
        progress,
    );
    let mut code = o.code;
    if out.write_all(o.stdout.as_bytes()).is_err() || out.flush().is_err() {
        code = code.max(1);
    }
    let _ = std::io::stderr().lock().write_all(o.stderr.as_bytes());
    ExitCode::from(code)
}
