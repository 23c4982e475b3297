//! The command line: a thin layer over the library.

use crate::checks::{self, Severity};
use crate::model::LoadOptions;
use crate::model::package::PackageMap;
use crate::pipeline::{self, CheckOptions};
use crate::report::{self, Gate, Status};
use clap::{Parser, Subcommand, ValueEnum};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

/// Exit codes: 0 every asset passed, 1 some asset failed, 2 the tool could not run.
pub const EXIT_PASS: i32 = 0;
pub const EXIT_FAIL: i32 = 1;
pub const EXIT_USAGE: i32 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "articheck",
    version,
    about = "Check that an articulated asset (URDF + meshes) really works."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Diagnose URDF files (a directory is searched recursively for *.urdf).
    Check(CheckArgs),
    /// Print what a diagnostic code means (without a code: list every rule).
    Explain {
        /// A code (J004) or name (reference-outside-limits).
        code: Option<String>,
    },
    /// Sweep a URDF and write a copy whose limits stop at the first contacts
    /// (only the `lower`/`upper` values of the affected <limit> elements change).
    Calibrate(CalibrateArgs),
    /// Render one picture of a URDF at a joint vector (CPU ray casting).
    Render(RenderArgs),
    /// Write the asset as a GLB: the link tree with visual meshes and one animation clip
    /// per movable joint sweeping its range.
    ExportGltf(ExportGltfArgs),
    /// Compare a predicted asset with its ground truth (CD, F-score, joint errors over
    /// K joint states); two directories compare every URDF pair by relative path.
    Compare(CompareArgs),
    /// Write procedural scenario assets with a truth.json each.
    Gen {
        /// Scenario kind, or `all` (see --list).
        kind: Option<String>,
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// List the scenario kinds.
        #[arg(long)]
        list: bool,
    },
}

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// URDF files or directories.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Skip the collision sweep (static checks only).
    #[arg(long)]
    pub no_sweep: bool,
    /// Penetration (asset units) below which contact counts as touching
    /// [default: 0.0005 × the asset's bounding-box diagonal].
    #[arg(long, value_name = "LEN")]
    pub tolerance: Option<f64>,
    /// `warnings`: fail on warnings too.
    #[arg(long, value_enum)]
    pub deny: Option<Deny>,
    /// Map a ROS package to a folder: --package NAME=DIR (repeatable).
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
    /// Refuse to read mesh files outside the asset folder.
    #[arg(long)]
    pub sandbox: bool,
    /// The asset folder mesh paths must stay in (default: the folder above the URDF's).
    #[arg(long)]
    pub asset_root: Option<PathBuf>,
    /// Write the report to FILE instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Only print failing assets and the summary (text format).
    #[arg(short, long)]
    pub quiet: bool,
    /// Also write an HTML report with pictures to DIR (DIR/index.html, one folder per asset).
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    pub urdf: PathBuf,
    /// Joint value over the reference pose, NAME=VALUE (rad or m; `90deg` works), repeatable.
    /// The links these joints move are tinted.
    #[arg(long = "joint", value_parser = crate::render::asset::parse_joint_assignment)]
    pub joints: Vec<(String, f64)>,
    /// The PNG to write.
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long, default_value = "800x600", value_parser = crate::render::asset::parse_size)]
    pub size: (u32, u32),
    /// View: a preset (iso, front, back, left, right, top, bottom) or
    /// `eye=x,y,z;target=x,y,z;fov=deg`, `;ortho` for orthographic
    /// [default: the view from above that shows the moving parts best, else iso].
    #[arg(long)]
    pub camera: Option<crate::render::ViewSpec>,
    /// Frame the `whole` asset or only the `moving` part.
    #[arg(long, default_value = "whole")]
    pub frame: crate::render::asset::Framing,
    /// Also write the depth map: `.npy` (float32 metres) or a 16-bit PNG (millimetres).
    #[arg(long)]
    pub depth: Option<PathBuf>,
    /// Also write the camera-frame normal map: `.npy` (float32 H×W×3) or an RGB PNG.
    #[arg(long)]
    pub normals: Option<PathBuf>,
    /// Red marker at x,y,z (asset frame), repeatable.
    #[arg(long = "mark", value_parser = parse_point)]
    pub marks: Vec<[f32; 3]>,
    /// Ambient-occlusion samples per pixel (0 = off).
    #[arg(long, default_value_t = 0)]
    pub ao: u32,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

