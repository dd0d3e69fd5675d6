//! Evaluation of parsed equal-style formulas against an environment (variables, thermo keywords,
//! groups, computes, the step clock). Mirrors the arithmetic of `Variable::evaluate` and
//! `Variable::math_function` in LAMMPS's `src/variable.cpp`, operation order included.
//!
//! Evaluation walks the tree left to right, which is the order LAMMPS's stack machine evaluates
//! operands in; `&&` and `||` do not short-circuit (LAMMPS evaluates both sides). No allocation
//! happens unless an error is returned.

use crate::script::formula::{BinOp, Expr, ExprKind, Index, MathFn, PI};
use crate::script::random::MAX_SEED;

/// An evaluation error. `offset` (into the formula string) is filled in by [`eval`] with the
/// position of the node that failed when the environment leaves it unset.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
#[error("{message}")]
pub struct EvalError {
    pub message: String,
    pub offset: Option<usize>,
}

impl EvalError {
    /// An error without a position (what an environment returns).
    pub fn new(message: impl Into<String>) -> EvalError {
        EvalError { message: message.into(), offset: None }
    }

    fn at(message: impl Into<String>, offset: usize) -> EvalError {
        EvalError { message: message.into(), offset: Some(offset) }
    }

    pub fn offset(&self) -> usize {
        self.offset.unwrap_or(0)
    }
}

/// The clock of the current `run`: `update->ntimestep`, `beginstep`, `endstep` and `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepClock {
    pub step: i64,
    pub beginstep: i64,
    pub endstep: i64,
    pub dt: f64,
}

/// What a formula can ask of the simulation. Messages an implementation should use (LAMMPS's):
/// unknown variable `Invalid variable reference v_NAME in variable formula`; unknown keyword
/// `Invalid thermo keyword 'w' in variable formula`; no box yet `Variable evaluation before
/// simulation box is defined`; unknown group `Group ID 'g' in variable formula does not exist`.
pub trait FormulaEnv {
    /// `v_name`. For an equal-style variable LAMMPS goes through `retrieve()`, i.e. the value is
    /// printed with `%.15g` and read back with `atof`; the implementation must do the same
    /// (`cfmt::g(v, 15)` then `formula::atof`) to match LAMMPS's precision loss.
    fn variable(&mut self, name: &str) -> Result<f64, EvalError>;
    /// A thermo keyword (`step`, `time`, `ke`, `atoms`, …).
    fn keyword(&mut self, word: &str) -> Result<f64, EvalError>;
    /// `count(g[,region])`, `xcm(g,dim)`, …; `args` are the trimmed argument words.
    fn group_function(&mut self, func: &str, args: &[String]) -> Result<f64, EvalError>;
    /// The clock of the current run; `Err` between runs (the error itself is replaced by
    /// LAMMPS's `Cannot use <func> in variable formula between runs`).
    fn step_clock(&self) -> Result<StepClock, EvalError>;
    /// The next uniform deviate in [0,1) of the single formula generator, created with `seed`
    /// on first use (see [`crate::script::random::EqualRandom`]). `seed` is already checked.
    fn random_uniform(&mut self, seed: i64) -> f64;
    /// `c_ID`, `c_ID[i]` (kind `'c'`) or `f_ID`, `f_ID[i]` (kind `'f'`); `index` is 1-based.
    fn compute_or_fix(&mut self, kind: char, id: &str, index: Option<usize>) -> Result<f64, EvalError>;

    /// A standard normal deviate from the same generator. Override with
    /// [`crate::script::random::EqualRandom::gaussian`] to get LAMMPS's exact sequence; this default
    /// (polar Box–Muller over `random_uniform`, partner discarded) has the right distribution only.
    fn random_gaussian(&mut self, seed: i64) -> f64 {
        for _ in 0..1000 {
            let v1 = 2.0 * self.random_uniform(seed) - 1.0;
            let v2 = 2.0 * self.random_uniform(seed) - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                return v2 * (-2.0 * rsq.ln() / rsq).sqrt();
            }
        }
        0.0
    }

    /// `c_ID[i][j]` / `f_ID[i][j]`: an element of a global array.
    fn compute_or_fix_array(&mut self, kind: char, id: &str, _i: usize, _j: usize) -> Result<f64, EvalError> {
        Err(EvalError::new(format!("Array reference {kind}_{id}[][] in variable formula is not supported")))
    }

    /// A bare per-atom vector (`x`, `radius`, `type` …): the value of the atom being evaluated in an
    /// atom-style formula; an error in equal-style formulas, as in LAMMPS.
    fn atom_vector(&mut self, _name: &str) -> Result<f64, EvalError> {
        Err(EvalError::new("Atom vector in equal-style variable formula"))
    }

    /// `x[ID]`: a per-atom value of one atom, by atom ID.
    fn atom_value(&mut self, name: &str, _id: usize) -> Result<f64, EvalError> {
        Err(EvalError::new(format!("Atom value {name}[] in variable formula is not supported")))
    }
}

