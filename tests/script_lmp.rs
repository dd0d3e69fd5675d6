//! Differential test of the script layer against real LAMMPS: small decks of `variable` and `print`
//! lines are run through `lmp -echo screen` and through a minimal driver built only from
//! `sablier::script` (reader, comments, `$` substitution, words, formulas) and `formats::cfmt`.
//! Screen output (echoed lines, progressive substitution echoes, printed text, the first error
//! message) must match byte for byte, from that driver and from the `sablier` binary (the interpreter's own
//! `variable`, `print` and `-echo screen`). Skipped, with a note, when `lmp` is not on PATH.

use sablier::formats::cfmt;
use sablier::script::error::ScriptError;
use sablier::script::formula::{self, EvalError, FormulaEnv, StepClock};
use sablier::script::line::{comment_start, format_immediate, split_words, substitute, substitute_all, SubstRef};
use sablier::script::random::EqualRandom;
use sablier::script::reader::split_logical_lines;
use std::collections::HashMap;
use std::process::Command;

#[derive(Clone)]
enum Var {
    Text(String),
    Equal(String),
}

#[derive(Default)]
struct Driver {
    vars: HashMap<String, Var>,
    rng: EqualRandom,
    out: Vec<String>,
}

/// The formula environment of the driver: no box, no run (as in a deck with only `print`s).
struct Env<'a> {
    vars: &'a HashMap<String, Var>,
    rng: &'a mut EqualRandom,
    depth: usize,
}

impl Env<'_> {
    /// `Variable::retrieve`: text as is, equal-style as `%.15g` of its value.
    fn retrieve(&mut self, name: &str) -> Result<Option<String>, EvalError> {
        match self.vars.get(name).cloned() {
            None => Ok(None),
            Some(Var::Text(t)) => Ok(Some(t)),
            Some(Var::Equal(f)) => {
                if self.depth > 50 {
                    return Err(EvalError::new("Variable recursion"));
                }
                let e = formula::parse(&f).map_err(|e| EvalError::new(format!("Variable {name}: {}", e.message)))?;
                let mut inner = Env { vars: self.vars, rng: self.rng, depth: self.depth + 1 };
                let v = formula::eval(&e, &mut inner).map_err(|e| {
                    if e.message.starts_with("Variable ") {
                        e
                    } else {
                        EvalError::new(format!("Variable {name}: {}", e.message))
                    }
                })?;
                Ok(Some(cfmt::g(v, 15)))
            }
        }
    }
}

impl FormulaEnv for Env<'_> {
    fn variable(&mut self, name: &str) -> Result<f64, EvalError> {
        match self.retrieve(name)? {
            Some(t) => Ok(formula::atof(&t)),
            None => Err(EvalError::new(format!("Invalid variable reference v_{name} in variable formula"))),
        }
    }
    fn keyword(&mut self, _: &str) -> Result<f64, EvalError> {
        Err(EvalError::new("Variable evaluation before simulation box is defined"))
    }
    fn group_function(&mut self, _: &str, _: &[String]) -> Result<f64, EvalError> {
        Err(EvalError::new("Variable evaluation before simulation box is defined"))
    }
    fn step_clock(&self) -> Result<StepClock, EvalError> {
        Err(EvalError::new("between runs"))
    }
    fn random_uniform(&mut self, seed: i64) -> f64 {
        self.rng.uniform(seed)
    }
    fn random_gaussian(&mut self, seed: i64) -> f64 {
        self.rng.gaussian(seed)
    }
    fn compute_or_fix(&mut self, _: char, _: &str, _: Option<usize>) -> Result<f64, EvalError> {
        Err(EvalError::new("Variable evaluation before simulation box is defined"))
    }
}

impl Driver {
    fn resolve(&mut self, r: SubstRef<'_>, at: usize) -> Result<String, ScriptError> {
        let mut env = Env { vars: &self.vars, rng: &mut self.rng, depth: 0 };
        match r {
            SubstRef::Name(n) => match env.retrieve(n) {
                Ok(Some(t)) => Ok(t),
                Ok(None) => Err(ScriptError::IllegalVariable { name: n.to_string(), offset: at }),
                Err(e) => Err(ScriptError::Other { message: e.message, offset: at }),
            },
            SubstRef::Immediate { expr, format } => {
                let e = formula::parse(expr).map_err(|e| ScriptError::from_immediate(e, at))?;
                let v = formula::eval(&e, &mut env).map_err(|e| ScriptError::from_immediate(e.into(), at))?;
                format_immediate(v, format, at)
            }
        }
    }

