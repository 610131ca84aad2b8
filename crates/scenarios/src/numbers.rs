//! The fast reading of a scenario file (a trajectory file is almost all numbers).
//!
//! serde's generic path costs several times the polar method's solve per wrench: it walks every
//! number twice (checking the document, then reading it) through a generic visitor. Here the
//! top-level object is split by a small scanner; `name` and `contacts` are read by serde; the long
//! arrays (`wrenches`, `times`) by a scanner that checks the JSON number grammar exactly and reads
//! each number with the standard library's correctly rounded parser, on two threads for a long
//! array. Anything it does not expect (an escaped or unknown key, a repeated key, a string or null
//! among the numbers, a row of another length, a number out of range, text after the object)
//! makes it return `None`, and the file is read again the reference way, whose error names the
//! field. So it accepts exactly the files the reference accepts, with the same values (both round
//! correctly: the workspace enables serde_json's `float_roundtrip`).

/// JSON whitespace.
pub(crate) fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && matches!(b[i], b' ' | b'\n' | b'\r' | b'\t') {
        i += 1;
    }
    i
}

/// `byte` at `i` after whitespace: the position after it.
fn expect(b: &[u8], i: usize, byte: u8) -> Option<usize> {
    let i = skip_ws(b, i);
    (b.get(i) == Some(&byte)).then_some(i + 1)
}

fn digits(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    i
}

/// The end of the JSON number at `i`: `-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`.
fn number_end(b: &[u8], mut i: usize) -> Option<usize> {
    if b.get(i) == Some(&b'-') {
        i += 1;
    }
    match b.get(i) {
        Some(b'0') => i += 1,
        Some(b'1'..=b'9') => i = digits(b, i + 1),
        _ => return None,
    }
    if b.get(i) == Some(&b'.') {
        let j = digits(b, i + 1);
        if j == i + 1 {
            return None;
        }
        i = j;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let j = digits(b, i);
        if j == i {
            return None;
        }
        i = j;
    }
    Some(i)
}

/// The finite number at `i`, and where it ends.
fn number(text: &str, i: usize) -> Option<(f64, usize)> {
    let end = number_end(text.as_bytes(), i)?;
    let v: f64 = text.get(i..end)?.parse().ok()?;
    v.is_finite().then_some((v, end))
}

/// Items separated by commas spanning `text[from..to]` exactly (whitespace around them allowed),
/// each read by `item` from its first byte and handed to `push`, which may stop the reading by
/// returning `false` (then `None`, as for text that is not such items).
fn each_item<T>(
    text: &str,
    from: usize,
    to: usize,
    item: &impl Fn(usize) -> Option<(T, usize)>,
    mut push: impl FnMut(T) -> bool,
) -> Option<()> {
    let b = text.as_bytes();
    let mut i = from;
    loop {
        let (v, j) = item(skip_ws(b, i))?;
        if !push(v) {
            return None;
        }
        let j = skip_ws(b, j);
        if j == to {
            return Some(());
        }
        if j > to || b[j] != b',' {
            return None;
        }
        i = j + 1;
    }
}

/// [`each_item`] collected.
fn items<T>(
    text: &str,
    from: usize,
    to: usize,
    item: &impl Fn(usize) -> Option<(T, usize)>,
) -> Option<Vec<T>> {
    // About 20 bytes per number as written (a short guess only costs a reallocation).
    let mut out = Vec::with_capacity((to - from) / (20 * size_of::<T>() / 8).max(1));
    each_item(text, from, to, item, |v| {
        out.push(v);
        true
    })?;
    Some(out)
}

/// The positions after `[` and of `]` of the JSON array `text` (nothing but whitespace around
/// it), and whether it is empty.
fn bounds(text: &str) -> Option<(usize, usize, bool)> {
    let b = text.as_bytes();
    let open = expect(b, 0, b'[')?;
    let mut close = b.len();
    while close > 0 && matches!(b[close - 1], b' ' | b'\n' | b'\r' | b'\t') {
        close -= 1;
    }
    if close <= open || b[close - 1] != b']' {
        return None;
    }
    let close = close - 1;
    Some((open, close, skip_ws(b, open) == close))
}

/// Arrays longer than this are read on two threads.
const PARALLEL_BYTES: usize = 1 << 20;

