//! `softbeam`: critical loads, paths, sweeps and plots of the finite-strain beam family.
//!
//! Exit codes: 0 success, 2 bad input (clap's usage errors included), 1 runtime failures.

mod commands;
mod progress;

use clap::{Parser, Subcommand, ValueEnum};
use softbeam_cli::args::{self, Model, ModelList};
use softbeam_cli::range;
use softbeam_incremental::strip::StripElement;
use softbeam_model::Support;
use std::path::PathBuf;
use std::process::ExitCode;

/// Critical loads, equilibrium paths and parameter sweeps of the shearable,
/// thickness-stretchable finite-strain beam (He, Lou, Dong et al., Meccanica 2018), its family
/// of laws and the exact neo-Hookean slab. Nondimensional: loads P / (mu B H), slenderness L / H.
#[derive(Debug, Parser)]
#[command(
    name = "softbeam",
    version,
    arg_required_else_help = true,
    after_help = "Examples:\n  softbeam critical --model timoshenko --bc pinned --slenderness 5\n  softbeam run examples/pinned-critical.toml\n  softbeam trace examples/cantilever-tip-load.toml --format csv --plot cantilever.svg\n  softbeam sweep --default --vary beam.law=eb,timoshenko --vary beam.slenderness=2:100:50:log --out sweep.csv --plot sweep.svg\n\nExit codes: 0 ok, 1 runtime failure, 2 bad input (the message names the option or scene key)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The plane-strain strip's element family (`critical --model plane-strain`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StripElementArg {
    /// Qk displacement, discontinuous P(k-1) pressure (k = --order); spurious
    /// compressed-element instabilities past a tabulated strain, refined past when possible.
    Quadrilateral,
    /// P2 / discontinuous P1 on the barycentric split of each rectangle's two triangles:
    /// no spurious instability, upper bounds for the platen column, order 2 only, about 3
    /// times Q2's band and less accurate per unknown (default 8 across).
    ScottVogelius,
}

/// Output format of `critical` and `run`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable.
    Table,
    /// JSON.
    Json,
    /// CSV.
    Csv,
}

/// Output format of `trace` and scene sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RowFormat {
    /// CSV with a header.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// Output of `bench`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BenchFormat {
    /// Pareto fronts, human-readable.
    Table,
    /// Every run, CSV.
    Csv,
}

