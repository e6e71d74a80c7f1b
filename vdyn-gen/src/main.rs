//! `vdyn-gen MODEL [--report] [-o DIR] [--emit rust,c] [--fmu]` (DESIGN §7): writes
//! `DIR/src/<model>.rs` (default `generated/`) and refreshes `DIR/src/lib.rs`, and/or
//! `DIR/c/<model>.h` and `DIR/c/<model>.c`, and/or `DIR/<model>.fmu` (`vdyn_gen::fmu`);
//! `vdyn-gen MODEL --lint` checks the model for unit and sign mistakes (`vdyn_model::lint`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;

#[derive(Parser, Debug)]
#[command(
    name = "vdyn-gen",
    version,
    about = "vdyn model compiler: YAML vehicle model -> sparsity analysis -> generated code"
)]
struct Cli {
    /// The model file (YAML).
    model: PathBuf,
    /// Print the coordinates, the sparsity patterns of M, K, C, T and of the LDLᵀ factor,
    /// their non-zero counts, the elimination order and the operation counts of the kernels.
    #[arg(long)]
    report: bool,
    /// Output folder: the `vdyn-generated` crate (`src/<model>.rs` is written there).
    #[arg(
        short = 'o',
        long = "output",
        value_name = "DIR",
        default_value = "generated"
    )]
    output: PathBuf,
    /// Languages to emit, comma separated: rust (`DIR/src/<model>.rs`), c (`DIR/c/<model>.h`
    /// and `.c`). Default: rust, or nothing with --fmu.
    #[arg(long, value_delimiter = ',', value_name = "LANG")]
    emit: Option<Vec<String>>,
    /// Also build `DIR/<model>.fmu`: an FMI 2.0 co-simulation FMU of a vehicle model (the
    /// generated C, the C runtime and the FMI wrapper, compiled by `$CC` or `cc`).
    #[arg(long)]
    fmu: bool,
    /// Make DIR a self-contained Cargo crate of the model: the Rust module (as `--emit
    /// rust`), `src/lib.rs` and a `Cargo.toml` depending on `vdyn-runtime` (this checkout's,
    /// by path, when it exists; else the version of this vdyn-gen), which `cargo build` builds.
    #[arg(long = "crate")]
    krate: bool,
    /// Check the model for unit and sign mistakes that load fine (DESIGN §7a): angles in
    /// degrees, steering ratios written as gains, lengths in millimetres, and, for a vehicle
    /// settled at rest, stops engaged, ride heights off design, tyre loads outside the
    /// `.tir`'s range; prints each as `file:line:column: warning[name]: ...`, then the settled
    /// ride heights and wheel loads. Silence a lint with `lint: {allow: [name]}` or an
    /// element's `allow_lints: [name]`. Writes no code. Exit status 1 if the vehicle does not
    /// settle.
    #[arg(long)]
    lint: bool,
}

/// Writes `text` to standard output through a handle (`print!` panics on a closed pipe). A
/// closed pipe (`vdyn-gen MODEL --report | head`) is a clean end: the reader has what it wanted.
fn write_stdout(text: &str) -> Result<(), String> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("standard output: {e}"))
        }
        _ => Ok(()),
    }
}

/// The model path as the header names it: forward slashes, as given.
fn source_name(path: &Path) -> String {
    path.to_string_lossy().replace('\\', "/")
}

/// Rewrites `src/lib.rs` of the output crate from the `.rs` modules present.
/// Writes a data file that goes with a module, or removes a stale one when the model has no
/// such data (any more).
fn write_or_remove(file: &Path, bytes: Option<&[u8]>) -> Result<(), String> {
    match bytes {
        Some(bytes) => {
            std::fs::write(file, bytes).map_err(|e| format!("{}: {e}", file.display()))?;
            eprintln!("vdyn-gen: wrote {}", file.display());
        }
        None if file.exists() => {
            std::fs::remove_file(file).map_err(|e| format!("{}: {e}", file.display()))?;
            eprintln!("vdyn-gen: removed {}", file.display());
        }
        None => {}
    }
    Ok(())
}

