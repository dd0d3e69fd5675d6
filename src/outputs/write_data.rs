//! `write_data` for `atom_style sphere` (`src/write_data.cpp`, `AtomVec::write_data`,
//! `AtomVecSphere::pack_data_pre`): header, box, `Atoms # sphere` (id type diameter density x y z ix iy iz)
//! and `Velocities` (id vx vy vz wx wy wz), every number in {fmt}'s shortest round-trip form, so a
//! state identical to LAMMPS's gives a byte-identical file.


use crate::engine::system::System;
use crate::formats::cfmt::shortest;

/// The version string LAMMPS 29Sep2021 writes in the first line.
pub const LAMMPS_VERSION: &str = "29 Sep 2021";

/// The whole file as text, atoms in storage order.
pub fn render(sys: &System) -> String {
    let a = &sys.atoms;
    let d = &sys.domain;
    let mut s = String::with_capacity(120 * a.len() + 256);
    s += &format!("LAMMPS data file via write_data, version {}, timestep = {}\n\n", LAMMPS_VERSION, sys.step);
    s += &format!("{} atoms\n{} atom types\n", a.len(), sys.ntypes);
    s += &format!("\n{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n", shortest(d.lo[0]), shortest(d.hi[0]), shortest(d.lo[1]), shortest(d.hi[1]), shortest(d.lo[2]), shortest(d.hi[2]));
    if d.triclinic {
        s += &format!("{} {} {} xy xz yz\n", shortest(d.xy), shortest(d.xz), shortest(d.yz));
    }
    if a.is_empty() {
        return s;
    }
    s += "\nAtoms # sphere\n\n";
    for i in 0..a.len() {
        let r = a.radius[i];
        // pack_data_pre: diameter = 2 r, density = m / ((4 PI/3) r^3) in this operation order.
        let density = if r != 0.0 { a.rmass[i] / (4.0 * std::f64::consts::PI / 3.0 * r * r * r) } else { a.rmass[i] };
        let x = &a.x[i];
        let im = &a.image[i];
        s += &format!(
            "{} {} {} {} {} {} {} {} {} {}\n",
            a.tag[i],
            a.kind[i],
            shortest(r * 2.0),
            shortest(density),
            shortest(x[0]),
            shortest(x[1]),
            shortest(x[2]),
            im[0],
            im[1],
            im[2]
        );
    }
    s += "\nVelocities\n\n";
    for i in 0..a.len() {
        let v = &a.v[i];
        let w = &a.omega[i];
        s += &format!("{} {} {} {} {} {} {}\n", a.tag[i], shortest(v[0]), shortest(v[1]), shortest(v[2]), shortest(w[0]), shortest(w[1]), shortest(w[2]));
    }
    s
}

/// Crash-safe like restarts: a data file is either the old one or the whole new one.
pub fn write(path: &std::path::Path, sys: &System) -> std::io::Result<()> {
    crate::formats::write_atomically(path, render(sys).as_bytes())
}
