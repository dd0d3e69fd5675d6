//! What the fuzz targets share: a formula environment that answers every kind of reference, so the
//! fuzzer reaches the evaluator's arithmetic and not only its "unknown name" errors.

use sablier::script::formula::{EvalError, FormulaEnv, StepClock};
use sablier::script::random::EqualRandom;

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
