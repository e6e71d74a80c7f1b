//! Structure-aware fuzzing of the file readers with proptest (shared by the fuzz tests of
//! vdyn-runtime, vdyn-model and the root crate, which include this file by `#[path]`).
//!
//! An input is a real file from data/ or models/ (a seed) with a few mutations applied: lines
//! deleted, duplicated or swapped, a number replaced by a huge/negative/NaN/inf/overlong one, the
//! text truncated, a format-specific token or random bytes inserted, a byte flipped. Each
//! reader must, on every input: return (Ok or a typed error) without panicking, within
//! [`TIME_BOUND`], and without any single allocation above [`allocation_bound`] (a header that
//! claims a gigabyte must be refused before it is allocated).
//!
//! proptest (not a coverage-guided fuzzer) because it runs on stable Rust under `cargo test`,
//! is deterministic with a fixed seed (CI reproduces a failure exactly) and shrinks a failing
//! input to a minimal list of mutations. Cases per reader: `VDYN_FUZZ_CASES` (default given
//! by each test), seed `VDYN_FUZZ_SEED` (default fixed), for longer local campaigns.
//!
//! A failing input is written to `target/fuzz-failures/` to be kept as a regression under
//! `<crate>/tests/fuzz_regressions/<reader>/`, which [`check_regressions`] replays.

#![allow(dead_code)] // each test binary uses a part

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestError, TestRunner};

/// A reader must finish any input up to 1 MB within this much CPU time of its thread: longer
/// is a hang (a correctness bound with a wide margin, not a speed measurement). CPU time, not
/// wall time, so a loaded machine does not trip it; a reader that blocks without computing is
/// caught by [`WALL_BOUND`]. The bound is for optimised
/// code (`--release`, as the tests run); an unoptimised build, run to find the arithmetic
/// overflows that panic only there, gets ten times more.
pub const TIME_BOUND: Duration = if cfg!(debug_assertions) {
    Duration::from_secs(10)
} else {
    Duration::from_secs(1)
};

/// The largest single allocation a reader may make for an input of `len` bytes: the data it
/// holds grows with the file, a claim in a header must not.
pub fn allocation_bound(len: usize) -> usize {
    64 * 1024 * 1024 + 16 * len
}

/// Counts the largest single allocation of the current thread (the readers are
/// single-threaded), so a reader's allocations are measured even with tests running in
/// parallel.
pub struct LargestAllocation;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
    /// Whether this thread is in a reader under [`check_input`], which reports a panic itself.
    static READING: Cell<bool> = const { Cell::new(false) };
    /// Where the reader of this thread last panicked.
    static PANIC_LOCATION: Cell<Option<&'static str>> = const { Cell::new(None) };
}

/// A panic of a reader is caught and reported by [`check_input`]: the panic hook stays quiet
/// for it (shrinking would print hundreds of backtraces), and only for it, so the other tests
/// of the binary keep their messages.
fn quiet_panics_while_reading() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if READING.with(Cell::get) {
                let at = info
                    .location()
                    .map(|l| format!("{}:{}:{}", l.file(), l.line(), l.column()));
                // Leaked: a handful of panics per failing test, shrinking included.
                PANIC_LOCATION.with(|p| p.set(at.map(|s| &*Box::leak(s.into_boxed_str()))));
            } else {
                default(info)
            }
        }));
    });
}

unsafe impl GlobalAlloc for LargestAllocation {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

fn note(size: usize) {
    // `try_with`: no panic while the thread-local is being torn down.
    let _ = LARGEST.try_with(|l| {
        if size > l.get() {
            l.set(size)
        }
    });
}

/// Runs `f`, returning its result and the largest single allocation it made.
pub fn largest_allocation<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = LARGEST.with(|l| l.replace(0));
    let r = f();
    let largest = LARGEST.with(|l| l.replace(before.max(l.get())));
    (r, largest)
}

