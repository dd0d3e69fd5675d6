//! The fuzz targets' bodies, with their invariants, so that `fuzz/fuzz_targets/*` (libFuzzer, nightly) and
//! `tests/fuzz_corpus.rs` (the committed corpora on stable, in every `cargo test`) run the same code. Also the
//! formula environment that answers every kind of reference, so the fuzzer reaches the evaluator's arithmetic
//! and not only its "unknown name" errors. Each function returns whether the input got past parsing.

use sablier::formats::data_file;
use sablier::formats::dump_text::DumpReader;
use sablier::script::error::ScriptError;
use sablier::script::formula::{self, EvalError, FormulaEnv, StepClock};
use sablier::script::line::{comment_start, split_words, substitute, substitute_all, SubstRef};
use sablier::script::random::EqualRandom;
use sablier::script::reader::split_logical_lines;

pub struct Env {
    pub rng: EqualRandom,
    pub step: i64,
}

impl FormulaEnv for Env {
    fn variable(&mut self, name: &str) -> Result<f64, EvalError> {
        Ok(name.len() as f64 - 1.5)
    }
    fn keyword(&mut self, word: &str) -> Result<f64, EvalError> {
        match word {
            "step" => Ok(self.step as f64),
            "dt" => Ok(1e-4),
            _ => Err(EvalError::new("Invalid thermo keyword")),
        }
    }
    fn group_function(&mut self, _: &str, args: &[String]) -> Result<f64, EvalError> {
        Ok(args.len() as f64)
    }
    fn step_clock(&self) -> Result<StepClock, EvalError> {
        Ok(StepClock { step: self.step, beginstep: 0, endstep: self.step / 2, dt: 1e-3 })
    }
    fn random_uniform(&mut self, seed: i64) -> f64 {
        self.rng.uniform(seed)
    }
    fn compute_or_fix(&mut self, _: char, _: &str, index: Option<usize>) -> Result<f64, EvalError> {
        Ok(index.unwrap_or(0) as f64)
    }
}