/// How `critical` computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CriticalMethod {
    /// Closed form (theory Sec. 8) or exact slab.
    Analytic,
    /// Discretised column (`--elements`, `--order`).
    Discrete,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Critical stretch and load of one model (closed form, or the discretised column).
    #[command(
        after_help = "Examples:\n  softbeam critical --model timoshenko --bc pinned --slenderness 5\n  softbeam critical --model eb --bc clamped --slenderness 10 --mode 2 --format json\n  softbeam critical --model timoshenko --bc cantilever --slenderness 5 --method discrete --elements 32 --order 3"
    )]
    Critical {
        /// euler | eb | timoshenko | timoshenko-exact | linear | linear-unshearable | slab |
        /// plane-strain (the 2-D strip, always discrete); not with --tolerance, which chooses
        #[arg(long, value_parser = args::parse_model, required_unless_present = "tolerance", conflicts_with = "tolerance")]
        model: Option<Model>,
        /// pinned | clamped | cantilever (plane-strain: between two platens | bonded to two
        /// plates, one moving axially | bonded at 0, uniform compressive traction at L)
        #[arg(long, value_parser = args::parse_support)]
        bc: Support,
        /// L / H, in [1e-100, 1e100]
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_slenderness)]
        slenderness: f64,
        /// Mode number n in 1..=1000 (clamped: odd = symmetric, even = antisymmetric)
        #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = args::parse_mode)]
        mode: u32,
        /// analytic (closed form; the slab is analytic only) | discrete
        #[arg(long, value_enum, default_value = "analytic")]
        method: CriticalMethod,
        /// Elements of the discrete column, 1..=100000 (1..=2000 for unshearable laws) (default 64; --method discrete only)
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_elements)]
        elements: Option<usize>,
        /// Lagrange degree of shearable laws, 1..=4 (default 2; --method discrete only;
        /// plane-strain: 2..=4, Qk displacement with a P(k-1) pressure)
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_order)]
        order: Option<usize>,
        /// plane-strain only: elements across the thickness, 1..=512 (default 4; even for
        /// order 3)
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_thickness_elements)]
        thickness_elements: Option<usize>,
        /// plane-strain only: the strip's element family (default quadrilateral)
        #[arg(long, value_enum)]
        strip_element: Option<StripElementArg>,
        /// Output format
        #[arg(long, value_enum, default_value = "table")]
        format: Format,
        /// Relative tolerance T in (0, 1): the cheapest law and resolution whose estimated model
        /// plus discretisation error is <= T (T/2 each) is chosen and reported
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_tolerance)]
        tolerance: Option<f64>,
    },
    /// Runs the analysis a scene file asks for (critical, path or post-buckling).
    #[command(
        after_help = "Examples:\n  softbeam run examples/pinned-critical.toml\n  softbeam run examples/self-weight-critical.toml --format json\n  softbeam run examples/pinned-post-buckling.toml --format csv --plot post.svg\n\nA critical scene of a closed-form case (straight column, one axial end force at X = L,\npinned + sliding, clamped + sliding-clamp or clamped + free) uses the closed form\n(method = \"analytic\"); everything else is discretised."
    )]
    Run {
        /// The scene (TOML)
        scene: PathBuf,
        /// Output format
        #[arg(long, value_enum, default_value = "table")]
        format: Format,
        /// Also draw the result to this SVG file
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Relative tolerance T in (0, 1): the cheapest law and resolution whose estimated model
        /// plus discretisation error is <= T (T/2 each) is chosen and reported
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_tolerance)]
        tolerance: Option<f64>,
    },
    /// One record per point of a path or post-buckling scene.
    #[command(
        after_help = "Examples:\n  softbeam trace examples/cantilever-tip-load.toml\n  softbeam trace examples/pinned-post-buckling.toml --format csv --out post.csv --plot post.svg\n\nRecords: step, load (p), load_ei (F L^2/EI or q L^3/EI), tip_x, tip_y (end displacement / L\nat X = L), tip_rotation (rad), mid_deflection (v(L/2)/L), end_shortening ((u(0) - u(L))/L),\nstable, special (null | fold | branch_point | limit)."
    )]
    Trace {
        /// The scene (TOML), analysis.kind = "path" or "post-buckling"
        scene: PathBuf,
        /// Output format
        #[arg(long, value_enum, default_value = "jsonl")]
        format: RowFormat,
        /// Output file (default: standard output)
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also draw load vs displacement and the deformed shapes to this SVG file
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Relative tolerance T in (0, 1): the cheapest law and resolution whose estimated model
        /// plus discretisation error is <= T (T/2 each) is chosen and reported
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_tolerance)]
        tolerance: Option<f64>,
    },
    /// The speed-accuracy trade: every law and resolution on representative scenes, timed and
    /// compared with the converged result and a reference; the Pareto front.
    #[command(
        after_help = "Examples:\n  softbeam bench --quick\n  softbeam bench --tolerance 1e-3 --plot pareto.svg\n  softbeam bench --format csv --out tradeoff.csv\n\nCases: critical load pinned L/H = 5 and 20; cantilever tip load F L^2/EI = 5 (L/H = 20);\npost-buckling between platens to a mid-span rotation of 90 deg (L/H = 20). Reference, printed\nwith its own error estimate: the exact slab for critical loads, the converged plane-strain\nstrip of the same scene otherwise (2s x 2, 4s x 4, 8s x 8 Q2 elements, s = ceil(L/H), graded\n8:1 towards bonded faces; --quick: each level halved). --tolerance T prints the law and\nresolution the rule picks: model and discretisation error each within T/2, fewest unknowns."
    )]
    Bench {
        /// Fewer resolutions (4, 8, 16 quadratic elements) and a coarser strip reference for a
        /// quick look
        #[arg(long)]
        quick: bool,
        /// Also pick the cheapest law and resolution meeting this relative tolerance (> 0)
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_tolerance)]
        tolerance: Option<f64>,
        /// Timing repeats per run (best of), 1..=20
        #[arg(long, default_value = "3", value_parser = clap::value_parser!(u32).range(1..=20))]
        repeats: u32,
        /// table (Pareto fronts) | csv (every run)
        #[arg(long, value_enum, default_value = "table")]
        format: BenchFormat,
        /// Output file (default: standard output)
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also draw error vs time to this SVG file
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Sweep a scene over any of its keys, or the closed-form models over L/H.
    #[command(
        after_help = "Examples:\n  softbeam sweep examples/pinned-critical.toml --vary beam.law=eb,timoshenko,linear --vary beam.slenderness=2:100:50:log --out sweep.csv --plot sweep.svg\n  softbeam sweep --default --vary beam.slenderness=2:100:10000:log --out big.csv\n  softbeam sweep examples/pinned-post-buckling.toml --vary beam.slenderness=5:20:4 --format jsonl --out post.jsonl --shard 1/2\n  softbeam sweep --model euler,eb,timoshenko,linear,slab --bc pinned --slenderness 2:100:50:log --out sweep.csv\n  softbeam sweep examples/pinned-critical.toml --vary beam.slenderness=3:40:12:log --tolerance 1e-2\n\nVALUES: a list a,b,c | START:STOP:COUNT | START:STOP:COUNT:log; the cartesian product of all\n--vary options, first one slowest. Keys are dotted scene paths (beam.law, resolution.elements,\nload.0.scale, ...). Rows are written as they complete, in order; --resume skips rows already in\n--out; --shard K/N keeps the points with index % N == K - 1. A failed point is a row with its\nerror. --tolerance T chooses the law and resolution on the corners and every k-th point\n(--sample-every, default 4) and reuses a choice between sampled points that agree.\nThe built-in default scene (--default, or no SCENE and no --model) is\nexamples/pinned-critical.toml."
    )]
    Sweep {
        /// The scene (TOML); omit for the built-in default scene or the --model form
        scene: Option<PathBuf>,
        /// Use the built-in default scene (the pinned-pinned column's critical load)
        #[arg(long = "default", conflicts_with = "scene")]
        default_scene: bool,
        /// KEY=VALUES, repeatable
        #[arg(long, value_parser = range::parse_vary)]
        vary: Vec<range::Vary>,
        /// Scene sweeps: csv | jsonl (the --model form writes CSV)
        #[arg(long, value_enum, default_value = "csv")]
        format: RowFormat,
        /// Output file (default: standard output)
        #[arg(long)]
        out: Option<PathBuf>,
        /// Skip the points already in --out and append the rest
        #[arg(long, requires = "out")]
        resume: bool,
        /// K/N: run the K-th of N disjoint slices (1 <= K <= N)
        #[arg(long, value_parser = args::parse_shard)]
        shard: Option<(usize, usize)>,
        /// Also draw the results to this SVG file (critical load vs the first numeric key)
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Scene sweeps: relative tolerance T in (0, 1) (or analysis.tolerance in the scene):
        /// the law and resolution are chosen on a sample of the points and reused between
        /// sampled points that agree (README "Sweeps")
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_tolerance, conflicts_with = "model")]
        tolerance: Option<f64>,
        /// With a tolerance: sample every K-th point along each numeric --vary key (and its
        /// last; default 4; 1 = choose every point itself)
        #[arg(long, allow_hyphen_values = true, value_parser = args::parse_sample_every, conflicts_with = "model")]
        sample_every: Option<usize>,
        /// Closed-form form: comma-separated models, e.g. timoshenko,slab
        #[arg(long, value_parser = args::parse_models, conflicts_with_all = ["scene", "default_scene", "vary"])]
        model: Option<ModelList>,
        /// Closed-form form: pinned | clamped | cantilever
        #[arg(long, value_parser = args::parse_support, requires = "model")]
        bc: Option<Support>,
        /// Closed-form form: LIST (5,10,20) | START:STOP:COUNT | START:STOP:COUNT:log (COUNT <= 10^7, values in [1e-100, 1e100])
        #[arg(long, allow_hyphen_values = true, value_parser = range::parse_slenderness_spec, requires = "model")]
        slenderness: Option<range::Slenderness>,
        /// Closed-form form: mode number n in 1..=1000
        #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = args::parse_mode)]
        mode: u32,
    },
}

