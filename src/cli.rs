//! The command line: a thin layer over the library.

use crate::diagnostic::Severity;
use crate::model::LoadOptions;
use crate::model::package::PackageMap;
use crate::pipeline::CheckOptions;
use crate::report::{self, Gate};
use crate::rules;
use clap::{Parser, Subcommand, ValueEnum};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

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
    /// (only the `lower`/`upper` values of the affected `<limit>` elements change);
    /// `--inertia` also writes computed `<inertial>` elements, `--inertia --no-limits`
    /// only those.
    Calibrate(CalibrateArgs),
    /// Snap joint axes and pivots to the geometry (hinge lines, symmetry axes, bounding
    /// boxes) and write a copy; the child's origins are compensated, so nothing moves at q = 0.
    Snap(SnapArgs),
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
        /// Links of the `chain` and `star` kinds.
        #[arg(long, default_value_t = 1000)]
        links: usize,
    },
    /// Combine the JSONL outputs of shards (`check --shard K/N --jsonl FILE`)
    /// into one report, deduplicated by asset path and ordered by path.
    Merge(MergeArgs),
    /// Run the asset in rapier's dynamics: mass properties, static hold torques, the
    /// settle test, and free runs (`--release J=V --trace out.csv`).
    Simulate(SimulateArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    Completions {
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// JSONL files written by `check --jsonl`.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Json)]
    pub format: Format,
    /// Write the report to FILE instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// URDF files or directories.
    #[arg(required_unless_present = "from_list")]
    pub paths: Vec<PathBuf>,
    /// Also check the paths listed in FILE (one a line, `#` comments;
    /// relative paths are relative to FILE's folder).
    #[arg(long, value_name = "FILE")]
    pub from_list: Option<PathBuf>,
    /// Assets checked at once [default: the number of cores].
    #[arg(short, long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Check only shard K of N (0-based K, 0 <= K < N), chosen by hashing each
    /// asset's path relative to the directory given: `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<crate::batch::shard::Shard>,
    /// Stream one JSON line per asset to FILE as each finishes.
    #[arg(long, value_name = "FILE")]
    pub jsonl: Option<PathBuf>,
    /// With --jsonl: skip assets already in FILE with the same content hash
    /// (URDF + meshes) and settings; append the rest.
    #[arg(long, requires = "jsonl")]
    pub resume: bool,
    /// Give up on an asset after SECS seconds (recorded as `error: timeout`;
    /// its thread is abandoned, not killed).
    #[arg(long, value_name = "SECS")]
    pub timeout: Option<f64>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Skip the collision sweep (static checks only).
    #[arg(long)]
    pub no_sweep: bool,
    /// Penetration (asset units) below which contact counts as touching
    /// [default: 0.0005 × the asset's bounding-box diagonal].
    #[arg(long, value_name = "LEN")]
    pub tolerance: Option<f64>,
    /// Largest surface displacement between two sweep samples (asset units):
    /// contacts briefer than this can be stepped over unless `--certify`
    /// proves the stretches between samples [default: 2 × tolerance].
    #[arg(long, value_name = "LEN")]
    pub step: Option<f64>,
    /// Contacts shallower than this up to the limit are grazes (warning C009),
    /// deeper ones pass through (C001); 0 counts every contact
    /// [default: 0.01 × the moving part's bounding-box diagonal].
    #[arg(long, value_name = "LEN")]
    pub graze: Option<f64>,
    /// Report each contact's depth profile (`penetration` in the JSON, the
    /// depth column and plots) to the end of its search; without it a
    /// contact is measured only as far as its class needs.
    #[arg(long)]
    pub depth: bool,
    /// Prove every stretch between sweep samples clear (or find the contact
    /// the samples stepped over), so `certified` can read true; slower
    /// (about 3-4x the sweep on assets with many near contacts).
    #[arg(long)]
    pub certify: bool,
    /// Do not test adjacent links against each other (joined by a joint, links
    /// without geometry bridged), as MoveIt, PyBullet and Genesis do by default:
    /// robot descriptions let neighbouring hulls overlap around the joint.
    #[arg(long)]
    pub skip_adjacent: bool,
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
    /// An asset with more links is refused (M012) before its meshes are read.
    #[arg(long, value_name = "N", default_value_t = crate::model::Limits::default().max_links)]
    pub max_links: usize,
    /// Reading stops (M012) once an asset's meshes pass N triangles (over every
    /// visual and collision reference).
    #[arg(long, value_name = "N", default_value_t = crate::model::Limits::default().max_triangles)]
    pub max_triangles: usize,
    /// View direction for the continuous/limited classifier's representative normal
    /// (Sketch2Arti's variant; default: the view-free normal scatter).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point)]
    pub view: Option<[f32; 3]>,
    /// Write the report to FILE instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Only print failing assets and the summary (text format).
    #[arg(short, long)]
    pub quiet: bool,
    /// Also write an HTML report with pictures to DIR (DIR/index.html, one folder per asset).
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Also run the dynamics stage (a `dynamics` section in the report; see `simulate`).
    #[arg(long)]
    pub simulate: bool,
    #[command(flatten)]
    pub sim: SimArgs,
}

#[derive(clap::Args, Debug)]
pub struct SimArgs {
    /// Density (kg/m³) for links whose mass properties come from their geometry.
    #[arg(long, default_value_t = crate::sim::inertial::DEFAULT_DENSITY)]
    pub density: f64,
    /// Leave the root link free (floating base) instead of fixed to the world.
    #[arg(long)]
    pub floating: bool,
    /// Let links joined by a joint collide (off by default, as in simulators).
    #[arg(long)]
    pub all_pairs: bool,
    /// Settle duration (s).
    #[arg(long, default_value_t = crate::sim::settle::SettleOptions::default().duration)]
    pub settle_seconds: f64,
    /// Simulation steps per second.
    #[arg(long, default_value_t = crate::sim::settle::SettleOptions::default().rate)]
    pub rate: f64,
    /// One convex hull per collision element, no convex decomposition (faster; what a
    /// simulator given the hulls sees).
    #[arg(long)]
    pub convex_hulls: bool,
    /// VHACD voxel resolution for the convex decomposition (8–256).
    #[arg(long, default_value_t = crate::sim::collider::DecomposeOptions::default().resolution)]
    pub decompose_resolution: u32,
    /// At most this many convex parts per decomposed collision element (1–1024).
    #[arg(long, default_value_t = crate::sim::collider::DecomposeOptions::default().max_parts)]
    pub max_parts: u32,
    /// Skip the reach test (each joint driven to each limit and back).
    #[arg(long)]
    pub no_reach: bool,
    /// Seconds allowed for each leg of the reach test.
    #[arg(long, default_value_t = crate::sim::reach::ReachOptions::default().seconds)]
    pub reach_seconds: f64,
}

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    pub urdf: PathBuf,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Joint values for hold and the start pose: JOINT=VALUE[,JOINT=VALUE] (rad or m, `90deg`).
    #[arg(long, value_delimiter = ',', value_parser = crate::render::asset::parse_joint_assignment)]
    pub pose: Vec<(String, f64)>,
    /// Release these joints from rest at these values: JOINT=VALUE[,JOINT=VALUE].
    #[arg(long, value_delimiter = ',', value_parser = crate::render::asset::parse_joint_assignment)]
    pub release: Vec<(String, f64)>,
    /// With --release: every joint free, not only the released ones.
    #[arg(long, requires = "release")]
    pub free: bool,
    /// With --release: seconds to run.
    #[arg(long, default_value_t = 2.0)]
    pub duration: f64,
    /// With --release: write the trajectory as CSV (`t,<joint>,…`, rad or m).
    #[arg(long, requires = "release")]
    pub trace: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write the report to FILE instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

impl SimArgs {
    /// The flags given values other than their defaults.
    fn changed(&self) -> Vec<&'static str> {
        let d = crate::sim::SimOptions::default();
        let mut out = Vec::new();
        if self.density != d.density {
            out.push("--density");
        }
        if self.floating {
            out.push("--floating");
        }
        if self.all_pairs {
            out.push("--all-pairs");
        }
        if self.settle_seconds != d.settle.duration {
            out.push("--settle-seconds");
        }
        if self.rate != d.settle.rate {
            out.push("--rate");
        }
        if self.convex_hulls {
            out.push("--convex-hulls");
        }
        if self.decompose_resolution != d.build.decompose.resolution {
            out.push("--decompose-resolution");
        }
        if self.max_parts != d.build.decompose.max_parts {
            out.push("--max-parts");
        }
        if self.no_reach {
            out.push("--no-reach");
        }
        if self.reach_seconds != crate::sim::reach::ReachOptions::default().seconds {
            out.push("--reach-seconds");
        }
        out
    }

    fn options(&self, pose: Vec<(String, f64)>) -> Result<crate::sim::SimOptions, String> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be a positive number, got {v}"))
            }
        };
        positive("--density", self.density)?;
        positive("--settle-seconds", self.settle_seconds)?;
        positive("--rate", self.rate)?;
        positive("--reach-seconds", self.reach_seconds)?;
        if !(8..=256).contains(&self.decompose_resolution) {
            return Err(format!(
                "--decompose-resolution must be between 8 and 256, got {}",
                self.decompose_resolution
            ));
        }
        if !(1..=1024).contains(&self.max_parts) {
            return Err(format!(
                "--max-parts must be between 1 and 1024, got {}",
                self.max_parts
            ));
        }
        Ok(crate::sim::SimOptions {
            density: self.density,
            build: crate::sim::build::BuildOptions {
                floating: self.floating,
                all_pairs: self.all_pairs,
                decompose: crate::sim::collider::DecomposeOptions {
                    enabled: !self.convex_hulls,
                    resolution: self.decompose_resolution,
                    max_parts: self.max_parts,
                    ..Default::default()
                },
                ..Default::default()
            },
            settle: crate::sim::settle::SettleOptions {
                duration: self.settle_seconds,
                rate: self.rate,
            },
            pose,
            run_settle: true,
            reach: (!self.no_reach).then_some(crate::sim::reach::ReachOptions {
                seconds: self.reach_seconds,
            }),
        })
    }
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
    /// Largest surface displacement between two sweep samples (asset units).
    #[arg(long, value_name = "LEN")]
    pub step: Option<f64>,
    /// Stop limits at the first contact deeper than this; grazes keep their
    /// limits; 0 stops at every contact [default: 0.01 × the moving part's
    /// bounding-box diagonal].
    #[arg(long, value_name = "LEN")]
    pub graze: Option<f64>,
    /// Report each contact's depth profile (`penetration` in the JSON, the
    /// depth column and plots) to the end of its search; without it a
    /// contact is measured only as far as its class needs.
    #[arg(long)]
    pub depth: bool,
    /// Do not test adjacent links against each other (see `check --help`).
    #[arg(long)]
    pub skip_adjacent: bool,
    /// Snap axes and pivots to the geometry first (as `articheck snap`), then calibrate.
    #[arg(long)]
    pub snap: bool,
    /// Turn continuous joints that collide into revolute joints limited at the contacts.
    #[arg(long)]
    pub limit_continuous: bool,
    /// Also write computed `<inertial>` elements (from the collision geometry, at
    /// `--density`) for links whose own is missing or unusable; nothing else changes.
    #[arg(long)]
    pub inertia: bool,
    /// With --inertia: write only the inertials; no sweep, every limit (and every
    /// other byte) stays as it was.
    #[arg(
        long,
        requires = "inertia",
        conflicts_with_all = [
            "margin", "tolerance", "step", "graze", "depth", "skip_adjacent", "snap",
            "limit_continuous",
        ]
    )]
    pub no_limits: bool,
    /// Density (kg/m³) for `--inertia`.
    #[arg(long, default_value_t = crate::sim::inertial::DEFAULT_DENSITY)]
    pub density: f64,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

