//! Command-line entry points of `sablier analyze`, `sablier voronoi` and `sablier plot`: clap argument structs and
//! `run_*` functions that the main binary calls. They only read files, call the analysis and plotting modules and
//! write CSV/PNG/SVG; all the physics is in the sibling modules.

use super::profile::Profile;
use super::summary::{analyze_snapshot, AnalyzeOptions, SnapshotSummary, VerticalCylinder};
use super::voronoi::{compute_cells, Container};
use super::{checks, AnalysisError};
use crate::formats::dump_text::{DumpReader, PrintTable, Snapshot};
use crate::plotting::{self, HistogramFigure, LineFigure, MapFigure, Series};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `sablier analyze DUMP... [--out DIR]`: per snapshot z_g, Φ(z), bulk ⟨Φ⟩, free surface (and Φ(r) in a cylinder).
#[derive(clap::Args, Debug, Clone, PartialEq)]
pub struct AnalyzeArgs {
    /// Dump files (LAMMPS text dumps, optionally gzipped), in any order: snapshots are sorted by step.
    #[arg(required = true)]
    pub dumps: Vec<PathBuf>,
    /// Output directory (created if needed).
    #[arg(long, default_value = "analysis")]
    pub out: PathBuf,
    /// Bin width of the profiles, in mean grain diameters d.
    #[arg(long, default_value_t = 0.05)]
    pub bin: f64,
    /// Atom types analysed as grains (comma separated).
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub types: Vec<i64>,
    /// The bulk window starts this many d above the base.
    #[arg(long, default_value_t = 3.0)]
    pub above_base: f64,
    /// The bulk window ends this many d below the free surface.
    #[arg(long, default_value_t = 3.0)]
    pub below_surface: f64,
    /// Height of the base (default: the lowest grain bottom, min(z - r)).
    #[arg(long, allow_hyphen_values = true)]
    pub base: Option<f64>,
    /// Horizontal cross-section (default: πR² with --cylinder, else the box's Lx·Ly).
    #[arg(long)]
    pub area: Option<f64>,
    /// Radius of a vertical cylinder wall (box units): sets the area and adds Φ(r) profiles.
    #[arg(long)]
    pub cylinder: Option<f64>,
    /// Axis of the cylinder (x y).
    #[arg(long, num_args = 2, value_names = ["CX", "CY"], allow_hyphen_values = true)]
    pub centre: Option<Vec<f64>>,
    /// Steps per tap cycle: the `cycle` column is step / this (default: the snapshot's rank, 0 for the first).
    #[arg(long)]
    pub cycle_steps: Option<f64>,
    /// `fix print` files of kinetic energy per grain ("time ke" rows), written to kinetic*.csv.
    #[arg(long = "ke")]
    pub ke: Vec<PathBuf>,
    /// Column (0-based) of the kinetic energy in the --ke files; the time is column 0.
    #[arg(long, default_value_t = 1)]
    pub ke_column: usize,
    /// Time of one tap cycle, to turn the --ke time into a cycle number (10·T in the thesis).
    #[arg(long)]
    pub cycle_time: Option<f64>,
    /// Also draw the figures (PNG and SVG) into the output directory.
    #[arg(long)]
    pub plot: bool,
}

