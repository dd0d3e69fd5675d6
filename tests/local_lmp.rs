//! `compute pair/local`, `compute property/local` and `dump local` against lmp, byte for byte: 108 spheres of two
//! sizes falling onto a granular floor in a box periodic across (pairs through the periodic images included),
//! with each granular pair style LAMMPS 2021 has a `single()` for (gran/hooke, gran/hooke/history,
//! gran/hertz/history, granular with and without history, rolling and twisting), under `newton off` and `on`, and
//! the same packing on a floor that shears it. Rows must be lmp's rows in lmp's order (the neighbor list's), every
//! number printed at %.17g the same.

mod common;

use common::differential::run_both;

fn deck(pair: &str, newton: &str, extra: &str, floor: &str, steps: u32) -> String {
    format!(
        "units lj\natom_style sphere\nboundary p p fm\nnewton {newton}\ncomm_modify vel yes\n\
         region box block 0 6 0 6 0 12 units box\ncreate_box 2 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\n\
         create_atoms 1 region fill\nset type 1 diameter 0.9\nset group all type/fraction 2 0.3 4242\nset type 2 diameter 0.7\n\
         {pair}\nfix 1 all nve/sphere\nfix g all gravity 10.0 vector 0 0 -1\n\
         fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL{floor}\n\
         timestep 1e-3\nvelocity all create 0.5 777\ngroup t1 type 1\n\
         compute pl all pair/local dist eng force fx fy fz {extra}\n\
         compute pr all property/local patom1 patom2 ptype1 ptype2\n\
         compute pn t1 property/local natom1 natom2 ntype2\n\
         compute pc t1 pair/local force p4 cutoff radius\n\
         dump d all local 250 d.txt index c_pr[*] c_pl[*]\ndump_modify d format float %.17g\n\
         dump n all local 250 n.txt c_pn[*]\n\
         dump c all local 250 c.txt c_pc[2] index c_pc[1]\ndump_modify c format float %.17g\n\
         dump r all local 250 r.txt c_pl[2*4] index c_pr[*2] c_pl[9*]\ndump_modify r format float %.17g\n\
         run {steps}\n"
    )
}

const P10: &str = "p1 p2 p3 p4 p5 p6 p7 p8 p9 p10";
const P12: &str = "p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 p12";

/// Runs the deck in both programs; the three dumps must be lmp's bytes, and enough pairs touch for the
/// comparison to say something (rows with a non-zero tangential force `p4`).
fn check(pair: &str, newton: &str, extra: &str, floor: &str, steps: u32, min_contacts: usize) {
    let runs = run_both(&[], &deck(pair, newton, extra, floor, steps), &[]);
    let d = runs.same_text("d.txt");
    runs.same_text("n.txt");
    runs.same_text("c.txt");
    // Ranges of columns (`utils::expand_args`): the header names each column as lmp's does.
    let r = runs.same_text("r.txt");
    assert!(r.contains("c_pl[2] c_pl[3] c_pl[4] index c_pr[1] c_pr[2] c_pl[9]"), "{}", r.lines().take(9).collect::<Vec<_>>().join("\n"));
    // Columns: index, 4 of property/local, then dist eng force fx fy fz p1.. : p4 is the 14th.
    let contacts = d.lines().filter(|l| l.split_whitespace().count() > 10 && l.split_whitespace().nth(13) != Some("0")).count();
    assert!(contacts >= min_contacts, "{pair} newton {newton}: only {contacts} touching rows");
}

#[test]
fn classic_styles_agree_with_lmp() {
    for newton in ["off", "on"] {
        check("pair_style gran/hooke 2e5 NULL 5.7 NULL 0.5 1\npair_coeff * *", newton, P10, "", 1000, 20);
        check("pair_style gran/hooke/history 2e5 NULL 5.7 NULL 0.5 1\npair_coeff * *", newton, P10, "", 1000, 20);
        check("pair_style gran/hertz/history 2e5 NULL 5.7 NULL 0.5 1\npair_coeff * *", newton, P10, "", 1000, 60);
    }
}

#[test]
fn granular_styles_agree_with_lmp() {
    for newton in ["off", "on"] {
        check(
            "pair_style granular\npair_coeff * * hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.4 damping tsuji rolling sds 1e3 50 0.1 twisting marshall",
            newton,
            P12,
            "",
            1000,
            200,
        );
        check("pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_nohistory 1.0 0.4 damping viscoelastic", newton, P12, "", 1000, 15);
    }
}

#[test]
fn sheared_packing_agrees_with_lmp() {
    check("pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity", "off", P12, " shear x 2.0", 600, 5);
    check("pair_style gran/hertz/history 2e5 NULL 5.7 NULL 0.5 1\npair_coeff * *", "on", P10, " shear x 2.0", 600, 30);
}

/// LAMMPS's refusals, with its words: a pN beyond the pair style's extra values (10 for the classic styles), a
/// property/local mixing pair and neighbor attributes, dump local of a per-atom compute.
#[test]
fn refusals_are_lammps_words() {
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1\n\
                pair_style gran/hooke 2e5 NULL 5.7 NULL 0.5 1\npair_coeff * *\ncomm_modify vel yes\n";
    common::assert_refused_like_lmp(
        head,
        &[
            ("compute p all pair/local p11\ndump d all local 1 d.txt c_p\nrun 0\n", "Pair style does not have extra field requested by compute pair/local"),
            ("compute p all property/local patom1 natom2\n", "Compute property/local cannot use these inputs together"),
            ("compute k all ke/atom\ndump d all local 1 d.txt c_k\n", "Dump local compute does not compute local info"),
            ("compute p all pair/local dist force\ndump d all local 1 d.txt c_p\n", "Dump local compute does not calculate local vector"),
            ("compute p all property/local patom1 patom2\ndump d all local 1 d.txt c_p[2*3]\n", "Numeric index 3 is out of bounds (1-2)"),
        ],
    );
}