#[derive(clap::Args, Debug)]
pub struct SnapArgs {
    pub urdf: PathBuf,
    /// Where to write the snapped URDF.
    #[arg(short, long, required_unless_present = "in_place")]
    pub output: Option<PathBuf>,
    /// Overwrite the input file.
    #[arg(long)]
    pub in_place: bool,
    /// View direction for the representative normal (Sketch2Arti's variant):
    /// the mean of the normals facing X,Y,Z instead of the view-free scatter.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_point)]
    pub view: Option<[f32; 3]>,
    /// Skip the sweep before and after that drops snaps making a contact come earlier.
    #[arg(long)]
    pub no_verify: bool,
    #[arg(long = "package", value_parser = parse_package)]
    pub packages: Vec<(String, PathBuf)>,
}

#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// Predicted URDF (or directory of URDFs).
    pub pred: PathBuf,
    /// Ground-truth URDF (or directory, paired with PRED by relative path).
    pub gt: PathBuf,
    #[arg(long, value_enum, default_value_t = CompareFormat::Text)]
    pub format: CompareFormat,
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
pub enum CompareFormat {
    Text,
    Json,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
    /// JUnit XML (GitLab, Jenkins): a testsuite per asset, a testcase per rule.
    Junit,
    /// SARIF 2.1.0 (GitHub code scanning).
    Sarif,
}

