//! `sablier compare --run DECK`: the deck run three times, each in its own folder that mirrors the
//! current directory (symlinks, so the deck's relative paths resolve as they would here): by `lmp`,
//! by sablier, and by `lmp` with another neighbor skin (same physics, other summation order: LAMMPS's
//! own envelope). Variable overrides are written into the deck copy, since `lmp` cannot override an
//! equal-style variable. Then our deviation from `lmp` is reported against the envelope, step by step.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde::Serialize;

use super::series::{self, CompareError, SnapshotDeviation};
use super::CompareArgs;
use crate::interpreter::{Interpreter, Options};
use crate::outputs::console::Console;

/// One program's run.
#[derive(Clone, Debug, Serialize)]
pub struct RunRecord {
    pub name: String,
    pub folder: String,
    pub wall_seconds: f64,
    pub ok: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct StepRow {
    pub step: i64,
    /// sablier against lmp.
    pub ours: SnapshotDeviation,
    /// lmp with the other skin against lmp.
    pub envelope: SnapshotDeviation,
    /// ours.max / envelope.max (infinite when LAMMPS agrees with itself exactly and we do not).
    pub ratio: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    pub deck: String,
    pub dump: String,
    pub skin: f64,
    pub alt_skin: f64,
    pub runs: Vec<RunRecord>,
    pub steps: Vec<StepRow>,
    pub worst_ratio: f64,
}

impl RunReport {
    pub fn text(&self) -> String {
        let g = |x: f64| crate::formats::cfmt::g(x, 3);
        let mut s = format!("deck {} (dumps {}), envelope: lmp with skin {} against skin {}\n", self.deck, self.dump, g(self.alt_skin), g(self.skin));
        for r in &self.runs {
            s += &format!("  {}: {} s{} in {}\n", r.name, g(r.wall_seconds), if r.ok { "" } else { " (exit status not 0)" }, r.folder);
        }
        s += "# step  sablier-lmp max  median  dz_g | lmp-lmp max  median  dz_g | ratio of max\n";
        for r in &self.steps {
            s += &format!(
                "{} {} {} {} | {} {} {} | {}\n",
                r.step,
                g(r.ours.max),
                g(r.ours.median),
                g(r.ours.barycentre[2]),
                g(r.envelope.max),
                g(r.envelope.median),
                g(r.envelope.barycentre[2]),
                g(r.ratio)
            );
        }
        s += &format!("worst ratio (sablier's deviation over LAMMPS's own): {}\n", g(self.worst_ratio));
        s
    }
}

fn input(msg: impl Into<String>) -> CompareError {
    CompareError::Input(msg.into())
}

/// `-var` groups from `NAME=V1,V2`.
fn parse_vars(v: &[String]) -> Result<Vec<(String, Vec<String>)>, CompareError> {
    v.iter()
        .map(|s| s.split_once('=').map(|(n, vals)| (n.to_string(), vals.split(',').map(|x| x.to_string()).collect())).ok_or_else(|| input(format!("--var expects NAME=V1[,V2...], got `{}`", s))))
        .collect()
}

/// The deck text with `variable NAME STYLE ...` lines redefined (style kept) and, if given, every
/// `neighbor SKIN style` line's skin replaced.
pub fn rewrite_deck(text: &str, overrides: &[(String, String)], skin: Option<f64>) -> Result<String, CompareError> {
    let mut used = vec![false; overrides.len()];
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let mut replaced = None;
        if words.len() >= 3 && words[0] == "variable" {
            if let Some(k) = overrides.iter().position(|(n, _)| n == words[1]) {
                used[k] = true;
                replaced = Some(format!("variable {} {} {}", words[1], words[2], overrides[k].1));
            }
        }
        if let (Some(sk), true) = (skin, words.len() >= 3 && words[0] == "neighbor") {
            replaced = Some(format!("neighbor {:?} {}", sk, words[2..].join(" ")));
        }
        out += replaced.as_deref().unwrap_or(line);
        out.push('\n');
    }
    if let Some(k) = used.iter().position(|u| !u) {
        return Err(input(format!("--override {}: no `variable {} ...` line in the deck", overrides[k].0, overrides[k].0)));
    }
    Ok(out)
}

/// A folder whose entries are symlinks to the current directory's, plus the deck copy. Left out: `skip`
/// (the runs' own parent) and `outputs`, the top folder of the dumps, so each run writes its own.
fn mirror(folder: &Path, skip: &Path, outputs: &str, deck_name: &str, deck_text: &str) -> Result<(), CompareError> {
    let io = |e: std::io::Error| input(format!("{}: {}", folder.display(), e));
    if folder.exists() {
        std::fs::remove_dir_all(folder).map_err(io)?;
    }
    std::fs::create_dir_all(folder).map_err(io)?;
    let here = std::env::current_dir().map_err(io)?;
    let skip = std::fs::canonicalize(skip).unwrap_or_else(|_| skip.to_path_buf());
    for e in std::fs::read_dir(&here).map_err(io)?.flatten() {
        let p = e.path();
        if std::fs::canonicalize(&p).map(|c| c == skip).unwrap_or(false) || e.file_name() == deck_name || e.file_name() == outputs {
            continue;
        }
        #[cfg(unix)]
        std::os::unix::fs::symlink(&p, folder.join(e.file_name())).map_err(io)?;
    }
    std::fs::write(folder.join(deck_name), deck_text).map_err(io)?;
    Ok(())
}

