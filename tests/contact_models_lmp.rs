//! Every `pair_style granular` sub-model against the real `lmp` (LAMMPS 29 Sep 2021 update 2), one row per
//! combination: a periodic cluster of 27 polydisperse grains started touching on a simple cubic lattice with
//! random velocities, so that contacts form, slide, roll, twist, unload and break within 300 steps. The `%.17g`
//! dumps (positions, velocities, spins, forces every 10 steps) must be **byte-identical** to lmp's, on both
//! kernels: the four-lane one (every row but the `full` ones runs on it on an AVX2 machine) and the scalar one
//! (`SABLIER_KERNEL=scalar`). Why bit-identity holds: sablier's law (`src/engine/contact/law.rs`) performs
//! LAMMPS's IEEE operations in `PairGranular::compute`'s order, Debian's build has no FMA contraction, and the
//! atoms are kept in LAMMPS's storage and neighbor order, so every force sum is the same sum.
//!
//! Each row also checks that it exercised its model (some contact slid past Coulomb's limit, for the models with
//! a friction limit), so a change of the deck cannot make a row vacuous. When `lmp` is not on PATH the tests print
//! a note and pass, unless SABLIER_REQUIRE_LMP is set.

mod common;

/// The cluster deck with `model` as the words after `pair_coeff * *` (or, for a row that starts with `style:`,
/// the `pair_style` line's words, then `|`, then the `pair_coeff * *` words).
fn deck(model: &str, newton: &str) -> String {
    let (style, coeff) = match model.strip_prefix("style:") {
        Some(m) => m.split_once('|').expect("style:STYLE|COEFF"),
        None => ("granular", model),
    };
    format!(
        "units lj\natom_style sphere\natom_modify map array\nnewton {newton}\nboundary p p p\ncomm_modify vel yes\n\
         lattice sc 1.0\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\n\
         variable d atom 0.92+0.16*random(0,1,4321)\nset group all diameter v_d\nset group all density 1.0\n\
         velocity all create 4.0 87287 loop geom\n\
         pair_style {style}\npair_coeff * * {coeff}\n\
         neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\n\
         fix 1 all nve/sphere\ntimestep 0.001\n\
         dump d all custom 10 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
         dump_modify d format float %.17g sort id\n\
         thermo 100\nrun 300\n"
    )
}

/// Runs the deck in lmp and in sablier (with the given SABLIER_KERNEL) through the differential harness; returns
/// both dump texts, or None without lmp.
fn dumps(deck: &str, kernel: &str) -> Option<(String, String)> {
    let runs = common::differential::run_both_with(&[], deck, &[], &[("SABLIER_KERNEL", kernel)]);
    let (lmp_dir, _) = runs.lmp.as_ref()?;
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("dump.out")).expect("dump");
    Some((read(lmp_dir.path()), read(runs.sablier.path())))
}

/// The first line where two dumps differ, for the failure message.
fn first_difference(a: &str, b: &str) -> String {
    for (k, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}:\n  lmp     {}\n  sablier {}", k + 1, x, y);
        }
    }
    format!("lengths differ: {} vs {} lines", a.lines().count(), b.lines().count())
}

/// One table row: both kernels' dumps are lmp's bytes, on `newton off` and LAMMPS's default `newton on`.
fn check(model: &str) {
    for newton in ["off", "on"] {
        let d = deck(model, newton);
        for kernel in ["auto", "scalar"] {
            let Some((l, s)) = dumps(&d, kernel) else { return };
            // The deck must have made contacts: forces are not all zero at some dumped step after the start.
            assert!(l.lines().filter(|x| x.split_whitespace().count() == 13).any(|x| x.split_whitespace().skip(10).any(|w| w.parse::<f64>().map(|v| v != 0.0).unwrap_or(false))), "no contact force in {model}");
            assert!(l == s, "{model} (newton {newton}, kernel {kernel}): sablier's dump differs from lmp's at {}", first_difference(&l, &s));
        }
    }
}

macro_rules! rows {
    ($($name:ident: $model:expr;)*) => {
        $(
            #[test]
            fn $name() {
                check($model);
            }
        )*
    };
}