/// Evaluates an equal-style formula.
pub fn eval(e: &Expr, env: &mut dyn FormulaEnv) -> Result<f64, EvalError> {
    let place = |r: Result<f64, EvalError>| {
        r.map_err(|mut err| {
            err.offset.get_or_insert(e.offset);
            err
        })
    };
    match &e.kind {
        ExprKind::Number(v) => Ok(*v),
        ExprKind::Neg(a) => Ok(-eval(a, env)?),
        ExprKind::Not(a) => Ok(truth(eval(a, env)? == 0.0)),
        ExprKind::Binary(op, a, b) => {
            let x = eval(a, env)?;
            let y = eval(b, env)?;
            binary(*op, x, y, e.offset)
        }
        ExprKind::Math(f, args) => {
            // At most 3 arguments (arity is checked by the parser); a fixed array avoids allocation.
            let mut v = [0.0f64; 3];
            for (slot, a) in v.iter_mut().zip(args.iter()) {
                *slot = eval(a, env)?;
            }
            place(math(*f, v, e.offset, env))
        }
        ExprKind::Group { func, args } => place(env.group_function(func, args)),
        ExprKind::Variable { name, index: None } => place(env.variable(name)),
        ExprKind::Variable { name, index: Some(_) } => {
            Err(EvalError::at(format!("Vector-style variable reference v_{name}[] is not supported"), e.offset))
        }
        ExprKind::ComputeOrFix { kind, id, index, index2 } => {
            let i = match index {
                Some(ix) => Some(place(index_value(ix, env))? as usize),
                None => None,
            };
            let r = match (i, index2) {
                (Some(i), Some(ix2)) => {
                    let j = place(index_value(ix2, env))? as usize;
                    env.compute_or_fix_array(*kind, id, i, j)
                }
                _ => env.compute_or_fix(*kind, id, i),
            };
            place(r)
        }
        ExprKind::AtomValue { name, id } => {
            let i = place(index_value(id, env))? as usize;
            place(env.atom_value(name, i))
        }
        ExprKind::AtomVector(name) => place(env.atom_vector(name)),
        ExprKind::Keyword(w) => place(env.keyword(w)),
    }
}

/// An environment with nothing in it: no variables, no box, no run, no generator.
struct Empty;

