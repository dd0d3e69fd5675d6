//! The pair pass of a tilted box, or of any box deformed with `fix deform ... remap v` (simple shear with
//! Lees-Edwards-like images): each partner across a periodic face is placed, and under `remap v` moves, as
//! LAMMPS's ghost atom does (`neighbor::Images`: shifts added swap by swap, `borders`' fractional coordinates at a
//! re-neighboring step, `pbc * h_rate` added to a ghost's velocity by `pack_comm_vel` with `comm_modify vel yes`).
//! A separate serial pass, so the orthogonal scenes' kernels are untouched: they keep adding one shift vector.

use super::{contact_out, frozen_meff, pair_geometry, prepare_atoms, reverse_comm, virial_fdotr, with_arms, zeroed, AddTo, PairGranular, PairScratch, Rows, Sink, State, ToGhosts, Touching, Virial};
use crate::engine::atoms::Atoms;
use crate::engine::contact::law::{self, ClassicGeometry, Coeffs, HertzArm, Hist, Setting};
use crate::engine::contact::model::{ContactModel, Dynamic};
use crate::engine::neighbor::{History, Images, PairList};
use crate::engine::Vec3;

impl PairGranular {
    /// `compute` with the ghosts of `list.images`.
    pub(super) fn compute_imaged<const VIR: bool>(&self, atoms: &mut Atoms, list: &mut PairList, scratch: &mut PairScratch, dt: f64, history_update: bool) -> Virial {
        let Some(images) = list.images.take() else { return Virial::default() };
        prepare_atoms(&atoms.x, &atoms.radius, &mut atoms.f, &mut atoms.torque, &mut scratch.packed);
        // The touching pairs, with the ghosts' positions (`apart_or_touching` on them).
        let mut k = 0;
        for p in 0..list.j.len() {
            let (i, j, s) = (list.owner[p] as usize, list.j[p] as usize, list.shift[p]);
            let (xi, xg) = (atoms.x[i], images.position(&atoms.x, j, s));
            let (dx, dy, dz) = (xi[0] - xg[0], xi[1] - xg[1], xi[2] - xg[2]);
            let rsq = dx * dx + dy * dy + dz * dz;
            let radsum = atoms.radius[i] + atoms.radius[j];
            let t = !(rsq >= radsum * radsum);
            if std::mem::replace(&mut list.touch[p], t) && !t {
                list.history[p] = [0.0; 3];
            }
            if t {
                scratch.touching[k] = p as u32;
                k += 1;
            }
        }
        let rows = Rows { start: &list.start, j: &list.j, shift: &list.shift, shifts: &list.shifts };
        let Atoms { x, v, f, omega, torque, radius, rmass, kind, mask, .. } = atoms;
        let state = State { packed: &scratch.packed, x, v, omega, radius, rmass, kind, mask };
        let pairs = Touching { p: &scratch.touching[..k], owner: &list.owner, base: 0 };
        let virial = if list.newton {
            let ng = list.ghosts.parent.len();
            let (gf, gt) = (zeroed(&mut scratch.ghost_f, ng), zeroed(&mut scratch.ghost_t, ng));
            let mut sink = ToGhosts::<VIR, false> { f, torque, gf, gt, of_pair: &list.ghosts.of_pair, virial: Virial::default(), vatom: &mut [], gv: &mut [] };
            self.contacts_imaged(&state, &rows, &pairs, &mut list.history, dt, history_update, &mut sink, &images);
            let ToGhosts { f, torque, gf, gt, virial, .. } = sink;
            let virial = if VIR && self.fdotr() { virial_fdotr(x, f, list, gf) } else { virial };
            reverse_comm(&list.ghosts, f, torque, gf, gt);
            virial
        } else {
            let mut sink = AddTo::<VIR, false> { f, torque, virial: Virial::default(), vatom: &mut [] };
            self.contacts_imaged(&state, &rows, &pairs, &mut list.history, dt, history_update, &mut sink, &images);
            sink.virial
        };
        // The next evaluations see forward-communicated ghosts.
        let mut images = images;
        images.fresh = false;
        list.images = Some(images);
        virial
    }

    /// The second sweep, pair by pair: the geometry of `pair_geometry` with the ghost's position and velocity
    /// (del = x_i - x_ghost, vr = v_i - v_ghost, as LAMMPS subtracts the ghost's).
    #[allow(clippy::too_many_arguments)]
    fn contacts_imaged<S: Sink>(&self, s: &State, rows: &Rows, pairs: &Touching, hist: &mut [History], dt: f64, history_update: bool, sink: &mut S, images: &Images) {
        let zero = Vec3::zeros();
        for &p in pairs.p {
            let p = p as usize;
            let i = pairs.owner[p] as usize;
            let j = rows.j[p] as usize;
            let shift = rows.shift[p];
            let at = |g: &mut law::Geometry<f64>| {
                let (xi, xg) = (s.x[i], images.position(s.x, j, shift));
                g.del = [xi[0] - xg[0], xi[1] - xg[1], xi[2] - xg[2]];
                g.rsq = g.del[0] * g.del[0] + g.del[1] * g.del[1] + g.del[2] * g.del[2];
                let (vi, vg) = (s.v[i], images.velocity(s.v, s.mask, j, shift));
                g.vr = [vi[0] - vg[0], vi[1] - vg[1], vi[2] - vg[2]];
            };
            if let Some((kind, c)) = &self.classic {
                let (mut g, radi, radj) = pair_geometry(s, i, j, &zero, &ContactModel::ZERO.kinds());
                at(&mut g);
                if self.freeze != 0 {
                    g.meff = frozen_meff(s, i, j, g.meff, self.freeze);
                }
                let geo = ClassicGeometry { del: g.del, rsq: g.rsq, radsum: g.radsum, vr: g.vr, wr: g.wr, meff: g.meff, arm: HertzArm::Pair { radi, radj } };
                let out = law::classic(*kind, c, &geo, &mut hist[p], dt, history_update);
                sink.take(i, p, j, shift, &with_arms(out.f, out.tor, &g.del, radi, radj));
            } else {
                let c = &self.dense[s.kind[i] * (self.ntypes + 1) + s.kind[j]];
                let setting = Setting::pair(c.kinds(), self.layout, history_update, dt);
                let (mut g, radi, radj) = pair_geometry(s, i, j, &zero, &setting.kinds);
                at(&mut g);
                if self.freeze != 0 {
                    g.meff = frozen_meff(s, i, j, g.meff, self.freeze);
                }
                let mut h = Hist { t: hist[p], a_last: 0.0, roll: [0.0; 3], twist: 0.0 };
                let out = law::granular::<f64, Dynamic>(&setting, &Coeffs::of(c), &g, &mut h);
                hist[p] = h.t;
                sink.take(i, p, j, shift, &contact_out(&out, &g.del, radi, radj));
            }
        }
    }
}