/// `sablier voronoi DUMP [--out FILE.csv] [--radical]`: per-grain cell volume, local Φ and face count.
#[derive(clap::Args, Debug, Clone, PartialEq)]
pub struct VoronoiArgs {
    pub dump: PathBuf,
    /// Output CSV (`id,volume,phi_local,faces,type,x,y,z`); with several snapshots, the step is added to the name.
    #[arg(long, default_value = "voronoi.csv")]
    pub out: PathBuf,
    /// Radical (Laguerre) cells from the `radius` column, for polydisperse packings.
    #[arg(long)]
    pub radical: bool,
    /// Radius of a vertical cylinder wall (box units), which clips the cells.
    #[arg(long)]
    pub cylinder: Option<f64>,
    #[arg(long, num_args = 2, value_names = ["CX", "CY"], allow_hyphen_values = true)]
    pub centre: Option<Vec<f64>>,
    /// Only this step (default: every complete snapshot of the file).
    #[arg(long)]
    pub step: Option<i64>,
    /// Types whose cells are reported and summarised (all atoms take part in the tessellation, as in LAMMPS).
    #[arg(long, value_delimiter = ',')]
    pub types: Vec<i64>,
    /// Height bins of the local-Φ distribution, in mean diameters d.
    #[arg(long, default_value_t = 1.0)]
    pub bin: f64,
    /// Also draw the local-Φ histogram and (x, z) map.
    #[arg(long)]
    pub plot: bool,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotKind {
    /// Φ(z) from profile_STEP.csv files (figures III-2, III-5, III-6, III-9).
    Profile,
    /// Φ(r) from profile_r_STEP.csv files.
    Radial,
    /// z_g against cycle from summary.csv files (III-3, III-7, III-10 with --normalize).
    Zg,
    /// ⟨Φ⟩ against cycle from summary.csv files (III-4, III-11; III-8 with --normalize).
    Phi,
    /// Kinetic energy per grain against cycle from kinetic.csv files (III-1).
    Ke,
    /// Histogram of local Φ from voronoi CSV files.
    Hist,
    /// Map of local Φ in the (x, z) plane from one voronoi CSV file.
    Map,
}

/// `sablier plot KIND INPUT... --out FIG.png`.
#[derive(clap::Args, Debug, Clone, PartialEq)]
pub struct PlotArgs {
    #[arg(value_enum)]
    pub kind: PlotKind,
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Figure file: `.png` or `.svg`.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write an SVG beside a PNG.
    #[arg(long)]
    pub svg: bool,
    /// Legend labels, one per input (comma separated; default the file names).
    #[arg(long, value_delimiter = ',')]
    pub labels: Vec<String>,
    #[arg(long)]
    pub log_x: bool,
    #[arg(long)]
    pub log_y: bool,
    /// Divide each curve by its first value (z_g/z_0, ⟨Φ⟩/⟨Φ⟩_0).
    #[arg(long)]
    pub normalize: bool,
    #[arg(long)]
    pub title: Option<String>,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> AnalysisError + '_ {
    move |source| AnalysisError::Io { path: path.to_path_buf(), source }
}

fn write_file(path: &Path, text: &str) -> Result<(), AnalysisError> {
    std::fs::write(path, text).map_err(io_err(path))
}

fn cylinder_of(r: Option<f64>, centre: &Option<Vec<f64>>) -> Option<VerticalCylinder> {
    let c = centre.clone().unwrap_or_else(|| vec![0.0, 0.0]);
    r.map(|r| VerticalCylinder { cx: c[0], cy: c[1], r })
}

/// Reads every snapshot of every file, calling `f` on each; a snapshot cut off at the end of a file is reported
/// on stderr and skipped; any other error stops.
fn for_each_snapshot(
    files: &[PathBuf],
    mut f: impl FnMut(&Path, Snapshot) -> Result<(), AnalysisError>,
) -> Result<usize, AnalysisError> {
    let mut skipped = 0;
    for file in files {
        for snap in DumpReader::open(file)? {
            match snap {
                Ok(s) => f(file, s)?,
                Err(e) if e.is_truncation() => {
                    eprintln!("warning: {e}; skipped");
                    skipped += 1;
                }
                Err(e) => return Err(e.into()),
            }
        }
    }
    Ok(skipped)
}

fn profile_csv(p: &Profile, x: &str) -> String {
    let mut s = format!("{x},phi\n");
    for (k, phi) in p.phi.iter().enumerate() {
        let _ = writeln!(s, "{:.10},{:.10}", p.centre(k), phi);
    }
    s
}

/// Runs `sablier analyze`.
pub fn run_analyze(args: &AnalyzeArgs) -> Result<(), AnalysisError> {
    if !(args.bin > 0.0) {
        return Err(AnalysisError::Usage(format!("--bin must be positive, got {}", args.bin)));
    }
    let opt = AnalyzeOptions {
        types: args.types.clone(),
        bin: args.bin,
        above_base: args.above_base,
        below_surface: args.below_surface,
        base: args.base,
        area: args.area,
        cylinder: cylinder_of(args.cylinder, &args.centre),
    };
    let mut sums: Vec<SnapshotSummary> = Vec::new();
    for_each_snapshot(&args.dumps, |file, s| {
        sums.push(analyze_snapshot(&s, &opt, file)?);
        Ok(())
    })?;
    if sums.is_empty() {
        return Err(AnalysisError::Usage("no complete snapshot in the dump files".into()));
    }
    sums.sort_by_key(|s| s.step);
    let n0 = sums.len();
    sums.dedup_by_key(|s| s.step);
    if sums.len() < n0 {
        eprintln!("warning: {} snapshots repeat a step already read; the first one is kept", n0 - sums.len());
    }
    std::fs::create_dir_all(&args.out).map_err(io_err(&args.out))?;
    let cycles: Vec<f64> = sums
        .iter()
        .enumerate()
        .map(|(k, s)| args.cycle_steps.map_or(k as f64, |c| s.step as f64 / c))
        .collect();
    let mut csv = format!("{},cycle\n", SnapshotSummary::CSV_HEADER);
    for (s, c) in sums.iter().zip(&cycles) {
        let _ = writeln!(csv, "{},{}", s.csv_row(), c);
        write_file(&args.out.join(format!("profile_{}.csv", s.step)), &profile_csv(&s.profile, "z"))?;
        if let Some(r) = &s.radial {
            write_file(&args.out.join(format!("profile_r_{}.csv", s.step)), &profile_csv(r, "r"))?;
        }
        if s.phi_mean.is_nan() {
            eprintln!(
                "warning: step {}: the bulk window [{:.4}, {:.4}] is empty (packing too thin for the margins); phi_mean is NaN",
                s.step, s.window.0, s.window.1
            );
        }
    }
    write_file(&args.out.join("summary.csv"), &csv)?;
    let mut ke_series = Vec::new();
    for (k, f) in args.ke.iter().enumerate() {
        let mut t = PrintTable::read(f)?;
        t.dedup_run_boundaries();
        let (time, ke) = (t.column(0), t.column(args.ke_column));
        // `fix print ... append` keeps adding to one file: a deck run twice (or resumed from an early restart)
        // starts its times again, and drawn as one series the curve went back to cycle 0. Each place where the
        // time goes back starts a new run; they are numbered in the CSV and drawn apart.
        let mut run = vec![0usize; time.len()];
        for i in 1..time.len() {
            run[i] = run[i - 1] + (time[i] < time[i - 1]) as usize;
        }
        let runs = run.last().map_or(0, |r| r + 1);
        if runs > 1 {
            let i = (1..time.len()).find(|&i| run[i] > 0).unwrap_or(0);
            eprintln!(
                "warning: {}:{}: the time goes back from {} to {}: this file holds {runs} runs appended one after another (fix print ... append); column `run` numbers them and each is drawn as its own line",
                f.display(), t.lines[i], time[i - 1], time[i]
            );
        }
        let mut s = String::from("time,ke,cycle,segment,run\n");
        let cyc: Vec<f64> = time.iter().map(|x| args.cycle_time.map_or(f64::NAN, |c| x / c)).collect();
        for i in 0..time.len() {
            let _ = writeln!(s, "{},{},{},{},{}", time[i], ke[i], cyc[i], t.segment[i], run[i]);
        }
        let name = if args.ke.len() == 1 { "kinetic.csv".to_string() } else { format!("kinetic_{k}.csv") };
        write_file(&args.out.join(name), &s)?;
        let x = if args.cycle_time.is_some() { cyc } else { time };
        for r in 0..runs {
            let pick = |v: &[f64]| v.iter().zip(&run).filter(|(_, &q)| q == r).map(|(a, _)| *a).collect::<Vec<f64>>();
            let label = if runs > 1 { format!("{} (run {})", file_label(f), r + 1) } else { file_label(f) };
            ke_series.push(Series { label, x: pick(&x), y: pick(&ke) });
        }
    }
    let first = &sums[0];
    let last = &sums[sums.len() - 1];
    println!(
        "{} snapshots (steps {}..{}), {} grains: z_g {:.6} -> {:.6}, <phi> {:.6} -> {:.6}, free surface {:.6} -> {:.6}",
        sums.len(), first.step, last.step, last.grains, first.zg, last.zg, first.phi_mean, last.phi_mean, first.z_free, last.z_free
    );
    let two_d = last.two_d;
    if two_d {
        println!("2-d dump (every atom at one z, z periodic): heights are along y, phi is the disks' area fraction");
    }
    if sums.iter().any(|s| s.two_d != two_d) {
        eprintln!("warning: the dumps mix 2-d and 3-d snapshots; each was analysed as what it is");
    }
    if args.plot {
        let x_label = if args.cycle_steps.is_some() { "cycles" } else { "snapshot" };
        let d = last.d_mean;
        let mut profiles = vec![profile_series(&first.profile, d, &format!("step {}", first.step))];
        if sums.len() > 1 {
            profiles.push(profile_series(&last.profile, d, &format!("step {}", last.step)));
        }
        both(&args.out.join("phi_z.png"), |p| {
            let (title, x_label) = if two_d { ("Φ(y), area fraction", "y / d") } else { ("Φ(z)", "z / d") };
            plotting::draw_lines(&LineFigure { title: title.into(), x_label: x_label.into(), y_label: "Φ".into(), series: profiles.clone(), ..Default::default() }, p)
        })?;
        let whole_x = cycles.iter().all(|c| c.fract() == 0.0);
        let zg: Vec<f64> = sums.iter().map(|s| s.zg / first.zg).collect();
        both(&args.out.join("zg.png"), |p| {
            plotting::draw_lines(&LineFigure { title: "barycentre".into(), x_label: x_label.into(), y_label: "z_g / z_0".into(), markers: true, whole_x, series: vec![Series { label: String::new(), x: cycles.clone(), y: zg.clone() }], ..Default::default() }, p)
        })?;
        let phi: Vec<f64> = sums.iter().map(|s| s.phi_mean).collect();
        if phi.iter().any(|p| p.is_finite()) {
            both(&args.out.join("phi_mean.png"), |p| {
                plotting::draw_lines(&LineFigure { title: if two_d { "bulk area fraction".into() } else { "bulk volume fraction".into() }, x_label: x_label.into(), y_label: "<Φ>".into(), markers: true, whole_x, series: vec![Series { label: String::new(), x: cycles.clone(), y: phi.clone() }], ..Default::default() }, p)
            })?;
        } else {
            // Already warned per snapshot above; the other figures are still worth drawing.
            eprintln!("warning: no snapshot has a bulk window, so phi_mean.png is not drawn");
        }
        if let (Some(r0), Some(r1)) = (&first.radial, &last.radial) {
            let mut s = vec![profile_series(r0, d, &format!("step {}", first.step))];
            if sums.len() > 1 {
                s.push(profile_series(r1, d, &format!("step {}", last.step)));
            }
            both(&args.out.join("phi_r.png"), |p| {
                plotting::draw_lines(&LineFigure { title: "Φ(r) in the bulk window".into(), x_label: "r / d".into(), y_label: "Φ".into(), series: s.clone(), ..Default::default() }, p)
            })?;
        }
        if !ke_series.is_empty() {
            let x_label = if args.cycle_time.is_some() { "cycles" } else { "time" };
            both(&args.out.join("ke.png"), |p| {
                plotting::draw_lines(&LineFigure { title: "kinetic energy per grain".into(), x_label: x_label.into(), y_label: "<E_c>".into(), log_y: true, series: ke_series.clone(), ..Default::default() }, p)
            })?;
        }
    }
    Ok(())
}

/// Draws a figure to `png` and to the same name with `.svg`.
fn both(png: &Path, draw: impl Fn(&Path) -> Result<(), plotting::PlotError>) -> Result<(), AnalysisError> {
    let plot_err = |e: plotting::PlotError| AnalysisError::Plot { path: e.path, message: e.message };
    draw(png).map_err(plot_err)?;
    draw(&png.with_extension("svg")).map_err(plot_err)
}

fn profile_series(p: &Profile, d: f64, label: &str) -> Series {
    Series { label: label.into(), x: (0..p.phi.len()).map(|k| p.centre(k) / d).collect(), y: p.phi.clone() }
}

fn file_label(p: &Path) -> String {
    p.file_name().map_or_else(|| p.display().to_string(), |f| f.to_string_lossy().into_owned())
}

/// Per-grain Voronoi results of one snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct VoronoiRows {
    pub step: i64,
    pub id: Vec<f64>,
    pub typ: Vec<f64>,
    pub pos: Vec<[f64; 3]>,
    pub radius: Vec<f64>,
    pub volume: Vec<f64>,
    pub faces: Vec<u32>,
    pub container_volume: f64,
}

