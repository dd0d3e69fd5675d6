//! `fix nph/sphere` (`fix_nph_sphere.cpp` over `fix_nh_sphere.cpp` and `fix_nh.cpp`): the Nose-Hoover barostat of
//! Martyna, Tobias and Klein (with the MTK correction terms and a Nose-Hoover chain on the barostat) driving the box
//! towards a target pressure, with nve/sphere's half-kicks of velocity and spin between its half-steps. The box
//! changes in `initial_integrate` (two half-step remaps around the drift), as LAMMPS's `FixNH::remap`, so the
//! neighbor check and the ghosts' shifts see it as they see fix deform's. Its temperature is a `temp/sphere` on
//! group all (LAMMPS's `ID_temp`), its pressure a `compute pressure` on that temperature (`ID_press`), or the
//! computes `fix_modify temp|press` named (`Measures`, `FixNH::modify_param`); the operations follow LAMMPS's
//! expressions one by one, so the run matches `lmp` to the bit.

use crate::engine::atoms::Atoms;
use crate::engine::compute::{Compute, ComputeKind, Ctx, Pressure, Temp, TempStyle};
use crate::engine::domain::Domain;
use crate::engine::fixes::deform::RunSpan;
use crate::engine::neighbor::PairList;
use crate::engine::Vec3;

/// Which diagonal components share one pressure (`couple`, and `iso` = xyz).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Couple {
    None,
    Xyz,
    Xy,
    Yz,
    Xz,
}

/// How many box degrees of freedom the barostat moves (`pstyle`): one (iso), three (aniso), six (tri).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PStyle {
    Iso,
    Aniso,
    Triclinic,
}

/// The deck's settings (FixNH's keywords), components in LAMMPS's Voigt order xx yy zz yz xz xy.
#[derive(Clone, Debug)]
pub struct Barostat {
    pub p_start: [f64; 6],
    pub p_stop: [f64; 6],
    pub p_period: [f64; 6],
    pub p_flag: [bool; 6],
    pub pcouple: Couple,
    pub drag: f64,
    /// `pchain`: the length of the barostat's thermostat chain (0: none).
    pub mpchain: usize,
    pub mtk: bool,
    /// `ploop`.
    pub nc_pchain: i64,
    /// `nreset`: steps between resets of the reference cell (0: never).
    pub nreset_h0: i64,
    /// `scaleyz`, `scalexz`, `scalexy`.
    pub scale: [bool; 3],
    pub flip: bool,
    pub fixedpoint: Vec3,
    /// `ptemp`.
    pub p_temp: Option<f64>,
    /// A single component was given (`x`, `y`, `z`, `yz`, `xz`, `xy`): the target is a stress, not a pressure.
    pub deviatoric: bool,
    /// The moment of inertia prefactor: 0.4 for spheres, 0.5 with `disc`.
    pub inertia: f64,
    /// `dilate ID`: the group whose atoms move with the box (None: `all`).
    pub dilate: Option<u32>,
}

impl Barostat {
    /// FixNH's defaults on this box: tilt factors scale with the box when they are not zero.
    pub fn defaults(domain: &Domain) -> Barostat {
        let three = domain.dimension == 3 && domain.periodic(2);
        Barostat {
            p_start: [0.0; 6],
            p_stop: [0.0; 6],
            p_period: [0.0; 6],
            p_flag: [false; 6],
            pcouple: Couple::None,
            drag: 0.0,
            mpchain: 3,
            mtk: true,
            nc_pchain: 1,
            nreset_h0: 0,
            scale: [three && domain.yz != 0.0, three && domain.xz != 0.0, domain.periodic(1) && domain.xy != 0.0],
            flip: true,
            fixedpoint: 0.5 * (domain.lo + domain.hi),
            p_temp: None,
            deviatoric: false,
            inertia: 0.4,
            dilate: None,
        }
    }
}

/// FixNH's refusals, in LAMMPS's words.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NhError {
    /// The temperature compute's own failure (`Temperature compute degrees of freedom < 0`).
    #[error("{0}")]
    Temperature(String),
    #[error("Pressure control must be used with fix nph/sphere")]
    NoPressure,
    #[error("Invalid fix nvt/npt/nph command for a 2d simulation")]
    TwoD,
    #[error("Invalid fix nvt/npt/nph command pressure settings")]
    Settings,
    #[error("Invalid fix nvt/npt/nph pressure settings")]
    Unequal,
    #[error("Cannot use fix nvt/npt/nph on a non-periodic dimension")]
    NonPeriodic,
    #[error("Cannot use fix nvt/npt/nph on a 2nd non-periodic dimension")]
    NonPeriodic2nd,
    #[error("Cannot use fix nvt/npt/nph with tilt scaling along a non-periodic dimension")]
    ScaleNonPeriodic,
    #[error("Cannot use fix nvt/npt/nph with both tilt dynamics and tilt scaling")]
    ScaleAndDynamics,
    #[error("Can not specify Pxy/Pxz/Pyz in fix nvt/npt/nph with non-triclinic box")]
    NotTriclinic,
    #[error("Fix nvt/npt/nph damping parameters must be > 0.0")]
    Damping,
    #[error("Cannot use fix npt and fix deform on same component of stress tensor")]
    Deform,
    #[error("Fix nvt/npt/nph/sphere require extended particles")]
    NotExtended,
    #[error("Current temperature too close to zero, consider using ptemp setting")]
    ColdStart,
    #[error("Non-numeric pressure - simulation unstable")]
    NonNumeric,
    #[error("Fix npt/nph has tilted box too far in one step - periodic cell is too far from equilibrium state")]
    TiltTooFar,
}

