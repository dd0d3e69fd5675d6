//! The Park–Miller "minimal standard" generator that LAMMPS calls `RanPark` (`src/random_park.cpp`),
//! written from the published algorithm (Park & Miller, CACM 31 (1988) 1192). LAMMPS seeds it per atom
//! from a hash of the atom's coordinates (`displace_atoms random`, `velocity loop geom`,
//! `set type/fraction`) so that results do not depend on which process owns an atom; we do the same.

/// One Park–Miller stream with LAMMPS's polar Box–Muller pair cache.
#[derive(Clone, Debug)]
pub struct RanPark {
    seed: i32,
    second: Option<f64>,
}

const IA: i32 = 16807;
const IM: i32 = 2147483647;
const IQ: i32 = 127773;
const IR: i32 = 2836;

impl RanPark {
    /// A stream from a positive seed (callers reject seed <= 0 with LAMMPS's message first).
    pub fn new(seed: i32) -> RanPark {
        RanPark { seed: seed.max(1), second: None }
    }

    /// Uniform deviate in (0,1): Schrage's method keeps 16807*seed mod (2^31-1) in 32 bits.
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / IQ;
        self.seed = IA.wrapping_mul(self.seed - k * IQ).wrapping_sub(IR.wrapping_mul(k));
        if self.seed < 0 {
            self.seed += IM;
        }
        // LAMMPS multiplies by the reciprocal (AM = 1/IM) rather than dividing: the same bits as it.
        (1.0 / IM as f64) * self.seed as f64
    }

    /// Standard normal deviate; every second call returns the cached partner.
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.second.take() {
            return s;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.second = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }

    /// Reseeds from the caller's seed and a position: Jenkins' one-at-a-time hash over the bytes of the
    /// 4-byte seed and the three doubles, each byte taken as a *signed* char as on x86 LAMMPS, then 27 bits
    /// kept (LAMMPS masks with 0x7ffffff) and five numbers discarded.
    pub fn reset_at(&mut self, seed: i32, x: &[f64; 3]) {
        let mut hash: u32 = 0;
        let mut mix = |b: u8| {
            hash = hash.wrapping_add(b as i8 as i32 as u32);
            hash = hash.wrapping_add(hash << 10);
            hash ^= hash >> 6;
        };
        for b in seed.to_le_bytes() {
            mix(b);
        }
        for v in x {
            for b in v.to_le_bytes() {
                mix(b);
            }
        }
        hash = hash.wrapping_add(hash << 3);
        hash ^= hash >> 11;
        hash = hash.wrapping_add(hash << 15);
        self.seed = (hash & 0x7ffffff) as i32;
        if self.seed == 0 {
            self.seed = 1;
        }
        for _ in 0..5 {
            self.uniform();
        }
        self.second = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_standard_check_value() {
        // Park & Miller's published check: from seed 1, the 10,000th value of the state is 1043618065.
        let mut r = RanPark::new(1);
        for _ in 0..10_000 {
            r.uniform();
        }
        assert_eq!(r.seed, 1043618065);
    }

    #[test]
    fn uniform_moments() {
        // Mean 1/2 and variance 1/12 of U(0,1); with n = 1e5 the standard errors are 9e-4 and 3e-4,
        // so 5 sigma bounds are 5e-3 and 1.5e-3.
        let mut r = RanPark::new(4928);
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|_| r.uniform()).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n as f64;
        assert!((m - 0.5).abs() < 5e-3, "{m}");
        assert!((v - 1.0 / 12.0).abs() < 1.5e-3, "{v}");
    }
}
