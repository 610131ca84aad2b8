//! A scenario file read in blocks while its wrenches are used ([`Scenario::stream`]).
//!
//! A long trajectory is mostly its `wrenches` array. Reading the whole file first costs, besides
//! the reading, the fresh memory it fills (on this kind of machine the page faults of a 4 MB file
//! cost about what its numbers cost to read), and nothing can be used until it is done. Here the
//! file is read in blocks of [`CHUNK`] bytes into one window that is reused: the members before
//! `wrenches` (the name, the contacts) first, then the rows on a second thread, handed over in
//! blocks of [`BLOCK`] wrenches as the consumer takes them, then whatever follows the array (the
//! times). The numbers are read by the same scanner as the fast whole-file reading
//! ([`crate::numbers`]). A file it does not expect (a key after `wrenches` that must come first,
//! a row it refuses, anything the fast reading refuses) is read again from its start by
//! [`Scenario::from_json`], whose answer, or error naming the field, is the one given.

use crate::file::{check_times, contacts_of, name_and_contacts, plain};
use crate::numbers::{list, members, members_until, row, skip_ws};
use crate::{Scenario, ScenarioError, check_wrench};
use sfc_core::{Contact, Wrench};
use std::io::{Read, Seek, SeekFrom};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

/// Bytes read at a time.
const CHUNK: usize = 1 << 18;
/// A row of wrenches longer than this (whitespace, mostly) is left to the reference reading.
const MAX_ROW: usize = 1 << 16;
/// The members before `wrenches` are looked for in at most this many bytes.
const HEAD_LIMIT: usize = 1 << 24;
/// Wrenches handed over at a time (48 KB: read and used while in cache), the first block
/// smaller so that the consumer starts soon.
const BLOCK: usize = 1024;
const FIRST_BLOCK: usize = 64;

/// Why [`Scenario::stream`] gave no answer.
#[derive(Debug)]
pub enum StreamError {
    /// The file could not be read.
    Io(std::io::Error),
    /// The file was read and refused; the error names the field.
    Scenario(ScenarioError),
}

impl std::fmt::Display for StreamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StreamError::Io(e) => e.fmt(f),
            StreamError::Scenario(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for StreamError {}

/// Appends up to `n` bytes of `r` to `buf`; whether `r` has ended.
fn fill(r: &mut impl Read, buf: &mut Vec<u8>, n: usize) -> std::io::Result<bool> {
    let start = buf.len();
    let read = r.take(n as u64).read_to_end(buf)?;
    Ok(read == 0 || buf.len() - start < n)
}

/// The longest prefix of `b` that is UTF-8 (a block can end inside a character).
fn text_of(b: &[u8]) -> &str {
    match std::str::from_utf8(b) {
        Ok(t) => t,
        Err(e) => std::str::from_utf8(&b[..e.valid_up_to()]).unwrap_or_default(),
    }
}

/// The wrenches, as the reading thread sends them.
struct Streamed {
    blocks: Receiver<Vec<Wrench>>,
    block: std::vec::IntoIter<Wrench>,
}

impl Iterator for Streamed {
    type Item = Wrench;

    fn next(&mut self) -> Option<Wrench> {
        loop {
            if let Some(w) = self.block.next() {
                return Some(w);
            }
            self.block = self.blocks.recv().ok()?.into_iter();
        }
    }
}

/// The reading thread's side: the file, the window of it in memory, and whether it has ended.
struct Rows<R> {
    r: R,
    buf: Vec<u8>,
    eof: bool,
    /// Bytes read at a time.
    chunk: usize,
}

impl<R: Read> Rows<R> {
    /// Reads the rows from `at` (the array's `[`), sends them, and returns the text after the
    /// array's `]` (the rest of the file) and how many rows there were, or `None` for a file the
    /// fast reading refuses.
    fn read(
        &mut self,
        at: usize,
        send: &SyncSender<Vec<Wrench>>,
    ) -> std::io::Result<Option<(String, usize)>> {
        let mut i = at + 1;
        let mut block = Vec::with_capacity(FIRST_BLOCK);
        let mut count = 0usize;
        'window: loop {
            let text = text_of(&self.buf);
            let b = text.as_bytes();
            if count == 0 && b.get(skip_ws(b, i)) == Some(&b']') {
                // An empty array.
                i = skip_ws(b, i) + 1;
                break;
            }
            loop {
                // A row, and the byte after it: if either is not in the window, the window is
                // read further (a row cut by its end does not parse: it lacks its `]`).
                let j = skip_ws(b, i);
                let next = row::<6>(text, j).map(|(w, e)| (w, skip_ws(b, e)));
                let (w, after) = match next {
                    Some((w, after)) if after < b.len() => (w, after),
                    _ if self.eof || b.len() - j > MAX_ROW => return Ok(None),
                    _ => {
                        self.buf.drain(..j);
                        i = 0;
                        self.eof = fill(&mut self.r, &mut self.buf, self.chunk)?;
                        continue 'window;
                    }
                };
                if check_wrench(count, &w).is_err() {
                    return Ok(None);
                }
                count += 1;
                block.push(Wrench::from(w));
                if block.len() == block.capacity()
                    && send
                        .send(std::mem::replace(&mut block, Vec::with_capacity(BLOCK)))
                        .is_err()
                {
                    return Ok(None);
                }
                i = after + 1;
                match b[after] {
                    b',' => {}
                    b']' => break 'window,
                    _ => return Ok(None),
                }
            }
        }
        if send.send(block).is_err() {
            return Ok(None);
        }
        self.buf.drain(..i);
        self.r.read_to_end(&mut self.buf)?;
        Ok(String::from_utf8(std::mem::take(&mut self.buf))
            .ok()
            .map(|rest| (rest, count)))
    }
}