#[derive(clap::Args, Debug)]
pub struct ExportGltfArgs {
    pub urdf: PathBuf,
    /// The GLB to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Keyframes per joint clip.
    #[arg(long, default_value_t = 16)]
    pub states: usize,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    pub urdf: PathBuf,
    /// Where to write the corrected URDF.
    #[arg(short, long, required_unless_present = "in_place")]
    pub output: Option<PathBuf>,
    /// Overwrite the input file.
    #[arg(long)]
    pub in_place: bool,
    /// Back-off from each contact, in joint units (rad or m)
    /// [default: twice the joint's tolerance travel].
    #[arg(long)]
    pub margin: Option<f64>,
    /// Penetration (asset units) below which contact counts as touching.
    #[arg(long, value_name = "LEN")]
    pub tolerance: Option<f64>,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// Predicted URDF (or directory of URDFs).
    pub pred: PathBuf,
    /// Ground-truth URDF (or directory, paired with PRED by relative path).
    pub gt: PathBuf,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Number of joint states, from each joint's reference to its farther limit.
    #[arg(long, default_value_t = 6)]
    pub states: usize,
    /// Surface points per side, per state (whole surface).
    #[arg(long, default_value_t = 100_000)]
    pub points: usize,
    /// Surface points per side for each matched moving part's own CD / F
    /// [default: min(20000, --points)].
    #[arg(long)]
    pub part_points: Option<usize>,
    /// F-score threshold, in the comparison frame (0.05 = 5% of the GT's largest side).
    #[arg(long, default_value_t = 0.05)]
    pub threshold: f64,
    /// Rigidly align the prediction to the GT at state 0 (ICP) before comparing.
    #[arg(long, value_enum, default_value_t = AlignArg::None)]
    pub align: AlignArg,
    /// `gt`: one similarity from the GT bbox for both; `per-asset`: FreeArt3D's own
    /// normalisation of each asset; `none`: asset units.
    #[arg(long, value_enum, default_value_t = NormalizeArg::Gt)]
    pub normalize: NormalizeArg,
    /// Sampling seed (both sides use the same one).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
    /// Write the report to FILE instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AlignArg {
    None,
    Rigid,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum NormalizeArg {
    Gt,
    PerAsset,
    None,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Deny {
    Warnings,
}

fn parse_package(s: &str) -> Result<(String, PathBuf), String> {
    let (name, dir) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=DIR, got `{s}`"))?;
    if name.is_empty() || dir.is_empty() {
        return Err(format!("expected NAME=DIR, got `{s}`"));
    }
    Ok((name.to_string(), PathBuf::from(dir)))
}

fn parse_point(s: &str) -> Result<[f32; 3], String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|c| c.trim().parse::<f32>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("`{s}` is not x,y,z"))?;
    v.try_into().map_err(|_| format!("`{s}` is not x,y,z"))
}

pub fn run(cli: Cli) -> i32 {
    match cli.command {
        Command::Check(args) => check(args),
        Command::Explain { code } => explain(code.as_deref()),
        Command::Calibrate(args) => calibrate(args),
        Command::Render(args) => render(args),
        Command::ExportGltf(args) => export_gltf(args),
        Command::Compare(args) => compare(args),
        Command::Gen {
            kind,
            out,
            seed,
            list,
        } => gen_scenarios(kind.as_deref(), out, seed, list),
    }
}

fn use_color() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()) && std::io::stdout().is_terminal()
}

