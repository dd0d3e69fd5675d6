//! Volume-fraction profiles Φ(z) and Φ(r) from the exact volume of each sphere inside each bin (not centre
//! counting), as in chapter III of the thesis ("méthodes géométriques standards"). LAMMPS has no counterpart
//! (its `compute chunk/atom` + `fix ave/chunk` counts centres); this is what the thesis' Python scripts did.
//!
//! Φ(z): the part of a sphere between two horizontal planes is a difference of spherical caps, exact in closed
//! form. Φ(r): the part of a sphere inside a vertical cylinder (coaxial with the container) has no elementary
//! closed form, so it is integrated over horizontal slices: each slice of the sphere is a disk whose overlap with
//! the cylinder's disk is a circle–circle lens (exact), and the lens area is integrated over height by
//! Gauss–Legendre in the angle θ (z = R sin θ, removing the square-root end points), split where the lens changes
//! form; the integrand is then smooth on each piece and 24 points give ~1e-13 relative (tested against the
//! coaxial closed form and the tiling sum).

use std::f64::consts::PI;

/// Volume of the sphere (centre height `zc`, radius `r`) between the planes `z = a` and `z = b` (`a <= b`).
pub fn sphere_slab_volume(zc: f64, r: f64, a: f64, b: f64) -> f64 {
    // Primitive of the slice area π(r² - t²): F(t) = π(r² t - t³/3), with t clamped to [-r, r].
    let f = |t: f64| {
        let t = t.clamp(-r, r);
        PI * (r * r * t - t * t * t / 3.0)
    };
    (f(b - zc) - f(a - zc)).max(0.0)
}

/// Area of the disk (centre height `yc`, radius `r`) between the lines `y = a` and `y = b` (`a <= b`): the 2-d
/// counterpart of `sphere_slab_volume`, for the area fractions of a 2-d dump.
pub fn disk_strip_area(yc: f64, r: f64, a: f64, b: f64) -> f64 {
    // Primitive of the chord length 2 sqrt(r² - t²): F(t) = t sqrt(r² - t²) + r² asin(t / r), t clamped to [-r, r].
    let f = |t: f64| {
        let t = t.clamp(-r, r);
        t * (r * r - t * t).max(0.0).sqrt() + r * r * (t / r).clamp(-1.0, 1.0).asin()
    };
    if r <= 0.0 {
        return 0.0;
    }
    (f(b - yc) - f(a - yc)).max(0.0)
}

/// How much of one particle lies between two heights: a sphere's volume in 3-d, a disk's area in 2-d.
pub type SlabMeasure = fn(f64, f64, f64, f64) -> f64;

/// Area of the intersection of two disks of radii `a` and `r` whose centres are `d` apart.
pub fn disk_overlap_area(a: f64, r: f64, d: f64) -> f64 {
    if a <= 0.0 || r <= 0.0 {
        return 0.0;
    }
    if d >= a + r {
        return 0.0;
    }
    if d <= (a - r).abs() {
        let m = a.min(r);
        return PI * m * m;
    }
    // Lens: sum of the two circular segments.
    let c1 = ((d * d + a * a - r * r) / (2.0 * d * a)).clamp(-1.0, 1.0);
    let c2 = ((d * d + r * r - a * a) / (2.0 * d * r)).clamp(-1.0, 1.0);
    let k = (-d + a + r) * (d + a - r) * (d - a + r) * (d + a + r);
    a * a * c1.acos() + r * r * c2.acos() - 0.5 * k.max(0.0).sqrt()
}

/// Gauss–Legendre nodes and weights on [-1, 1], computed once by Newton iteration on P_n.
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

thread_local! {
    static GL24: Vec<(f64, f64)> = gauss_legendre(24);
}

