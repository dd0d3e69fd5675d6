//! `compute pressure` (`compute_pressure.cpp`): the scalar pressure and the pressure tensor (xx yy zz xy xz yz)
//! from a temperature's kinetic part and the virial of the pair style and of the fixes that tally one. Thermo's
//! `press` and `pxx` ... `pyz` are LAMMPS's `thermo_press`, this compute on thermo's temperature.

use super::super::domain::Domain;

/// Which parts a pressure sums (`keflag`, `pairflag`, `fixflag`), and the temperature of the kinetic part.
#[derive(Clone, Debug, PartialEq)]
pub struct Pressure {
    /// The temperature compute's ID; `None` for `NULL` (no kinetic part is then allowed).
    pub temp: Option<String>,
    pub ke: bool,
    pub pair: bool,
    /// Fix virials: no fix of a granular deck tallies one in LAMMPS 29Sep2021 (fix wall/gran, wall/gran/region,
    /// setforce, aveforce, gravity ... leave `virial_global_flag` 0), so the flag is kept and adds nothing.
    pub fix: bool,
}

impl Pressure {
    /// Thermo's `thermo_press`: every part, on thermo's temperature.
    pub const THERMO: Pressure = Pressure { temp: None, ke: true, pair: true, fix: true };

    /// `virial_compute`: the contributions summed onto zeros (so a -0 tally reads +0, as in LAMMPS).
    fn virial(&self, pair: Option<&[f64; 6]>) -> [f64; 6] {
        let mut v = [0.0; 6];
        if let Some(p) = pair.filter(|_| self.pair) {
            for (s, x) in v.iter_mut().zip(p) {
                *s += x;
            }
        }
        v
    }

    /// `compute_scalar`. `pair`: the pair style's virial (None without a pair style); `kinetic`: the temperature
    /// and its degrees of freedom when `ke`. nktv2p is 1 in the unit styles sablier runs (lj, si).
    pub fn scalar(&self, pair: Option<&[f64; 6]>, kinetic: Option<(f64, f64)>, boltz: f64, domain: &Domain) -> f64 {
        let v = self.virial(pair);
        let p = domain.prd();
        let ke = kinetic.filter(|_| self.ke).map(|(t, dof)| dof * boltz * t);
        if domain.dimension == 3 {
            let inv_volume = 1.0 / (p[0] * p[1] * p[2]);
            match ke {
                Some(k) => (k + v[0] + v[1] + v[2]) / 3.0 * inv_volume,
                None => (v[0] + v[1] + v[2]) / 3.0 * inv_volume,
            }
        } else {
            let inv_volume = 1.0 / (p[0] * p[1]);
            match ke {
                Some(k) => (k + v[0] + v[1]) / 2.0 * inv_volume,
                None => (v[0] + v[1]) / 2.0 * inv_volume,
            }
        }
    }

    /// `compute_vector`: the tensor from the temperature's kinetic energy tensor when `ke`. In 2-D the in-plane
    /// components xx, yy, xy, the others 0.
    pub fn vector(&self, pair: Option<&[f64; 6]>, ke_tensor: Option<[f64; 6]>, domain: &Domain) -> [f64; 6] {
        let v = self.virial(pair);
        let p = domain.prd();
        let ke = ke_tensor.filter(|_| self.ke);
        let inv_volume = if domain.dimension == 3 { 1.0 / (p[0] * p[1] * p[2]) } else { 1.0 / (p[0] * p[1]) };
        let one = |i: usize| match ke {
            Some(k) => (k[i] + v[i]) * inv_volume,
            None => v[i] * inv_volume,
        };
        if domain.dimension == 3 {
            [one(0), one(1), one(2), one(3), one(4), one(5)]
        } else {
            [one(0), one(1), 0.0, one(3), 0.0, 0.0]
        }
    }
}