/// LAMMPS's `DELTAFLIP`, `TILTMAX`, `EPSILON` of fix_nh.cpp.
const DELTAFLIP: f64 = 0.1;
const TILTMAX: f64 = 1.5;
const EPSILON: f64 = 1.0e-6;

/// The computes the barostat reads (FixNH's `temperature` and `pressure`): by default its own temp/sphere on group
/// all and a pressure of every part on it; `fix_modify temp|press` names others, which the interpreter resolves
/// into `temperature` and `pressure` at each run's setup (`FixNH::init` finds them by ID there).
#[derive(Clone, Debug)]
pub struct Measures {
    /// The IDs `fix_modify` gave (None: the fix's own).
    pub temp_id: Option<String>,
    pub press_id: Option<String>,
    /// A temperature without a velocity bias (temp or temp/sphere): the fix's half-kicks never remove one.
    pub temperature: Compute,
    /// The pressure's parts; its kinetic part is always `temperature`'s.
    pub pressure: Pressure,
}

impl Measures {
    /// FixNPHSphere's own computes: `ID_temp all temp/sphere` and `ID_press all pressure ID_temp`.
    pub fn own(fix_id: &str, dimension: usize) -> Measures {
        let temp = Temp::new(TempStyle::Sphere { rotate: false, bias: None }, dimension);
        let temperature = Compute { id: format!("{fix_id}_temp"), group: "all".into(), groupbit: 1, kind: ComputeKind::Temp(temp) };
        Measures { temp_id: None, press_id: None, temperature, pressure: Pressure::THERMO }
    }
}

#[derive(Clone, Debug)]
pub struct NphSphere {
    pub set: Barostat,
    pstyle: PStyle,
    p_freq: [f64; 6],
    p_freq_max: f64,
    /// The fix has a pre_exchange (flips): tilt dynamics or a tilted box, with `flip yes`.
    pub flips: bool,
    pdim: usize,
    // Timestep constants (`FixNH::init`).
    dtv: f64,
    dtf: f64,
    dthalf: f64,
    dt4: f64,
    dt8: f64,
    dto: f64,
    pdrag_factor: f64,
    span: RunSpan,
    // The reference cell and temperature, set once (kept across runs, as LAMMPS keeps them).
    vol0: f64,
    t0: f64,
    h0_inv: [f64; 6],
    // The barostat's variables.
    omega: [f64; 6],
    omega_dot: [f64; 6],
    omega_mass: [f64; 6],
    etap: Vec<f64>,
    /// One longer than the chain: a dummy last thermostat held at 0.
    etap_dot: Vec<f64>,
    etap_dotdot: Vec<f64>,
    etap_mass: Vec<f64>,
    p_target: [f64; 6],
    p_hydro: f64,
    p_current: [f64; 6],
    sigma: [f64; 6],
    fdev: [f64; 6],
    mtk_term1: f64,
    mtk_term2: f64,
    t_target: f64,
    t_current: f64,
    /// The temperature's degrees of freedom as the fix last read them (`tdof`, at the setup and each
    /// final_integrate: the MTK term's), and as the temperature last counted them (its `dof`: the pressure's).
    tdof: f64,
    t_dof: f64,
    /// The temperature's last scalar and kinetic energy tensor (its `scalar`, `vector`).
    t_scalar: f64,
    t_vector: [f64; 6],
    pub measures: Measures,
}

/// What FixNH keeps in a restart file (`pack_restart_data`): the cell's variables, the reference volume and
/// temperature, the chain's positions and velocities, and for a deviatoric target the reference cell.
#[derive(Clone, Debug, PartialEq)]
pub struct BarostatState {
    pub omega: [f64; 6],
    pub omega_dot: [f64; 6],
    pub vol0: f64,
    pub t0: f64,
    pub etap: Vec<f64>,
    pub etap_dot: Vec<f64>,
    pub h0_inv: Option<[f64; 6]>,
}