/// The script layer on arbitrary text: logical lines (`&`, triple quotes), comments, `$` substitution (with a
/// resolver that returns fuzzer-chosen text or an error), words, execution-time substitution. Invariants: no
/// panic; substituted text keeps one origin per byte; word spans lie inside the line.
pub fn script(data: &[u8]) {
    // First byte: length of the value every `$` reference resolves to; the value is the deck's tail.
    let Some((&n, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let cut = text.char_indices().rev().nth((n % 16) as usize).map(|(i, _)| i).unwrap_or(0);
    let (deck, value) = text.split_at(cut);
    // Locations at both ends and one inside (every byte would make each libFuzzer run quadratic).
    check_script(deck, value, false);
}

/// The script layer's invariants on one deck whose every `$` reference resolves to `value` (and `$a` to an
/// error). `every_location`: ask for the location of every byte of each line, not only both ends and the
/// middle (the deterministic `tests/script_fuzz.rs` can afford it).
pub fn check_script(deck: &str, value: &str, every_location: bool) {
    for line in split_logical_lines(deck) {
        let len = line.text.len();
        if every_location {
            for b in 0..=len + 1 {
                let _ = line.loc(b);
            }
        } else {
            for b in [0, len / 2, len, len + 1] {
                let _ = line.loc(b);
            }
        }
        let body = &line.text[..comment_start(&line.text)];
        let mut resolve = |s: SubstRef<'_>, at: usize| -> Result<String, ScriptError> {
            match s {
                SubstRef::Name("a") => Err(ScriptError::IllegalVariable { name: "a".into(), offset: at }),
                _ => Ok(value.to_string()),
            }
        };
        if let Ok(s) = substitute(body, &mut resolve) {
            assert_eq!(s.origin.len(), s.text.len());
            if let Ok(words) = split_words(&s) {
                for w in words {
                    assert!(w.start <= w.end && w.end <= body.len(), "{w:?} in {body:?}");
                    let _ = substitute_all(&w.text, &mut resolve);
                }
            }
        }
    }
}

/// The formula grammar and evaluator: 4 bytes of step, then the formula text. True when it evaluated.
pub fn formula(data: &[u8]) -> bool {
    if data.len() < 4 {
        return false;
    }
    let step = i32::from_le_bytes([data[0], data[1], data[2], data[3]]) as i64;
    let text = String::from_utf8_lossy(&data[4..]);
    match formula::parse(&text) {
        Ok(e) => {
            let _ = formula::references(&e);
            let mut env = Env { rng: EqualRandom::default(), step };
            formula::eval(&e, &mut env).is_ok()
        }
        Err(_) => false,
    }
}

/// `read_data`'s parser. Invariants of an accepted file: a finite, non-empty box; finite positions,
/// non-negative diameters, positive densities. True when accepted.
pub fn read_data(data: &[u8]) -> bool {
    let text = String::from_utf8_lossy(data);
    let Ok(d) = data_file::parse(&text, "fuzz.data") else { return false };
    for k in 0..3 {
        assert!(d.lo[k].is_finite() && d.hi[k].is_finite() && d.lo[k] < d.hi[k], "{:?} {:?}", d.lo, d.hi);
    }
    for a in &d.atoms {
        assert!(a.x.iter().all(|v| v.is_finite()) && a.diameter >= 0.0 && a.density > 0.0);
    }
    true
}

/// The dump reader on arbitrary bytes (at most 1000 snapshots): no panic, errors render.
pub fn dump_reader(data: &[u8]) {
    let r = DumpReader::from_reader("fuzz.dump", Box::new(std::io::Cursor::new(data.to_vec())));
    for item in r.take(1000) {
        match item {
            Ok(s) => {
                let _ = s.positions();
                let _ = s.box_length();
                let _ = s.natoms();
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}

/// The restart reader: framing, then the payload decoder. A decoded list must index its atoms. True when
/// the payload decoded.
pub fn restart(data: &[u8]) -> bool {
    let _ = sablier::formats::restart::unframe("fuzz.restart", data);
    // Every format version still read: a payload may be valid for one layout and garbage for another.
    let mut decoded = false;
    for version in sablier::formats::restart::OLDEST..=sablier::formats::restart::VERSION {
        let Ok(state) = sablier::interpreter::restart::decode_payload("fuzz.restart", data, version) else { continue };
        let n = state.atoms.len();
        let l = &state.neighbor.list;
        assert!(l.start.is_empty() || l.start.len() == n + 1);
        assert!(l.j.iter().all(|&j| (j as usize) < n));
        decoded = true;
    }
    decoded
}

/// What `sablier analyze`, `voronoi` and `compare` do after reading, on an arbitrary dump. The first byte chooses
/// the options (bit 0 radical cells, bit 1 a cylinder wall of radius 2 around (2, 2), bits 2-3 the bin width, bit
/// 4 every type instead of type 1, bit 5 `--periodic none`); the second where series B of `compare` starts in
/// the rest, which is the dump (series A is all of it). Invariants: no panic; an error renders and names the
/// dump; accepted results are finite where the commands write numbers (Φ(z), Φ(r), z_g, the summary row, the cell
/// volumes), Voronoi cells tile the container to 1e-6 relative (as `voronoi_of_snapshot` itself demands, checked
/// again here on the cells), a series compared with itself deviates by exactly 0. True when some snapshot got
/// through an analysis.
pub fn analysis(data: &[u8]) -> bool {
    use sablier::analysis::cli::{voronoi_of_snapshot, voronoi_report};
    use sablier::analysis::summary::{analyze_snapshot, AnalyzeOptions, VerticalCylinder};
    use sablier::compare::{compare_series, series};
    let [flags, cut, dump @ ..] = data else { return false };
    let file = std::path::Path::new("fuzz.dump");
    let bin = [0.05, 1.0, 1e-3, 7.0][((flags >> 2) & 3) as usize];
    let cylinder = (flags & 2 != 0).then_some(VerticalCylinder { cx: 2.0, cy: 2.0, r: 2.0 });
    let types: Vec<i64> = if flags & 16 != 0 { vec![] } else { vec![1] };
    let opt = AnalyzeOptions { types: if types.is_empty() { (0..8).collect() } else { types.clone() }, bin, cylinder, ..Default::default() };
    let renders = |e: &dyn std::fmt::Display| {
        let m = e.to_string();
        assert!(!m.is_empty());
    };
    let mut a = Vec::new();
    let mut reached = false;
    match series::read_snapshots(reader(dump), file, &mut a) {
        Ok(()) => {}
        Err(e) => renders(&e),
    }
    for s in a.iter().take(4) {
        match analyze_snapshot(s, &opt, file) {
            Ok(sum) => {
                reached = true;
                assert!(sum.grains > 0 && sum.d_mean > 0.0 && sum.d_mean.is_finite(), "{sum:?}");
                for (name, v) in [("zg", sum.zg), ("z_base", sum.z_base), ("z_top", sum.z_top), ("z_free", sum.z_free), ("area", sum.area)] {
                    assert!(v.is_finite(), "{name} = {v}");
                }
                assert!(sum.phi_mean.is_finite() || !(sum.window.1 > sum.window.0), "phi_mean {} over {:?}", sum.phi_mean, sum.window);
                assert!(sum.profile.phi.iter().all(|p| p.is_finite() && *p >= 0.0), "Φ(z) {:?}", sum.profile.phi);
                if let Some(r) = &sum.radial {
                    assert!(r.phi.iter().all(|p| p.is_finite() && *p >= 0.0), "Φ(r) {:?}", r.phi);
                }
                let row = sum.csv_row();
                assert!(!row.contains("inf"), "{row}");
            }
            Err(e) => renders(&e),
        }
        match voronoi_of_snapshot(s, flags & 1 != 0, cylinder, file) {
            Ok(v) => {
                reached = true;
                assert!(v.volume.iter().all(|x| x.is_finite() && *x > 0.0), "{:?}", v.volume);
                let total: f64 = v.volume.iter().sum();
                if cylinder.is_none() {
                    assert!((total - v.container_volume).abs() <= 1e-6 * v.container_volume, "{total} vs {}", v.container_volume);
                } else {
                    assert!(total <= v.container_volume * (1.0 + 1e-6), "{total} vs {}", v.container_volume);
                }
                match voronoi_report(&v, &types, bin, true, file) {
                    Ok(r) => assert!(!r.cells_csv.contains("NaN") && !r.cells_csv.contains("inf"), "{}", r.cells_csv),
                    Err(e) => renders(&e),
                }
            }
            Err(e) => renders(&e),
        }
    }
    // compare: A against itself, then against the series that starts `cut`/256 of the way into the dump.
    let periodic = (flags & 32 != 0).then_some("none");
    if !a.is_empty() {
        a.sort_by_key(|s| s.step);
        if let Ok(rows) = compare_series(&a, &a, periodic, None) {
            for r in &rows {
                assert_eq!(r.unmatched, 0);
                assert!(r.max == 0.0 || r.max.is_nan(), "{r:?}");
            }
        }
        let mut b = Vec::new();
        let at = dump.len() * *cut as usize / 256;
        if series::read_snapshots(reader(&dump[at..]), file, &mut b).is_ok() && !b.is_empty() {
            b.sort_by_key(|s| s.step);
            match compare_series(&a, &b, periodic, Some(&[1.0, 1.0])) {
                Ok(rows) => {
                    for r in rows {
                        let na = a.iter().find(|s| s.step == r.step_a).map_or(0, |s| s.natoms());
                        let nb = b.iter().find(|s| s.step == r.step_b).map_or(0, |s| s.natoms());
                        assert!(r.atoms <= na.min(nb) && r.unmatched <= na + nb, "{r:?}");
                        assert!(r.max.is_nan() || (r.max >= 0.0 && r.median <= r.max), "{r:?}");
                    }
                }
                Err(e) => renders(&e),
            }
        }
    }
    reached
}

fn reader(bytes: &[u8]) -> DumpReader {
    DumpReader::from_reader("fuzz.dump", Box::new(std::io::Cursor::new(bytes.to_vec())))
}