    fn line(&mut self, raw: &str) -> Result<(), String> {
        self.out.push(raw.to_string());
        let copy = &raw[..comment_start(raw)];
        let s = substitute(copy, &mut |r, at| self.resolve(r, at)).map_err(|e| e.to_string())?;
        self.out.extend(s.echoes.iter().cloned());
        let words = split_words(&s).map_err(|e| e.to_string())?;
        let w: Vec<&str> = words.iter().map(|w| w.text.as_str()).collect();
        match w.as_slice() {
            [] => Ok(()),
            ["print", text] => {
                let text = text.to_string();
                let p = substitute_all(&text, &mut |r, at| self.resolve(r, at)).map_err(|e| e.to_string())?;
                self.out.push(p.text);
                Ok(())
            }
            ["print", ..] => Err("Illegal print command".into()),
            ["variable", name, "equal", f] => {
                self.vars.insert(name.to_string(), Var::Equal(f.to_string()));
                Ok(())
            }
            ["variable", name, "string", t] => {
                self.vars.insert(name.to_string(), Var::Text(t.to_string()));
                Ok(())
            }
            ["variable", name, "index", t, ..] => {
                self.vars.entry(name.to_string()).or_insert(Var::Text(t.to_string()));
                Ok(())
            }
            _ => Err(format!("Unknown command: {raw}")),
        }
    }

    fn run(deck: &str) -> Vec<String> {
        let mut d = Driver::default();
        for l in split_logical_lines(deck) {
            if let Err(e) = d.line(&l.text) {
                d.out.push(format!("ERROR: {e}"));
                break;
            }
        }
        d.out
    }
}

/// lmp's screen output, minus the banner and the wall time, the first error normalised to
/// `ERROR: message` (no `on proc 0`, no source location) and nothing after it.
fn lmp(deck: &str) -> Option<Vec<String>> {
    screen(common::lmp(), deck, 3)
}

/// The same from the `sablier` binary (its banner is two lines; its located report goes to stderr).
fn sablier_screen(deck: &str) -> Option<Vec<String>> {
    screen(common::sablier(), deck, 2)
}

fn screen(mut cmd: Command, deck: &str, banner: usize) -> Option<Vec<String>> {
    let dir = tempfile::tempdir().ok()?;
    std::fs::write(dir.path().join("in.deck"), deck).ok()?;
    let out = cmd.args(["-in", "in.deck", "-log", "none", "-echo", "screen"]).current_dir(dir.path()).output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut lines = Vec::new();
    for l in text.lines().skip(banner) {
        if l.starts_with("Total wall time") {
            break;
        }
        if let Some(rest) = l.strip_prefix("ERROR") {
            let msg = rest.trim_start_matches(" on proc 0").trim_start_matches(": ");
            let msg = match msg.rfind(" (src/") {
                Some(p) => &msg[..p],
                None => msg,
            };
            lines.push(format!("ERROR: {msg}"));
            break;
        }
        lines.push(l.to_string());
    }
    Some(lines)
}

mod common;

fn lmp_available() -> bool {
    common::lmp_available()
}

