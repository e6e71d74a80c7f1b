//! `vdyn-gen MODEL [--report] [-o DIR] [--emit rust,c]` (DESIGN §7).

use std::path::PathBuf;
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
    /// their non-zero counts and the elimination order.
    #[arg(long)]
    report: bool,
    /// Output folder for generated code.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    output: Option<PathBuf>,
    /// Languages to emit (rust, c), comma separated.
    #[arg(long, value_delimiter = ',', value_name = "LANG")]
    emit: Vec<String>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let model = match vdyn_gen::load_model(&cli.model) {
        Ok(model) => model,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let emission_asked = cli.output.is_some() || !cli.emit.is_empty();
    if cli.report {
        let analysis = vdyn_gen::Analysis::new(&model);
        print!("{}", vdyn_gen::report::report(&model, &analysis));
        if emission_asked {
            eprintln!(
                "note: code emission comes with the compiler issue; only the report was made"
            );
        }
        return ExitCode::SUCCESS;
    }
    eprintln!(
        "vdyn-gen: `{}` is valid; code emission comes with the compiler issue (use --report)",
        cli.model.display()
    );
    ExitCode::from(2)
}
