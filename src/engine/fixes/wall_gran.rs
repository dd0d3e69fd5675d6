//! `fix wall/gran` with a flat wall (`xplane`, `yplane`, `zplane`) or a z cylinder about the z axis, with the
//! classic `hooke`, `hooke/history` and `hertz/history` laws and the `wiggle` and `shear` motions
//! (`src/GRANULAR/fix_wall_gran.cpp`, `FixWallGran::post_force`). The law is the one the `gran/*` pair styles
//! use (`engine::contact::law::classic`); this file is the wall's geometry and per-atom shear history.

use super::wall_contact::{Grain, WallPoint};
pub use super::wall_contact::{WallHistory, WallLaw};
use crate::engine::atoms::Atoms;

/// LAMMPS's `BIG`: a NULL plane bound.
pub const BIG: f64 = 1.0e20;

/// Where the wall is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallShape {
    /// Two planes normal to `axis` at `lo` and `hi` (±BIG for NULL): an atom meets the nearer one.
    Plane { axis: usize, lo: f64, hi: f64 },
    /// A cylinder of radius `radius` about the z axis through the origin.
    ZCylinder { radius: f64 },
}

/// How the wall moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallMotion {
    Still,
    /// Oscillation along `axis`: position `amplitude (1 - cos(omega t))`, velocity `amplitude omega sin(omega t)`.
    Wiggle { axis: usize, amplitude: f64, omega: f64 },
    /// Tangential velocity `vshear` along `axis` (the surface slides; it does not move).
    Shear { axis: usize, vshear: f64 },
}

#[derive(Clone, Debug)]
pub struct WallGran {
    pub law: WallLaw,
    pub shape: WallShape,
    pub motion: WallMotion,
    /// The step the wiggle counts from (`time_origin`: the step the fix was defined at).
    pub time_origin: i64,
    /// Per atom (storage order): the history, zero when apart.
    history: Vec<WallHistory>,
}

impl WallGran {
    pub fn new(law: WallLaw, shape: WallShape, motion: WallMotion, time_origin: i64, natoms: usize) -> WallGran {
        WallGran { law, shape, motion, time_origin, history: vec![[0.0; 9]; natoms] }
    }

    pub fn keeps_history(&self) -> bool {
        self.law.keeps_history()
    }