/// One edit of an input.
#[derive(Debug, Clone)]
pub enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index, u8),
    SwapLines(Index, Index),
    /// Replace the i-th number of the text.
    Number(Index, NumberKind),
    Truncate(Index),
    /// Insert a token of the format's dictionary at a line start.
    InsertToken(Index, Index),
    /// Insert arbitrary bytes anywhere.
    InsertBytes(Index, Vec<u8>),
    FlipByte(Index, u8),
    DeleteRange(Index, u16),
}

#[derive(Debug, Clone, Copy)]
pub enum NumberKind {
    Huge,
    HugeInteger,
    Gigabyte,
    Negative,
    Zero,
    Tiny,
    NaN,
    Inf,
    NegInf,
    Overlong,
    Garbage,
}

impl NumberKind {
    fn text(self, old: &[u8]) -> Vec<u8> {
        let s: &str = match self {
            NumberKind::Huge => "1e308",
            NumberKind::HugeInteger => "18446744073709551617",
            NumberKind::Gigabyte => "1000000000",
            NumberKind::Negative => {
                let mut v = b"-".to_vec();
                v.extend_from_slice(old);
                return v;
            }
            NumberKind::Zero => "0",
            NumberKind::Tiny => "4.9e-324",
            NumberKind::NaN => "NaN",
            NumberKind::Inf => "inf",
            NumberKind::NegInf => "-Infinity",
            NumberKind::Overlong => return "9".repeat(400).into_bytes(),
            NumberKind::Garbage => "1.2.3e+-",
        };
        s.as_bytes().to_vec()
    }
}

fn number_kind() -> impl Strategy<Value = NumberKind> {
    prop_oneof![
        Just(NumberKind::Huge),
        Just(NumberKind::HugeInteger),
        Just(NumberKind::Gigabyte),
        Just(NumberKind::Negative),
        Just(NumberKind::Zero),
        Just(NumberKind::Tiny),
        Just(NumberKind::NaN),
        Just(NumberKind::Inf),
        Just(NumberKind::NegInf),
        Just(NumberKind::Overlong),
        Just(NumberKind::Garbage),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => any::<Index>().prop_map(Mutation::DeleteLine),
        2 => (any::<Index>(), 1u8..64).prop_map(|(i, n)| Mutation::DuplicateLine(i, n)),
        2 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        6 => (any::<Index>(), number_kind()).prop_map(|(i, k)| Mutation::Number(i, k)),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        3 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::InsertToken(a, b)),
        1 => (any::<Index>(), prop::collection::vec(any::<u8>(), 1..12))
            .prop_map(|(i, b)| Mutation::InsertBytes(i, b)),
        1 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::FlipByte(i, b)),
        1 => (any::<Index>(), 1u16..512).prop_map(|(i, n)| Mutation::DeleteRange(i, n)),
    ]
}

/// Byte ranges of the lines of `text` (each with its `\n`).
fn lines(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        out.push((start, text.len()));
    }
    out
}