impl NphSphere {
    /// FixNH's constructor after the keywords: the checks, the pressure style and the frequencies. `id`: the fix's,
    /// which names its own temperature (`ID_temp`).
    pub fn new(set: Barostat, domain: &Domain, id: &str) -> Result<NphSphere, NhError> {
        let dim = domain.dimension;
        let f = &set.p_flag;
        if !f.iter().any(|&b| b) {
            return Err(NhError::NoPressure);
        }
        let c = set.pcouple;
        if dim == 2 && (f[2] || f[3] || f[4] || matches!(c, Couple::Yz | Couple::Xz) || set.scale[0] || set.scale[1]) {
            return Err(NhError::TwoD);
        }
        let settings = match c {
            Couple::Xyz => !f[0] || !f[1] || (dim == 3 && !f[2]),
            Couple::Xy => !f[0] || !f[1],
            Couple::Yz => !f[1] || !f[2],
            Couple::Xz => !f[0] || !f[2],
            Couple::None => false,
        };
        if settings {
            return Err(NhError::Settings);
        }
        if (0..3).any(|k| f[k] && !domain.periodic(k)) {
            return Err(NhError::NonPeriodic);
        }
        if (f[3] || f[4]) && !domain.periodic(2) || f[5] && !domain.periodic(1) {
            return Err(NhError::NonPeriodic2nd);
        }
        let [syz, sxz, sxy] = set.scale;
        if (syz || sxz) && !domain.periodic(2) || sxy && !domain.periodic(1) {
            return Err(NhError::ScaleNonPeriodic);
        }
        if f[3] && syz || f[4] && sxz || f[5] && sxy {
            return Err(NhError::ScaleAndDynamics);
        }
        if !domain.triclinic && (f[3] || f[4] || f[5]) {
            return Err(NhError::NotTriclinic);
        }
        let (s, e, p) = (&set.p_start, &set.p_stop, &set.p_period);
        let same = |i: usize, j: usize| s[i] == s[j] && e[i] == e[j] && p[i] == p[j];
        let unequal = match c {
            Couple::Xyz if dim == 3 => !same(0, 1) || !same(0, 2),
            Couple::Xyz | Couple::Xy => !same(0, 1),
            Couple::Yz => !same(1, 2),
            Couple::Xz => !same(0, 2),
            Couple::None => false,
        };
        if unequal {
            return Err(NhError::Unequal);
        }
        if (0..6).any(|k| f[k] && p[k] <= 0.0) {
            return Err(NhError::Damping);
        }
        let pstyle = if f[3] || f[4] || f[5] {
            PStyle::Triclinic
        } else if c == Couple::Xyz || (dim == 2 && c == Couple::Xy) {
            PStyle::Iso
        } else {
            PStyle::Aniso
        };
        let flips = set.flip && (f[3] || f[4] || f[5] || domain.yz != 0.0 || domain.xz != 0.0 || domain.xy != 0.0);
        let p_freq = std::array::from_fn(|k| if f[k] { 1.0 / p[k] } else { 0.0 });
        let n = set.mpchain;
        Ok(NphSphere {
            pstyle,
            p_freq,
            p_freq_max: 0.0,
            flips,
            pdim: 0,
            dtv: 0.0,
            dtf: 0.0,
            dthalf: 0.0,
            dt4: 0.0,
            dt8: 0.0,
            dto: 0.0,
            pdrag_factor: 0.0,
            span: RunSpan { firststep: 0, beginstep: 0, endstep: 0, dt: 0.0 },
            vol0: 0.0,
            t0: 0.0,
            h0_inv: [0.0; 6],
            omega: [0.0; 6],
            omega_dot: [0.0; 6],
            omega_mass: [0.0; 6],
            etap: vec![0.0; n],
            etap_dot: vec![0.0; n + 1],
            etap_dotdot: vec![0.0; n],
            etap_mass: vec![0.0; n],
            p_target: [0.0; 6],
            p_hydro: 0.0,
            p_current: [0.0; 6],
            sigma: [0.0; 6],
            fdev: [0.0; 6],
            mtk_term1: 0.0,
            mtk_term2: 0.0,
            t_target: 0.0,
            t_current: 0.0,
            tdof: 0.0,
            t_dof: 0.0,
            t_scalar: 0.0,
            t_vector: [0.0; 6],
            measures: Measures::own(id, dim),
            set,
        })
    }

    /// The state a restart file keeps (`FixNH::pack_restart_data`).
    pub fn restart_state(&self) -> BarostatState {
        let n = self.set.mpchain;
        BarostatState {
            omega: self.omega,
            omega_dot: self.omega_dot,
            vol0: self.vol0,
            t0: self.t0,
            etap: self.etap.clone(),
            etap_dot: self.etap_dot[..n].to_vec(),
            h0_inv: self.set.deviatoric.then_some(self.h0_inv),
        }
    }

    /// `FixNH::restart`: the cell's variables and references are taken whatever the settings; the chain only when
    /// it has the same length, the reference cell only when the file has one.
    pub fn restore(&mut self, s: &BarostatState) {
        self.omega = s.omega;
        self.omega_dot = s.omega_dot;
        self.vol0 = s.vol0;
        self.t0 = s.t0;
        let n = self.set.mpchain;
        if s.etap.len() == n && s.etap_dot.len() == n {
            self.etap.copy_from_slice(&s.etap);
            self.etap_dot[..n].copy_from_slice(&s.etap_dot);
        }
        if let Some(h) = s.h0_inv {
            self.h0_inv = h;
        }
    }

    /// One line for `check`'s plan: what is barostatted and how.
    pub fn describe(&self) -> String {
        let names = ["x", "y", "z", "yz", "xz", "xy"];
        let moved: Vec<String> = (0..6).filter(|&k| self.set.p_flag[k]).map(|k| format!("{} {}->{}", names[k], self.set.p_start[k], self.set.p_stop[k])).collect();
        let style = match self.pstyle {
            PStyle::Iso => "iso",
            PStyle::Aniso => "aniso",
            PStyle::Triclinic => "tri",
        };
        format!("{} barostat ({}), damping {:?}, drag {}, pchain {}, velocity Verlet of x, v, omega between its half-steps", style, moved.join(", "), &self.set.p_period, self.set.drag, self.set.mpchain)
    }

    /// Which box components the barostat changes (its `box_change` flags), for the conflict with fix deform.
    pub fn p_flag(&self) -> [bool; 6] {
        self.set.p_flag
    }

