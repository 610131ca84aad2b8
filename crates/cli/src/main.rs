//! `sfc`: the command line; all of it is [`sfc_cli::run`].

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let out = sfc_cli::run(std::env::args_os(), &mut std::io::stdin().lock());
    let mut stdout = std::io::stdout().lock();
    if stdout.write_all(out.stdout.as_bytes()).is_err() || stdout.flush().is_err() {
        return ExitCode::from(1);
    }
    let _ = std::io::stderr().lock().write_all(out.stderr.as_bytes());
    ExitCode::from(out.code)
}
