//! The `sfc` command line on arbitrary arguments (NUL-separated words of the input; the part
//! after the first 0xFF byte is standard input): never a panic, exit status 0, 1 or 2, one line
//! on stderr on failure, and JSON on stdout on success, with no NaN or infinity in it.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (args, stdin) = match data.iter().position(|&b| b == 0xff) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[][..]),
    };
    let Ok(args) = std::str::from_utf8(args) else {
        return;
    };
    let words: Vec<&str> = args.split('\0').filter(|w| !w.is_empty()).collect();
    // Sizes that are valid but only cost time and memory (a 10^7-point flask, 10^6 edges).
    if words.iter().any(|w| {
        w.trim_start_matches('-')
            .parse::<f64>()
            .is_ok_and(|x| x.abs() > 2000.0)
    }) {
        return;
    }
    // `recommend` searches a grid of up to 1024 edges per contact by default: valid, but
    // seconds per input. The fuzzer gets a small grid unless it names the limits itself.
    let mut words = words;
    if words.contains(&"recommend") {
        if words.iter().any(|w| w.parse::<f64>().is_ok_and(|x| x.abs() > 64.0)) {
            return;
        }
        for (flag, value) in [("--max-edges", "24"), ("--j-max", "8"), ("--k-max", "2")] {
            if !words.contains(&flag) {
                words.extend([flag, value]);
            }
        }
    }
    let mut input = stdin;
    let out = sfc_cli::run(std::iter::once("sfc").chain(words.iter().copied()), &mut input);
    assert!(out.code <= 2, "exit {}", out.code);
    if out.code == 0 {
        assert!(out.stderr.is_empty());
        json_or_text(&out.stdout);
    } else {
        assert_eq!(out.stderr.lines().count(), 1, "{}", out.stderr);
        // A batch answers every line even when some are refused (exit 2): JSON Lines. Any
        // other failure prints nothing.
        if !out.stdout.is_empty() {
            assert!(words.contains(&"batch"), "{}", out.stdout);
            json_or_text(&out.stdout);
        }
    }
});

/// A JSON document, JSON Lines (`--format jsonl`, `sfc batch`), CSV, or clap's --help / --version
/// text; never NaN (JSON has no infinity either, and serde_json refuses to write one).
fn json_or_text(stdout: &str) {
    if stdout.starts_with('{') {
        for line in stdout.lines() {
            serde_json::from_str::<serde_json::Value>(line).expect("each line is JSON");
        }
    }
    assert!(!stdout.contains("NaN"));
}
