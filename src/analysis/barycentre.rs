//! Barycentre height z_g of the grains, eq. (22)-(24) of the thesis: z_g = ∫ z dm / ∫ dm with dm = ρ Φ(z) dV.
//! With Φ(z) built from exact sphere volumes, eq. (24) reduces exactly to the mass-weighted mean of the centres
//! (each sphere's volume is centred on its centre), which is what we compute; `from_profile` evaluates the
//! discretised eq. (24) on a binned profile, used to check the two agree. No LAMMPS counterpart (the thesis' scripts).

use super::profile::Profile;

/// Mass-weighted mean height Σ m z / Σ m. NaN when there is no mass.
pub fn barycentre_z(z: &[f64], mass: &[f64]) -> f64 {
    let (mut mz, mut m) = (0.0, 0.0);
    for (zi, mi) in z.iter().zip(mass) {
        mz += mi * zi;
        m += mi;
    }
    mz / m
}

/// Eq. (24) on a binned profile: Σ z_k Φ_k / Σ Φ_k, z_k the bin centres (bins of equal width and cross-section).
pub fn from_profile(p: &Profile) -> f64 {
    let (mut zf, mut f) = (0.0, 0.0);
    for (k, phi) in p.phi.iter().enumerate() {
        zf += p.centre(k) * phi;
        f += phi;
    }
    zf / f
}

/// Masses of the grains: the dump's `mass` column if it has one, else a uniform density (m ∝ r³).
pub fn masses(mass_column: Option<&[f64]>, radii: &[f64]) -> Vec<f64> {
    match mass_column {
        Some(m) => m.to_vec(),
        None => radii.iter().map(|r| r * r * r).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::profile::phi_z;
    use super::*;

    #[test]
    fn eq24_on_exact_profile_equals_mass_weighted_mean() {
        // Polydisperse column of spheres: the discretised eq. (24) converges to Σ m z / Σ m with the bin width
        // squared (midpoint rule on a piecewise-polynomial Φ); at width 1e-3 the difference is below 1e-6.
        let sph: Vec<(f64, f64)> =
            (0..40).map(|i| (0.6 + 0.37 * i as f64 + 0.05 * ((i * 7) % 5) as f64, 0.4 + 0.02 * (i % 6) as f64)).collect();
        let z: Vec<f64> = sph.iter().map(|s| s.0).collect();
        let r: Vec<f64> = sph.iter().map(|s| s.1).collect();
        let zg = barycentre_z(&z, &masses(None, &r));
        let p = phi_z(&sph, 1.0, 0.0, 17.0, 1e-3);
        let zp = from_profile(&p);
        assert!((zg - zp).abs() < 1e-6, "{zg} vs {zp}");
        // And it is not the plain mean of the centres (radii differ), so the weighting is exercised.
        let plain = z.iter().sum::<f64>() / z.len() as f64;
        assert!((plain - zg).abs() > 1e-3);
    }
}