fn launch(mut cmd: Command, folder: &Path, deck_name: &str, vars: &[(String, Vec<String>)], name: &str) -> Result<RunRecord, CompareError> {
    cmd.current_dir(folder).args(["-in", deck_name, "-log", "none", "-echo", "none", "-screen", "none"]);
    for (n, vals) in vars {
        cmd.arg("-var").arg(n).args(vals);
    }
    let t0 = Instant::now();
    let status = cmd.status().map_err(|e| input(format!("cannot start {}: {}", name, e)))?;
    Ok(RunRecord { name: name.into(), folder: folder.display().to_string(), wall_seconds: t0.elapsed().as_secs_f64(), ok: status.success() })
}

pub fn run_deck(deck: &Path, a: &CompareArgs) -> Result<RunReport, CompareError> {
    let overrides = crate::cli::parse_overrides(&a.overrides).map_err(input)?;
    let vars = parse_vars(&a.vars)?;
    let text = std::fs::read_to_string(deck).map_err(|e| input(format!("{}: {}", deck.display(), e)))?;
    let deck_name = deck.file_name().and_then(|n| n.to_str()).ok_or_else(|| input("the deck needs a file name"))?.to_string();
    // The plan (skin, dump files) from a check pass with the same variables.
    let mut it = Interpreter::new(Console::silent(), Options { vars: vars.clone(), overrides: overrides.clone(), check_only: true, universe: Default::default(), progress: false });
    it.run_file(deck).map_err(|e| input(format!("{}: {}", deck.display(), e)))?;
    let plan = it.plan.runs.first().ok_or_else(|| input("the deck has no `run`"))?;
    let skin = plan.skin;
    let alt_skin = a.alt_skin.unwrap_or(1.5 * skin);
    let dump = match &a.dump {
        Some(d) => d.clone(),
        None => plan.dump_files.first().cloned().ok_or_else(|| input("the deck writes no dump; give --dump"))?,
    };
    let base = rewrite_deck(&text, &overrides, None)?;
    let alt = rewrite_deck(&text, &overrides, Some(alt_skin))?;
    let folders: [(&str, PathBuf, &String); 3] = [("lmp", a.out.join("lmp"), &base), ("sablier", a.out.join("sablier"), &base), ("lmp-skin", a.out.join("lmp-skin"), &alt)];
    let mut runs = Vec::new();
    for (name, folder, deck_text) in &folders {
        let top = Path::new(&dump).components().next().and_then(|c| c.as_os_str().to_str()).unwrap_or_default().to_string();
        mirror(folder, &a.out, &top, &deck_name, deck_text)?;
        let cmd = if *name == "sablier" {
            let mut c = Command::new(std::env::current_exe().map_err(|e| input(e.to_string()))?);
            c.arg("--no-progress");
            if let Some(t) = a.threads {
                c.arg("--threads").arg(t.to_string());
            }
            c
        } else {
            Command::new("lmp")
        };
        runs.push(launch(cmd, folder, &deck_name, &vars, name)?);
    }
    let load = |k: usize| series::read_series(&folders[k].1.join(&dump));
    let (lmp, ours, env) = (load(0)?, load(1)?, load(2)?);
    let rows_ours = super::compare_series(&lmp, &ours, None, None)?;
    let rows_env = super::compare_series(&lmp, &env, None, None)?;
    let mut steps = Vec::new();
    for o in rows_ours {
        if let Some(e) = rows_env.iter().find(|e| e.step_a == o.step_a) {
            let ratio = if e.max > 0.0 { o.max / e.max } else if o.max == 0.0 { 0.0 } else { f64::INFINITY };
            steps.push(StepRow { step: o.step_a, ours: o, envelope: e.clone(), ratio });
        }
    }
    let worst_ratio = steps.iter().map(|s| s.ratio).fold(0.0, f64::max);
    Ok(RunReport { deck: deck.display().to_string(), dump, skin, alt_skin, runs, steps, worst_ratio })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rewrite_keeps_style_and_replaces_skin() {
        let deck = "variable delT equal 1e-4 # dt\nneighbor ${skin} bin\nvariable a index 1\nrun 10\n";
        let out = rewrite_deck(deck, &[("delT".into(), "5e-4".into())], Some(0.3)).unwrap();
        assert_eq!(out, "variable delT equal 5e-4\nneighbor 0.3 bin\nvariable a index 1\nrun 10\n");
        assert!(rewrite_deck(deck, &[("nope".into(), "1".into())], None).is_err(), "an override that matches nothing is an error");
    }
}