/// Byte ranges of the numbers of `text` (runs of digits, sign, point and exponent with a
/// digit).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let is_part = |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-');
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if is_part(text[i]) {
            let start = i;
            while i < text.len() && is_part(text[i]) {
                i += 1;
            }
            if text[start..i].iter().any(u8::is_ascii_digit) {
                out.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    out
}

/// `text` with `m` applied.
pub fn apply(text: &[u8], m: &Mutation, dictionary: &[&str]) -> Vec<u8> {
    let mut t = text.to_vec();
    let ls = lines(text);
    match m {
        Mutation::DeleteLine(i) if !ls.is_empty() => {
            let (a, b) = ls[i.index(ls.len())];
            t.drain(a..b);
        }
        Mutation::DuplicateLine(i, n) if !ls.is_empty() => {
            let (a, b) = ls[i.index(ls.len())];
            let mut line = text[a..b].to_vec();
            if line.last() != Some(&b'\n') {
                line.push(b'\n');
            }
            let copies: Vec<u8> = line.repeat(*n as usize);
            t.splice(a..a, copies);
        }
        Mutation::SwapLines(i, j) if ls.len() > 1 => {
            let (x, y) = (i.index(ls.len()), j.index(ls.len()));
            let (x, y) = (x.min(y), x.max(y));
            if x != y {
                let (a, b) = ls[x];
                let (c, d) = ls[y];
                let mut out = text[..a].to_vec();
                out.extend_from_slice(&text[c..d]);
                out.extend_from_slice(&text[b..c]);
                out.extend_from_slice(&text[a..b]);
                out.extend_from_slice(&text[d..]);
                t = out;
            }
        }
        Mutation::Number(i, kind) => {
            let ns = numbers(text);
            if !ns.is_empty() {
                let (a, b) = ns[i.index(ns.len())];
                t.splice(a..b, kind.text(&text[a..b]));
            }
        }
        Mutation::Truncate(i) => t.truncate(i.index(text.len() + 1)),
        Mutation::InsertToken(at, which) if !dictionary.is_empty() => {
            let pos = if ls.is_empty() {
                0
            } else {
                ls[at.index(ls.len())].0
            };
            let token = dictionary[which.index(dictionary.len())].as_bytes();
            t.splice(pos..pos, token.iter().copied());
        }
        Mutation::InsertBytes(at, bytes) => {
            let pos = at.index(text.len() + 1);
            t.splice(pos..pos, bytes.iter().copied());
        }
        Mutation::FlipByte(at, b) if !text.is_empty() => t[at.index(text.len())] = *b,
        Mutation::DeleteRange(at, n) if !text.is_empty() => {
            let a = at.index(text.len());
            t.drain(a..(a + *n as usize).min(text.len()));
        }
        _ => {}
    }
    t
}

/// A reader under test: its name (regression folder, messages), the seeds, the format's
/// dictionary of interesting tokens, and the reading itself (`Ok` or `Err(message)` are both
/// fine: only a panic, a hang or a huge allocation fail).
/// Wall-clock bound per input: ten times [`TIME_BOUND`] (a reader blocked on a device or a
/// pipe; the readers refuse non-regular files, this is the net under that).
pub const WALL_BOUND: Duration = Duration::from_secs(10 * TIME_BOUND.as_secs());

/// CPU time consumed by the calling thread (POSIX `CLOCK_THREAD_CPUTIME_ID`).
#[cfg(unix)]
pub fn thread_cpu_time() -> Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec the call writes; the clock id is a constant.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

/// Where the thread clock is not available, wall time (stricter under load).
#[cfg(not(unix))]
pub fn thread_cpu_time() -> Duration {
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed()
}

pub struct Reader<'a> {
    pub name: &'a str,
    pub seeds: Vec<Vec<u8>>,
    pub dictionary: &'a [&'a str],
    pub read: &'a dyn Fn(&[u8]) -> Result<(), String>,
}

/// Checks one input: no panic, within [`TIME_BOUND`], no allocation above
/// [`allocation_bound`]. `Ok(accepted)`: whether the reader accepted the input.
pub fn check_input(reader: &Reader, input: &[u8]) -> Result<bool, String> {
    quiet_panics_while_reading();
    let start = Instant::now();
    let cpu_start = thread_cpu_time();
    READING.with(|r| r.set(true));
    let (outcome, largest) = largest_allocation(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| (reader.read)(input)))
    });
    READING.with(|r| r.set(false));
    let elapsed = thread_cpu_time() - cpu_start;
    let wall = start.elapsed();
    let outcome = match outcome {
        Ok(read) => read,
        Err(payload) => {
            let message = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            let at = PANIC_LOCATION.with(Cell::take).unwrap_or("?");
            return Err(format!("{}: panicked: {message} at {at}", reader.name));
        }
    };
    if elapsed > TIME_BOUND || wall > WALL_BOUND {
        return Err(format!(
            "{}: {} bytes read in {elapsed:?} CPU, {wall:?} wall (a hang: bounds \
             {TIME_BOUND:?} CPU, {WALL_BOUND:?} wall)",
            reader.name,
            input.len()
        ));
    }
    if largest > allocation_bound(input.len()) {
        return Err(format!(
            "{}: a {largest}-byte allocation for a {}-byte input",
            reader.name,
            input.len()
        ));
    }
    Ok(outcome.is_ok())
}