/// Tessellates one snapshot: the container from the box (periodic axes from the `p` letters, box faces as walls
/// on the others) and the optional cylinder.
pub fn voronoi_of_snapshot(
    s: &Snapshot,
    radical: bool,
    cylinder: Option<VerticalCylinder>,
    file: &Path,
) -> Result<VoronoiRows, AnalysisError> {
    let input = |message: String| AnalysisError::Input { file: file.to_path_buf(), message };
    super::checks::snapshot(s, file)?;
    let pos = s.positions().map_err(input)?;
    let radius: Vec<f64> = match (s.column("radius"), s.column("diameter")) {
        (Some(r), _) => r.to_vec(),
        (None, Some(d)) => d.iter().map(|d| 0.5 * d).collect(),
        _ => return Err(input(format!("step {}: no `radius` column, needed for the local volume fraction", s.step))),
    };
    let mut c = Container::new(s.lo, s.hi, [s.periodic(0), s.periodic(1), s.periodic(2)]);
    c.cylinder = cylinder;
    let cells = compute_cells(&pos, radical.then_some(radius.as_slice()), &c)?;
    // Cells tile the container and each holds its own site: an empty, negative or non-finite volume, or a sum that
    // misses the container, means the coordinates outran f64 (a 1e15 box around unit spheres; two atoms at one
    // point) and the results would be noise.
    let total: f64 = cells.iter().map(|c| c.volume).sum();
    let bad = cells.iter().position(|c| !(c.volume.is_finite() && c.volume > 0.0));
    let missed = cylinder.is_none() && !((total - c.volume()).abs() <= 1e-6 * c.volume());
    if let Some(i) = bad {
        return Err(input(format!("step {}: atom row {}: its Voronoi cell has volume {} (two atoms at one point, or coordinates beyond what f64 resolves at this box size)", s.step, i + 1, cells[i].volume)));
    }
    if missed {
        return Err(input(format!("step {}: the Voronoi cells add up to {total:e}, the container is {:e}: the coordinates are beyond what f64 resolves at this box size", s.step, c.volume())));
    }
    let n = s.natoms();
    Ok(VoronoiRows {
        step: s.step,
        id: s.column("id").map_or_else(|| (1..=n).map(|i| i as f64).collect(), |c| c.to_vec()),
        typ: s.column("type").map_or_else(|| vec![1.0; n], |c| c.to_vec()),
        pos,
        radius,
        volume: cells.iter().map(|c| c.volume).collect(),
        faces: cells.iter().map(|c| c.faces).collect(),
        container_volume: c.volume(),
    })
}