fn check(args: CheckArgs) -> i32 {
    let files = match pipeline::collect_urdfs(&args.paths) {
        Ok(f) if f.is_empty() => {
            eprintln!("articheck: no .urdf files found under the given paths");
            return EXIT_USAGE;
        }
        Ok(f) => f,
        Err(e) => {
            eprintln!("articheck: {e}\n  hint: pass a .urdf file or a directory containing some");
            return EXIT_USAGE;
        }
    };
    let options = CheckOptions {
        load: LoadOptions {
            packages: PackageMap::from_env(args.packages.clone()),
            sandbox: args.sandbox,
            asset_root: args.asset_root.clone(),
        },
        gate: Gate {
            fail_at: if args.deny == Some(Deny::Warnings) {
                Severity::Warning
            } else {
                Severity::Error
            },
        },
        sweep: (!args.no_sweep).then(|| crate::sweep::SweepOptions {
            tolerance: args.tolerance,
            ..Default::default()
        }),
    };
    let reports: Vec<_> = match &args.report {
        None => files
            .iter()
            .map(|f| pipeline::check_file(f, &options))
            .collect(),
        Some(dir) => match report::html::check_batch(&files, &options, dir) {
            Ok((reports, index)) => {
                eprintln!("articheck: wrote {}", index.display());
                reports
            }
            Err(e) => {
                eprintln!(
                    "articheck: cannot write the HTML report under {}: {e}",
                    dir.display()
                );
                return EXIT_USAGE;
            }
        },
    };
    let rendered = match args.format {
        Format::Json => report::json::render(&reports),
        Format::Text => {
            let style = report::text::Style {
                color: args.output.is_none() && use_color(),
                snippets: true,
            };
            let line = |p: &std::path::Path, n: usize| {
                std::fs::read_to_string(p)
                    .ok()
                    .and_then(|t| t.lines().nth(n - 1).map(str::to_string))
            };
            let mut s = String::new();
            for r in reports
                .iter()
                .filter(|r| !args.quiet || r.status != Status::Pass)
            {
                s.push_str(&report::text::render(r, style, &line));
            }
            s.push_str(&report::text::summary(&reports));
            s
        }
    };
    if let Err(e) = emit(&rendered, args.output.as_ref()) {
        eprintln!("articheck: cannot write the report: {e}");
        return EXIT_USAGE;
    }
    if reports.iter().any(|r| r.status != Status::Pass) {
        EXIT_FAIL
    } else {
        EXIT_PASS
    }
}

fn emit(text: &str, output: Option<&PathBuf>) -> std::io::Result<()> {
    match output {
        Some(p) => crate::fsutil::write_atomic(p, text.as_bytes()),
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())?;
            out.flush()
        }
    }
}

fn calibrate(args: CalibrateArgs) -> i32 {
    use crate::sweep::calibrate;
    let out = match (&args.output, args.in_place) {
        (Some(o), false) => o.clone(),
        (None, true) => args.urdf.clone(),
        _ => {
            eprintln!("articheck: give either -o OUT or --in-place");
            return EXIT_USAGE;
        }
    };
    let same_file =
        |a: &std::path::Path, b: &std::path::Path| match (a.canonicalize(), b.canonicalize()) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        };
    if !args.in_place && same_file(&args.urdf, &out) {
        eprintln!(
            "articheck: -o {} is the input file\n  hint: pass --in-place to overwrite it",
            out.display()
        );
        return EXIT_USAGE;
    }
    let text = match std::fs::read_to_string(&args.urdf) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            return EXIT_USAGE;
        }
    };
    let load = LoadOptions {
        packages: PackageMap::from_env(args.packages.clone()),
        ..Default::default()
    };
    let asset = crate::model::Asset::from_bytes(&args.urdf, text.as_bytes(), &load);
    let options = crate::sweep::SweepOptions {
        tolerance: args.tolerance,
        ..Default::default()
    };
    let Some(report) = crate::sweep::sweep_asset(&asset, &options) else {
        eprintln!(
            "articheck: {}: nothing to sweep (no kinematic tree or no geometry)\n  hint: `articheck check` explains why",
            args.urdf.display()
        );
        return EXIT_FAIL;
    };
    let edits = calibrate::plan(&report, args.margin);
    let patched = match calibrate::patch(&text, &edits) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            return EXIT_FAIL;
        }
    };
    if let Err(e) = crate::fsutil::write_atomic(&out, patched.as_bytes()) {
        eprintln!("articheck: cannot write {}: {e}", out.display());
        return EXIT_USAGE;
    }
    for e in &edits {
        println!("{}", calibrate::describe(e));
    }
    println!("{} limit(s) changed; wrote {}", edits.len(), out.display());
    EXIT_PASS
}

