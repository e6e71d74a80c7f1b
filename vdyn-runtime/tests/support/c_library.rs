//! Builds C sources (the C runtime `vdyn-runtime/c`, plus any a test adds) into a shared
//! library with the platform's C compiler as the `cc` crate finds it (`CC`, else `cc`), and
//! loads it with `dlopen`, so a plain `cargo test` compares C against Rust in-process without a
//! build script (a runtime crate's build script would compile C for every user of the crate).
//! Include with `#[path = "support/c_library.rs"] mod c_library;`.
//!
//! The library is compiled with the runtime's own warning policy,
//! `-std=c99 -Wall -Wextra -Werror -pedantic -O2`, plus `-fPIC -shared`, into
//! `CARGO_TARGET_TMPDIR` under a name unique to the process (a loaded library is never
//! overwritten), and stays loaded until the test process ends.

#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The warning and language flags the C runtime and generated C must be clean under.
pub const STRICT_FLAGS: &[&str] = &[
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic",
    "-O2",
];

// POSIX dynamic loading; in glibc >= 2.34 (and macOS libSystem) part of the C library that
// std already links.
unsafe extern "C" {
    fn dlopen(filename: *const c_char, flags: c_int) -> *mut c_void;
    fn dlsym(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
    fn dlerror() -> *mut c_char;
}
const RTLD_NOW: c_int = 2;

/// `vdyn-runtime/c`.
pub fn runtime_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("c")
}

/// The C runtime's sources (`vdyn-runtime/c/*.c`), sorted.
pub fn runtime_sources() -> Vec<PathBuf> {
    let mut sources: Vec<PathBuf> = std::fs::read_dir(runtime_dir())
        .expect("vdyn-runtime/c exists")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "c"))
        .collect();
    sources.sort();
    sources
}

/// The target triple of this test binary, for `cc::Build` (cargo's `TARGET` is only set for
/// build scripts).
fn target_triple() -> String {
    let arch = std::env::consts::ARCH;
    match std::env::consts::OS {
        "macos" => format!("{arch}-apple-darwin"),
        _ => format!("{arch}-unknown-linux-gnu"),
    }
}

/// The C compiler the `cc` crate chooses for this target (honours `CC`), without its default
/// flags.
pub fn compiler_command() -> Command {
    let target = target_triple();
    let tool = cc::Build::new()
        .target(&target)
        .host(&target)
        .opt_level(2)
        .cargo_metadata(false)
        .try_get_compiler()
        .expect("a C compiler (set CC)");
    Command::new(tool.path())
}

/// Scratch directory for compiler outputs.
pub fn scratch_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_runtime");
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// Runs `command`, failing with the compiler's output when it does not succeed.
pub fn run(mut command: Command) -> Result<(), String> {
    let output = command
        .output()
        .map_err(|e| format!("cannot run {command:?}: {e}"))?;
    if output.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{command:?} failed ({}):\n{}{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        ))
    }
}

/// A loaded shared library.
pub struct CLibrary {
    handle: *mut c_void,
    pub path: PathBuf,
}

// The handle is only read (dlsym is thread-safe) and the library is never closed.
unsafe impl Send for CLibrary {}
unsafe impl Sync for CLibrary {}

impl CLibrary {
    /// Compiles `sources` (with `include` directories; the runtime's is always included) into
    /// `<name>-<pid>.so` under the flags of the module comment and loads it.
    pub fn build(name: &str, sources: &[PathBuf], include: &[PathBuf]) -> Result<CLibrary, String> {
        let path = scratch_dir().join(format!("{name}-{}.so", std::process::id()));
        let mut command = compiler_command();
        command.args(STRICT_FLAGS).args(["-fPIC", "-shared", "-o"]);
        command.arg(&path);
        command.arg("-I").arg(runtime_dir());
        for dir in include {
            command.arg("-I").arg(dir);
        }
        command.args(sources).arg("-lm");
        run(command)?;
        let c_path = CString::new(path.to_string_lossy().as_bytes()).map_err(|e| e.to_string())?;
        let handle = unsafe { dlopen(c_path.as_ptr(), RTLD_NOW) };
        if handle.is_null() {
            let message = unsafe { CStr::from_ptr(dlerror()) };
            return Err(format!(
                "dlopen {}: {}",
                path.display(),
                message.to_string_lossy()
            ));
        }
        Ok(CLibrary { handle, path })
    }

    /// The address of symbol `name`, as `T` (a function pointer type the caller declares to
    /// match the C prototype).
    ///
    /// # Safety
    /// `T` must be a pointer-sized type matching the symbol's C declaration.
    pub unsafe fn symbol<T: Copy>(&self, name: &str) -> T {
        assert_eq!(std::mem::size_of::<T>(), std::mem::size_of::<*mut c_void>());
        let c_name = CString::new(name).expect("symbol name without NUL");
        let address = unsafe { dlsym(self.handle, c_name.as_ptr()) };
        assert!(
            !address.is_null(),
            "{}: no symbol {name}",
            self.path.display()
        );
        unsafe { std::mem::transmute_copy(&address) }
    }
}