/// Runs `sablier voronoi`.
pub fn run_voronoi(args: &VoronoiArgs) -> Result<(), AnalysisError> {
    let cyl = cylinder_of(args.cylinder, &args.centre);
    let mut results = Vec::new();
    for_each_snapshot(std::slice::from_ref(&args.dump), |file, s| {
        if args.step.is_none_or(|st| st == s.step) {
            results.push(voronoi_of_snapshot(&s, args.radical, cyl, file)?);
        }
        Ok(())
    })?;
    if results.is_empty() {
        return Err(AnalysisError::Usage(match args.step {
            Some(st) => format!("{}: no complete snapshot of step {st}", args.dump.display()),
            None => format!("{}: no complete snapshot", args.dump.display()),
        }));
    }
    let many = results.len() > 1;
    for v in &results {
        let out = if many { with_suffix(&args.out, &format!(".{}", v.step)) } else { args.out.clone() };
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        }
        let r = voronoi_report(v, &args.types, args.bin, args.plot, &args.dump)?;
        write_file(&out, &r.cells_csv)?;
        println!("{}", r.summary);
        write_file(&with_suffix(&out, "_by_height"), &r.by_height_csv)?;
        write_file(&with_suffix(&out, "_hist"), &r.hist_csv)?;
        if let Some(map) = &r.map {
            let (zlo, zhi) = r.z_range;
            let thirds: Vec<(String, Vec<f64>)> = (0..3)
                .map(|t| {
                    let (a, b) = (zlo + (zhi - zlo) * t as f64 / 3.0, zlo + (zhi - zlo) * (t + 1) as f64 / 3.0);
                    let name = ["bottom third", "middle third", "top third"][t];
                    (name.to_string(), r.keep.iter().filter(|&&i| v.pos[i][2] >= a && v.pos[i][2] <= b).map(|&i| r.phi[i]).collect())
                })
                .collect();
            let fig = HistogramFigure { title: format!("local Φ, step {}", v.step), x_label: "V_sphere / V_cell".into(), bins: 40, range: None, samples: thirds };
            both(&with_suffix(&out, "_hist").with_extension("png"), |p| plotting::draw_histogram(&fig, p))?;
            both(&with_suffix(&out, "_map").with_extension("png"), |p| plotting::draw_map(map, p))?;
        }
    }
    Ok(())
}