fn compare(args: CompareArgs) -> i32 {
    use crate::compare::{Align, CompareOptions, Normalize, batch, compare_assets, report};
    let options = CompareOptions {
        states: args.states,
        points: args.points,
        part_points: args.part_points.unwrap_or(args.points.min(20_000)),
        threshold: args.threshold,
        align: match args.align {
            AlignArg::None => Align::None,
            AlignArg::Rigid => Align::Rigid,
        },
        normalize: match args.normalize {
            NormalizeArg::Gt => Normalize::Gt,
            NormalizeArg::PerAsset => Normalize::PerAsset,
            NormalizeArg::None => Normalize::None,
        },
        seed: args.seed,
    };
    if options.states == 0 || options.points == 0 || options.part_points == 0 {
        eprintln!("articheck: --states, --points and --part-points must be at least 1");
        return EXIT_USAGE;
    }
    if !(options.threshold.is_finite() && options.threshold > 0.0) {
        eprintln!("articheck: --threshold must be a positive number");
        return EXIT_USAGE;
    }
    let load = LoadOptions {
        packages: PackageMap::from_env(args.packages.clone()),
        ..Default::default()
    };
    let kind = |p: &std::path::Path| std::fs::metadata(p).map(|m| m.is_dir());
    let rendered = match (kind(&args.pred), kind(&args.gt)) {
        (Err(e), _) => {
            eprintln!("articheck: {}: {e}", args.pred.display());
            return EXIT_USAGE;
        }
        (_, Err(e)) => {
            eprintln!("articheck: {}: {e}", args.gt.display());
            return EXIT_USAGE;
        }
        (Ok(true), Ok(true)) => match batch::compare_dirs(&args.pred, &args.gt, &load, &options) {
            Ok(b) => match args.format {
                Format::Json => {
                    serde_json::to_string_pretty(&batch::to_json(&b, &options)).unwrap_or_default()
                        + "\n"
                }
                Format::Text => batch::to_text(&b),
            },
            Err(e) => {
                eprintln!("articheck: {e}");
                return EXIT_USAGE;
            }
        },
        (Ok(false), Ok(false)) => {
            let load_one = |p: &std::path::Path| crate::model::Asset::load(p, &load);
            let (pa, ga) = match (load_one(&args.pred), load_one(&args.gt)) {
                (Ok(a), Ok(b)) => (a, b),
                (Err(e), _) | (_, Err(e)) => {
                    eprintln!("articheck: {e}");
                    return EXIT_USAGE;
                }
            };
            match compare_assets(&pa, &ga, &options) {
                Ok(c) => match args.format {
                    Format::Json => {
                        serde_json::to_string_pretty(&report::to_json(&c, &args.pred, &args.gt))
                            .unwrap_or_default()
                            + "\n"
                    }
                    Format::Text => report::to_text(&c, &args.pred, &args.gt),
                },
                Err(e) => {
                    eprintln!(
                        "articheck: cannot compare {} with {}: {e}\n  hint: `articheck check` diagnoses an asset",
                        args.pred.display(),
                        args.gt.display()
                    );
                    return EXIT_USAGE;
                }
            }
        }
        _ => {
            eprintln!("articheck: PRED and GT must both be URDF files or both be directories");
            return EXIT_USAGE;
        }
    };
    if let Err(e) = emit(&rendered, args.output.as_ref()) {
        eprintln!("articheck: cannot write the report: {e}");
        return EXIT_USAGE;
    }
    EXIT_PASS
}