impl Format {
    fn batch(self) -> crate::batch::output::Format {
        use crate::batch::output::Format as F;
        match self {
            Format::Text => F::Text,
            Format::Json => F::Json,
            Format::Junit => F::Junit,
            Format::Sarif => F::Sarif,
        }
    }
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
        Command::Snap(args) => snap(args),
        Command::Render(args) => render(args),
        Command::ExportGltf(args) => export_gltf(args),
        Command::Compare(args) => compare(args),
        Command::Gen {
            kind,
            out,
            seed,
            list,
            links,
        } => gen_scenarios(kind.as_deref(), out, seed, list, links),
        Command::Merge(args) => merge(args),
        Command::Simulate(args) => simulate(args),
        Command::Completions { shell } => {
            let mut cmd = <Cli as clap::CommandFactory>::command();
            clap_complete::generate(shell, &mut cmd, "articheck", &mut std::io::stdout());
            EXIT_PASS
        }
    }
}

/// `check --report DIR`: every asset checked in order with its loaded model kept for
/// the pictures, then the HTML pages, then the usual text or JSON on stdout.
fn check_with_html_report(
    args: &CheckArgs,
    files: &[PathBuf],
    options: &CheckOptions,
    dir: &std::path::Path,
) -> i32 {
    let reports = match report::html::check_batch(files, options, dir) {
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
    };
    let rendered = match args.format {
        Format::Json | Format::Junit | Format::Sarif => report::json::render(&reports),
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
                .filter(|r| !args.quiet || r.status != crate::report::Status::Pass)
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
    if reports
        .iter()
        .any(|r| r.status != crate::report::Status::Pass)
    {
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

fn use_color() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()) && std::io::stdout().is_terminal()
}

fn check(args: CheckArgs) -> i32 {
    use crate::batch::{drive, isolate, jsonl, listing, output, progress::Progress, runner};
    let mut paths = args.paths.clone();
    if let Some(list) = &args.from_list {
        match listing::read_list(list) {
            Ok(p) => paths.extend(p),
            Err(e) => {
                eprintln!("articheck: {e}");
                return EXIT_USAGE;
            }
        }
    }
    let mut items = match listing::collect(&paths) {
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
    if let Some(shard) = args.shard {
        items.retain(|i| shard.contains(&i.key));
    }
    if args.jobs == Some(0) {
        eprintln!("articheck: --jobs must be at least 1");
        return EXIT_USAGE;
    }
    let timeout = match args.timeout {
        None => None,
        Some(t) if t > 0.0 && t.is_finite() => Some(std::time::Duration::from_secs_f64(t)),
        Some(t) => {
            eprintln!("articheck: --timeout must be a positive number of seconds, got {t}");
            return EXIT_USAGE;
        }
    };
    if !lengths_are_positive(&[("--tolerance", args.tolerance), ("--step", args.step)])
        || !graze_is_valid(args.graze)
    {
        return EXIT_USAGE;
    }
    // Dynamics flags that would change something, given without `--simulate`.
    let unused_sim_flags = args.sim.changed();
    let check_options = CheckOptions {
        load: LoadOptions {
            packages: PackageMap::from_env(args.packages.clone()),
            sandbox: args.sandbox,
            asset_root: args.asset_root.clone(),
            limits: crate::model::Limits {
                max_links: args.max_links,
                max_triangles: args.max_triangles,
            },
        },
        gate: Gate {
            fail_at: if args.deny == Some(Deny::Warnings) {
                Severity::Warning
            } else {
                Severity::Error
            },
        },
        snap: crate::snap::SnapOptions {
            view: args.view.map(|v| glam::Vec3::from_array(v).as_dvec3()),
            ..Default::default()
        },
        sweep: (!args.no_sweep).then(|| crate::sweep::SweepOptions {
            tolerance: args.tolerance,
            step: args.step,
            skip_adjacent: args.skip_adjacent,
            graze: args.graze,
            depth: args.depth,
            certify: args.certify,
            ..Default::default()
        }),
        simulate: match args.simulate.then(|| args.sim.options(Vec::new())) {
            None if !unused_sim_flags.is_empty() => {
                let flags = unused_sim_flags;
                let verb = if flags.len() == 1 { "acts" } else { "act" };
                eprintln!(
                    "articheck: {} {verb} on the dynamics stage only\n  hint: add --simulate",
                    flags.join(", ")
                );
                return EXIT_USAGE;
            }
            None => None,
            Some(Ok(o)) => Some(o),
            Some(Err(e)) => {
                eprintln!("articheck: {e}");
                return EXIT_USAGE;
            }
        },
    };
    if let Some(dir) = &args.report {
        let files: Vec<PathBuf> = items.into_iter().map(|i| i.path).collect();
        return check_with_html_report(&args, &files, &check_options, dir);
    }
    let mut options = runner::BatchOptions::new(check_options);
    if let Some(j) = args.jobs {
        options.jobs = j;
    }
    options.timeout = timeout;
    let mut writer = None;
    if let Some(path) = &args.jsonl {
        if args.resume && path.exists() {
            match jsonl::read(path) {
                Ok((records, _)) => {
                    options.prior = records
                        .into_iter()
                        .map(|r| {
                            let key = crate::batch::runner::resume_key(Path::new(&r.view.asset));
                            (key, r)
                        })
                        .collect();
                }
                Err(e) => {
                    eprintln!("articheck: cannot read {}: {e}", path.display());
                    return EXIT_USAGE;
                }
            }
        }
        match jsonl::Writer::open(path, args.resume) {
            Ok(w) => writer = Some(w),
            Err(e) => {
                eprintln!("articheck: cannot write {}: {e}", path.display());
                return EXIT_USAGE;
            }
        }
    }
    let text = output::TextOptions {
        style: report::text::Style {
            color: args.output.is_none() && use_color(),
            snippets: true,
        },
        only_failures: args.quiet,
    };
    let progress = if items.len() > 1 || args.quiet {
        Progress::auto(items.len(), args.quiet)
    } else {
        Progress::Silent
    };
    let checker = isolate::default_checker();
    let started = std::time::Instant::now();
    let result = match &args.output {
        Some(p) => output::AtomicFile::create(p).and_then(|f| {
            let outs = drive::Outputs {
                format: args.format.batch(),
                text,
                report: f,
                jsonl: writer.as_mut(),
                progress: &progress,
            };
            let (summary, f) = drive::drive(&items, &options, &checker, outs)?;
            f.commit()?;
            Ok(summary)
        }),
        None => {
            let outs = drive::Outputs {
                format: args.format.batch(),
                text,
                report: std::io::stdout().lock(),
                jsonl: writer.as_mut(),
                progress: &progress,
            };
            drive::drive(&items, &options, &checker, outs).map(|(s, _)| s)
        }
    };
    let summary = match result {
        Ok(s) => s,
        Err(e) => {
            eprintln!("articheck: cannot write the report: {e}");
            return EXIT_USAGE;
        }
    };
    if args.format != Format::Text || args.output.is_some() {
        if !args.quiet || summary.failures() > 0 {
            eprint!("{}", summary.table(started.elapsed().as_secs_f64()));
        }
    } else if !args.quiet && items.len() > 1 {
        let secs = started.elapsed().as_secs_f64();
        eprintln!(
            "{:.1} s, {:.0} assets/min",
            secs,
            (summary.assets - summary.resumed) as f64 / secs.max(1e-9) * 60.0
        );
    }
    if summary.failures() > 0 {
        EXIT_FAIL
    } else {
        EXIT_PASS
    }
}

fn merge(args: MergeArgs) -> i32 {
    use crate::batch::{merge, output};
    let (records, bad) = match merge::merge(&args.inputs) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("articheck: {e}");
            return EXIT_USAGE;
        }
    };
    if bad > 0 {
        eprintln!("articheck: skipped {bad} unreadable line(s)");
    }
    let result = match &args.output {
        Some(p) => output::AtomicFile::create(p).and_then(|f| {
            let (summary, f) = render_merged(&records, args.format, f)?;
            f.commit()?;
            Ok(summary)
        }),
        None => render_merged(&records, args.format, std::io::stdout().lock()).map(|(s, _)| s),
    };
    match result {
        Ok(s) if s.failures() > 0 => EXIT_FAIL,
        Ok(_) => EXIT_PASS,
        Err(e) => {
            eprintln!("articheck: cannot write the report: {e}");
            EXIT_USAGE
        }
    }
}