fn dispatch(cli: Cli) -> Result<(), (u8, String)> {
    match cli.command {
        Command::Critical {
            model,
            bc,
            slenderness,
            mode,
            method,
            elements,
            order,
            thickness_elements,
            strip_element,
            format,
            tolerance,
        } => match (tolerance, model) {
            (Some(t), _) => {
                if elements.is_some()
                    || order.is_some()
                    || thickness_elements.is_some()
                    || strip_element.is_some()
                {
                    return Err((
                        2,
                        "error: --elements, --order, --thickness-elements and --strip-element \
                         are chosen by --tolerance: remove them"
                            .into(),
                    ));
                }
                commands::critical_tolerance(bc, slenderness, mode, method, t, format)
            }
            (None, None) => Err((2, "error: --model is required (or --tolerance)".into())),
            (None, Some(model)) => commands::critical(
                model,
                bc,
                slenderness,
                mode,
                method,
                elements,
                order,
                thickness_elements,
                strip_element.map(|e| match e {
                    StripElementArg::Quadrilateral => StripElement::Quadrilateral,
                    StripElementArg::ScottVogelius => StripElement::ScottVogelius,
                }),
                format,
            ),
        },
        Command::Run {
            scene,
            format,
            plot,
            tolerance,
        } => commands::run(&scene, format, plot.as_deref(), tolerance),
        Command::Bench {
            quick,
            tolerance,
            repeats,
            format,
            out,
            plot,
        } => commands::bench(
            quick,
            tolerance,
            repeats as usize,
            format,
            out.as_deref(),
            plot.as_deref(),
        ),
        Command::Trace {
            scene,
            format,
            out,
            plot,
            tolerance,
        } => commands::trace(&scene, format, out.as_deref(), plot.as_deref(), tolerance),
        Command::Sweep {
            scene,
            default_scene,
            vary,
            format,
            out,
            resume,
            shard,
            plot,
            tolerance,
            sample_every,
            model,
            bc,
            slenderness,
            mode,
        } => match model {
            Some(models) => {
                let bc = bc.ok_or((2, "error: --bc is required with --model".to_string()))?;
                let s = slenderness.ok_or((
                    2,
                    "error: --slenderness is required with --model".to_string(),
                ))?;
                if resume || shard.is_some() {
                    return Err((
                        2,
                        "error: --resume and --shard apply to scene sweeps (--vary), not to --model"
                            .into(),
                    ));
                }
                commands::sweep_closed(&models, bc, &s, mode, out.as_deref(), plot.as_deref())
            }
            None => {
                if bc.is_some() || slenderness.is_some() {
                    return Err((
                        2,
                        "error: --bc and --slenderness belong to the --model form; in a scene sweep use --vary supports.right=... or --vary beam.slenderness=..."
                            .into(),
                    ));
                }
                let _ = default_scene;
                commands::sweep_scene(commands::SweepArgs {
                    scene: scene.as_deref(),
                    vary: &vary,
                    format,
                    out: out.as_deref(),
                    resume,
                    shard: shard.unwrap_or((1, 1)),
                    plot: plot.as_deref(),
                    tolerance,
                    sample_every,
                })
            }
        },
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
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, msg)) => {
            eprintln!("{msg}");
            ExitCode::from(code)
        }
    }
}