    pub fn name(&self) -> &'static str {
        self.law.name()
    }

    /// `FixWallGran::init` at each run's setup (`WallLaw::init`).
    pub fn init(&mut self) {
        self.law.init();
    }

    /// New atoms start apart from the wall.
    pub fn grow(&mut self, natoms: usize) {
        self.history.resize(natoms, [0.0; 9]);
    }

    /// Keeps the per-atom history with its atoms after a reorder or removal.
    pub fn permute(&mut self, order: &[usize]) {
        self.history = order.iter().map(|&i| self.history.get(i).copied().unwrap_or([0.0; 9])).collect();
    }

    pub fn history(&self) -> &[WallHistory] {
        &self.history
    }

    pub fn restore_history(&mut self, h: Vec<WallHistory>) {
        self.history = h;
    }

    /// `FixWallGran::post_force` for the group's atoms, in storage order.
    pub fn post_force(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64, step: i64, history_update: bool) {
        let (mut wlo, mut whi) = match self.shape {
            WallShape::Plane { lo, hi, .. } => (lo, hi),
            WallShape::ZCylinder { .. } => (0.0, 0.0),
        };
        let mut vwall = [0.0f64; 3];
        match self.motion {
            WallMotion::Wiggle { axis, amplitude, omega } => {
                let arg = omega * (step - self.time_origin) as f64 * dt;
                if let WallShape::Plane { axis: wa, lo, hi } = self.shape {
                    if wa == axis {
                        wlo = lo + amplitude - amplitude * arg.cos();
                        whi = hi + amplitude - amplitude * arg.cos();
                    }
                }
                vwall[axis] = amplitude * omega * arg.sin();
            }
            WallMotion::Shear { axis, vshear } => vwall[axis] = vshear,
            WallMotion::Still => {}
        }
        let n = atoms.len();
        if self.history.len() < n {
            self.history.resize(n, [0.0; 9]);
        }
        let keeps = self.keeps_history();
        let jkr = self.law.jkr();
        if let (WallShape::Plane { axis, .. }, false) = (self.shape, jkr) {
            return self.plane_sweep(atoms, groupbit, axis, [wlo, whi], vwall, dt, history_update);
        }
        // LAMMPS's `rwall` is set by the cylinder branch and kept from one atom to the next.
        let mut rwall = 0.0;
        let Atoms { x, v, omega, radius, rmass, mask, f, torque, .. } = atoms;
        for i in 0..n {
            if mask[i] & groupbit == 0 {
                continue;
            }
            let xi = x[i];
            let (mut dx, mut dy, mut dz) = (0.0, 0.0, 0.0);
            match self.shape {
                WallShape::Plane { axis, .. } => {
                    let del1 = xi[axis] - wlo;
                    let del2 = whi - xi[axis];
                    let d = if del1 < del2 { del1 } else { -del2 };
                    match axis {
                        0 => dx = d,
                        1 => dy = d,
                        _ => dz = d,
                    }
                }
                WallShape::ZCylinder { radius: cylradius } => {
                    let delxy = (xi[0] * xi[0] + xi[1] * xi[1]).sqrt();
                    let delr = cylradius - delxy;
                    if delr > radius[i] {
                        dz = cylradius;
                        rwall = 0.0;
                    } else {
                        dx = -delr / delxy * xi[0];
                        dy = -delr / delxy * xi[1];
                        // rwall = -2 r_c inside the cylinder, 2 r_c outside.
                        rwall = if delxy < cylradius { -2.0 * cylradius } else { 2.0 * cylradius };
                        // LAMMPS adds the rotating cylinder's velocity to `vwall` without resetting it, so it
                        // accumulates over the atoms in contact within a step (reproduced).
                        if let WallMotion::Shear { axis, vshear } = self.motion {
                            if axis != 2 {
                                vwall[0] += vshear * xi[1] / delxy;
                                vwall[1] += -vshear * xi[0] / delxy;
                                vwall[2] = 0.0;
                            }
                        }
                    }
                }
            }
            let rsq = dx * dx + dy * dy + dz * dz;
            let rad = radius[i];
            let reach = self.law.reach(rad);
            if rsq > reach * reach {
                if keeps {
                    self.history[i] = [0.0; 9];
                }
                continue;
            }
            // JKR: a grain not yet in contact touches at its radius, one in contact holds on to the pull-off.
            if jkr && self.history[i][0] == 0.0 && rsq > rad * rad {
                self.history[i] = [0.0; 9];
                continue;
            }
            let p = WallPoint { del: [dx, dy, dz], rsq, rwall, vwall };
            let g = Grain { v: v[i], omega: omega[i], radius: rad, meff: rmass[i], f: &mut f[i], torque: &mut torque[i] };
            self.law.touch(&p, g, &mut self.history[i], dt, history_update);
        }
    }

    /// `post_force` for a flat wall and a law whose reach is the grain's radius (all but JKR): the shape's and
    /// the law's questions answered once, not per atom, for the walls most decks have (the per-atom loop was 50
    /// instructions for a grain far from the wall). The same arithmetic: `rsq` of a vector with two zero
    /// components is the square of the third, bit for bit.
    #[allow(clippy::too_many_arguments)]
    fn plane_sweep(&mut self, atoms: &mut Atoms, groupbit: u32, axis: usize, [wlo, whi]: [f64; 2], vwall: [f64; 3], dt: f64, history_update: bool) {
        let n = atoms.len();
        let keeps = self.keeps_history();
        let Atoms { x, v, omega, radius, rmass, mask, f, torque, .. } = atoms;
        let (x, mask, radius, history) = (&x[..n], &mask[..n], &radius[..n], &mut self.history[..n]);
        for i in 0..n {
            if mask[i] & groupbit == 0 {
                continue;
            }
            let c = x[i][axis];
            let (del1, del2) = (c - wlo, whi - c);
            let d = if del1 < del2 { del1 } else { -del2 };
            let (rsq, rad) = (d * d, radius[i]);
            if rsq > rad * rad {
                if keeps {
                    history[i] = [0.0; 9];
                }
                continue;
            }
            let mut del = [0.0; 3];
            del[axis] = d;
            let p = WallPoint { del, rsq, rwall: 0.0, vwall };
            let g = Grain { v: v[i], omega: omega[i], radius: rad, meff: rmass[i], f: &mut f[i], torque: &mut torque[i] };
            self.law.touch(&p, g, &mut history[i], dt, history_update);
        }
    }
}
