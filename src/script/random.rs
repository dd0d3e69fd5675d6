//! The random number generator behind `random()` and `normal()` in formulas: the universal generator of
//! Marsaglia, Zaman and Tsang (Stat. Prob. Lett. 9 (1990) 35), which LAMMPS uses as `RanMars`
//! (`src/random_mars.cpp`). Written here from the published algorithm; checked against `lmp` output.

/// Marsaglia–Zaman–Tsang lagged Fibonacci generator with a Weyl sequence, 24-bit resolution.
#[derive(Debug, Clone)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    /// Polar Box–Muller gives two normals; the second is kept for the next call, as LAMMPS does.
    saved: Option<f64>,
}

/// Largest seed LAMMPS accepts ("Invalid seed for Marsaglia random # generator" above it).
pub const MAX_SEED: i64 = 900_000_000;

const CD: f64 = 7654321.0 / 16777216.0;
const CM: f64 = 16777213.0 / 16777216.0;

impl RanMars {
    /// Seeds the generator; seeds outside 1..=[`MAX_SEED`] are folded into range (callers report
    /// LAMMPS's error before getting here, this only keeps arbitrary input from misbehaving).
    pub fn new(seed: i64) -> RanMars {
        let seed = if (1..=MAX_SEED).contains(&seed) { seed } else { seed.rem_euclid(MAX_SEED) + 1 };
        // The published initialisation: two seeds in 0..31328 and 0..30081 give four small
        // state integers, from which 97 24-bit fractions are assembled bit by bit.
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let mut i = (ij / 177) % 177 + 2;
        let mut j = ij % 177 + 2;
        let mut k = (kl / 169) % 178 + 1;
        let mut l = kl % 169;
        let mut u = [0.0; 98];
        for slot in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *slot = s;
        }
        let mut r = RanMars { u, i97: 97, j97: 33, c: 362436.0 / 16777216.0, saved: None };
        // LAMMPS discards the first number after seeding.
        r.uniform();
        r
    }

    /// Uniform deviate in [0,1).
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 = if self.i97 == 1 { 97 } else { self.i97 - 1 };
        self.j97 = if self.j97 == 1 { 97 } else { self.j97 - 1 };
        self.c -= CD;
        if self.c < 0.0 {
            self.c += CM;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }

    /// Standard normal deviate (polar Box–Muller; every second call returns the saved partner).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(v) = self.saved.take() {
            return v;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.saved = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}

/// The single generator of equal-style formulas: created with the seed of the first
/// `random()`/`normal()` call and shared by all later calls, whatever their seed (LAMMPS semantics).
/// An interpreter embeds one and forwards [`crate::script::eval::FormulaEnv::random_uniform`] and
/// `random_gaussian` to it.
#[derive(Debug, Clone, Default)]
pub struct EqualRandom {
    generator: Option<RanMars>,
}

impl EqualRandom {
    fn get(&mut self, seed: i64) -> &mut RanMars {
        self.generator.get_or_insert_with(|| RanMars::new(seed))
    }

    pub fn uniform(&mut self, seed: i64) -> f64 {
        self.get(seed).uniform()
    }

    pub fn gaussian(&mut self, seed: i64) -> f64 {
        self.get(seed).gaussian()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_lmp_sequence() {
        // lmp 29Sep2021: `print "$(random(0,1,12345)) $(random(0,1,1)) $(normal(0,1,1)) $(normal(0,1,1))"`
        // printed 0.86995309591293334961 0.010425925254821777344 -0.22060725448637513724
        // -0.47322402546230701859 (one generator, seeded by the first call). Exact equality:
        // the generator does only exact 24-bit arithmetic, and ln/sqrt are the same libm calls.
        let mut r = EqualRandom::default();
        assert_eq!(r.uniform(12345), 0.86995309591293334961);
        assert_eq!(r.uniform(1), 0.010425925254821777344);
        assert_eq!(r.gaussian(1), -0.22060725448637513724);
        assert_eq!(r.gaussian(1), -0.47322402546230701859);
    }

    #[test]
    fn any_seed_is_safe() {
        for s in [i64::MIN, -1, 0, 1, MAX_SEED, MAX_SEED + 1, i64::MAX] {
            let x = RanMars::new(s).uniform();
            assert!((0.0..1.0).contains(&x));
        }
    }
}
