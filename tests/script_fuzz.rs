//! No panics on any input: random text from an alphabet of the characters the script layer treats
//! specially, fed to every public entry point. Deterministic (fixed-seed xorshift) so a failure
//! reproduces; the real fuzzing campaign will come later, this is the cheap always-on guard.

use sablier::formats::cfmt::{self, Value};
use sablier::script::formula;
use sablier::script::random::EqualRandom;

// The script-layer invariants and the formula environment, shared with the fuzz targets.
#[path = "../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod targets;
use targets::Env;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn text(&mut self, alphabet: &[&str], max: usize) -> String {
        let n = self.below(max + 1);
        (0..n).map(|_| alphabet[self.below(alphabet.len())]).collect()
    }
}

const SCRIPT: &[&str] = &[
    "$", "{", "}", "(", ")", ":", "%", ".", "\"", "'", "\"\"\"", "#", "&", "\n", "\t", " ", " ", "a", "v_", "c_x", "[", "]",
    "1", "2", "e", "-", "+", "!", "=", "|", "^", "<", ">", ",", "é", "\r", "%.3f", "sqrt", "swiggle", "count",
];
const FORMULA: &[&str] = &[
    "1", "2.5", "0", "e3", "+", "-", "*", "/", "%", "^", "(", ")", "!", "<=", "==", "&&", "||", "|^", " ", "v_a", "step",
    "sqrt(", "atan2(", ",", "swiggle(", "random(", "normal(", "stagger(", "logfreq(", "ramp(", "x[1]", "c_c[2]",
    "count(all)", "PI", "round(", "ln(",
];
const SPECS: &[&str] = &["%", "-", "+", " ", "0", "#", "1", "2", "9", ".", "l", "d", "e", "f", "g", "G", "x", "%%", "a", "*"];

#[test]
fn script_layer_never_panics() {
    let mut r = Rng(0x1234_5678_9abc_def1);
    for _ in 0..20_000 {
        let deck = r.text(SCRIPT, 40);
        let value = r.text(SCRIPT, 6);
        targets::check_script(&deck, &value, true);
    }
}

#[test]
fn formulas_never_panic() {
    let mut r = Rng(0xdead_beef_cafe_f00d);
    let mut env = Env { rng: EqualRandom::default(), step: 0 };
    let (mut parsed, mut evaluated) = (0, 0);
    for i in 0..50_000 {
        let f = if i % 2 == 0 { r.text(SCRIPT, 24) } else { r.text(FORMULA, 12) };
        env.step = (r.next() % 1_000_000) as i64 - 1000;
        if let Ok(e) = formula::parse(&f) {
            parsed += 1;
            evaluated += formula::eval(&e, &mut env).is_ok() as usize;
            let _ = formula::references(&e);
        }
        if i % 1000 == 0 {
            // Deep nesting is refused, not a stack overflow.
            let n = 1 + r.below(5000);
            let deep = format!("{}1{}", "(-".repeat(n), ")".repeat(n));
            let _ = formula::parse(&deep);
        }
    }
    // The alphabet must reach past the syntax checks, or this guards nothing.
    eprintln!("parsed {parsed}, evaluated {evaluated} of 50000");
    assert!(parsed > 1000 && evaluated > 500, "parsed {parsed}, evaluated {evaluated}");
}

#[test]
fn formats_never_panic() {
    let mut r = Rng(0x0bad_c0de_1234_5678);
    for _ in 0..50_000 {
        let spec = r.text(SPECS, 8);
        let v = f64::from_bits(r.next());
        let _ = cfmt::format_f64(&spec, v);
        let _ = cfmt::format_i64(&spec, r.next() as i64);
        let vals = [Value::Int(r.next() as i64), Value::Float(v)];
        let _ = cfmt::format_line(&spec, &vals[..r.below(3)]);
        let _ = cfmt::shortest(v);
        let _ = cfmt::g(v, r.below(40));
    }
}