/// The members after `wrenches` (`rest` is the text after its `]`): the times' text, if given.
/// `None` for anything [`crate::numbers::members`] refuses.
fn after_wrenches(rest: &str) -> Option<Vec<(String, String)>> {
    let b = rest.as_bytes();
    let i = skip_ws(b, 0);
    match b.get(i)? {
        b'}' => (skip_ws(b, i + 1) == b.len()).then(Vec::new),
        b',' => {
            let object = format!("{{{}", &rest[i + 1..]);
            let m = members(&object)?;
            Some(
                m.into_iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect(),
            )
        }
        _ => None,
    }
}

impl Scenario {
    /// The scenario file `r` read while its wrenches are used: `consume` gets the name, the
    /// validated contacts and the wrenches in order, which a second thread reads from `r` as
    /// `consume` takes them (in blocks of 256 KB, into one reused window), so that reading and using a long trajectory
    /// overlap and the file is never all in memory.
    ///
    /// The answer is `consume`'s only if the whole file is valid; otherwise it is the error
    /// [`Scenario::from_json`] gives on the file. So `consume` may have seen a prefix of the
    /// wrenches of a file that is then refused, and must keep what it does with them to itself
    /// until it returns (the summary of `sfc solve` does). A file the block reading does not take
    /// is read again from its start (hence `Seek`), whole, and `consume` called on it; so
    /// `consume` can be called twice, the first answer dropped.
    pub fn stream<T, R: Read + Seek + Send>(
        r: R,
        consume: impl FnMut(&str, &[Contact], &mut dyn Iterator<Item = Wrench>) -> T,
    ) -> Result<T, StreamError> {
        stream_with(r, CHUNK, consume).map(|(answer, _)| answer)
    }
}