/// What `sablier voronoi` writes and prints for one tessellated snapshot, before it touches a file (so the fuzz
/// target checks the same numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct VoronoiReport {
    /// The rows reported (of the `--types` asked, all when none).
    pub keep: Vec<usize>,
    /// Local Φ of every cell: the sphere's volume over its cell's.
    pub phi: Vec<f64>,
    pub cells_csv: String,
    /// The line printed on stdout.
    pub summary: String,
    pub by_height_csv: String,
    pub hist_csv: String,
    /// Lowest and highest centre of the rows reported.
    pub z_range: (f64, f64),
    /// The (x, z) map of local Φ, made when `map` is asked.
    pub map: Option<MapFigure>,
}

/// The tables of one tessellated snapshot: the cells of `types` (all when empty), the summary line, local Φ by
/// height in bins of `bin` mean diameters, the Φ histogram, and with `map` the (x, z) map.
pub fn voronoi_report(v: &VoronoiRows, types: &[i64], bin: f64, map: bool, file: &Path) -> Result<VoronoiReport, AnalysisError> {
    let keep: Vec<usize> = (0..v.id.len()).filter(|&i| types.is_empty() || types.contains(&(v.typ[i] as i64))).collect();
    let phi: Vec<f64> = (0..v.id.len()).map(|i| 4.0 / 3.0 * PI * v.radius[i].powi(3) / v.volume[i]).collect();
    let mut csv = String::from("id,volume,phi_local,faces,type,x,y,z\n");
    for &i in &keep {
        let _ = writeln!(
            csv,
            "{},{:.12e},{:.10},{},{},{},{},{}",
            v.id[i], v.volume[i], phi[i], v.faces[i], v.typ[i], v.pos[i][0], v.pos[i][1], v.pos[i][2]
        );
    }
    // Summary statistics, and the distribution of local Φ per height.
    let total: f64 = v.volume.iter().sum();
    let phis: Vec<f64> = keep.iter().map(|&i| phi[i]).filter(|p| p.is_finite()).collect();
    let (m, sd) = mean_std(&phis);
    let vs: f64 = keep.iter().map(|&i| 4.0 / 3.0 * PI * v.radius[i].powi(3)).sum();
    let vc: f64 = keep.iter().map(|&i| v.volume[i]).sum();
    let faces = keep.iter().map(|&i| v.faces[i] as f64).sum::<f64>() / keep.len().max(1) as f64;
    let summary = format!(
        "step {}: {} cells ({} reported), sum of volumes {:.12e} (container {:.12e}), local phi {:.6} ± {:.6}, \
         sum V_sphere / sum V_cell {:.6}, mean faces {:.3}",
        v.step, v.id.len(), keep.len(), total, v.container_volume, m, sd, vs / vc, faces
    );
    let d = 2.0 * keep.iter().map(|&i| v.radius[i]).sum::<f64>() / keep.len().max(1) as f64;
    let h = bin * d;
    let (zlo, zhi) = keep.iter().map(|&i| v.pos[i][2]).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| (a.min(z), b.max(z)));
    let nb = if h > 0.0 && zhi >= zlo {
        checks::bins(zhi - zlo, h, &format!("step {}: the by-height table from z = {} to {}", v.step, checks::g(zlo), checks::g(zhi)), &format!("--bin {bin} times the mean diameter {d}"), file)? + 1
    } else {
        0
    };
    let mut by = String::from("z_lo,z_hi,cells,phi_mean,phi_std,phi_cells\n");
    for b in 0..nb {
        let (a, bb) = (zlo + b as f64 * h, zlo + (b + 1) as f64 * h);
        let sel: Vec<usize> = keep.iter().copied().filter(|&i| v.pos[i][2] >= a && v.pos[i][2] < bb).collect();
        let p: Vec<f64> = sel.iter().map(|&i| phi[i]).collect();
        let (m, sd) = mean_std(&p);
        let vs: f64 = sel.iter().map(|&i| 4.0 / 3.0 * PI * v.radius[i].powi(3)).sum();
        let vc: f64 = sel.iter().map(|&i| v.volume[i]).sum();
        let _ = writeln!(by, "{a},{bb},{},{m},{sd},{}", sel.len(), vs / vc);
    }
    let bins = 50;
    let dens = plotting::density(&phis, 0.0, 1.0, bins);
    let mut hist = String::from("phi_lo,phi_hi,density\n");
    for (k, dv) in dens.iter().enumerate() {
        let _ = writeln!(hist, "{},{},{}", k as f64 / bins as f64, (k + 1) as f64 / bins as f64, dv);
    }
    let map = if map { Some(phi_map(v, &keep, d, &|i| phi[i], file)?) } else { None };
    Ok(VoronoiReport { keep, phi, cells_csv: csv, summary, by_height_csv: by, hist_csv: hist, z_range: (zlo, zhi), map })
}

