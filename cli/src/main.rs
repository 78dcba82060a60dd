//! `softbeam`: critical loads of the finite-strain beam family and the exact slab.
//!
//! Exit codes: 0 success, 2 bad input (clap's usage errors included), 1 output failure.

mod args;
mod output;
mod range;

use args::{Model, ModelList};
use clap::{Parser, Subcommand, ValueEnum};
use rayon::prelude::*;
use softbeam_model::Support;
use std::io::Write;
use std::process::ExitCode;

/// Critical loads of the shearable, thickness-stretchable finite-strain beam (He, Lou, Dong et
/// al., Meccanica 2018), its family of laws and the exact neo-Hookean slab. Nondimensional:
/// loads P / (mu B H), slenderness L / H.
#[derive(Debug, Parser)]
#[command(name = "softbeam", version, arg_required_else_help = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Format {
    Table,
    Json,
    Csv,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Critical stretch and load of one model.
    Critical {
        /// euler | eb | timoshenko | timoshenko-exact | linear | linear-unshearable | slab
        #[arg(long, value_parser = args::parse_model)]
        model: Model,
        /// pinned | clamped | cantilever
        #[arg(long, value_parser = args::parse_support)]
        bc: Support,
        /// L / H, finite and > 0
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_slenderness)]
        slenderness: f64,
        /// Mode number n >= 1 (clamped: odd = symmetric, even = antisymmetric)
        #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = args::parse_mode)]
        mode: u32,
        /// Output format
        #[arg(long, value_enum, default_value = "table")]
        format: Format,
    },
    /// One CSV row per (model, slenderness).
    Sweep {
        /// Comma-separated models, e.g. timoshenko,slab
        #[arg(long, value_parser = args::parse_models)]
        model: ModelList,
        /// pinned | clamped | cantilever
        #[arg(long, value_parser = args::parse_support)]
        bc: Support,
        /// LIST (5,10,20) | START:STOP:COUNT | START:STOP:COUNT:log
        #[arg(long, allow_hyphen_values = true, value_parser = range::parse_slenderness_spec)]
        slenderness: range::Slenderness,
        /// Mode number n >= 1
        #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = args::parse_mode)]
        mode: u32,
        /// Output CSV file (default: standard output)
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
}

fn run(cli: Cli) -> Result<(), (u8, String)> {
    let io = |e: &dyn std::fmt::Display| (1u8, format!("error: writing output: {e}"));
    match cli.command {
        Command::Critical {
            model,
            bc,
            slenderness,
            mode,
            format,
        } => {
            let r = output::evaluate(model, bc, slenderness, mode);
            let stdout = std::io::stdout();
            match format {
                Format::Table => write!(stdout.lock(), "{}", output::table(&r)).map_err(|e| io(&e)),
                Format::Json => {
                    let s = serde_json::to_string_pretty(&r).map_err(|e| io(&e))?;
                    writeln!(stdout.lock(), "{s}").map_err(|e| io(&e))
                }
                Format::Csv => output::write_csv(stdout.lock(), &[r]).map_err(|e| io(&e)),
            }
        }
        Command::Sweep {
            model,
            bc,
            slenderness,
            mode,
            out,
        } => {
            let points: Vec<(Model, f64)> = model
                .0
                .iter()
                .flat_map(|&m| slenderness.0.iter().map(move |&s| (m, s)))
                .collect();
            // Parallel over points; collect() keeps the input order.
            let records: Vec<output::Record> = points
                .par_iter()
                .map(|&(m, s)| output::evaluate(m, bc, s, mode))
                .collect();
            match out {
                Some(path) => {
                    let f = std::fs::File::create(&path).map_err(|e| {
                        (
                            2u8,
                            format!("error: --out: cannot create `{}`: {e}", path.display()),
                        )
                    })?;
                    output::write_csv(std::io::BufWriter::new(f), &records).map_err(|e| io(&e))
                }
                None => output::write_csv(std::io::stdout().lock(), &records).map_err(|e| io(&e)),
            }
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap: help/version exit 0, usage errors exit 2.
            let code = e.exit_code();
            let _ = e.print();
            return ExitCode::from(u8::try_from(code).unwrap_or(2));
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, msg)) => {
            eprintln!("{msg}");
            ExitCode::from(code)
        }
    }
}