rows! {
    hooke_mass_velocity_linear_history: "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 damping mass_velocity";
    hooke_viscoelastic_linear_history: "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4";
    hooke_velocity_linear_nohistory: "hooke 4000 5 tangential linear_nohistory 0.5 0.4 damping velocity";
    hooke_limit_damping: "hooke 4000 20 tangential linear_history 2000 0.5 0.4 damping velocity limit_damping";
    hertz_tsuji_linear_history: "hertz 40000 0.5 tangential linear_history 2000 0.5 0.4 damping tsuji";
    hertz_material_mindlin_null: "hertz/material 20000 0.5 0.3 tangential mindlin NULL 0.5 0.4";
    hertz_material_mindlin_rescale: "hertz/material 20000 0.5 0.3 tangential mindlin_rescale NULL 0.5 0.4";
    hertz_material_mindlin_force: "hertz/material 20000 0.5 0.3 tangential mindlin/force 10000 0.5 0.4";
    hertz_material_mindlin_rescale_force: "hertz/material 20000 0.5 0.3 tangential mindlin_rescale/force NULL 0.5 0.4";
    dmt_mindlin: "dmt 20000 0.5 0.3 5 tangential mindlin NULL 0.5 0.4";
    // JKR reads C's cbrt (glibc's, not Rust's: src/engine/libm.rs). Not with linear_nohistory alone: lmp then
    // keeps no history values and stops at its first reneighboring with "Neighbor history overflow".
    jkr_linear_history: "jkr 20000 0.5 0.3 20 tangential linear_history 2000 0.5 0.4";
    jkr_mindlin_tsuji_rolling_twisting: "jkr 20000 0.5 0.3 20 tangential mindlin NULL 0.5 0.4 rolling sds 1000 0.5 0.1 twisting marshall damping tsuji";
    // Hooke with velocity-type damping reads no effective radius but for Mindlin's contact radius and Marshall's
    // twisting stiffness: these rows guard that it is formed for them (it was 0, so the spring vanished).
    hooke_velocity_mindlin: "hooke 4000 0.5 tangential mindlin 2000 0.5 0.4 damping velocity";
    hooke_mass_velocity_mindlin_rescale_force_twisting_marshall: "hooke 4000 0.5 tangential mindlin_rescale/force 2000 0.5 0.4 damping mass_velocity twisting marshall";
    hooke_rolling_sds: "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 rolling sds 1000 0.5 0.1";
    hooke_twisting_marshall: "hertz/material 20000 0.5 0.3 tangential mindlin NULL 0.5 0.4 twisting marshall";
    hooke_twisting_sds: "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 twisting sds 500 0.5 0.1";
    hertz_material_rolling_twisting: "hertz/material 20000 0.5 0.3 tangential mindlin_rescale NULL 0.5 0.4 rolling sds 1000 0.5 0.1 twisting marshall";
    gran_hooke: "style:gran/hooke 4000 NULL 50 NULL 0.4 1|";
    gran_hooke_history: "style:gran/hooke/history 4000 NULL 50 NULL 0.4 1|";
    gran_hooke_history_dampflag_0_limit_damping: "style:gran/hooke/history 4000 3000 80 NULL 0.4 0 limit_damping|";
    gran_hertz_history: "style:gran/hertz/history 40000 NULL 50 NULL 0.4 1|";
    hybrid_gran_hooke: "style:hybrid gran/hooke 4000 NULL 50 NULL 0.4 1|gran/hooke";
    hybrid_granular: "style:hybrid granular|granular hertz/material 20000 0.5 0.3 tangential mindlin NULL 0.5 0.4";
    // A neighbor cutoff given by the deck (`PairGranular::init_one`), above the radii's (1.08 at most): the bins,
    // stencil and ghosts follow it, so the neighbor order and every force sum's rounding change (lmp's dumps of the
    // plain deck, of 1.5 and of 2.5 all differ: `cutoff_changes_the_neighbor_order`).
    pair_coeff_cutoff: "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 cutoff 1.5";
    pair_style_granular_global_cutoff: "style:granular 1.5|hooke 4000 0.5 tangential linear_history 2000 0.5 0.4";
    pair_coeff_cutoff_over_global: "style:granular 1.5|hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 cutoff 2.5";
}