/// [`Scenario::stream`] reading `chunk` bytes at a time; the answer, and whether the file was
/// read in blocks (not again whole).
fn stream_with<T, R: Read + Seek + Send>(
    mut r: R,
    chunk: usize,
    mut consume: impl FnMut(&str, &[Contact], &mut dyn Iterator<Item = Wrench>) -> T,
) -> Result<(T, bool), StreamError> {
    let mut buf = Vec::with_capacity(chunk);
    let mut eof = fill(&mut r, &mut buf, chunk).map_err(StreamError::Io)?;
    // The members before `wrenches`, in as many blocks as they take.
    let (head, at) = loop {
        let n = buf.len();
        match members_until(text_of(&buf), Some("wrenches")) {
            // The array's first byte must be in the window too.
            Some((m, Some(at))) if at < n => {
                break (
                    m.into_iter()
                        .map(|(k, v)| (k.to_string(), v.to_string()))
                        .collect::<Vec<_>>(),
                    at,
                );
            }
            Some((_, None)) => return whole(r, &mut consume),
            Some((_, Some(_))) | None if eof || buf.len() >= HEAD_LIMIT => {
                return whole(r, &mut consume);
            }
            Some((_, Some(_))) | None => {
                eof = fill(&mut r, &mut buf, n.max(1)).map_err(StreamError::Io)?;
            }
        }
    };
    let value = |key: &str| head.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
    let head_read = name_and_contacts(value).and_then(|(n, c)| Some((n, contacts_of(&c).ok()?)));
    let (Some((name, contacts)), true) = (head_read, buf.get(at) == Some(&b'[')) else {
        return whole(r, &mut consume);
    };
    let head_times = value("times").map(str::to_string);
    let head_keys: Vec<String> = head.iter().map(|(k, _)| k.clone()).collect();
    let mut rows = Rows { r, buf, eof, chunk };
    let (answer, read) = std::thread::scope(|s| {
        let (send, blocks) = sync_channel::<Vec<Wrench>>(4);
        let reader = s.spawn(move || {
            let valid = rows.read(at, &send).map(|rest| {
                drop(send);
                rest.is_some_and(|(rest, count)| {
                    rest_valid(&rest, &head_keys, head_times.as_deref(), count)
                })
            });
            (rows, valid)
        });
        let mut streamed = Streamed {
            blocks,
            block: Vec::new().into_iter(),
        };
        let answer = consume(&name, &contacts, &mut streamed);
        // A consumer that stopped early (its own failure) is answered only if the rest of
        // the file is valid too.
        streamed.for_each(drop);
        (answer, reader.join())
    });
    let Ok((rows, valid)) = read else {
        return Err(StreamError::Io(std::io::Error::other(
            "the reading thread panicked",
        )));
    };
    if valid.map_err(StreamError::Io)? {
        Ok((answer, true))
    } else {
        whole(rows.r, &mut consume)
    }
}

/// Whether what follows the wrenches (`rest`, the text after the array's `]`) is as the fast
/// reading takes it: its keys, with those before the array, known and given once, no contacts
/// after the wrenches, and the times (before or after) `count` valid numbers.
fn rest_valid(rest: &str, head_keys: &[String], head_times: Option<&str>, count: usize) -> bool {
    after_wrenches(rest).is_some_and(|tail| {
        let keys = head_keys
            .iter()
            .map(String::as_str)
            .chain(["wrenches"])
            .chain(tail.iter().map(|(k, _)| k.as_str()));
        let times = head_times
            .or(tail
                .iter()
                .find(|(k, _)| k == "times")
                .map(|(_, v)| v.as_str()))
            .filter(|t| *t != "null");
        plain(keys)
            && !tail.iter().any(|(k, _)| k == "contacts")
            && times.is_none_or(|t| list(t).is_some_and(|t| check_times(&t, count).is_ok()))
    })
}