fn render_merged<W: Write>(
    records: &[crate::batch::record::Record],
    format: Format,
    out: W,
) -> std::io::Result<(crate::batch::summary::Summary, W)> {
    let mut w = out;
    let summary = crate::batch::merge::render(records, format.batch(), &mut w)?;
    Ok((summary, w))
}

/// `-o OUT` or `--in-place`, never the input by accident.
fn output_path(urdf: &Path, output: &Option<PathBuf>, in_place: bool) -> Result<PathBuf, i32> {
    let out = match (output, in_place) {
        (Some(o), false) => o.clone(),
        (None, true) => urdf.to_path_buf(),
        _ => {
            eprintln!("articheck: give either -o OUT or --in-place");
            return Err(EXIT_USAGE);
        }
    };
    let same_file = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    if !in_place && same_file(urdf, &out) {
        eprintln!(
            "articheck: -o {} is the input file\n  hint: pass --in-place to overwrite it",
            out.display()
        );
        return Err(EXIT_USAGE);
    }
    Ok(out)
}

fn calibrate(args: CalibrateArgs) -> i32 {
    use crate::sweep::calibrate;
    if !(args.density.is_finite() && args.density > 0.0) {
        eprintln!(
            "articheck: --density must be a positive number, got {}",
            args.density
        );
        return EXIT_USAGE;
    }
    let out = match output_path(&args.urdf, &args.output, args.in_place) {
        Ok(o) => o,
        Err(code) => return code,
    };
    if !lengths_are_positive(&[("--tolerance", args.tolerance), ("--step", args.step)])
        || !graze_is_valid(args.graze)
    {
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
    if args.no_limits {
        let patched = match write_inertials(&args, &load, &text) {
            Ok(p) => p,
            Err(code) => return code,
        };
        if let Err(e) = crate::fsutil::write_atomic(&out, patched.as_bytes()) {
            eprintln!("articheck: cannot write {}: {e}", out.display());
            return EXIT_USAGE;
        }
        println!(
            "limits not calibrated (--no-limits); wrote {}",
            out.display()
        );
        return EXIT_PASS;
    }
    let mut text = text;
    if args.snap {
        let asset = crate::model::Asset::from_bytes(&args.urdf, text.as_bytes(), &load);
        let snapped = crate::snap::verify::snap_verified(
            &asset,
            &load,
            &crate::snap::SnapOptions::default(),
            &crate::sweep::SweepOptions {
                tolerance: args.tolerance,
                step: args.step,
                skip_adjacent: args.skip_adjacent,
                ..Default::default()
            },
        );
        match snapped.map(|v| (v.text, v.edits)) {
            Ok((snapped, edits)) => {
                for e in &edits {
                    println!("{}", crate::snap::write::describe(e));
                }
                println!("{} joint(s) snapped", edits.len());
                text = snapped;
            }
            Err(e) => {
                eprintln!("articheck: {}: {e}", args.urdf.display());
                return EXIT_FAIL;
            }
        }
    }
    let asset = crate::model::Asset::from_bytes(&args.urdf, text.as_bytes(), &load);
    let options = crate::sweep::SweepOptions {
        tolerance: args.tolerance,
        step: args.step,
        skip_adjacent: args.skip_adjacent,
        graze: args.graze,
        depth: args.depth,
        ..Default::default()
    };
    let calibrated =
        calibrate::calibrate_text(&asset, &text, &options, args.margin, args.limit_continuous);
    let (patched, edits, continuous) = match calibrated {
        Ok(c) => (c.text, c.edits, c.continuous),
        Err(e @ calibrate::CalibrateError::NothingToSweep) => {
            eprintln!(
                "articheck: {}: {e}\n  hint: `articheck check` explains why",
                args.urdf.display()
            );
            return EXIT_FAIL;
        }
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            return EXIT_FAIL;
        }
    };
    for e in &continuous {
        println!("{}", crate::sweep::limit_continuous::describe(e));
    }
    let mut patched = patched;
    if args.inertia {
        // From the calibrated text, so that snapped origins are those measured.
        match write_inertials(&args, &load, &patched) {
            Ok(text) => patched = text,
            Err(code) => return code,
        }
    }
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

/// `text` with computed `<inertial>` elements written (`calibrate --inertia`), each
/// one listed on stdout; the exit code on failure.
fn write_inertials(args: &CalibrateArgs, load: &LoadOptions, text: &str) -> Result<String, i32> {
    let asset = crate::model::Asset::from_bytes(&args.urdf, text.as_bytes(), load);
    match crate::sim::inertial::write_computed(&asset, text, args.density) {
        Ok((text, written)) => {
            for w in &written {
                println!(
                    "link `{}`: {} computed <inertial> ({:.6} kg at {} kg/m³)",
                    w.link,
                    if w.replaced {
                        "replaced by a"
                    } else {
                        "added a"
                    },
                    w.mass,
                    args.density
                );
            }
            println!("{} inertial(s) written", written.len());
            Ok(text)
        }
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            Err(EXIT_FAIL)
        }
    }
}