    /// `FixNH::init` at each run: the timestep constants, the drag, and the reference cell the first time.
    /// `deformed`: the components a fix deform controls (xx yy zz yz xz xy).
    pub fn init(&mut self, domain: &Domain, span: RunSpan, deformed: [bool; 6]) -> Result<(), NhError> {
        if (0..6).any(|k| self.set.p_flag[k] && deformed[k]) {
            return Err(NhError::Deform);
        }
        let dt = span.dt;
        self.span = span;
        self.dtv = dt;
        self.dtf = 0.5 * dt;
        self.dthalf = 0.5 * dt;
        self.dt4 = 0.25 * dt;
        self.dt8 = 0.125 * dt;
        self.dto = self.dthalf;
        let pf = &self.p_freq;
        let mut max = pf[0].max(pf[1]).max(pf[2]);
        if self.pstyle == PStyle::Triclinic {
            max = max.max(pf[3]).max(pf[4]).max(pf[5]);
        }
        self.p_freq_max = max;
        self.pdrag_factor = 1.0 - (dt * max * self.set.drag / self.set.nc_pchain as f64);
        self.pdim = self.set.p_flag[..3].iter().filter(|&&b| b).count();
        if self.vol0 == 0.0 {
            self.vol0 = domain.volume();
            self.h0_inv = domain.h_inv();
        }
        Ok(())
    }

    /// `FixNHSphere::init`'s check: every atom of the group is a finite sphere.
    pub fn check_extended(&self, atoms: &Atoms, groupbit: u32) -> Result<(), NhError> {
        if (0..atoms.len()).any(|i| atoms.mask[i] & groupbit != 0 && atoms.radius[i] == 0.0) {
            return Err(NhError::NotExtended);
        }
        Ok(())
    }

    /// `FixNH::setup` after the setup's forces: the temperature that sets the barostat's masses (once), the
    /// pressure and the masses. `virial`: the pair style's, tallied at the setup.
    pub fn setup(&mut self, atoms: &Atoms, domain: &Domain, virial: Option<&[f64; 6]>, boltz: f64, step: i64) -> Result<(), NhError> {
        // `Modify::setup` counts the temperatures' dof before the fixes' setup.
        let list = PairList::default();
        let ctx = measuring(atoms, domain, boltz, &list, step);
        let c = &self.measures.temperature;
        if let ComputeKind::Temp(t) = &c.kind {
            let mut t = t.clone();
            t.setup(c, &ctx, None).map_err(|e| NhError::Temperature(e.0))?;
            self.measures.temperature.kind = ComputeKind::Temp(t);
        }
        self.t_current = self.temperature(atoms, domain, boltz)?;
        self.tdof = self.t_dof;
        if self.t0 == 0.0 {
            self.t0 = match self.set.p_temp {
                Some(t) => t,
                None => {
                    let t = self.temperature(atoms, domain, boltz)?;
                    if t < EPSILON {
                        return Err(NhError::ColdStart);
                    }
                    t
                }
            };
        }
        self.t_target = self.t0;
        self.compute_press_target(domain, step);
        if self.pstyle != PStyle::Iso {
            self.t_vector = self.tensor(atoms, domain)?;
        }
        self.couple(domain, virial, boltz)?;
        let kt = boltz * self.t_target;
        let nkt = (atoms.len() + 1) as f64 * kt;
        let last = if self.pstyle == PStyle::Triclinic { 6 } else { 3 };
        for i in 0..last {
            if self.set.p_flag[i] {
                self.omega_mass[i] = nkt / (self.p_freq[i] * self.p_freq[i]);
            }
        }
        let n = self.set.mpchain;
        if n > 0 {
            let pfm = self.p_freq_max;
            for ich in 0..n {
                self.etap_mass[ich] = boltz * self.t_target / (pfm * pfm);
            }
            for ich in 1..n {
                self.etap_dotdot[ich] = (self.etap_mass[ich - 1] * self.etap_dot[ich - 1] * self.etap_dot[ich - 1] - boltz * self.t_target) / self.etap_mass[ich];
            }
        }
        Ok(())
    }