/// The reference reading of the whole of `r` from its start, and `consume` on it.
fn whole<T, R: Read + Seek>(
    mut r: R,
    consume: &mut impl FnMut(&str, &[Contact], &mut dyn Iterator<Item = Wrench>) -> T,
) -> Result<(T, bool), StreamError> {
    r.seek(SeekFrom::Start(0)).map_err(StreamError::Io)?;
    let mut text = String::new();
    r.read_to_string(&mut text).map_err(StreamError::Io)?;
    let s = Scenario::from_json(&text).map_err(StreamError::Scenario)?;
    Ok((
        consume(&s.name, &s.contacts, &mut s.wrenches.iter().copied()),
        false,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::io::Cursor;

    /// What a consumer saw: the name, the contacts (as text) and the wrenches' bits.
    type Seen = (String, String, Vec<u64>);

    fn seen(name: &str, contacts: &[Contact], wrenches: &mut dyn Iterator<Item = Wrench>) -> Seen {
        (
            name.to_string(),
            format!("{contacts:?}"),
            wrenches
                .flat_map(<[f64; 6]>::from)
                .map(f64::to_bits)
                .collect(),
        )
    }

    fn reference(text: &str) -> Result<Seen, ScenarioError> {
        let s = Scenario::from_json(text)?;
        Ok(seen(&s.name, &s.contacts, &mut s.wrenches.iter().copied()))
    }

    fn streamed(text: &str, chunk: usize) -> Result<(Seen, bool), String> {
        stream_with(Cursor::new(text.as_bytes()), chunk, seen).map_err(|e| e.to_string())
    }

    const GOOD: &str = r#"{
      "name": "two",
      "contacts": [
        { "position": [16, 0, 105], "normal": [-1, 0, 0], "tangent": [0, 0, 1],
          "model": "soft-linear", "mu": 0.2, "mu_s": 0.4 },
        { "position": [-16, 0, 105], "normal": [2, 0, 0], "model": "frictionless" }
      ],
      "wrenches": [[-0.3185, 0, 0.9328, 0, 0.2884, 0],
                   [1e-3, -2.5E+1, 0.0, 3, -0, 7]],
      "times": [0.0, 0.25]
    }"#;

    fn plain_files() -> Vec<String> {
        let mut files = crate::suite::files(10);
        files.push(GOOD.to_string());
        files.push(GOOD.replace(['\n', ' '], ""));
        files.push(GOOD.replace("\"times\": [0.0, 0.25]", "\"times\": null"));
        // The times, or the name, before the wrenches.
        files.push(
            GOOD.replace(
                "\"name\": \"two\",",
                "\"times\": [0.0, 0.25], \"name\": \"two\",",
            )
            .replace(",\n      \"times\": [0.0, 0.25]", ""),
        );
        files.push(GOOD.replace("\"wrenches\": [[-0.3185, 0, 0.9328, 0, 0.2884, 0],\n                   [1e-3, -2.5E+1, 0.0, 3, -0, 7]],\n      \"times\": [0.0, 0.25]", "\"wrenches\": [ ]"));
        files
    }

    /// Every plain file is read in blocks, whatever the block size, to what the reference reading
    /// gives, bit for bit.
    #[test]
    fn block_reading_equals_the_reference_on_plain_files() {
        for text in plain_files() {
            let want = reference(&text).map_err(|e| e.to_string());
            for chunk in [1, 2, 7, 64, 1000, CHUNK] {
                let got = streamed(&text, chunk);
                assert_eq!(got.clone().map(|g| g.0), want, "chunk {chunk}: {text}");
                assert_eq!(got.map(|g| g.1), Ok(true), "not read in blocks: {text}");
            }
        }
        let flask =
            crate::flask::scenario(3000, sfc_core::Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
                .expect("the flask")
                .to_json();
        assert_eq!(
            streamed(&flask, 4096).map(|g| g.0),
            reference(&flask).map_err(|e| e.to_string())
        );
    }

    /// A file the block reading refuses (or that is not valid) gets the reference reading's
    /// answer or error, word for word.
    #[test]
    fn what_the_block_reading_refuses_is_answered_as_the_reference_answers() {
        let cases = [
            GOOD.replace("[[-0.3185, 0,", "[[-0.3185, \"0\","),
            GOOD.replace("[[-0.3185, 0,", "[[-0.3185,"),
            GOOD.replace("[[-0.3185, 0,", "[[-0.3185, 1e999,"),
            GOOD.replace("3, -0, 7]]", "3, -0, 1e300]]"),
            GOOD.replace("[0.0, 0.25]", "[0.0]"),
            GOOD.replace("[0.0, 0.25]", "[0.0, 0.25], \"times\": [1, 2]"),
            GOOD.replace("\"times\"", "\"timez\""),
            GOOD.replace("\"times\": [0.0, 0.25]", "\"contacts\": []"),
            GOOD.replace("\"wrenches\": [[", "\"wrenches\": [[[").replace("7]]", "7]]]"),
            GOOD.replace("7]],", "7],],"),
            GOOD.replace("\"mu\": 0.2", "\"mu\": -0.2"),
            GOOD.replace("}\"#", "} x"),
            format!("{GOOD} x"),
            GOOD[..GOOD.len() / 2].to_string(),
            GOOD[..GOOD.len() - 3].to_string(),
            // Plain, but its contacts after its wrenches: read whole.
            GOOD.replace("\"name\": \"two\",", "\"wrenches\": [],")
                .replace("\"wrenches\": [[-0.3185, 0, 0.9328, 0, 0.2884, 0],\n                   [1e-3, -2.5E+1, 0.0, 3, -0, 7]],", ""),
            String::new(),
            "[]".to_string(),
        ];
        for text in cases {
            let want = reference(&text).map_err(|e| e.to_string());
            for chunk in [1, 5, 64, CHUNK] {
                assert_eq!(
                    streamed(&text, chunk).map(|g| g.0),
                    want,
                    "chunk {chunk}: {text}"
                );
            }
        }
    }

    /// A consumer that stops early is answered if the file is valid, refused if it is not.
    #[test]
    fn a_consumer_that_stops_early_is_answered_only_for_a_valid_file() {
        let first = |_: &str, _: &[Contact], w: &mut dyn Iterator<Item = Wrench>| w.next();
        let good = Scenario::stream(Cursor::new(GOOD.as_bytes()), first);
        assert!(matches!(good, Ok(Some(_))));
        let bad = GOOD.replace("3, -0, 7]]", "3, -0, 1e300]]");
        match Scenario::stream(Cursor::new(bad.as_bytes()), first) {
            Err(StreamError::Scenario(e)) => assert_eq!(e.path(), "wrenches[1][5]"),
            other => panic!("{other:?}"),
        }
    }

    fn floats() -> impl Strategy<Value = f64> {
        (prop::num::f64::NORMAL | prop::num::f64::ZERO)
            .prop_filter("in range", |x| x.abs() <= crate::MAX_MAGNITUDE)
    }

    proptest! {
        /// Any trajectory serde_json writes (compact or pretty, times or none) is read in blocks
        /// of any size to the reference reading's wrenches, bit for bit.
        #[test]
        fn written_trajectories_read_back_in_blocks(
            w in prop::collection::vec(prop::array::uniform6(floats()), 0..30),
            pretty in any::<bool>(),
            with_times in any::<bool>(),
            chunk in 1usize..400,
        ) {
            let s = Scenario {
                name: "t".into(),
                contacts: crate::flask::contacts(sfc_core::Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
                    .map_err(|e| TestCaseError::fail(e.to_string()))?,
                wrenches: w.iter().map(|r| Wrench::from(*r)).collect(),
                times: with_times.then(|| (0..w.len()).map(|i| i as f64 * 0.1).collect()),
            };
            let text = if pretty { s.to_json() } else { s.to_json().replace(['\n', ' '], "") };
            let want = reference(&text).map_err(|e| e.to_string());
            prop_assert!(want.is_ok());
            let got = streamed(&text, chunk);
            prop_assert_eq!(got.clone().map(|g| g.0), want);
            prop_assert_eq!(got.map(|g| g.1), Ok(true));
        }
    }
}