impl FormulaEnv for Empty {
    fn variable(&mut self, name: &str) -> Result<f64, EvalError> {
        Err(EvalError::new(format!("Invalid variable reference v_{name} in variable formula")))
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
    fn random_uniform(&mut self, _: i64) -> f64 {
        0.0
    }
    fn compute_or_fix(&mut self, _: char, _: &str, _: Option<usize>) -> Result<f64, EvalError> {
        Err(EvalError::new("Variable evaluation before simulation box is defined"))
    }
}

/// Evaluates a formula that may only use numbers, constants and math functions (no variables,
/// keywords, groups, computes, run clock or random numbers), e.g. to fold constants or in tests.
pub fn eval_constant(e: &Expr) -> Result<f64, EvalError> {
    if let Some(r) = crate::script::formula::references(e).first() {
        if r.kind == crate::script::formula::ReferenceKind::Random {
            return Err(EvalError::at("random() and normal() are not constant", r.offset));
        }
    }
    eval(e, &mut Empty)
}

/// The value of `[i]` or `[v_name]`: `static_cast<tagint>(atof(…))`, which must be positive.
fn index_value(ix: &Index, env: &mut dyn FormulaEnv) -> Result<f64, EvalError> {
    match ix {
        Index::Const(i) => Ok(*i as f64),
        Index::Var(name) => {
            let v = env.variable(name)?.trunc();
            if v >= 1.0 && v < 9.0e18 {
                Ok(v)
            } else {
                Err(EvalError::new("Index between variable brackets must be positive"))
            }
        }
    }
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn binary(op: BinOp, x: f64, y: f64, offset: usize) -> Result<f64, EvalError> {
    Ok(match op {
        BinOp::Add => x + y,
        BinOp::Sub => x - y,
        BinOp::Mul => x * y,
        BinOp::Div => {
            if y == 0.0 {
                return Err(EvalError::at("Divide by 0 in variable formula", offset));
            }
            x / y
        }
        BinOp::Mod => {
            if y == 0.0 {
                return Err(EvalError::at("Modulo 0 in variable formula", offset));
            }
            // Rust's `%` on f64 is C's fmod.
            x % y
        }
        BinOp::Pow => {
            // LAMMPS: x^0 is 1 for any x (NaN included), 0^negative is an error, else pow().
            if y == 0.0 {
                1.0
            } else if x == 0.0 && y < 0.0 {
                return Err(EvalError::at("Invalid power expression in variable formula", offset));
            } else {
                x.powf(y)
            }
        }
        BinOp::Lt => truth(x < y),
        BinOp::Le => truth(x <= y),
        BinOp::Gt => truth(x > y),
        BinOp::Ge => truth(x >= y),
        BinOp::Eq => truth(x == y),
        BinOp::Ne => truth(x != y),
        BinOp::And => truth(x != 0.0 && y != 0.0),
        BinOp::Or => truth(x != 0.0 || y != 0.0),
        BinOp::Xor => truth((x == 0.0 && y != 0.0) || (x != 0.0 && y == 0.0)),
    })
}

const BAD_MATH: &str = "Invalid math function in variable formula";

/// C's `static_cast<int>` of a double for the values formulas use (saturating instead of UB).
fn c_int(v: f64) -> i64 {
    if v.is_nan() {
        0
    } else {
        (v as i64).clamp(i32::MIN as i64, i32::MAX as i64)
    }
}

fn clock(f: MathFn, env: &dyn FormulaEnv, offset: usize) -> Result<StepClock, EvalError> {
    env.step_clock()
        .map_err(|_| EvalError::at(format!("Cannot use {} in variable formula between runs", f.name()), offset))
}

fn seed_of(v: f64, offset: usize) -> Result<i64, EvalError> {
    let seed = c_int(v);
    // LAMMPS checks seed <= 0 only when the generator is created; we check every call.
    if seed <= 0 {
        return Err(EvalError::at(BAD_MATH, offset));
    }
    if seed > MAX_SEED {
        return Err(EvalError::at("Invalid seed for Marsaglia random # generator", offset));
    }
    Ok(seed)
}

fn math(f: MathFn, v: [f64; 3], offset: usize, env: &mut dyn FormulaEnv) -> Result<f64, EvalError> {
    let [a, b, c] = v;
    let err = |m: &str| Err(EvalError::at(m, offset));
    Ok(match f {
        MathFn::Sqrt => {
            if a < 0.0 {
                return err("Sqrt of negative value in variable formula");
            }
            a.sqrt()
        }
        MathFn::Exp => a.exp(),
        MathFn::Ln | MathFn::Log => {
            if a <= 0.0 {
                return err("Log of zero/negative value in variable formula");
            }
            if f == MathFn::Ln {
                a.ln()
            } else {
                a.log10()
            }
        }
        MathFn::Abs => a.abs(),
        MathFn::Sin => a.sin(),
        MathFn::Cos => a.cos(),
        MathFn::Tan => a.tan(),
        MathFn::Asin | MathFn::Acos => {
            if !(-1.0..=1.0).contains(&a) {
                return err(if f == MathFn::Asin {
                    "Arcsin of invalid value in variable formula"
                } else {
                    "Arccos of invalid value in variable formula"
                });
            }
            if f == MathFn::Asin {
                a.asin()
            } else {
                a.acos()
            }
        }
        MathFn::Atan => a.atan(),
        MathFn::Atan2 => a.atan2(b),
        MathFn::Random => {
            let seed = seed_of(c, offset)?;
            env.random_uniform(seed) * (b - a) + a
        }
        MathFn::Normal => {
            if b < 0.0 {
                return err(BAD_MATH);
            }
            let seed = seed_of(c, offset)?;
            a + b * env.random_gaussian(seed)
        }
        MathFn::Ceil => a.ceil(),
        MathFn::Floor => a.floor(),
        MathFn::Round => {
            // LAMMPS: halves go up (towards +inf): round(-2.5) = -2, round(2.5) = 3.
            if a - a.floor() < 0.5 {
                a.floor()
            } else {
                a.ceil()
            }
        }
        MathFn::Ramp => {
            let k = clock(f, env, offset)?;
            let mut delta = (k.step - k.beginstep) as f64;
            if delta != 0.0 && k.beginstep != k.endstep {
                delta /= (k.endstep - k.beginstep) as f64;
            }
            a + delta * (b - a)
        }
        MathFn::Vdisplace => {
            let k = clock(f, env, offset)?;
            let delta = (k.step - k.beginstep) as f64;
            a + b * delta * k.dt
        }
        MathFn::Swiggle | MathFn::Cwiggle => {
            let k = clock(f, env, offset)?;
            if c == 0.0 {
                return err(BAD_MATH);
            }
            // Exactly LAMMPS's operation order: omega = 2.0*PI/P, then (omega*delta)*dt.
            let omega = 2.0 * PI / c;
            let delta = (k.step - k.beginstep) as f64;
            let arg = omega * delta * k.dt;
            if f == MathFn::Swiggle {
                a + b * arg.sin()
            } else {
                a + b * (1.0 - arg.cos())
            }
        }
        MathFn::Stagger => {
            let (x, y) = (c_int(a), c_int(b));
            if x <= 0 || y <= 0 || x <= y {
                return err(BAD_MATH);
            }
            let step = step_now(env, offset)?;
            let lower = step / x * x;
            if step - lower < y {
                lower.saturating_add(y) as f64
            } else {
                lower.saturating_add(x) as f64
            }
        }
        MathFn::Logfreq => {
            let (x, y, z) = (c_int(a), c_int(b), c_int(c));
            if x <= 0 || y <= 0 || z <= 0 || y >= z {
                return err(BAD_MATH);
            }
            let step = step_now(env, offset)?;
            if step < x {
                x as f64
            } else {
                let mut lower = x;
                while step >= z.saturating_mul(lower) {
                    lower *= z;
                }
                let multiple = step / lower;
                if multiple < y {
                    (multiple + 1).saturating_mul(lower) as f64
                } else {
                    lower.saturating_mul(z) as f64
                }
            }
        }
    })
}

/// `update->ntimestep`, which stagger/logfreq read even between runs: asked as the `step` keyword.
fn step_now(env: &mut dyn FormulaEnv, offset: usize) -> Result<i64, EvalError> {
    let s = env.keyword("step").map_err(|mut e| {
        e.offset.get_or_insert(offset);
        e
    })?;
    Ok(s as i64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::formula::parse;
    use crate::script::random::EqualRandom;

    /// A small environment: variables a=1.5, third=1/3 (via %.15g like LAMMPS), thermo step.
    struct Env {
        clock: Option<StepClock>,
        rng: EqualRandom,
        calls: Vec<String>,
    }

    impl Env {
        fn new() -> Env {
            Env { clock: None, rng: EqualRandom::default(), calls: Vec::new() }
        }
    }

    impl FormulaEnv for Env {
        fn variable(&mut self, name: &str) -> Result<f64, EvalError> {
            self.calls.push(format!("v_{name}"));
            match name {
                "a" => Ok(1.5),
                "i" => Ok(2.7),
                "third" => Ok(crate::script::formula::atof(&crate::formats::cfmt::g(1.0 / 3.0, 15))),
                _ => Err(EvalError::new(format!("Invalid variable reference v_{name} in variable formula"))),
            }
        }
        fn keyword(&mut self, word: &str) -> Result<f64, EvalError> {
            self.calls.push(word.to_string());
            match (word, self.clock) {
                ("step", Some(k)) => Ok(k.step as f64),
                ("step", None) => Ok(50.0),
                _ => Err(EvalError::new(format!("Invalid thermo keyword '{word}' in variable formula"))),
            }
        }
        fn group_function(&mut self, func: &str, args: &[String]) -> Result<f64, EvalError> {
            match (func, args) {
                ("count", [g]) if g == "all" => Ok(394.0),
                _ => Err(EvalError::new(format!("Group ID '{}' in variable formula does not exist", args[0]))),
            }
        }
        fn step_clock(&self) -> Result<StepClock, EvalError> {
            self.clock.ok_or_else(|| EvalError::new("between runs"))
        }
        fn random_uniform(&mut self, seed: i64) -> f64 {
            self.rng.uniform(seed)
        }
        fn random_gaussian(&mut self, seed: i64) -> f64 {
            self.rng.gaussian(seed)
        }
        fn compute_or_fix(&mut self, kind: char, id: &str, index: Option<usize>) -> Result<f64, EvalError> {
            self.calls.push(format!("{kind}_{id}{index:?}"));
            Ok(index.unwrap_or(0) as f64 + 0.25)
        }
    }

    fn ev(s: &str) -> Result<f64, String> {
        let e = parse(s).map_err(|e| format!("parse: {} @{}", e.message, e.offset))?;
        eval(&e, &mut Env::new()).map_err(|e| format!("{} @{}", e.message, e.offset()))
    }

    #[test]
    fn verified_lammps_values() {
        // docs/lammps-semantics.md, "The formula grammar"; each value checked with lmp 29Sep2021.
        assert_eq!(ev("2^3^2"), Ok(64.0));
        assert_eq!(ev("-2^2"), Ok(4.0));
        assert_eq!(ev("2*-3"), Ok(-6.0));
        assert_eq!(ev("round(-2.5)+round(2.5)*10"), Ok(28.0));
        assert_eq!(ev("7%3"), Ok(1.0));
        assert_eq!(ev("1e3+.5"), Ok(1000.5));
        assert_eq!(ev("1 < 2 && 3 >= 3 || 0"), Ok(1.0));
        assert_eq!(ev("!0+!5"), Ok(1.0));
        assert_eq!(ev("10/4*2"), Ok(5.0));
        assert_eq!(ev("2^-1"), Ok(0.5));
        assert_eq!(ev("ln(exp(2))+log(100)+abs(-1)+sqrt(16)+floor(1.7)+ceil(1.2)"), Ok(12.0));
        assert_eq!(ev("1+2*3^--4"), Ok(163.0));
        assert_eq!(ev("version"), Ok(20210929.0));
        // `$(!1) $(!0) $(!-0.5)` -> 0 1 0; `$(2!=3) $(1|^1) $(0|^1) $(1==1.0)` -> 1 0 1 1.
        assert_eq!(ev("!1*100+!0*10+!-0.5"), Ok(10.0));
        assert_eq!(ev("(2!=3)*1000+(1|^1)*100+(0|^1)*10+(1==1.0)"), Ok(1011.0));
        // `$(7.5%2) $(-7.5%2) $(round(-0.4))` -> 1.5 -1.5 -0 (fmod keeps the sign; -0 stays -0).
        assert_eq!(ev("7.5%2"), Ok(1.5));
        assert_eq!(ev("-7.5%2"), Ok(-1.5));
        assert!(ev("round(-0.4)").is_ok_and(|v| v == 0.0 && v.is_sign_negative()));
    }

    #[test]
    fn precision_of_nested_variables() {
        // docs/lammps-semantics.md, "Variables" (verified with lmp): `variable t2 equal v_third*3` with third = 1/3,
        // printed as
        // `$(v_t2:%.20g)`, gives 0.9999999999999990008: both v_third and v_t2 go through %.15g.
        use crate::formats::cfmt;
        let t2 = ev("v_third*3").unwrap();
        let t2 = crate::script::formula::atof(&cfmt::g(t2, 15));
        assert_eq!(cfmt::format_f64("%.20g", t2).unwrap(), "0.9999999999999990008");
        // Without the round trips the product is not the same number.
        assert_ne!(cfmt::format_f64("%.20g", (1.0f64 / 3.0) * 3.0).unwrap(), "0.9999999999999990008");
    }

    #[test]
    fn errors_with_lammps_wording() {
        assert_eq!(ev("1+1/0"), Err("Divide by 0 in variable formula @3".into()));
        assert_eq!(ev("1%0"), Err("Modulo 0 in variable formula @1".into()));
        assert_eq!(ev("0^-1"), Err("Invalid power expression in variable formula @1".into()));
        assert_eq!(ev("0^0"), Ok(1.0));
        assert_eq!(ev("sqrt(-1)"), Err("Sqrt of negative value in variable formula @0".into()));
        assert_eq!(ev("2*ln(0)"), Err("Log of zero/negative value in variable formula @2".into()));
        assert_eq!(ev("asin(2)"), Err("Arcsin of invalid value in variable formula @0".into()));
        assert_eq!(ev("acos(-1.5)"), Err("Arccos of invalid value in variable formula @0".into()));
        assert_eq!(ev("swiggle(0,1,2)"), Err("Cannot use swiggle in variable formula between runs @0".into()));
        assert_eq!(ev("1+ramp(0,1)"), Err("Cannot use ramp in variable formula between runs @2".into()));
        assert_eq!(ev("random(0,1,0)"), Err("Invalid math function in variable formula @0".into()));
        assert_eq!(ev("normal(0,-1,3)"), Err("Invalid math function in variable formula @0".into()));
        assert_eq!(ev("2+radius"), Err("Atom vector in equal-style variable formula @2".into()));
        assert_eq!(ev("3*v_nope"), Err("Invalid variable reference v_nope in variable formula @2".into()));
        assert_eq!(ev("foo + 1"), Err("Invalid thermo keyword 'foo' in variable formula @0".into()));
        assert_eq!(ev("count(walls)"), Err("Group ID 'walls' in variable formula does not exist @0".into()));
        assert_eq!(ev("x[1]"), Err("Atom value x[] in variable formula is not supported @0".into()));
    }

    #[test]
    fn wiggles_follow_lammps_operation_order() {
        let mut env = Env::new();
        env.clock = Some(StepClock { step: 137, beginstep: 100, endstep: 200, dt: 1e-5 });
        let e = parse("swiggle(0.01,2e-3,0.0125)").unwrap();
        let omega = (2.0 * std::f64::consts::PI) / 0.0125;
        let want = 0.01 + 2e-3 * ((omega * 37.0) * 1e-5).sin();
        assert_eq!(eval(&e, &mut env).unwrap().to_bits(), want.to_bits());
        let e = parse("cwiggle(0,1,0.0125)").unwrap();
        assert_eq!(eval(&e, &mut env).unwrap().to_bits(), (1.0 - ((omega * 37.0) * 1e-5).cos()).to_bits());
        assert_eq!(eval(&parse("ramp(0,10)").unwrap(), &mut env), Ok(3.7));
        assert_eq!(eval(&parse("vdisplace(1,2)").unwrap(), &mut env).unwrap(), 1.0 + 2.0 * 37.0 * 1e-5);
        assert_eq!(eval(&parse("swiggle(0,1,0)").unwrap(), &mut env).map_err(|e| e.message), Err(BAD_MATH.into()));
        // At the first step of a run the phase is 0: swiggle gives x exactly.
        env.clock = Some(StepClock { step: 100, beginstep: 100, endstep: 200, dt: 1e-5 });
        assert_eq!(eval(&parse("swiggle(0.5,1,3)").unwrap(), &mut env), Ok(0.5));
    }

    #[test]
    fn stagger_and_logfreq() {
        let mut env = Env::new();
        let at = |env: &mut Env, step: i64, s: &str| {
            env.clock = Some(StepClock { step, beginstep: 0, endstep: 1000, dt: 1.0 });
            eval(&parse(s).unwrap(), env).unwrap()
        };
        // doc/src/variable.rst: stagger(1000,100) gives 100,1000,1100,2000,…; logfreq(100,4,10)
        // gives 100,200,300,400,1000,2000,3000,4000,10000,…
        assert_eq!(at(&mut env, 0, "stagger(1000,100)"), 100.0);
        assert_eq!(at(&mut env, 100, "stagger(1000,100)"), 1000.0);
        assert_eq!(at(&mut env, 1000, "stagger(1000,100)"), 1100.0);
        assert_eq!(at(&mut env, 0, "logfreq(100,4,10)"), 100.0);
        assert_eq!(at(&mut env, 100, "logfreq(100,4,10)"), 200.0);
        assert_eq!(at(&mut env, 400, "logfreq(100,4,10)"), 1000.0);
        assert_eq!(at(&mut env, 4000, "logfreq(100,4,10)"), 10000.0);
    }

    #[test]
    fn operands_evaluate_left_to_right_without_short_circuit() {
        let mut env = Env::new();
        let e = parse("0 && c_a[2] || v_a + c_b[v_i]").unwrap();
        assert_eq!(eval(&e, &mut env), Ok(1.0));
        assert_eq!(env.calls, ["c_aSome(2)", "v_a", "v_i", "c_bSome(2)"]);
    }

    #[test]
    fn random_matches_lmp() {
        // Same lmp sequence as in random.rs, through the formula layer.
        let mut env = Env::new();
        let e = parse("random(0,1,12345)").unwrap();
        assert_eq!(eval(&e, &mut env), Ok(0.86995309591293334961));
        let e = parse("normal(0,1,1)").unwrap();
        env.random_uniform(1);
        assert_eq!(eval(&e, &mut env), Ok(-0.22060725448637513724));
    }
}