fn snap(args: SnapArgs) -> i32 {
    let out = match output_path(&args.urdf, &args.output, args.in_place) {
        Ok(o) => o,
        Err(code) => return code,
    };
    let asset = match load_for_output(&args.urdf, &args.packages) {
        Ok(a) => a,
        Err(code) => return code,
    };
    if asset.robot.is_none() {
        eprintln!(
            "articheck: {}: not a readable URDF\n  hint: `articheck check` explains why",
            args.urdf.display()
        );
        return EXIT_FAIL;
    }
    let options = crate::snap::SnapOptions {
        view: args.view.map(|v| glam::Vec3::from_array(v).as_dvec3()),
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let sweep_options = crate::sweep::SweepOptions::default();
    let result = if args.no_verify {
        crate::snap::snap_asset(&asset, &options).map(|(text, edits, alignments)| {
            crate::snap::verify::Verified {
                text,
                edits,
                alignments,
                verdicts: Vec::new(),
            }
        })
    } else {
        let load = LoadOptions {
            packages: PackageMap::from_env(args.packages.clone()),
            ..Default::default()
        };
        crate::snap::verify::snap_verified(&asset, &load, &options, &sweep_options)
    };
    let v = match result {
        Ok(v) => v,
        Err(e) => {
            eprintln!("articheck: {}: {e}", args.urdf.display());
            return EXIT_FAIL;
        }
    };
    let elapsed = t0.elapsed().as_secs_f64() * 1e3;
    for a in &v.alignments {
        println!("{}", crate::snap::describe_alignment(a));
    }
    for verdict in &v.verdicts {
        println!("{}", crate::snap::verify::describe(verdict));
    }
    for e in &v.edits {
        println!("{}", crate::snap::write::describe(e));
    }
    let (patched, edits) = (v.text, v.edits);
    if let Err(e) = crate::fsutil::write_atomic(&out, patched.as_bytes()) {
        eprintln!("articheck: cannot write {}: {e}", out.display());
        return EXIT_USAGE;
    }
    println!(
        "{} joint(s) snapped in {elapsed:.1} ms; wrote {}",
        edits.len(),
        out.display()
    );
    EXIT_PASS
}

fn simulate(args: SimulateArgs) -> i32 {
    let options = match args.sim.options(args.pose.clone()) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("articheck: {e}");
            return EXIT_USAGE;
        }
    };
    if !(args.duration.is_finite() && args.duration > 0.0) {
        eprintln!("articheck: --duration must be a positive number of seconds");
        return EXIT_USAGE;
    }
    let t_load = std::time::Instant::now();
    let a = match load_for_output(&args.urdf, &args.packages) {
        Ok(a) => a,
        Err(code) => return code,
    };
    let load = t_load.elapsed();
    let Some(kin) = a.kinematics.as_ref() else {
        eprintln!(
            "articheck: {}: no kinematic tree to simulate\n  hint: `articheck check` explains why",
            args.urdf.display()
        );
        return EXIT_FAIL;
    };
    let unknown: Vec<&str> = args
        .pose
        .iter()
        .chain(&args.release)
        .map(|(n, _)| n.as_str())
        .filter(|n| kin.joint(n).is_none())
        .collect();
    if !unknown.is_empty() {
        eprintln!("articheck: no joint named {}", unknown.join(", "));
        return EXIT_USAGE;
    }
    let t_checks = std::time::Instant::now();
    let mut diagnostics = crate::checks::run_all(&a);
    let checks = t_checks.elapsed();
    let dynamics = crate::sim::simulate(&a, &options, None);
    if let Some(d) = &dynamics {
        diagnostics.extend(crate::sim::rules::diagnostics(&a, d));
    }
    let ms = crate::pipeline::ms;
    let timing = crate::report::Timing {
        load: ms(load),
        checks: ms(checks),
        sweep: 0.0,
        total: ms(t_load.elapsed()),
    };
    let mut report = crate::report::AssetReport::new(&a, diagnostics, Gate::default(), timing);
    report.dynamics = dynamics;
    if !args.release.is_empty() {
        let mut start = options.pose.clone();
        start.extend(args.release.iter().cloned());
        let Some((mut model, _)) =
            crate::sim::build_at(&a, options.density, &start, &options.build)
        else {
            return EXIT_FAIL;
        };
        let released: Vec<usize> = args
            .release
            .iter()
            .map(|(n, _)| kin.joint_index[n])
            .collect();
        let trace = crate::sim::run::release(
            &mut model,
            &released,
            args.free,
            args.duration,
            options.settle.rate,
        );
        if let Some(path) = &args.trace {
            if let Err(e) = crate::fsutil::write_atomic(path, trace.to_csv().as_bytes()) {
                eprintln!("articheck: cannot write {}: {e}", path.display());
                return EXIT_USAGE;
            }
            eprintln!("wrote {} ({} rows)", path.display(), trace.rows.len());
        }
    }
    let reports = vec![report];
    let text = match args.format {
        Format::Json => crate::report::json::render(&reports),
        _ => {
            let style = crate::report::text::Style {
                color: false,
                snippets: false,
            };
            let mut s = String::new();
            for r in &reports {
                s.push_str(&crate::report::text::render(r, style, &|_, _| None));
            }
            s
        }
    };
    if let Err(e) = emit(&text, args.output.as_ref()) {
        eprintln!("articheck: cannot write the report: {e}");
        return EXIT_USAGE;
    }
    if reports[0].status == crate::report::Status::Fail {
        EXIT_FAIL
    } else {
        EXIT_PASS
    }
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
        keep_points: false,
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
                CompareFormat::Json => {
                    serde_json::to_string_pretty(&batch::to_json(&b, &options)).unwrap_or_default()
                        + "\n"
                }
                CompareFormat::Text => batch::to_text(&b),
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
                    CompareFormat::Json => {
                        serde_json::to_string_pretty(&report::to_json(&c, &args.pred, &args.gt))
                            .unwrap_or_default()
                            + "\n"
                    }
                    CompareFormat::Text => report::to_text(&c, &args.pred, &args.gt),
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
            for r in rules::all_rules() {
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
        Some(c) => match rules::find_rule(c) {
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

fn gen_scenarios(
    kind: Option<&str>,
    out: Option<PathBuf>,
    seed: u64,
    list: bool,
    links: usize,
) -> i32 {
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
    match crate::scenario::generate_sized(kind, &out, seed, links) {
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

/// Says which length flag is not a positive finite number, if any.
/// `--graze` may be 0 (every contact counts), never negative or not finite.
fn graze_is_valid(graze: Option<f64>) -> bool {
    match graze {
        Some(g) if !(g >= 0.0 && g.is_finite()) => {
            eprintln!("articheck: --graze must be a length >= 0 in asset units, got {g}");
            false
        }
        _ => true,
    }
}

fn lengths_are_positive(flags: &[(&str, Option<f64>)]) -> bool {
    for (flag, value) in flags {
        if let Some(v) = value.filter(|v| !(*v > 0.0 && v.is_finite())) {
            eprintln!("articheck: {flag} must be a positive length in asset units, got {v}");
            return false;
        }
    }
    true
}