/// Mean local Φ in (x, z) cells of side d.
fn phi_map(v: &VoronoiRows, keep: &[usize], d: f64, phi: &dyn Fn(usize) -> f64, file: &Path) -> Result<MapFigure, AnalysisError> {
    let (mut x0, mut x1, mut z0, mut z1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &i in keep {
        x0 = x0.min(v.pos[i][0]);
        x1 = x1.max(v.pos[i][0]);
        z0 = z0.min(v.pos[i][2]);
        z1 = z1.max(v.pos[i][2]);
    }
    let nx = checks::bins(x1 - x0, d, &format!("step {}: the Φ map across x from {} to {}", v.step, checks::g(x0), checks::g(x1)), "cells of one mean diameter", file)?;
    let nz = checks::bins(z1 - z0, d, &format!("step {}: the Φ map up z from {} to {}", v.step, checks::g(z0), checks::g(z1)), "cells of one mean diameter", file)?;
    checks::bins((nx * nz) as f64, 1.0, &format!("step {}: the Φ map of {nx} x {nz} cells", v.step), "cells of one mean diameter", file)?;
    let (mut sum, mut cnt) = (vec![0.0; nx * nz], vec![0usize; nx * nz]);
    for &i in keep {
        let ix = (((v.pos[i][0] - x0) / d) as usize).min(nx - 1);
        let iz = (((v.pos[i][2] - z0) / d) as usize).min(nz - 1);
        let p = phi(i);
        if p.is_finite() {
            sum[iz * nx + ix] += p;
            cnt[iz * nx + ix] += 1;
        }
    }
    Ok(MapFigure {
        title: format!("local Φ (mean over y), step {}", v.step),
        x_label: "x".into(),
        y_label: "z".into(),
        x: (x0, x0 + nx as f64 * d),
        y: (z0, z0 + nz as f64 * d),
        nx,
        ny: nz,
        values: sum.iter().zip(&cnt).map(|(s, c)| if *c > 0 { s / *c as f64 } else { f64::NAN }).collect(),
        scale: None,
    })
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
    (m, var.sqrt())
}

/// `dir/name.csv` + `_x` -> `dir/name_x.csv`.
fn with_suffix(p: &Path, suffix: &str) -> PathBuf {
    let stem = p.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = p.extension().map_or_else(|| "csv".to_string(), |e| e.to_string_lossy().into_owned());
    p.with_file_name(format!("{stem}{suffix}.{ext}"))
}

/// A CSV file with a header line, as columns of numbers.
struct Csv {
    names: Vec<String>,
    cols: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &Path) -> Result<Csv, AnalysisError> {
        let text = std::fs::read_to_string(path).map_err(io_err(path))?;
        let mut lines = text.lines();
        let names: Vec<String> = lines.next().unwrap_or("").split(',').map(|s| s.trim().to_string()).collect();
        let mut cols = vec![Vec::new(); names.len()];
        for (k, l) in lines.enumerate() {
            if l.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != names.len() {
                return Err(AnalysisError::Input { file: path.to_path_buf(), message: format!("line {}: {} fields, the header has {}", k + 2, f.len(), names.len()) });
            }
            for (c, w) in f.iter().enumerate() {
                let v = w.trim().parse::<f64>().map_err(|_| AnalysisError::Input {
                    file: path.to_path_buf(),
                    message: format!("line {}: `{w}` is not a number", k + 2),
                })?;
                cols[c].push(v);
            }
        }
        Ok(Csv { names, cols })
    }

    fn col(&self, name: &str, path: &Path) -> Result<&[f64], AnalysisError> {
        self.names.iter().position(|n| n == name).map(|i| self.cols[i].as_slice()).ok_or_else(|| AnalysisError::Input {
            file: path.to_path_buf(),
            message: format!("no column `{name}` (columns: {})", self.names.join(",")),
        })
    }
}

