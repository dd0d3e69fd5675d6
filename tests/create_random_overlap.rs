//! `create_atoms random N seed region overlap D maxtry M` (current LAMMPS's keywords; the 29Sep2021 oracle has
//! neither, so the check is the definition itself): every pair of created atoms, and every created atom and an
//! atom that existed before, is at least D apart (minimum image on periodic axes); when the space runs out,
//! atoms are skipped with a warning that says how many were inserted. Without the keywords the stream is
//! LAMMPS's (tests/fill_lmp.rs compares those data files with lmp's byte for byte).

mod common;

fn positions(data: &str) -> Vec<[f64; 3]> {
    let body = data.split("\nAtoms").nth(1).expect("Atoms section").split("\nVelocities").next().unwrap();
    body.lines()
        .filter(|l| l.split_whitespace().count() >= 7)
        .map(|l| {
            let w: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [w[4], w[5], w[6]]
        })
        .collect()
}

fn run(deck: &str) -> (String, Vec<[f64; 3]>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    let text = common::text(&o);
    assert!(o.status.success(), "{text}");
    let data = std::fs::read_to_string(dir.path().join("out.data")).unwrap();
    (text, positions(&data))
}

fn min_distance(p: &[[f64; 3]], period: [f64; 2]) -> f64 {
    let mut m = f64::INFINITY;
    for a in 0..p.len() {
        for b in a + 1..p.len() {
            let mut r2 = 0.0;
            for k in 0..3 {
                let mut d = p[a][k] - p[b][k];
                if k < 2 {
                    d -= period[k] * (d / period[k]).round();
                }
                r2 += d * d;
            }
            m = m.min(r2.sqrt());
        }
    }
    m
}

const HEAD: &str = "units si\natom_style sphere\nboundary p p f\nregion box block 0 10 0 10 0 10 units box\ncreate_box 1 box\n";

#[test]
fn created_atoms_keep_the_overlap_distance_from_each_other_and_from_existing_ones() {
    // 150 atoms, then 200 more with overlap 1.0: 350 spheres of d = 1 are Φ = 0.18, half random sequential
    // addition's jamming limit (Φ ≈ 0.38), so 1000 tries always find room (measured: 500 atoms, Φ = 0.26, already
    // lose a few at 100 tries).
    let deck = format!("{HEAD}create_atoms 1 random 150 4711 NULL overlap 1.0 maxtry 1000 units box\ncreate_atoms 1 random 200 815 NULL overlap 1.0 maxtry 1000 units box\nwrite_data out.data\n");
    let (text, p) = run(&deck);
    assert_eq!(p.len(), 350, "{text}");
    let m = min_distance(&p, [10.0, 10.0]);
    assert!(m >= 1.0, "closest pair {m}");
    // Without it the same counts land much closer: the keyword is doing the work.
    let (_, q) = run(&format!("{HEAD}create_atoms 1 random 350 4711 NULL units box\nwrite_data out.data\n"));
    assert!(min_distance(&q, [10.0, 10.0]) < 0.2);
}

#[test]
fn a_full_region_skips_atoms_with_a_warning_that_counts_them() {
    // 2,000 atoms at least 1.5 apart cannot fit in 1,000 d^3 (at most ~440 at random close packing of d = 1.5).
    let deck = format!("{HEAD}create_atoms 1 random 2000 99 NULL overlap 1.5 maxtry 5 units box\nwrite_data out.data\n");
    let (text, p) = run(&deck);
    assert!(p.len() < 2000 && p.len() > 100, "{} atoms", p.len());
    assert!(min_distance(&p, [10.0, 10.0]) >= 1.5);
    assert!(text.contains(&format!("Only inserted {} particles out of 2000", p.len())), "{text}");
    assert!(text.contains("in.deck:6:"), "the warning is located: {text}");
}