fn explain(code: Option<&str>) -> i32 {
    match code {
        None => {
            for r in checks::all_rules() {
                println!(
                    "{}  {:<34} {:<8} {}",
                    r.code,
                    r.name,
                    r.severity.name(),
                    r.summary
                );
            }
            EXIT_PASS
        }
        Some(c) => match checks::find_rule(c) {
            Some(r) => {
                print!("{}", r.explain());
                EXIT_PASS
            }
            None => {
                eprintln!("articheck: no rule `{c}`\n  hint: `articheck explain` lists every code");
                EXIT_USAGE
            }
        },
    }
}

fn gen_scenarios(kind: Option<&str>, out: Option<PathBuf>, seed: u64, list: bool) -> i32 {
    if list {
        for k in crate::scenario::KINDS {
            println!("{:<24} {}", k.name, k.summary);
        }
        return EXIT_PASS;
    }
    let (Some(kind), Some(out)) = (kind, out) else {
        eprintln!(
            "articheck: gen needs a KIND and --out DIR\n  hint: `articheck gen --list` shows the kinds; `articheck gen all --out scenarios`"
        );
        return EXIT_USAGE;
    };
    match crate::scenario::generate(kind, &out, seed) {
        Ok(written) => {
            for w in written {
                println!("{}", w.display());
            }
            EXIT_PASS
        }
        Err(e) => {
            eprintln!("articheck: {e}");
            EXIT_USAGE
        }
    }
}

fn load_for_output(
    urdf: &std::path::Path,
    packages: &[(String, PathBuf)],
) -> Result<crate::model::Asset, i32> {
    let load = LoadOptions {
        packages: PackageMap::from_env(packages.to_vec()),
        ..Default::default()
    };
    crate::model::Asset::load(urdf, &load).map_err(|e| {
        eprintln!("articheck: {}: {}", urdf.display(), e.reason);
        EXIT_USAGE
    })
}

fn render(args: RenderArgs) -> i32 {
    use crate::render::asset;
    let a = match load_for_output(&args.urdf, &args.packages) {
        Ok(a) => a,
        Err(code) => return code,
    };
    let job = asset::RenderJob {
        joints: args.joints.clone(),
        width: args.size.0,
        height: args.size.1,
        view: args.camera,
        framing: args.frame,
        marks: args
            .marks
            .iter()
            .map(|&p| glam::Vec3::from_array(p))
            .collect(),
        ao_samples: args.ao,
    };
    let rendered = match asset::render_asset(&a, &job) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            return EXIT_USAGE;
        }
    };
    let result = asset::save_outputs(
        &rendered,
        &args.output,
        args.depth.as_deref(),
        args.normals.as_deref(),
    )
    .map(|scale| {
        if let (Some(p), Some(s)) = (&args.depth, scale) {
            eprintln!("articheck: depth PNG {}: metres = value x {s}", p.display());
        }
    });
    if let Err(e) = result {
        eprintln!("articheck: cannot write the picture: {e}");
        return EXIT_USAGE;
    }
    EXIT_PASS
}

fn export_gltf(args: ExportGltfArgs) -> i32 {
    let a = match load_for_output(&args.urdf, &args.packages) {
        Ok(a) => a,
        Err(code) => return code,
    };
    match crate::export::asset::save_asset_glb(&a, args.states, &args.output) {
        Ok(g) => {
            println!(
                "wrote {}: {} nodes, {} animation clip(s)",
                args.output.display(),
                g.nodes.len() + 1,
                g.clips.len()
            );
            EXIT_PASS
        }
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            EXIT_USAGE
        }
    }
}