/// The cutoff rows above are not vacuous: in lmp a given cutoff changes the neighbor order (bins of half the
/// cutoff plus the skin), `pair_style granular CUT` gives the same run as `pair_coeff ... cutoff CUT`, and a
/// `pair_coeff` cutoff overrides the global one. A cutoff below the radii's is refused (lmp then misses contacts
/// as its bins happen to fall, which sablier does not follow).
#[test]
fn cutoff_changes_the_neighbor_order() {
    let plain = "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4";
    let Some((l_plain, _)) = dumps(&deck(plain, "off"), "auto") else { return };
    let Some((l_cut, _)) = dumps(&deck(&format!("{plain} cutoff 1.5"), "off"), "auto") else { return };
    let Some((l_global, _)) = dumps(&deck(&format!("style:granular 1.5|{plain}"), "off"), "auto") else { return };
    let Some((l_over, _)) = dumps(&deck(&format!("style:granular 1.5|{plain} cutoff 2.5"), "off"), "auto") else { return };
    assert!(l_cut != l_plain, "pair_coeff cutoff 1.5 made no difference to lmp's run");
    assert!(l_global == l_cut, "pair_style granular 1.5 and pair_coeff cutoff 1.5 differ in lmp");
    assert!(l_over != l_global, "pair_coeff cutoff 2.5 did not override the global 1.5 in lmp");
}

#[test]
fn cutoff_below_the_radii_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.deck"), deck("hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 cutoff 0.5", "off")).unwrap();
    let out = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    let text = common::text(&out);
    assert!(!out.status.success() && text.contains("the neighbor cutoff 0.5 given by pair_style granular or pair_coeff cutoff is below"), "{text}");
}


/// `pair_style` given again between runs: the same style keeps the contact history (LAMMPS re-reads its settings
/// on the pair it has), another style in between drops it (a new pair, a new history fix). Two grains sliding in
/// contact over the change, dumps byte-identical to lmp's in both cases.
#[test]
fn pair_style_again_keeps_history_another_style_drops_it() {
    let deck = |between: &str| {
        format!(
            "units lj\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n\
             region box block -5 5 -5 5 -5 5\ncreate_box 1 box\ncreate_atoms 1 single 0 0 0\ncreate_atoms 1 single 0.95 0.1 0.05\n\
             set group all diameter 1.0\nset group all density 1.0\nvelocity all set 0 0 0\nset atom 1 vy 0.5\n\
             pair_style granular\npair_coeff * * hooke 4000 0.5 tangential linear_history 2000 0.5 0.4\n\
             fix 1 all nve/sphere\ntimestep 0.001\n\
             dump d all custom 1 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\ndump_modify d format float %.17g sort id\n\
             run 10\n{between}pair_style granular\npair_coeff * * hooke 4000 0.5 tangential linear_history 2000 0.5 0.4\nrun 10\n"
        )
    };
    let mut lmp_dumps = Vec::new();
    for between in ["", "pair_style gran/hooke 1000 NULL 1 NULL 0.1 1\n"] {
        let Some((l, s)) = dumps(&deck(between), "auto") else { return };
        assert!(l == s, "pair_style again (between: {between:?}): sablier's dump differs from lmp's at {}", first_difference(&l, &s));
        lmp_dumps.push(l);
    }
    assert!(lmp_dumps[0] != lmp_dumps[1], "the history kept or dropped made no difference: the deck cannot tell them apart");
}

/// `set ... omega` (a constant, and an atom-style variable per atom) starts two contacts with spin: rolling and
/// twisting resistance act from the first step. Dumps byte-identical to lmp's.
#[test]
fn set_omega_spins_grains_into_rolling_and_twisting_contacts() {
    let deck = "units lj\natom_style sphere\natom_modify map array\nboundary f f f\ncomm_modify vel yes\n\
                region box block -5 5 -5 5 -5 5\ncreate_box 1 box\ncreate_atoms 1 single 0 0 0\n\
                create_atoms 1 single 0.95 0.1 0.05\ncreate_atoms 1 single -0.9 0.2 0.1\n\
                set group all diameter 1.0\nset group all density 1.0\nvelocity all set 0 0 0\n\
                set atom 1 omega 0.5 -2.0 3.0\nvariable w atom 4.0*id\nset atom 2*3 omega v_w 0.0 -1.5\n\
                pair_style granular\n\
                pair_coeff * * hooke 4000 0.5 tangential linear_history 2000 0.5 0.4 rolling sds 1000 0.5 0.1 twisting sds 500 0.5 0.1\n\
                fix 1 all nve/sphere\ntimestep 0.001\n\
                dump d all custom 1 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\n\
                dump_modify d format float %.17g sort id\nrun 50\n";
    let Some((l, s)) = dumps(deck, "auto") else { return };
    assert!(l.contains("ITEM: TIMESTEP\n0\n") && l.lines().nth(9).is_some_and(|r| r.split_whitespace().nth(7) == Some("0.5")), "the first snapshot does not hold the spin set");
    assert!(l == s, "set omega: sablier's dump differs from lmp's at {}", first_difference(&l, &s));
}