/// Where a long array `text[open..close]` (longer than [`PARALLEL_BYTES`]) is cut in two: the
/// comma before an item that starts with `[` after the middle, and that item's start.
fn cut(text: &str, open: usize, close: usize) -> Option<(usize, usize)> {
    if text.len() <= PARALLEL_BYTES {
        return None;
    }
    let b = text.as_bytes();
    let start = open + (close - open) / 2;
    let at = start + b.get(start..close)?.iter().position(|&c| c == b'[')?;
    let mut comma = at;
    while comma > open && matches!(b[comma - 1], b' ' | b'\n' | b'\r' | b'\t') {
        comma -= 1;
    }
    (comma > open && b[comma - 1] == b',').then_some((comma - 1, at))
}

/// The JSON array `text` (nothing but whitespace around it), its items read by `item`; a long one
/// is cut ([`cut`]) and read in two halves at once.
fn array<T: Send>(text: &str, item: impl Fn(usize) -> Option<(T, usize)> + Sync) -> Option<Vec<T>> {
    let (open, close, empty) = bounds(text)?;
    if empty {
        return Some(Vec::new());
    }
    match cut(text, open, close) {
        None => items(text, open, close, &item),
        Some((comma, at)) => {
            let (first, second) = std::thread::scope(|s| {
                let second = s.spawn(|| items(text, at, close, &item));
                let first = items(text, open, comma, &item);
                (first, second.join().ok().flatten())
            });
            let mut first = first?;
            first.extend(second?);
            Some(first)
        }
    }
}

/// A row `[n, ...N numbers]` starting at `i`, and where it ends.
pub(crate) fn row<const N: usize>(text: &str, i: usize) -> Option<([f64; N], usize)> {
    let b = text.as_bytes();
    if b.get(i) != Some(&b'[') {
        return None;
    }
    let mut row = [0.0; N];
    let mut at = i + 1;
    for (c, x) in row.iter_mut().enumerate() {
        let (v, end) = number(text, skip_ws(b, at))?;
        *x = v;
        at = expect(b, end, if c + 1 == N { b']' } else { b',' })?;
    }
    Some((row, at))
}

/// `[[n, ...N numbers], ...]`: rows of exactly `N` finite numbers.
pub(crate) fn rows<const N: usize>(text: &str) -> Option<Vec<[f64; N]>> {
    array(text, |i| row::<N>(text, i))
}

/// `[n, ...]`: finite numbers.
pub(crate) fn list(text: &str) -> Option<Vec<f64>> {
    array(text, |i| number(text, i))
}

/// The position after the string that starts at `i` (escapes followed, not checked).
fn string_end(b: &[u8], i: usize) -> Option<usize> {
    let mut j = i + 1;
    loop {
        match *b.get(j)? {
            b'\\' => j += 2,
            b'"' => return Some(j + 1),
            _ => j += 1,
        }
    }
}