/// Volume of the part of a sphere (radius `r`, centre at distance `d` from the axis, height `zc`) that lies inside
/// the vertical cylinder of radius `rc` around the axis and between heights `zlo` and `zhi`.
pub fn sphere_cylinder_volume(d: f64, zc: f64, r: f64, rc: f64, zlo: f64, zhi: f64) -> f64 {
    if rc <= 0.0 || zhi <= zlo {
        return 0.0;
    }
    let tlo = ((zlo - zc) / r).clamp(-1.0, 1.0);
    let thi = ((zhi - zc) / r).clamp(-1.0, 1.0);
    if thi <= tlo {
        return 0.0;
    }
    if d + r <= rc {
        return sphere_slab_volume(zc, r, zlo, zhi);
    }
    if d >= r + rc {
        return 0.0;
    }
    // In θ (t = sin θ), the slice radius is r cos θ; the lens changes form where r cos θ = |rc - d| or rc + d.
    let mut cuts = vec![tlo.asin(), thi.asin()];
    for a in [(rc - d).abs(), rc + d] {
        if a < r {
            let th = (a / r).acos();
            for c in [-th, th] {
                if c > cuts[0] && c < cuts[1] {
                    cuts.push(c);
                }
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    GL24.with(|gl| {
        let mut v = 0.0;
        for w in cuts.windows(2) {
            let (t0, t1) = (w[0], w[1]);
            let (h, m) = (0.5 * (t1 - t0), 0.5 * (t1 + t0));
            for &(x, wt) in gl {
                let th = m + h * x;
                // dz = r cos θ dθ
                v += wt * h * disk_overlap_area(r * th.cos(), rc, d) * r * th.cos();
            }
        }
        v
    })
}

/// A binned profile: bin `k` spans `[lo + k·width, lo + (k+1)·width)`; `phi[k]` is the solid fraction of that bin.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub lo: f64,
    pub width: f64,
    pub phi: Vec<f64>,
}

impl Profile {
    pub fn centre(&self, k: usize) -> f64 {
        self.lo + (k as f64 + 0.5) * self.width
    }
    pub fn hi(&self) -> f64 {
        self.lo + self.width * self.phi.len() as f64
    }
}

/// Φ(z) from `zlo` up in bins of `width`, enough bins to reach `zhi` (the last one may end above it), for spheres
/// `(z, r)` in a container of horizontal cross-section `area`.
pub fn phi_z(spheres: &[(f64, f64)], area: f64, zlo: f64, zhi: f64, width: f64) -> Profile {
    phi_z_of(spheres, area, zlo, zhi, width, sphere_slab_volume)
}

/// `phi_z` with the particles' measure between two heights given: `disk_strip_area` makes it the area fraction
/// Φ(y) of disks in a 2-d box (`area` is then the box's width).
pub fn phi_z_of(spheres: &[(f64, f64)], area: f64, zlo: f64, zhi: f64, width: f64, slab: SlabMeasure) -> Profile {
    let nb = (((zhi - zlo) / width).ceil() as usize).max(1);
    let mut vol = vec![0.0; nb];
    for &(z, r) in spheres {
        let k0 = (((z - r - zlo) / width).floor().max(0.0) as usize).min(nb - 1);
        let k1 = (((z + r - zlo) / width).floor().max(0.0) as usize).min(nb - 1);
        for (k, v) in vol.iter_mut().enumerate().take(k1 + 1).skip(k0) {
            let a = zlo + k as f64 * width;
            *v += slab(z, r, a, a + width);
        }
    }
    let bin_vol = area * width;
    Profile { lo: zlo, width, phi: vol.into_iter().map(|v| v / bin_vol).collect() }
}

/// Solid volume of the spheres between heights `a` and `b`.
pub fn solid_volume_between(spheres: &[(f64, f64)], a: f64, b: f64) -> f64 {
    solid_between_of(spheres, a, b, sphere_slab_volume)
}

/// `solid_volume_between` with the particles' measure given (disks' area in 2-d).
pub fn solid_between_of(spheres: &[(f64, f64)], a: f64, b: f64, slab: SlabMeasure) -> f64 {
    spheres.iter().map(|&(z, r)| slab(z, r, a, b)).sum()
}

/// Φ(r) in annuli from the axis out to `rmax`, counting only the part of each sphere between `zlo` and `zhi`.
/// `spheres` are `(distance from axis, z, radius)`. The annuli are `rmax / n` wide with n = ⌈rmax / width⌉, so
/// the last one ends at the wall: an annulus reaching past it would count empty space outside the container.
pub fn phi_r(spheres: &[(f64, f64, f64)], rmax: f64, zlo: f64, zhi: f64, width: f64) -> Profile {
    let nb = ((rmax / width).ceil() as usize).max(1);
    let width = rmax / nb as f64;
    let mut vol = vec![0.0; nb];
    for &(d, z, r) in spheres {
        if z + r <= zlo || z - r >= zhi {
            continue;
        }
        let k0 = (((d - r) / width).floor().max(0.0) as usize).min(nb - 1);
        let k1 = (((d + r) / width).floor().max(0.0) as usize).min(nb - 1);
        // Volume inside radius ρ, differenced between the annulus' radii. It never decreases with ρ, but its
        // quadrature can by an ulp where an annulus holds (almost) nothing of the sphere: held non-decreasing, so no
        // annulus gets a negative volume and the annuli still sum to the sphere's part inside the wall.
        let mut inner = if k0 == 0 { 0.0 } else { sphere_cylinder_volume(d, z, r, k0 as f64 * width, zlo, zhi) };
        for (k, v) in vol.iter_mut().enumerate().take(k1 + 1).skip(k0) {
            let outer = sphere_cylinder_volume(d, z, r, (k + 1) as f64 * width, zlo, zhi).max(inner);
            *v += outer - inner;
            inner = outer;
        }
    }
    let h = zhi - zlo;
    let phi = vol
        .into_iter()
        .enumerate()
        .map(|(k, v)| {
            let (r0, r1) = (k as f64 * width, (k + 1) as f64 * width);
            v / (PI * (r1 * r1 - r0 * r0) * h)
        })
        .collect();
    Profile { lo: 0.0, width, phi }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball(r: f64) -> f64 {
        4.0 / 3.0 * PI * r * r * r
    }

    #[test]
    fn caps_match_the_textbook_formula() {
        // A cap of height h of a sphere of radius R has volume π h² (3R - h)/3.
        let (r, zc) = (0.7, 2.0);
        for h in [0.0, 0.1, 0.35, 0.7, 1.2, 1.4] {
            let cap = PI * h * h * (3.0 * r - h) / 3.0;
            let v = sphere_slab_volume(zc, r, zc + r - h, 100.0);
            assert!((v - cap).abs() <= 1e-14 * ball(r), "h={h}: {v} vs {cap}");
        }
        assert_eq!(sphere_slab_volume(zc, r, -5.0, 5.0), ball(r));
        assert_eq!(sphere_slab_volume(zc, r, 3.0, 5.0), 0.0);
    }

    #[test]
    fn single_sphere_cut_by_bins_gives_cap_differences() {
        // A sphere of radius 0.5 at z = 1.23 in bins of 0.1 from 0: each bin holds the difference of two caps
        // (cap of height h: π h² (3R - h) / 3), and the bins sum to the whole sphere.
        let (zc, r) = (1.23, 0.5);
        let p = phi_z(&[(zc, r)], 2.0, 0.0, 2.0, 0.1);
        let cap_below = |z: f64| {
            let h = (z - (zc - r)).clamp(0.0, 2.0 * r);
            PI * h * h * (3.0 * r - h) / 3.0
        };
        let mut total = 0.0;
        for (k, phi) in p.phi.iter().enumerate() {
            let (a, b) = (k as f64 * 0.1, (k + 1) as f64 * 0.1);
            let want = (cap_below(b) - cap_below(a)) / (2.0 * 0.1);
            assert!((phi - want).abs() < 1e-13, "bin {k}: {phi} vs {want}");
            total += phi * 2.0 * 0.1;
        }
        assert!((total - ball(r)).abs() < 1e-14);
        assert!(p.phi[7] > 0.0 && p.phi[17] > 0.0 && p.phi[7] < p.phi[12] && p.phi[6] == 0.0 && p.phi[18] == 0.0);
    }

    #[test]
    fn disk_strips_tile_the_disk() {
        // Whole disk, half disk, and strips that tile it add up to pi r^2.
        let r = 0.7;
        assert!((disk_strip_area(1.0, r, -5.0, 5.0) - PI * r * r).abs() < 1e-14);
        assert!((disk_strip_area(1.0, r, 1.0, 9.0) - 0.5 * PI * r * r).abs() < 1e-14);
        let sum: f64 = (0..10).map(|k| disk_strip_area(1.0, r, 0.3 + 0.14 * k as f64, 0.3 + 0.14 * (k + 1) as f64)).sum();
        assert!((sum - PI * r * r).abs() < 1e-13, "{sum}");
        // A strip through the centre of width 2h: 2 (h sqrt(r² - h²) + r² asin(h / r)).
        let h = 0.2;
        assert!((disk_strip_area(1.0, r, 1.0 - h, 1.0 + h) - 2.0 * (h * (r * r - h * h).sqrt() + r * r * (h / r).asin())).abs() < 1e-14);
    }

    #[test]
    fn lens_limits() {
        assert!((disk_overlap_area(1.0, 2.0, 0.5) - PI).abs() < 1e-15);
        assert_eq!(disk_overlap_area(1.0, 1.0, 2.0), 0.0);
        // Two unit disks at distance 1: 2π/3 - √3/2.
        let exact = 2.0 * PI / 3.0 - 3f64.sqrt() / 2.0;
        assert!((disk_overlap_area(1.0, 1.0, 1.0) - exact).abs() < 1e-14);
    }

    #[test]
    fn coaxial_sphere_cylinder_matches_closed_form() {
        // Sphere centred on the axis: V = 4π/3 (R³ - (R² - ρ²)^{3/2}) for ρ < R.
        let r: f64 = 0.5;
        for rho in [0.05f64, 0.2, 0.37, 0.49999] {
            let exact = 4.0 * PI / 3.0 * (r * r * r - (r * r - rho * rho).powf(1.5));
            let v = sphere_cylinder_volume(0.0, 0.0, r, rho, -1.0, 1.0);
            assert!((v - exact).abs() < 1e-12 * ball(r), "ρ={rho}: {v} vs {exact}");
        }
    }

    #[test]
    fn annuli_tile_an_off_axis_sphere() {
        // Off-axis sphere, cut in z as well: the annuli sum to the slab volume, and the quadrature agrees with
        // a brute-force midpoint integration of the lens area to the integration's own accuracy.
        let (d, zc, r) = (0.83, 1.0, 0.5);
        let p = phi_r(&[(d, zc, r)], 2.0, 0.8, 3.0, 0.05);
        let tot: f64 = p.phi.iter().enumerate().map(|(k, f)| {
            let (r0, r1) = (k as f64 * 0.05, (k + 1) as f64 * 0.05);
            f * PI * (r1 * r1 - r0 * r0) * 2.2
        }).sum();
        let want = sphere_slab_volume(zc, r, 0.8, 3.0);
        assert!((tot - want).abs() < 1e-12 * want, "{tot} vs {want}");
        let n = 200_000;
        let mut brute = 0.0;
        for i in 0..n {
            let z = -r + (i as f64 + 0.5) * 2.0 * r / n as f64;
            brute += disk_overlap_area((r * r - z * z).sqrt(), 0.9, d) * 2.0 * r / n as f64;
        }
        let v = sphere_cylinder_volume(d, 0.0, r, 0.9, -1.0, 1.0);
        assert!((v - brute).abs() < 1e-8 * ball(r), "{v} vs {brute}");
    }
}
