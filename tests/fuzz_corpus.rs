//! The committed fuzz corpora (`fuzz/corpus/<target>/`, built by `scripts/fuzz`) replayed on stable Rust in
//! every `cargo test`, with the fuzz targets' invariants: what libFuzzer once reached keeps working without
//! nightly. A crash found later gets its input added here (as a file in the corpus) before it is fixed.

use std::path::Path;

use sablier::formats::data_file;
use sablier::formats::dump_text::DumpReader;
use sablier::script::error::ScriptError;
use sablier::script::formula::{self, EvalError, FormulaEnv, StepClock};
use sablier::script::line::{comment_start, split_words, substitute, substitute_all, SubstRef};
use sablier::script::random::EqualRandom;
use sablier::script::reader::split_logical_lines;

/// The inputs of one target's corpus (at least `min`, so an emptied corpus is noticed).
fn corpus(target: &str, min: usize) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let inputs: Vec<Vec<u8>> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| std::fs::read(e.path()).unwrap()).collect();
    assert!(inputs.len() >= min, "{}: {} inputs", dir.display(), inputs.len());
    inputs
}

/// Same answers as `fuzz/src/lib.rs`'s environment.
struct Env {
    rng: EqualRandom,
    step: i64,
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

#[test]
fn script_corpus() {
    for data in corpus("script", 100) {
        let Some((&n, rest)) = data.split_first() else { continue };
        let text = String::from_utf8_lossy(rest);
        let cut = text.char_indices().rev().nth((n % 16) as usize).map(|(i, _)| i).unwrap_or(0);
        let (deck, value) = text.split_at(cut);
        for line in split_logical_lines(deck) {
            for b in [0, line.text.len() / 2, line.text.len(), line.text.len() + 1] {
                let _ = line.loc(b);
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
}

#[test]
fn formula_corpus() {
    let mut evaluated = 0;
    for data in corpus("formula", 100) {
        if data.len() < 4 {
            continue;
        }
        let step = i32::from_le_bytes([data[0], data[1], data[2], data[3]]) as i64;
        if let Ok(e) = formula::parse(&String::from_utf8_lossy(&data[4..])) {
            let _ = formula::references(&e);
            let mut env = Env { rng: EqualRandom::default(), step };
            evaluated += formula::eval(&e, &mut env).is_ok() as usize;
        }
    }
    // The corpus must still reach the evaluator, or it guards only the syntax errors.
    assert!(evaluated > 100, "{evaluated} formulas evaluated");
}

#[test]
fn read_data_corpus() {
    let mut accepted = 0;
    for data in corpus("read_data", 50) {
        if let Ok(d) = data_file::parse(&String::from_utf8_lossy(&data), "fuzz.data") {
            accepted += 1;
            for k in 0..3 {
                assert!(d.lo[k].is_finite() && d.hi[k].is_finite() && d.lo[k] < d.hi[k], "{:?} {:?}", d.lo, d.hi);
            }
            for a in &d.atoms {
                assert!(a.x.iter().all(|v| v.is_finite()) && a.diameter >= 0.0 && a.density > 0.0);
            }
        }
    }
    assert!(accepted > 0);
}

#[test]
fn dump_reader_corpus() {
    for data in corpus("dump_reader", 50) {
        for item in DumpReader::from_reader("fuzz.dump", Box::new(std::io::Cursor::new(data))).take(1000) {
            if let Ok(s) = item {
                let _ = s.positions();
                let _ = s.box_length();
            }
        }
    }
}

#[test]
fn restart_corpus() {
    let mut decoded = 0;
    for data in corpus("restart", 20) {
        let _ = sablier::formats::restart::unframe("fuzz.restart", &data);
        if let Ok(state) = sablier::interpreter::restart::decode_payload("fuzz.restart", &data) {
            decoded += 1;
            let n = state.atoms.len();
            let l = &state.neighbor.list;
            assert!(l.start.is_empty() || l.start.len() == n + 1);
            assert!(l.j.iter().all(|&j| (j as usize) < n));
        }
    }
    // At least the seed (a real 3-atom payload) decodes.
    assert!(decoded > 0);
}