/// The end of the JSON value at `i`, found without reading it: strings and nesting are followed,
/// everything else is left to whoever reads the value (serde, or the array scanner above).
fn value_end(text: &str, i: usize) -> Option<usize> {
    let b = text.as_bytes();
    if b.get(i) == Some(&b'[') && b.get(skip_ws(b, i + 1)) == Some(&b'[') {
        // An array of rows of numbers (`wrenches`) ends at the first `]` followed by `]`: found by
        // the standard library's byte search instead of a walk over every byte. If the array is
        // anything else, its reader refuses the slice and the reference reading takes over.
        let mut j = skip_ws(b, i + 1) + 1;
        while let Some(k) = text.get(j..)?.find(']') {
            let after = skip_ws(b, j + k + 1);
            if b.get(after) == Some(&b']') {
                return Some(after + 1);
            }
            j = after;
        }
        return None;
    }
    match *b.get(i)? {
        b'"' => string_end(b, i),
        b'[' | b'{' => {
            let (mut depth, mut j) = (0usize, i);
            loop {
                match *b.get(j)? {
                    b'"' => {
                        j = string_end(b, j)?;
                        continue;
                    }
                    b'[' | b'{' => depth += 1,
                    b']' | b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            return Some(j + 1);
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
        }
        _ => {
            let mut j = i;
            while j < b.len() && !matches!(b[j], b',' | b'}' | b']' | b' ' | b'\n' | b'\r' | b'\t')
            {
                j += 1;
            }
            (j > i).then_some(j)
        }
    }
}

/// The members of the top-level object `text`, as (key, raw value text), in order; `None` for
/// anything but an object whose keys are plain (no escapes).
pub(crate) fn members(text: &str) -> Option<Members<'_>> {
    match members_until(text, None)? {
        (out, None) => Some(out),
        (_, Some(_)) => None,
    }
}

/// An object's members as (key, raw value text), in order.
pub(crate) type Members<'a> = Vec<(&'a str, &'a str)>;

/// [`members`], stopping at the key `stop` if it comes: then the members before it and where its
/// value starts. `None` also for text that ends before the object does (a file's first block).
pub(crate) fn members_until<'a>(
    text: &'a str,
    stop: Option<&str>,
) -> Option<(Members<'a>, Option<usize>)> {
    let b = text.as_bytes();
    let mut i = expect(b, 0, b'{')?;
    let mut out = Vec::new();
    if let Some(j) = expect(b, i, b'}') {
        return (skip_ws(b, j) == b.len()).then_some((out, None));
    }
    loop {
        let k = expect(b, i, b'"')?;
        let len = b.get(k..)?.iter().position(|&c| c == b'"' || c == b'\\')?;
        if b[k + len] != b'"' {
            return None;
        }
        let key = text.get(k..k + len)?;
        let v = skip_ws(b, expect(b, k + len + 1, b':')?);
        if stop == Some(key) {
            return Some((out, Some(v)));
        }
        let end = value_end(text, v)?;
        out.push((key, text.get(v..end)?));
        let j = skip_ws(b, end);
        match b.get(j) {
            Some(b',') => i = j + 1,
            Some(b'}') => return (skip_ws(b, j + 1) == b.len()).then_some((out, None)),
            _ => return None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn rows_and_lists_read_what_json_holds() {
        assert_eq!(rows::<2>("[]"), Some(vec![]));
        assert_eq!(
            rows::<2>(" [ [1, -2.5e-3] ,[0,1E+2]\n] "),
            Some(vec![[1.0, -2.5e-3], [0.0, 100.0]])
        );
        assert_eq!(list("[0.1,2,-3e300]"), Some(vec![0.1, 2.0, -3e300]));
        assert_eq!(list("[ ]"), Some(vec![]));
    }

    #[test]
    fn anything_unexpected_is_left_to_the_reference_reading() {
        for text in [
            "[[1,2,3]]",   // a row too long
            "[[1]]",       // too short
            "[[1,\"2\"]]", // a string
            "[[1,null]]",  // a null
            "[[1,2],3]",   // a number for a row
            "[[1,1e400]]", // out of range
            "{}",          // not an array
            "[[1,2]] x",   // trailing text
            "[[1,2],]",    // a trailing comma
            "[[01,2]]",    // not JSON numbers
            "[[+1,2]]",
            "[[.5,2]]",
            "[[1.,2]]",
            "[[1e,2]]",
            "[[1,2]",
        ] {
            assert_eq!(rows::<2>(text), None, "{text}");
        }
        assert_eq!(list("[1,[2]]"), None);
        assert_eq!(list("[1e999]"), None);
        assert_eq!(list("[NaN]"), None);
    }

    #[test]
    fn members_split_the_top_level_object() {
        let text = r#" {"name": "a,b}", "contacts": [{"x": [1, 2]}], "times": null, "w": [[1]] } "#;
        assert_eq!(
            members(text),
            Some(vec![
                ("name", "\"a,b}\""),
                ("contacts", "[{\"x\": [1, 2]}]"),
                ("times", "null"),
                ("w", "[[1]]"),
            ])
        );
        assert_eq!(members(r#"{"a": "x\"y"}"#), Some(vec![("a", r#""x\"y""#)]));
        assert_eq!(members("{}"), Some(vec![]));
        assert_eq!(members(r#"{"a\u0062": 1}"#), None);
        assert_eq!(members(r#"{"a": 1} {}"#), None);
        assert_eq!(members("[1]"), None);
    }

    fn floats() -> impl Strategy<Value = f64> {
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO
    }

    proptest! {
        /// What serde_json writes (compact or pretty), this reads back bit for bit: the numbers
        /// are shortest round-trip forms, and the standard library's parser rounds correctly. Long
        /// arrays take the two-thread path.
        #[test]
        fn written_rows_read_back_exactly(
            v in prop::collection::vec(prop::array::uniform6(floats()), 0..40),
            copies in 1usize..3,
            pretty in any::<bool>(),
        ) {
            let mut v = v;
            if copies == 2 {
                // Past PARALLEL_BYTES: about 8000 rows of six numbers.
                let base = v.clone();
                while !base.is_empty() && v.len() < 9000 {
                    v.extend_from_slice(&base);
                }
            }
            let text = if pretty { serde_json::to_string_pretty(&v) } else { serde_json::to_string(&v) }
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = rows::<6>(&text).ok_or_else(|| TestCaseError::fail("refused"))?;
            prop_assert_eq!(back.len(), v.len());
            for (a, b) in back.iter().zip(&v) {
                for (x, y) in a.iter().zip(b) {
                    prop_assert_eq!(x.to_bits(), y.to_bits());
                }
            }
        }
    }
}
