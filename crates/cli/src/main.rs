//! `sfc`: the command line; all of it is [`sfc_cli::run_to`].

use std::io::{IsTerminal, Write};
use std::process::ExitCode;

/// Standard output that ends the program quietly when its reader has gone (`sfc solve ... | head`):
/// nothing is left to write to, and that is the reader's choice, not an error.
struct Quiet<W: Write>(W);

impl<W: Write> Quiet<W> {
    fn check<T>(r: std::io::Result<T>) -> std::io::Result<T> {
        match r {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
            other => other,
        }
    }
}

impl<W: Write> Write for Quiet<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        Self::check(self.0.write(buf))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Self::check(self.0.flush())
    }
}

fn main() -> ExitCode {
    let stdout = Quiet(std::io::stdout().lock());
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout);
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