const DECKS: &[&str] = &[
    // Comments and `&` continuation: a comment ending in `&` swallows the next line, `#` inside a word.
    "# comment ending with &\nprint \"SWALLOWED\"\nprint \"visible\"\nprint \"a\"#nospace\nprint \"x\" # c\n\
     variable s string abc#def\nprint \"s=${s}\"\nprint \"no space&\nafter\"\nprint   \"sp   &\n    after\"\n",
    // One echo line per substitution.
    "variable a string A\nvariable b string B\nprint ${a}_${b}_$(1+1)\n",
    // Comments and quotes in values, the `$` forms, and the formula grammar (precedence, round, functions).
    "variable a index 1.5   # trailing comment\nvariable b string \"hello # not a comment\"\nprint \"b = ${b}\"\n\
     print 'a=$a, a+1=$(v_a+1), fmt=$(v_a/3:%.3f), def=$(1/3)'\nprint \"in quotes no subst? ${a}\"\nprint in_unquoted_${a}_x\n\
     variable c equal 2^3^2\nvariable d equal -2^2\nvariable e equal 2*-3\nvariable f equal round(-2.5)+round(2.5)*10\n\
     variable g equal 7%3\nvariable h equal 1e3+.5\nvariable i equal \"1 < 2 && 3 >= 3 || 0\"\nvariable j equal !0+!5\n\
     variable k equal PI\nvariable l equal 10/4*2\nvariable m equal 2^-1\n\
     print \"c=$c d=$d e=$e f=$f g=$g h=$h i=$i j=$j k=$k l=$l m=$m\"\nprint \"k full=$(v_k:%.20g)\"\n\
     print \"\"\"triple\nquoted ${a} line\"\"\"\nprint \"continued &\nline\"\n\
     variable n equal ln(exp(2))+log(100)+abs(-1)+sqrt(16)+floor(1.7)+ceil(1.2)\nprint \"n=$n\"\n\
     variable a index 99\nprint \"a still $a\"\nvariable x equal 3\nvariable x equal 4\nprint \"x redefined ${x}\"\n",
    // Precision through v_: %.15g round trips.
    "variable k equal PI\nprint \"direct $(PI:%.20g) via v_ $(v_k:%.20g) sub ${k}\"\nvariable third equal 1/3\n\
     variable t2 equal v_third*3\nprint \"t2=$(v_t2:%.20g)\"\n",
    // Quotes inside print's argument still protect at execution time; triple quotes keep a blank.
    "variable a string A\nprint \"x '${a}' y\"\nprint \"\"\"q \"${a}\" q\"\"\"\nprint 'z ${a} \"$a\"'\nprint \"\"\"a   \n  b  \n\"\"\"\n",
    // Numbers as atof, format suffixes, specials.
    "print \"$(1.2.3) $(.e5+1) $(1e) $(. + 1)\"\nprint \"[$(1/3:% .3f)] [$(PI:%010.4e)] [$(2>1:%.1f)] [$(1/3:%10.3fxyz)]\"\n\
     print \"[$(1/3:%5.3G)] [$(1e300*1e300)] [$(-1e300*1e300)] [$(1e-320)]\"\nprint \"[$(-0)] [$(-0.0:%.3f)] [$(0*-1)]\"\n\
     print \"[$(!1) $(!0) $(!-0.5)] [$(2!=3) $(1|^1) $(0|^1) $(1==1.0)]\"\n\
     print \"[$(7.5%2) $(-7.5%2) $(round(2.5)) $(round(-2.5)) $(round(-0.4))]\"\nprint \"$(1+2*3^--4) $(1<2+3*4^-5) $(1+2*3^-4-5*6^-7)\"\n\
     print \"$(version) $(atan2(1,2):%.17g) $(sin(1)*cos(2)/tan(3):%.17g) $(exp(-2.5)^0.3:%.17g) $(asin(0.3)+acos(-0.2)+atan(7):%.17g)\"\n",
    // The shared Marsaglia generator.
    "print \"$(random(0,1,12345)) $(random(-3,5,1)) $(normal(0,1,1)) $(normal(2,0.5,1)) $(normal(0,1,7))\"\n",
    // Reader corners: blank lines inside triple quotes, CRLF, `&` inside triple quotes, `&` then blank.
    "print \"\"\"a\n\n  b\n\"\"\"\nprint \"\"\"x\r\ny\"\"\"\r\nprint \"\"\"a &\nb\"\"\"\nprint \"u\" &\n   \n\nprint \"a&&\n&\nb\"\n",
    "variable a string A\r\nprint \"$a\" # c\r\nprint '$a'\t\r\n",
    // Blank lines and a dangling `&` at end of file.
    "\n\nprint \"x\" &",
    // One error per deck, LAMMPS's wording.
    "print $(+3)\n",
    "print $(1/0)\n",
    "print $(1%0)\n",
    "print $(0^-1)\n",
    "print $(sqrt(-1))\n",
    "print $(ln(0))\n",
    "print $(asin(2))\n",
    "print $(sqrt(1,2))\n",
    "print $(foo(4))\n",
    "print $(2 3)\n",
    "print $(swiggle(0,1,2))\n",
    "print $(1/3:%.3d)\n",
    "print $(1/3:%-10.3f)\n",
    "print \"[$(1/3:%.3f:%.4f)]\"\n",
    "print $((1/3)\n",
    "print ${abc\n",
    "print ${nope}\n",
    "print $\n",
    "print \"abc\"def\n",
    "print \"abc\n",
    "variable e equal 1/0\nprint \"${e}\"\n",
];