fn refresh_lib(src: &Path) -> Result<(), String> {
    let mut modules = Vec::new();
    let entries = std::fs::read_dir(src).map_err(|e| format!("{}: {e}", src.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", src.display()))?.path();
        if path.extension().is_some_and(|e| e == "rs") {
            if let Some(stem) = path.file_stem().and_then(|s| s.to_str()) {
                if stem != "lib" {
                    let source = std::fs::read_to_string(&path)
                        .map_err(|e| format!("{}: {e}", path.display()))?;
                    modules.push(vdyn_gen::codegen::rust_printer::LibModule::from_source(
                        stem, &source,
                    ));
                }
            }
        }
    }
    modules.sort_by(|a, b| a.name.cmp(&b.name));
    let text = vdyn_gen::codegen::rust_printer::print_lib(&modules).map_err(|e| e.to_string())?;
    let lib = src.join("lib.rs");
    std::fs::write(&lib, text).map_err(|e| format!("{}: {e}", lib.display()))
}

/// `Cargo.toml` of `vdyn-gen MODEL --crate`: a crate of its own (an empty `[workspace]`, so a
/// folder inside another workspace still builds alone) depending on `vdyn-runtime`: this
/// checkout's by path when it is there (a developer's build), else the version of this
/// vdyn-gen (an installed one).
fn crate_manifest(model: &vdyn_formulation::model::Model) -> String {
    let module = vdyn_gen::codegen::module_name(model);
    let version = env!("CARGO_PKG_VERSION");
    let checkout = Path::new(env!("CARGO_MANIFEST_DIR")).join("../vdyn-runtime");
    let runtime = match checkout.canonicalize() {
        Ok(path) if path.join("Cargo.toml").exists() => format!(
            "{{ path = \"{}\" }}",
            path.to_string_lossy().replace('\\', "/")
        ),
        _ => format!("\"{version}\""),
    };
    let name = format!("{}-model", module.replace('_', "-"));
    format!(
        "# @generated by vdyn-gen --crate — do not edit\n\
         [package]\n\
         name = \"{name}\"\n\
         version = \"{version}\"\n\
         edition = \"2021\"\n\
         description = \"The `{model}` model compiled by vdyn-gen\"\n\n\
         [dependencies]\n\
         vdyn-runtime = {runtime}\n\n\
         # A crate of its own, also inside another workspace's folder.\n\
         [workspace]\n",
        model = model.name,
    )
}

fn run(cli: &Cli) -> Result<(), String> {
    let model = vdyn_gen::load_model(&cli.model).map_err(|e| e.to_string())?;
    if cli.lint {
        let linter = vdyn_model::lint::Linter::read(&cli.model).map_err(|e| e.to_string())?;
        let report = vdyn_model::lint::lint_model(&linter, &model, 0.0);
        write_stdout(&report.text())?;
        return match report.settled {
            Some(Err(e)) => Err(format!("the model does not settle: {e}")),
            _ => Ok(()),
        };
    }
    let analysis = vdyn_gen::Analysis::new(&model);
    let plan = vdyn_gen::codegen::plan(&model, &analysis, &source_name(&cli.model));
    if cli.report {
        let mut text = vdyn_gen::report::report(&model, &analysis);
        match &plan {
            Ok(plan) => {
                text += &vdyn_gen::report::kernel_report(plan);
                text += &vdyn_gen::report::structure_report(plan);
            }
            Err(e) => text += &format!("\nkernels: {e}\n"),
        }
        if plan.is_ok() {
            match vdyn_gen::report::stage_report(&model, &analysis) {
                Ok(stages) => text += &stages,
                Err(e) => text += &format!("\nstages: {e}\n"),
            }
        }
        return write_stdout(&text);
    }
    let plan = plan.map_err(|e| e.to_string())?;
    let default = if cli.fmu {
        vec![]
    } else {
        vec!["rust".to_string()]
    };
    let mut languages = cli.emit.clone().unwrap_or(default);
    if cli.krate && !languages.iter().any(|l| l == "rust") {
        languages.push("rust".into());
    }
    if cli.krate {
        let manifest = cli.output.join("Cargo.toml");
        std::fs::create_dir_all(&cli.output)
            .map_err(|e| format!("{}: {e}", cli.output.display()))?;
        std::fs::write(&manifest, crate_manifest(&model))
            .map_err(|e| format!("{}: {e}", manifest.display()))?;
        eprintln!("vdyn-gen: wrote {}", manifest.display());
    }
    for lang in &languages {
        match lang.as_str() {
            "rust" => {
                let src = cli.output.join("src");
                std::fs::create_dir_all(&src).map_err(|e| format!("{}: {e}", src.display()))?;
                let sources = vdyn_gen::codegen::rust_printer::print_in(&plan, Some(&src))
                    .map_err(|e| e.to_string())?;
                let module = vdyn_gen::codegen::module_name(&model);
                let file = src.join(format!("{module}.rs"));
                std::fs::write(&file, sources.module)
                    .map_err(|e| format!("{}: {e}", file.display()))?;
                eprintln!("vdyn-gen: wrote {}", file.display());
                let tables = src.join(vdyn_gen::codegen::rust_printer::tables_file(&module));
                write_or_remove(&tables, sources.tables.as_deref())?;
                refresh_lib(&src)?;
            }
            "c" => {
                let text = vdyn_gen::codegen::c_printer::print(&plan).map_err(|e| e.to_string())?;
                let dir = cli.output.join("c");
                std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
                let stem = vdyn_gen::codegen::module_name(&model);
                for (ext, body) in [("h", &text.header), ("c", &text.source)] {
                    let file = dir.join(format!("{stem}.{ext}"));
                    std::fs::write(&file, body).map_err(|e| format!("{}: {e}", file.display()))?;
                    eprintln!("vdyn-gen: wrote {}", file.display());
                }
                let data = dir.join(vdyn_gen::codegen::c_printer::data_file(&stem));
                write_or_remove(&data, text.data.as_ref().map(|d| d.as_bytes()))?;
            }
            other => return Err(format!("--emit {other}: unknown language (rust, c)")),
        }
    }
    if cli.fmu {
        let fmu =
            vdyn_gen::fmu::write_fmu(&model, &plan, vdyn_gen::fmu::DEFAULT_SPEED, &cli.output)
                .map_err(|e| e.to_string())?;
        eprintln!("vdyn-gen: wrote {}", fmu.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