fn env_u64(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|s| s.parse().ok())
}

fn failures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|p| p.join("Cargo.lock").exists())
        .unwrap_or(Path::new("."))
        .join("target/fuzz-failures")
}

/// Fuzzes `reader` with `cases` mutated seeds (or `VDYN_FUZZ_CASES`); returns the number of
/// inputs read. Panics with the minimal failing input (also written to
/// `target/fuzz-failures/`).
pub fn fuzz(reader: &Reader, cases: u32) -> u64 {
    let cases = env_u64("VDYN_FUZZ_CASES").map_or(cases, |n| n as u32);
    let seed = env_u64("VDYN_FUZZ_SEED").unwrap_or(0x7664_796e); // "vdyn"
    let config = Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let executions = std::cell::Cell::new(0u64);
    let accepted = std::cell::Cell::new(0u64);
    let start = Instant::now();
    let strategy = (
        0..reader.seeds.len(),
        prop::collection::vec(mutation(), 1..6),
    );
    let result = runner.run(&strategy, |(seed, mutations)| {
        executions.set(executions.get() + 1);
        let mut input = reader.seeds[seed].clone();
        for m in &mutations {
            input = apply(&input, m, reader.dictionary);
        }
        let ok = check_input(reader, &input).map_err(TestCaseError::fail)?;
        accepted.set(accepted.get() + ok as u64);
        Ok(())
    });
    if let Err(e) = result {
        let detail = match &e {
            TestError::Fail(reason, (seed, mutations)) => {
                let mut input = reader.seeds[*seed].clone();
                for m in mutations {
                    input = apply(&input, m, reader.dictionary);
                }
                let dir = failures_dir();
                let _ = std::fs::create_dir_all(&dir);
                let file = dir.join(format!("{}-{:016x}", reader.name, fxhash(&input)));
                let _ = std::fs::write(&file, &input);
                format!(
                    "{reason}\nseed {seed}, mutations {mutations:?}\ninput written to {}",
                    file.display()
                )
            }
            TestError::Abort(reason) => reason.to_string(),
        };
        panic!("fuzzing {} failed: {detail}", reader.name);
    }
    eprintln!(
        "fuzz {}: {} inputs read in {:.1?} (seed {seed}), {} accepted, the others refused with an error",
        reader.name,
        executions.get(),
        start.elapsed(),
        accepted.get()
    );
    executions.get()
}

fn fxhash(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// Replays every kept input of `dir` (a regression folder); fails on the first that fails.
/// Returns the number of inputs replayed.
pub fn check_regressions(reader: &Reader, dir: &Path) -> usize {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.sort();
    for file in &files {
        let input = std::fs::read(file).unwrap();
        if let Err(e) = check_input(reader, &input) {
            panic!("regression {}: {e}", file.display());
        }
    }
    files.len()
}

/// Repeats the lines `body` of a file until the whole is about `size` bytes: a large but
/// well-formed input for the time bound.
pub fn grow(head: &str, body: &str, tail: &str, size: usize) -> Vec<u8> {
    let mut s = String::with_capacity(size + body.len());
    s.push_str(head);
    while s.len() + tail.len() < size {
        s.push_str(body);
    }
    s.push_str(tail);
    s.into_bytes()
}

/// The files of `dir` whose name ends with `ext`, read.
pub fn seeds_in(dir: &Path, ext: &str) -> Vec<Vec<u8>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(ext))
        .collect();
    files.sort();
    files.iter().map(|f| std::fs::read(f).unwrap()).collect()
}