/// Runs `sablier plot`.
pub fn run_plot(args: &PlotArgs) -> Result<(), AnalysisError> {
    let label = |k: usize| args.labels.get(k).cloned().unwrap_or_else(|| file_label(&args.inputs[k]));
    let mut series = Vec::new();
    let (title, xl, yl, default_log_y) = match args.kind {
        PlotKind::Profile => ("Φ(z)", "z", "Φ", false),
        PlotKind::Radial => ("Φ(r)", "r", "Φ", false),
        PlotKind::Zg => ("barycentre", "cycles", if args.normalize { "z_g / z_0" } else { "z_g" }, false),
        PlotKind::Phi => ("bulk volume fraction", "cycles", if args.normalize { "<Φ> / <Φ>_0" } else { "<Φ>" }, false),
        PlotKind::Ke => ("kinetic energy per grain", "cycles", "<E_c>", true),
        PlotKind::Hist => ("local volume fraction", "V_sphere / V_cell", "", false),
        PlotKind::Map => ("local Φ", "x", "z", false),
    };
    let title = args.title.clone().unwrap_or_else(|| title.to_string());
    for (k, f) in args.inputs.iter().enumerate() {
        if matches!(args.kind, PlotKind::Hist | PlotKind::Map) {
            break;
        }
        let c = Csv::read(f)?;
        let (x, mut y) = match args.kind {
            PlotKind::Profile => (c.col("z", f)?.to_vec(), c.col("phi", f)?.to_vec()),
            PlotKind::Radial => (c.col("r", f)?.to_vec(), c.col("phi", f)?.to_vec()),
            PlotKind::Zg => (c.col("cycle", f)?.to_vec(), c.col("zg", f)?.to_vec()),
            PlotKind::Phi => (c.col("cycle", f)?.to_vec(), c.col("phi_mean", f)?.to_vec()),
            PlotKind::Ke => {
                let cyc = c.col("cycle", f)?;
                let x = if cyc.iter().all(|v| v.is_nan()) { c.col("time", f)? } else { cyc };
                (x.to_vec(), c.col("ke", f)?.to_vec())
            }
            PlotKind::Hist | PlotKind::Map => unreachable!("handled above"),
        };
        if args.normalize {
            if let Some(y0) = y.iter().copied().find(|v| v.is_finite() && *v != 0.0) {
                y.iter_mut().for_each(|v| *v /= y0);
            }
        }
        series.push(Series { label: label(k), x, y });
    }
    let draw = |path: &Path| -> Result<(), AnalysisError> {
        let plot_err = |e: plotting::PlotError| AnalysisError::Plot { path: e.path, message: e.message };
        match args.kind {
            PlotKind::Hist => {
                let mut samples = Vec::new();
                for (k, f) in args.inputs.iter().enumerate() {
                    let c = Csv::read(f)?;
                    samples.push((label(k), c.col("phi_local", f)?.to_vec()));
                }
                plotting::draw_histogram(&HistogramFigure { title: title.clone(), x_label: xl.into(), bins: 40, range: None, samples }, path).map_err(plot_err)
            }
            PlotKind::Map => {
                let f = &args.inputs[0];
                let c = Csv::read(f)?;
                let (x, z, p) = (c.col("x", f)?, c.col("z", f)?, c.col("phi_local", f)?);
                let v = VoronoiRows {
                    step: 0,
                    id: vec![0.0; x.len()],
                    typ: vec![1.0; x.len()],
                    pos: x.iter().zip(z).map(|(x, z)| [*x, 0.0, *z]).collect(),
                    radius: vec![],
                    volume: vec![],
                    faces: vec![],
                    container_volume: 0.0,
                };
                let keep: Vec<usize> = (0..x.len()).collect();
                // Cells of about one grain diameter: from the mean spacing of the grains in (x, z).
                let d = ((x.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - x.iter().cloned().fold(f64::INFINITY, f64::min))
                    * (z.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - z.iter().cloned().fold(f64::INFINITY, f64::min))
                    / (x.len() as f64).max(1.0))
                .sqrt()
                .max(f64::MIN_POSITIVE)
                    * 3.0;
                let mut m = phi_map(&v, &keep, d, &|i| p[i], f)?;
                m.title = title.clone();
                plotting::draw_map(&m, path).map_err(plot_err)
            }
            _ => {
                let fig = LineFigure {
                    title: title.clone(),
                    x_label: xl.into(),
                    y_label: yl.into(),
                    log_x: args.log_x,
                    log_y: args.log_y || default_log_y,
                    markers: matches!(args.kind, PlotKind::Zg | PlotKind::Phi),
                    series: series.clone(),
                    ..Default::default()
                };
                plotting::draw_lines(&fig, path).map_err(plot_err)
            }
        }
    };
    draw(&args.out)?;
    if args.svg && !args.out.extension().is_some_and(|e| e == "svg") {
        draw(&args.out.with_extension("svg"))?;
    }
    Ok(())
}