#[test]
fn print_decks_match_lmp() {
    if !lmp_available() {
        eprintln!("note: `lmp` not on PATH, skipping the differential test against LAMMPS");
        return;
    }
    let mut failures = Vec::new();
    for deck in DECKS {
        let want = lmp(deck).expect("lmp ran");
        assert!(!want.is_empty(), "lmp printed nothing for {deck:?}");
        // Printed text may hold newlines (triple quotes); compare screen lines.
        let got: Vec<String> = Driver::run(deck).join("\n").lines().map(str::to_string).collect();
        if got != want {
            failures.push(format!("deck {deck:?}\n  lmp:     {want:?}\n  driver:  {got:?}"));
        }
        // And the interpreter itself, through the binary: the same screen lines.
        let bin = sablier_screen(deck).expect("sablier ran");
        if bin != want {
            failures.push(format!("deck {deck:?}\n  lmp:     {want:?}\n  sablier: {bin:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Flow commands the minimal driver does not have, through the binary only: loops with `next`/`jump SELF`
/// (the label line is echoed the first time through, not after a jump), nested loops, `if` with elif/else,
/// index/loop definitions of an existing name, an illegal loop range.
const FLOW_DECKS: &[&str] = &[
    "variable q loop 2 4\nlabel lp\nprint \"q=$q\"\nnext q\njump SELF lp\nprint done\n",
    "variable a loop 2\nlabel outer\nvariable b loop 3\nlabel inner\nprint \"a=$a b=$b\"\nnext b\njump SELF inner\nnext a\njump SELF outer\nprint end\n",
    "variable x equal 3\nif \"$x > 2\" then \"print big\" elif \"$x > 1\" \"print mid\" else \"print small\"\nif \"$x < 0\" then \"print neg\" else \"print nonneg\" \"print twice\"\n",
    "variable n index a b c\nlabel top\nprint \"n=$n\"\nnext n\njump SELF top\nprint \"after ${n}\"\n",
    // An existing variable of any style is kept by a later index or loop definition, silently.
    "variable x equal 5\nvariable x index 7\nprint \"x=${x}\"\nvariable s string a\nvariable s loop 3\nprint \"s=${s}\"\n",
    // `if` reads LAMMPS's Boolean grammar, not formulas: strings compare with == and != (before any box).
    "variable y string abc\nif \"${y} == abc\" then \"print strmatch\"\nif \"${y} != abc\" then \"print no\" else \"print yes\"\n\
     if \"(${y} == abc) && (2 > 1) && !(0.5 >= 1e0)\" then \"print both\"\nif \"-1.5e2 < -1 |^ 0\" then \"print xor\"\n",
    "if \"2+3 > 4\" then \"print arithmetic\"\n",
    // `universe yes` prints once more on one partition (the universe screen is the screen).
    "print \"u1\" universe yes\nprint \"u2\" universe yes screen no\nprint \"u3\" universe no\n",
    // A loop whose last value is negative is illegal.
    "variable i loop -5 -2\nprint \"i=${i}\"\n",
];

#[test]
fn flow_decks_match_lmp_through_the_binary() {
    if !lmp_available() {
        return;
    }
    let mut failures = Vec::new();
    for deck in FLOW_DECKS {
        let want = lmp(deck).expect("lmp ran");
        assert!(want.len() > 1, "lmp printed little for {deck:?}: {want:?}");
        let got = sablier_screen(deck).expect("sablier ran");
        if got != want {
            failures.push(format!("deck {deck:?}\n  lmp:     {want:?}\n  sablier: {got:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