    /// `FixNH::initial_integrate`: the chain's half-step, the barostat's half-step on the current pressure, the
    /// velocities' barostat scaling and half-kick, then the drift between two half-step box remaps.
    pub fn initial_integrate(&mut self, atoms: &mut Atoms, domain: &mut Domain, virial: Option<&[f64; 6]>, boltz: f64, step: i64, groupbit: u32) -> Result<(), NhError> {
        let natoms = atoms.len();
        if self.set.mpchain > 0 {
            self.nhc_press_integrate(boltz);
        }
        // The temperature is recomputed for the pressure, but `t_current` (the MTK term's) stays last step's.
        if self.pstyle == PStyle::Iso {
            self.temperature(atoms, domain, boltz)?;
        } else {
            self.t_vector = self.tensor(atoms, domain)?;
        }
        self.couple(domain, virial, boltz)?;
        self.compute_press_target(domain, step);
        self.nh_omega_dot(domain, boltz, natoms);
        self.nh_v_press(atoms, groupbit);
        self.nve_v(atoms, groupbit);
        self.remap(atoms, domain)?;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                let v = atoms.v[i];
                let x = &mut atoms.x[i];
                x[0] += self.dtv * v[0];
                x[1] += self.dtv * v[1];
                x[2] += self.dtv * v[2];
            }
        }
        self.remap(atoms, domain)
    }

    /// `FixNH::final_integrate`: the half-kick, the barostat scaling, then the barostat's and the chain's
    /// half-steps on the new temperature and pressure.
    pub fn final_integrate(&mut self, atoms: &mut Atoms, domain: &Domain, virial: Option<&[f64; 6]>, boltz: f64, groupbit: u32) -> Result<(), NhError> {
        self.nve_v(atoms, groupbit);
        self.nh_v_press(atoms, groupbit);
        self.t_current = self.temperature(atoms, domain, boltz)?;
        self.tdof = self.t_dof;
        if self.pstyle != PStyle::Iso {
            self.t_vector = self.tensor(atoms, domain)?;
        }
        self.couple(domain, virial, boltz)?;
        self.nh_omega_dot(domain, boltz, atoms.len());
        if self.set.mpchain > 0 {
            self.nhc_press_integrate(boltz);
        }
        Ok(())
    }

    /// The temperature's `compute_scalar`: stored as its `scalar`, with the dof it used.
    fn temperature(&mut self, atoms: &Atoms, domain: &Domain, boltz: f64) -> Result<f64, NhError> {
        let list = PairList::default();
        let ctx = measuring(atoms, domain, boltz, &list, 0);
        let c = &self.measures.temperature;
        let ComputeKind::Temp(t) = &c.kind else { return Ok(0.0) };
        let (scalar, dof) = t.scalar(c, &ctx, None).map_err(|e| NhError::Temperature(e.0))?;
        self.t_scalar = scalar;
        self.t_dof = dof;
        Ok(scalar)
    }

    /// The temperature's kinetic energy tensor (`compute_vector`).
    fn tensor(&self, atoms: &Atoms, domain: &Domain) -> Result<[f64; 6], NhError> {
        let list = PairList::default();
        let ctx = measuring(atoms, domain, 1.0, &list, 0);
        let c = &self.measures.temperature;
        let ComputeKind::Temp(t) = &c.kind else { return Ok([0.0; 6]) };
        t.vector(c, &ctx, None).map_err(|e| NhError::Temperature(e.0))
    }

    /// The fix's compute pressure (scalar for iso, else the tensor) on its temperature's last values, coupled
    /// into `p_current` (`FixNH::couple`).
    fn couple(&mut self, domain: &Domain, virial: Option<&[f64; 6]>, boltz: f64) -> Result<(), NhError> {
        let press = &self.measures.pressure;
        let pc = &mut self.p_current;
        let mut tensor = [0.0; 6];
        if self.pstyle == PStyle::Iso {
            let p = press.scalar(virial, Some((self.t_scalar, self.t_dof)), boltz, domain);
            pc[0] = p;
            pc[1] = p;
            pc[2] = p;
        } else {
            tensor = press.vector(virial, Some(self.t_vector), domain);
            let t = &tensor;
            match self.set.pcouple {
                Couple::Xyz => {
                    let ave = 1.0 / 3.0 * (t[0] + t[1] + t[2]);
                    *pc = [ave, ave, ave, pc[3], pc[4], pc[5]];
                }
                Couple::Xy => {
                    let ave = 0.5 * (t[0] + t[1]);
                    *pc = [ave, ave, t[2], pc[3], pc[4], pc[5]];
                }
                Couple::Yz => {
                    let ave = 0.5 * (t[1] + t[2]);
                    *pc = [t[0], ave, ave, pc[3], pc[4], pc[5]];
                }
                Couple::Xz => {
                    let ave = 0.5 * (t[0] + t[2]);
                    *pc = [ave, t[1], ave, pc[3], pc[4], pc[5]];
                }
                Couple::None => *pc = [t[0], t[1], t[2], pc[3], pc[4], pc[5]],
            }
        }
        if !pc[..3].iter().all(|p| p.is_finite()) {
            return Err(NhError::NonNumeric);
        }
        if self.pstyle == PStyle::Triclinic {
            // The tensor's xy xz yz into Voigt's yz xz xy.
            pc[3] = tensor[5];
            pc[4] = tensor[4];
            pc[5] = tensor[3];
            if !pc[3..].iter().all(|p| p.is_finite()) {
                return Err(NhError::NonNumeric);
            }
        }
        Ok(())
    }

    /// `compute_press_target`: the targets ramped over the run, their hydrostatic mean, and the deviatoric
    /// stress's sigma.
    fn compute_press_target(&mut self, domain: &Domain, step: i64) {
        let span = self.span;
        let mut delta = (step - span.beginstep) as f64;
        if delta != 0.0 {
            delta /= (span.endstep - span.beginstep) as f64;
        }
        let s = &self.set;
        self.p_hydro = 0.0;
        for i in 0..3 {
            if s.p_flag[i] {
                self.p_target[i] = s.p_start[i] + delta * (s.p_stop[i] - s.p_start[i]);
                self.p_hydro += self.p_target[i];
            }
        }
        if self.pdim > 0 {
            self.p_hydro /= self.pdim as f64;
        }
        if self.pstyle == PStyle::Triclinic {
            for i in 3..6 {
                self.p_target[i] = s.p_start[i] + delta * (s.p_stop[i] - s.p_start[i]);
            }
        }
        if s.deviatoric {
            self.compute_sigma(domain, step);
        }
    }

    /// `compute_sigma`: vol0 h0⁻¹ (p_target - p_hydro) h0⁻ᵀ, upper triangle, after the reference cell's reset
    /// every `nreset` steps.
    fn compute_sigma(&mut self, domain: &Domain, step: i64) {
        if self.set.nreset_h0 > 0 && (step - self.span.beginstep) % self.set.nreset_h0 == 0 {
            self.vol0 = domain.volume();
            self.h0_inv = domain.h_inv();
        }
        let (v, h, p, ph) = (self.vol0, &self.h0_inv, &self.p_target, self.p_hydro);
        self.sigma[0] = v * (h[0] * ((p[0] - ph) * h[0] + p[5] * h[5] + p[4] * h[4]) + h[5] * (p[5] * h[0] + (p[1] - ph) * h[5] + p[3] * h[4]) + h[4] * (p[4] * h[0] + p[3] * h[5] + (p[2] - ph) * h[4]));
        self.sigma[1] = v * (h[1] * ((p[1] - ph) * h[1] + p[3] * h[3]) + h[3] * (p[3] * h[1] + (p[2] - ph) * h[3]));
        self.sigma[2] = v * (h[2] * ((p[2] - ph) * h[2]));
        self.sigma[3] = v * (h[1] * (p[3] * h[2]) + h[3] * ((p[2] - ph) * h[2]));
        self.sigma[4] = v * (h[0] * (p[4] * h[2]) + h[5] * (p[3] * h[2]) + h[4] * ((p[2] - ph) * h[2]));
        self.sigma[5] = v * (h[0] * (p[5] * h[1] + p[4] * h[3]) + h[5] * ((p[1] - ph) * h[1] + p[3] * h[3]) + h[4] * (p[3] * h[1] + (p[2] - ph) * h[3]));
    }

    /// `compute_deviatoric`: h sigma hᵀ, the deviatoric stress's force on the cell.
    fn compute_deviatoric(&mut self, domain: &Domain) {
        let (h, s) = (domain.h(), &self.sigma);
        self.fdev[0] = h[0] * (s[0] * h[0] + s[5] * h[5] + s[4] * h[4]) + h[5] * (s[5] * h[0] + s[1] * h[5] + s[3] * h[4]) + h[4] * (s[4] * h[0] + s[3] * h[5] + s[2] * h[4]);
        self.fdev[1] = h[1] * (s[1] * h[1] + s[3] * h[3]) + h[3] * (s[3] * h[1] + s[2] * h[3]);
        self.fdev[2] = h[2] * (s[2] * h[2]);
        self.fdev[3] = h[1] * (s[3] * h[2]) + h[3] * (s[2] * h[2]);
        self.fdev[4] = h[0] * (s[4] * h[2]) + h[5] * (s[3] * h[2]) + h[4] * (s[2] * h[2]);
        self.fdev[5] = h[0] * (s[5] * h[1] + s[4] * h[3]) + h[5] * (s[1] * h[1] + s[3] * h[3]) + h[4] * (s[3] * h[1] + s[2] * h[3]);
    }

    /// `nh_omega_dot`: the cell's half-step from the pressure difference (plus the MTK kinetic term), damped by
    /// `drag`; then the MTK term the velocities' scaling uses.
    fn nh_omega_dot(&mut self, domain: &Domain, boltz: f64, natoms: usize) {
        let volume = domain.volume();
        if self.set.deviatoric {
            self.compute_deviatoric(domain);
        }
        let f = self.set.p_flag;
        let pdim_n = (self.pdim * natoms) as f64;
        self.mtk_term1 = 0.0;
        if self.set.mtk {
            if self.pstyle == PStyle::Iso {
                self.mtk_term1 = self.tdof * boltz * self.t_current;
                self.mtk_term1 /= pdim_n;
            } else {
                for i in 0..3 {
                    if f[i] {
                        self.mtk_term1 += self.t_vector[i];
                    }
                }
                self.mtk_term1 /= pdim_n;
            }
        }
        for i in 0..3 {
            if f[i] {
                let m = self.omega_mass[i];
                let mut f_omega = (self.p_current[i] - self.p_hydro) * volume / (m * 1.0) + self.mtk_term1 / m;
                if self.set.deviatoric {
                    f_omega -= self.fdev[i] / (m * 1.0);
                }
                self.omega_dot[i] += f_omega * self.dthalf;
                self.omega_dot[i] *= self.pdrag_factor;
            }
        }
        self.mtk_term2 = 0.0;
        if self.set.mtk {
            for i in 0..3 {
                if f[i] {
                    self.mtk_term2 += self.omega_dot[i];
                }
            }
            if self.pdim > 0 {
                self.mtk_term2 /= pdim_n;
            }
        }
        if self.pstyle == PStyle::Triclinic {
            for i in 3..6 {
                if f[i] {
                    let m = self.omega_mass[i];
                    let mut f_omega = self.p_current[i] * volume / (m * 1.0);
                    if self.set.deviatoric {
                        f_omega -= self.fdev[i] / (m * 1.0);
                    }
                    self.omega_dot[i] += f_omega * self.dthalf;
                    self.omega_dot[i] *= self.pdrag_factor;
                }
            }
        }
    }

    /// `nhc_press_integrate`: a half-step of the Nose-Hoover chain on the barostat's velocities.
    fn nhc_press_integrate(&mut self, boltz: f64) {
        let kt = boltz * self.t_target;
        let f = self.set.p_flag;
        let last = if self.pstyle == PStyle::Triclinic { 6 } else { 3 };
        let ke = |od: &[f64; 6], m: &[f64; 6]| {
            let mut k = 0.0;
            for i in 0..last {
                if f[i] {
                    k += m[i] * od[i] * od[i];
                }
            }
            k
        };
        let pdof = (0..last).filter(|&i| f[i]).count();
        let lkt_press = if self.pstyle == PStyle::Iso { kt } else { pdof as f64 * kt };
        let n = self.set.mpchain;
        let (ed, edd, em) = (&mut self.etap_dot, &mut self.etap_dotdot, &self.etap_mass);
        edd[0] = (ke(&self.omega_dot, &self.omega_mass) - lkt_press) / em[0];
        let ncfac = 1.0 / self.set.nc_pchain as f64;
        let (dt8, dt4, dthalf) = (self.dt8, self.dt4, self.dthalf);
        for _ in 0..self.set.nc_pchain {
            for ich in (1..n).rev() {
                let expfac = (-ncfac * dt8 * ed[ich + 1]).exp();
                ed[ich] *= expfac;
                ed[ich] += edd[ich] * ncfac * dt4;
                ed[ich] *= self.pdrag_factor;
                ed[ich] *= expfac;
            }
            let expfac = (-ncfac * dt8 * ed[1]).exp();
            ed[0] *= expfac;
            ed[0] += edd[0] * ncfac * dt4;
            ed[0] *= self.pdrag_factor;
            ed[0] *= expfac;
            for ich in 0..n {
                self.etap[ich] += ncfac * dthalf * ed[ich];
            }
            let factor_etap = (-ncfac * dthalf * ed[0]).exp();
            for i in 0..last {
                if f[i] {
                    self.omega_dot[i] *= factor_etap;
                }
            }
            edd[0] = (ke(&self.omega_dot, &self.omega_mass) - lkt_press) / em[0];
            ed[0] *= expfac;
            ed[0] += edd[0] * ncfac * dt4;
            ed[0] *= expfac;
            for ich in 1..n {
                let expfac = (-ncfac * dt8 * ed[ich + 1]).exp();
                ed[ich] *= expfac;
                edd[ich] = (em[ich - 1] * ed[ich - 1] * ed[ich - 1] - boltz * self.t_target) / em[ich];
                ed[ich] += edd[ich] * ncfac * dt4;
                ed[ich] *= expfac;
            }
        }
    }

    /// `nh_v_press`: the barostat's half-step scaling of the group's velocities (and, for tri, their shear).
    fn nh_v_press(&self, atoms: &mut Atoms, groupbit: u32) {
        let od = &self.omega_dot;
        let factor: [f64; 3] = std::array::from_fn(|k| (-self.dt4 * (od[k] + self.mtk_term2)).exp());
        let tri = self.pstyle == PStyle::Triclinic;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let v = &mut atoms.v[i];
            for k in 0..3 {
                v[k] *= factor[k];
            }
            if tri {
                v[0] += -self.dthalf * (v[1] * od[5] + v[2] * od[4]);
                v[1] += -self.dthalf * v[2] * od[3];
            }
            for k in 0..3 {
                v[k] *= factor[k];
            }
        }
    }

    /// `FixNHSphere::nve_v`: the half-kick of velocity, then of spin (inertia 0.4, or 0.5 with `disc`).
    fn nve_v(&self, atoms: &mut Atoms, groupbit: u32) {
        let dtfrotate = self.dtf / self.set.inertia;
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                let dtfm = self.dtf / atoms.rmass[i];
                let dtirotate = dtfrotate / (atoms.radius[i] * atoms.radius[i] * atoms.rmass[i]);
                let (f, t) = (atoms.f[i], atoms.torque[i]);
                let (v, w) = (&mut atoms.v[i], &mut atoms.omega[i]);
                for k in 0..3 {
                    v[k] += dtfm * f[k];
                }
                for k in 0..3 {
                    w[k] += dtirotate * t[k];
                }
            }
        }
    }

    /// `FixNH::remap`: a half-step of the cell, h' = exp(omega_dot dt/2) h in LAMMPS's time-symmetric order
    /// (tilts half, diagonal, tilts half), with the dilated atoms keeping their fractional coordinates.
    fn remap(&mut self, atoms: &mut Atoms, domain: &mut Domain) -> Result<(), NhError> {
        let od = self.omega_dot;
        for i in 0..6 {
            self.omega[i] += self.dto * od[i];
        }
        let dilated = |m: u32| self.set.dilate.is_none_or(|b| m & b != 0);
        for i in 0..atoms.len() {
            if dilated(atoms.mask[i]) {
                atoms.x[i] = domain.x2lamda(&atoms.x[i]);
            }
        }
        // LAMMPS's `domain->h` is not refreshed until the end: the tilts' updates read the old lengths.
        let mut h = domain.h();
        let f = self.set.p_flag;
        let (dto, dto2, dto4, dto8) = (self.dto, self.dto / 2.0, self.dto / 4.0, self.dto / 8.0);
        let tri = self.pstyle == PStyle::Triclinic;
        let tilts = |h: &mut [f64; 6]| {
            if f[4] {
                let e = (dto8 * od[0]).exp();
                h[4] *= e;
                h[4] += dto4 * (od[5] * h[3] + od[4] * h[2]);
                h[4] *= e;
            }
            if f[3] {
                let e = (dto4 * od[1]).exp();
                h[3] *= e;
                h[3] += dto2 * (od[3] * h[2]);
                h[3] *= e;
            }
            if f[5] {
                let e = (dto4 * od[0]).exp();
                h[5] *= e;
                h[5] += dto2 * (od[5] * h[1]);
                h[5] *= e;
            }
            if f[4] {
                let e = (dto8 * od[0]).exp();
                h[4] *= e;
                h[4] += dto4 * (od[5] * h[3] + od[4] * h[2]);
                h[4] *= e;
            }
        };
        if tri {
            tilts(&mut h);
        }
        let [syz, sxz, sxy] = self.set.scale;
        for k in 0..3 {
            if !f[k] {
                continue;
            }
            let fp = self.set.fixedpoint[k];
            let expfac = (dto * od[k]).exp();
            domain.lo[k] = (domain.lo[k] - fp) * expfac + fp;
            domain.hi[k] = (domain.hi[k] - fp) * expfac + fp;
            if k == 1 && sxy {
                h[5] *= expfac;
            }
            if k == 2 {
                if sxz {
                    h[4] *= expfac;
                }
                if syz {
                    h[3] *= expfac;
                }
            }
        }
        if tri {
            tilts(&mut h);
        }
        domain.yz = h[3];
        domain.xz = h[4];
        domain.xy = h[5];
        // Against the lengths before this remap (LAMMPS's xprd, yprd are reset after the test).
        let (xprd, yprd) = (h[0], h[1]);
        let out = |t: f64, l: f64| t < -TILTMAX * l || t > TILTMAX * l;
        if out(domain.yz, yprd) || out(domain.xz, xprd) || out(domain.xy, xprd) {
            return Err(NhError::TiltTooFar);
        }
        for i in 0..atoms.len() {
            if dilated(atoms.mask[i]) {
                atoms.x[i] = domain.lamda2x(&atoms.x[i]);
            }
        }
        Ok(())
    }

    /// `FixNH::pre_exchange` at a re-neighboring step: a tilt past (0.5 + 0.1) box lengths is brought back by one
    /// length (yz first, which carries xz with xy); the images follow, every atom is wrapped into the new box and
    /// goes through fractional coordinates and back (LAMMPS's migration), which rounds its last bits.
    pub fn pre_exchange(&mut self, atoms: &mut Atoms, domain: &mut Domain) {
        let p = domain.prd();
        let (xmax, ymax) = ((0.5 + DELTAFLIP) * p[0], (0.5 + DELTAFLIP) * p[1]);
        let (mut fxy, mut fxz, mut fyz) = (0, 0, 0);
        if domain.periodic(1) {
            if domain.yz < -ymax {
                domain.yz += p[1];
                domain.xz += domain.xy;
                fyz = 1;
            } else if domain.yz >= ymax {
                domain.yz -= p[1];
                domain.xz -= domain.xy;
                fyz = -1;
            }
        }
        if domain.periodic(0) {
            if domain.xz < -xmax {
                domain.xz += p[0];
                fxz = 1;
            } else if domain.xz >= xmax {
                domain.xz -= p[0];
                fxz = -1;
            }
            if domain.xy < -xmax {
                domain.xy += p[0];
                fxy = 1;
            } else if domain.xy >= xmax {
                domain.xy -= p[0];
                fxy = -1;
            }
        }
        if fxy == 0 && fxz == 0 && fyz == 0 {
            return;
        }
        super::deform::flip_images(atoms, [fxy, fxz, fyz]);
        for (x, img) in atoms.x.iter_mut().zip(atoms.image.iter_mut()) {
            domain.remap(x, img);
        }
        for x in atoms.x.iter_mut() {
            *x = domain.lamda2x(&domain.x2lamda(x));
        }
    }

    /// `FixNH::compute_scalar`, the energy the barostat exchanges with the atoms (thermo's `ecouple`): the cell's
    /// kinetic energy and P V work, and the chain's energies.
    pub fn energy(&self, domain: &Domain, boltz: f64) -> f64 {
        let kt = boltz * self.t_target;
        let volume = domain.volume();
        let f = &self.set.p_flag;
        let od = &self.omega_dot;
        let m = &self.omega_mass;
        let mut energy = 0.0;
        let mut lkt_press = 0.0;
        for i in 0..3 {
            if f[i] {
                energy += 0.5 * od[i] * od[i] * m[i] + self.p_hydro * (volume - self.vol0) / (self.pdim as f64 * 1.0);
                lkt_press += kt;
            }
        }
        if self.pstyle == PStyle::Triclinic {
            for i in 3..6 {
                if f[i] {
                    energy += 0.5 * od[i] * od[i] * m[i];
                    lkt_press += kt;
                }
            }
        }
        let n = self.set.mpchain;
        if n > 0 {
            energy += lkt_press * self.etap[0] + 0.5 * self.etap_mass[0] * self.etap_dot[0] * self.etap_dot[0];
            for ich in 1..n {
                energy += kt * self.etap[ich] + 0.5 * self.etap_mass[ich] * self.etap_dot[ich] * self.etap_dot[ich];
            }
        }
        if self.set.deviatoric {
            energy += self.strain_energy(domain);
        }
        energy
    }

    /// `compute_strain_energy`: 0.5 Tr(sigma h hᵀ).
    fn strain_energy(&self, domain: &Domain) -> f64 {
        let (h, s) = (domain.h(), &self.sigma);
        let d0 = s[0] * (h[0] * h[0] + h[5] * h[5] + h[4] * h[4]) + s[5] * (h[1] * h[5] + h[3] * h[4]) + s[4] * (h[2] * h[4]);
        let d1 = s[5] * (h[5] * h[1] + h[4] * h[3]) + s[1] * (h[1] * h[1] + h[3] * h[3]) + s[3] * (h[2] * h[3]);
        let d2 = s[4] * (h[4] * h[2]) + s[3] * (h[3] * h[2]) + s[2] * (h[2] * h[2]);
        0.5 * (d0 + d1 + d2) / 1.0
    }
}

/// What the temperature computes read: the atoms and the box (a temperature without a bias reads no region nor
/// pair list). The units' mvv2e is 1 in the unit styles sablier runs, as in `compute_eval::ctx`.
fn measuring<'a>(atoms: &'a Atoms, domain: &'a Domain, boltz: f64, list: &'a PairList, step: i64) -> Ctx<'a> {
    Ctx { atoms, domain, regions: &[], list, dimension: domain.dimension, boltz, mvv2e: 1.0, virial_atom: (&[], None), step }
}
