//! compute chunk/atom, com/chunk, msd and fix ave/chunk against lmp, bit for bit: 108 spheres of two types falling
//! onto a granular floor in a box periodic across (so unwrapped positions matter to com/chunk and msd).
//! Every ave/chunk file must have lmp's bytes, in the default ` %g` format and at `%.17g`: LAMMPS sums per chunk
//! in atom order and divides as written in `fix_ave_chunk.cpp`, and sablier performs the same operations in the
//! same order, so no tolerance is needed. The thermo rows (com/chunk elements, msd vectors, Nchunk) at %.17g
//! must be the same text.

mod common;

use common::differential::{assert_same_thermo, run_both};
use common::{assert_refused_like_lmp, sablier, text};

const PACKING: &str = "units lj\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\n\
region box block 0 6 0 6 0 12 units box\ncreate_box 2 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\n\
create_atoms 1 region fill\nset type 1 diameter 0.9\nset group all type/fraction 2 0.3 4242\nset type 2 diameter 0.7\n\
pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
fix 1 all nve/sphere\nfix g all gravity 10.0 vector 0 0 -1\nfix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL\n\
timestep 1e-3\nvelocity all create 0.5 777\ncompute ka all ke/atom\nvariable vz2 atom vz*vz\n";

/// The header line of each block of an ave/chunk file: (step, nchunk, total count).
fn blocks(file: &str) -> Vec<(i64, usize, f64)> {
    file.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with(' '))
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[0].parse().unwrap(), w[1].parse().unwrap(), w[2].parse().unwrap())
        })
        .collect()
}

/// Spatial bins (1d, 2d in reduced units, 3d with `bound` and `discard yes`, a cylinder with `pbc yes`), types,
/// a region with `compress yes` and an atom-style variable's values with `discard no`; every value of fix
/// ave/chunk (density/mass, density/number, vx vz fz, temp, mass, c_, v_) under norm all|sample|none and ave
/// one|running|window, `overwrite`; com/chunk of type and of bin chunks, msd plain, `com yes` and `average yes`.
#[test]
fn ave_chunk_files_com_chunk_and_msd_agree_with_lmp() {
    let deck = format!(
        "{PACKING}region low block 0 6 0 6 0 2 units box\n\
         compute cz all chunk/atom bin/1d z lower 0.5 units box\n\
         compute c2 all chunk/atom bin/2d x lower 2.0 z 0.25 0.5 units reduced\n\
         compute c3 all chunk/atom bin/3d x center 2 y lower 2 z upper 1 units box discard yes bound z 0 4\n\
         compute cy all chunk/atom bin/cylinder z lower 1 3 3 0 3 3 units box pbc yes\n\
         compute ct all chunk/atom type\n\
         compute cr all chunk/atom bin/1d z lower 0.5 units box region low compress yes\n\
         compute cv all chunk/atom v_vz2 discard no\n\
         compute com1 all com/chunk ct\ncompute comz all com/chunk cz\n\
         compute m all msd\ncompute mc all msd com yes\ncompute ma all msd average yes\n\
         fix a1 all ave/chunk 10 5 100 cz density/mass density/number vx vz fz temp mass c_ka v_vz2 file a1.txt format \" %.17g\"\n\
         fix a2 all ave/chunk 10 5 100 c2 density/mass vx temp norm sample ave running file a2.txt\n\
         fix a3 all ave/chunk 20 2 100 c3 vz mass norm none ave window 3 file a3.txt\n\
         fix a4 all ave/chunk 25 1 50 cy density/number vx vy file a4.txt format \" %.17g\"\n\
         fix a5 all ave/chunk 10 1 100 ct temp vx file a5.txt\n\
         fix a6 all ave/chunk 10 2 100 cr mass vz file a6.txt overwrite ave running\n\
         fix a7 all ave/chunk 10 1 100 cv vz file a7.txt\n\
         thermo 100\n\
         thermo_style custom step c_com1[1][1] c_com1[2][3] c_comz[3][3] c_comz[40][1] c_m[1] c_m[2] c_m[3] c_m[4] c_mc[4] c_ma[4] c_cz\n\
         thermo_modify format float %.17g\nrun 1000\n"
    );
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 12);
    let mut files = Vec::new();
    for f in ["a1.txt", "a2.txt", "a3.txt", "a4.txt", "a5.txt", "a6.txt", "a7.txt"] {
        files.push(runs.same_text(f));
    }
    // Checks of sablier's files that hold without lmp: every atom is in one of the z layers and of the types at
    // every block (norm all over 5 samples, all 108 atoms each), the blocks come every Nfreq steps, and
    // `overwrite` leaves one block, the last.
    let a1 = blocks(&files[0]);
    assert_eq!(a1.iter().map(|b| b.0).collect::<Vec<_>>(), (1..=10).map(|k| 100 * k).collect::<Vec<_>>());
    assert!(a1.iter().all(|b| b.1 == 24 && b.2 == 108.0), "{a1:?}");
    let a5 = blocks(&files[4]);
    assert!(a5.len() == 11 && a5.iter().all(|b| b.1 == 2 && b.2 == 108.0), "{a5:?}");
    assert_eq!(blocks(&files[5]).iter().map(|b| b.0).collect::<Vec<_>>(), vec![1000]);
    // The spheres fall: the mean squared displacement grows and is the sum of its parts.
    let rows = common::differential::thermo_rows(&runs.sablier_output);
    let last: Vec<f64> = rows.last().unwrap().split_whitespace().map(|w| w.parse().unwrap()).collect();
    assert!(last[8] > 0.5, "{rows:?}");
    assert!((last[5] + last[6] + last[7] - last[8]).abs() < 1e-12 * last[8], "{rows:?}");
    // A row beyond com/chunk's rows reads 0, as LAMMPS's variable-row arrays do.
    assert_eq!(last[4], 0.0);
}

/// bin/sphere with `discard no`, lattice units with `nchunk once`, `ids once`, `limit max` and `bound`, property/atom
/// chunks with `compress yes`, a variable's chunks with `limit exact`, `ids nfreq`, an x-axis cylinder; `title1`,
/// `adof`/`cdof`; two runs with an `unfix` and a `displace_atoms` between them (init and setup at the second
/// run), and com/chunk elements read by formulas after the run (the last invocation's array).
#[test]
fn chunk_keywords_across_runs_agree_with_lmp() {
    let deck = format!(
        "{PACKING}compute pr all property/atom type\nvariable half atom 1+floor(x/3)\n\
         compute cs all chunk/atom bin/sphere 3 3 0 0 4 4 units box discard no\n\
         compute cl all chunk/atom bin/1d z 0.3 0.6 units lattice nchunk once ids once limit 5 max bound z 0.3 3.3\n\
         compute cc all chunk/atom c_pr compress yes\n\
         compute cvh all chunk/atom v_half limit 2 exact\n\
         compute cm all chunk/atom bin/2d x lower 1.5 y lower 1.5 units box bound x 1 5 nchunk every ids nfreq\n\
         compute cyx all chunk/atom bin/cylinder x lower 2 3 1.5 0.5 2.5 2 units box discard yes\n\
         compute coml all com/chunk cl\ncompute comcc all com/chunk cc\n\
         fix b1 all ave/chunk 10 3 50 cs density/mass vx vz file b1.txt format \" %.17g\" title1 \"my title\" adof 2 cdof 1\n\
         fix b2 all ave/chunk 10 3 50 cl mass vz temp norm sample adof 2 cdof 1 file b2.txt format \" %.17g\"\n\
         fix b3 all ave/chunk 5 2 50 cc c_pr vz file b3.txt ave window 2\n\
         fix b4 all ave/chunk 10 1 50 cvh vx file b4.txt\n\
         fix b5 all ave/chunk 5 4 50 cm density/number vy fx file b5.txt format \" %.10e\"\n\
         fix b6 all ave/chunk 10 5 50 cyx vy file b6.txt ave running\n\
         thermo 50\nthermo_style custom step c_coml[1][3] c_coml[5][3] c_comcc[2][2] c_cc\n\
         thermo_modify format float %.17g\nrun 300\nunfix b4\ndisplace_atoms all move 0.1 0 0 units box\nrun 200\n\
         variable q equal c_coml[2][3]\nprint \"Q $(v_q:%.17g) $(c_comcc[1][1]:%.17g)\"\n"
    );
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 14);
    for f in ["b1.txt", "b2.txt", "b3.txt", "b4.txt", "b5.txt", "b6.txt"] {
        runs.same_text(f);
    }
    let prints = |o: &std::process::Output| String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.starts_with("Q ")).map(str::to_string).collect::<Vec<_>>();
    let ours = prints(&runs.sablier_output);
    assert_eq!(ours.len(), 1, "{}", text(&runs.sablier_output));
    if let Some((_, lmp)) = &runs.lmp {
        assert_eq!(ours, prints(lmp));
    }
    // The fix removed after the first run wrote no block after it; `title1` replaces the first header line.
    let b4 = std::fs::read_to_string(runs.sablier.path().join("b4.txt")).unwrap();
    assert_eq!(blocks(&b4).last().map(|b| b.0), Some(300));
    let b1 = std::fs::read_to_string(runs.sablier.path().join("b1.txt")).unwrap();
    assert!(b1.starts_with("my title\n"), "{b1}");
}

/// LAMMPS's verdicts on com/chunk's arguments, a molecule chunk without molecules, and count/type (which LAMMPS
/// 29Sep2021 does not have); and `check` lists each fix ave/chunk in the run's plan.
#[test]
fn chunk_errors_and_plan() {
    let head = "units lj\natom_style sphere\nregion box block 0 6 0 6 0 6\ncreate_box 1 box\n";
    assert_refused_like_lmp(
        head,
        &[
            ("compute c all count/type atom\n", "Unrecognized compute style 'count/type'"),
            ("compute c all chunk/atom molecule\n", "Compute chunk/atom molecule for non-molecular system"),
            ("compute c all com/chunk nope\n", "Chunk/atom compute does not exist for compute com/chunk"),
            ("compute k all ke\ncompute c all com/chunk k\n", "Compute com/chunk does not use chunk/atom compute"),
            ("compute c all com/chunk\n", "Illegal compute com/chunk command"),
            ("compute c all chunk/atom type\ncompute cc all com/chunk c extra\n", "Illegal compute com/chunk command"),
            ("compute c all chunk/atom type\nfix f all ave/chunk 10 2 5 c vx\n", "Illegal fix ave/chunk command"),
        ],
    );
    let dir = tempfile::tempdir().unwrap();
    let deck = format!("{PACKING}compute ct all chunk/atom type\nfix a all ave/chunk 10 5 100 ct vx file a.txt\nrun 100\n");
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let o = sablier().current_dir(dir.path()).args(["check", "in.deck"]).output().expect("cannot start sablier");
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("fix a ave/chunk: per chunk of compute ct, 5 sample(s) 10 steps apart, averaged every 100 steps"), "{t}");
}

/// A box that grows (gravity upward, `boundary p p fm`): bins in reduced units follow it (and their binning leaves
/// the positions as LAMMPS's in-place x2lamda/lamda2x does), box-unit bins locked by `ave running` keep their
/// layout and drop the atoms that rise above the last bin (discard mixed), `bound z 0.5 upper` drops those below;
/// a cylinder and a sphere in reduced units; msd with `com yes average yes` over two runs with an atom created
/// between them (its reference is where it was created).
#[test]
fn growing_box_and_reduced_bins_agree_with_lmp() {
    let deck = PACKING
        .replace("0 6 0 6 0 12 units box", "0 6 0 6 0 4 units box")
        .replace("0 5.5 0 5.5 1 3.5", "0 5.5 0 5.5 0.5 3.5")
        .replace("vector 0 0 -1", "vector 0 0 1")
        .replace("fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL\n", "")
        + "compute cz all chunk/atom bin/1d z lower 0.5 units box\n\
           compute czr all chunk/atom bin/1d z lower 0.1 units reduced\n\
           compute cyr all chunk/atom bin/cylinder z lower 0.25 0.5 0.5 0 0.5 3 units reduced\n\
           compute csr all chunk/atom bin/sphere 0.5 0.5 0.5 0 0.5 3 units reduced\n\
           compute czb all chunk/atom bin/1d z lower 0.5 units box bound z 0.5 upper\n\
           compute m all msd com yes average yes\n\
           fix a1 all ave/chunk 10 5 100 cz mass vz density/mass file a1.txt ave running\n\
           fix a2 all ave/chunk 10 5 100 czr density/mass vz file a2.txt\n\
           fix a3 all ave/chunk 10 1 100 cyr density/number vz file a3.txt format \" %.17g\"\n\
           fix a4 all ave/chunk 10 1 100 csr density/number vz file a4.txt format \" %.17g\"\n\
           fix a5 all ave/chunk 10 1 50 czb vz file a5.txt ave window 2\n\
           thermo 100\nthermo_style custom step atoms zhi c_m[4] c_czr\nthermo_modify format float %.17g\n\
           run 600\ncreate_atoms 1 single 3 3 0.5\nset atom 109 diameter 0.8\nrun 300\n";
    assert!(deck.contains("vector 0 0 1") && !deck.contains("zplane"), "PACKING no longer reads as this test expects");
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 13);
    let mut files = Vec::new();
    for f in ["a1.txt", "a2.txt", "a3.txt", "a4.txt", "a5.txt"] {
        files.push(runs.same_text(f));
    }
    // The grains rise out of the locked layers and above `bound`'s lower limit: the last windows count fewer
    // atoms than the 108 and 109 there are.
    let a5 = blocks(&files[4]);
    assert!(a5.last().is_some_and(|b| b.2 < 100.0), "{a5:?}");
}

/// `units lattice` with a lattice spacing other than 1 (`lattice sc 0.5` after the atoms are made): 1d, 3d and
/// sphere bins scale by it, a cylinder only along its axis (LAMMPS 29Sep2021 never reaches its branch scaling the
/// centre and radii; sablier warns). In an atom-style formula `c_ID` of a chunk/atom is its global scalar,
/// Nchunk, for every atom (`Variable::evaluate` tries the scalar first), while dumps and reduce read the chunks.
#[test]
fn lattice_units_and_chunk_numbers_in_formulas_agree_with_lmp() {
    let deck = format!(
        "{PACKING}lattice sc 0.5\n\
         compute cl all chunk/atom bin/1d z 0.3 0.6 units lattice\n\
         compute cyl all chunk/atom bin/cylinder z lower 1 2 2 0 2 3 units lattice\n\
         compute csl all chunk/atom bin/sphere 2 2 0 0.2 3 3 units lattice discard yes\n\
         compute c3l all chunk/atom bin/3d x lower 2 y upper 2 z center 0.7 units lattice\n\
         variable cc atom c_cl*2+c_cyl\ncompute s all reduce sum c_cl c_cyl c_csl v_cc\n\
         fix a1 all ave/chunk 10 1 50 cl mass vz file a1.txt format \" %.17g\"\n\
         fix a2 all ave/chunk 10 1 50 cyl density/number vz file a2.txt format \" %.17g\"\n\
         fix a3 all ave/chunk 10 1 50 csl density/mass vz file a3.txt format \" %.17g\"\n\
         fix a4 all ave/chunk 10 1 50 c3l density/mass vz file a4.txt format \" %.17g\"\n\
         dump d all custom 50 d.txt id c_cl c_cyl c_csl c_c3l v_cc\ndump_modify d sort id\n\
         thermo 50\nthermo_style custom step c_s[1] c_s[2] c_s[3] c_s[4] c_cl c_cyl c_csl c_c3l\n\
         thermo_modify format float %.17g\nrun 200\n"
    );
    let runs = run_both(&[], &deck, &[]);
    assert_same_thermo(&runs, 6);
    for f in ["a1.txt", "a2.txt", "a3.txt", "a4.txt", "d.txt"] {
        runs.same_text(f);
    }
    let t = text(&runs.sablier_output);
    assert!(t.contains("bin/cylinder units lattice: LAMMPS 29Sep2021 scales only the bins along the axis"), "{t}");
    // Nchunk of cl (17) twice plus that of cyl (30), for every atom.
    let d = runs.ours("d.txt");
    assert!(d[0].column("v_cc").unwrap().iter().all(|&v| v == 64.0), "{:?}", d[0].column("v_cc"));
}

/// `ids once` with an atom created between runs (it has no chunk: LAMMPS's kept ids give a new atom 0), and
/// com/chunk's masses summed once (`ids once`): the files and the thermo rows agree with lmp's, except the second
/// run's first row, where LAMMPS 29Sep2021 reads its per-atom chunk array in the atom order from before the
/// setup's sort (stale, and not reproduced); sablier must not fail there either.
#[test]
fn ids_once_with_atoms_created_between_runs_agree_with_lmp() {
    let deck = format!(
        "{PACKING}compute cl all chunk/atom bin/1d z lower 0.5 units box nchunk once ids once\n\
         compute ct all chunk/atom type ids once\ncompute com all com/chunk cl\ncompute comt all com/chunk ct\n\
         fix a1 all ave/chunk 10 1 50 cl mass vz file a1.txt format \" %.17g\"\n\
         fix a2 all ave/chunk 10 1 50 ct mass vz file a2.txt format \" %.17g\"\n\
         thermo 50\nthermo_style custom step atoms c_com[2][3] c_com[3][3] c_comt[1][1] c_comt[2][1]\n\
         thermo_modify format float %.17g\nrun 100\ncreate_atoms 2 single 3 3 5\nset atom 109 diameter 0.8\nrun 100\n"
    );
    let runs = run_both(&[], &deck, &[]);
    for f in ["a1.txt", "a2.txt"] {
        runs.same_text(f);
    }
    let ours = common::differential::thermo_rows(&runs.sablier_output);
    assert_eq!(ours.len(), 8, "{ours:#?}");
    if let Some((_, lmp)) = &runs.lmp {
        let theirs = common::differential::thermo_rows(lmp);
        assert_eq!(theirs.len(), ours.len());
        for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
            if k != 5 {
                assert_eq!(a, b, "thermo row {k} differs (sablier, lmp)");
            }
        }
    }
}

/// `bias`: a temp/region's bias removes the velocity of its atoms outside its region from `temp` only; a
/// temp/sphere with that bias removes nothing in LAMMPS 29Sep2021 (it has no `remove_bias_all`), and sablier warns.
#[test]
fn ave_chunk_temperature_bias_agrees_with_lmp() {
    let deck = format!(
        "{PACKING}region mid block 0 3 0 6 0 12 units box\ncompute treg all temp/region mid\n\
         compute tsb all temp/sphere bias treg\ncompute cz all chunk/atom bin/1d z lower 0.5 units box\n\
         fix b1 all ave/chunk 10 1 100 cz temp vx file b1.txt bias treg format \" %.17g\"\n\
         fix b2 all ave/chunk 10 1 100 cz temp vx file b2.txt bias tsb format \" %.17g\"\n\
         fix b3 all ave/chunk 10 1 100 cz temp vx file b3.txt format \" %.17g\"\n\
         fix b4 all ave/chunk 10 5 100 cz temp vx file b4.txt bias treg norm sample format \" %.17g\"\nrun 300\n"
    );
    let runs = run_both(&[], &deck, &[]);
    let files: Vec<String> = ["b1.txt", "b2.txt", "b3.txt", "b4.txt"].iter().map(|f| runs.same_text(f)).collect();
    let column = |f: &str, k: usize| f.lines().filter(|l| l.starts_with("  ")).map(|l| l.split_whitespace().nth(k).unwrap().to_string()).collect::<Vec<_>>();
    // Same samples, same arithmetic: temp/region's bias changes the temperatures and not vx; temp/sphere's nothing.
    assert_ne!(column(&files[0], 3), column(&files[2], 3));
    assert_eq!(column(&files[0], 4), column(&files[2], 4));
    assert_eq!(files[1].replace("fix b2", "fix b3"), files[2]);
    let t = text(&runs.sablier_output);
    assert!(t.contains("LAMMPS 29Sep2021's temp/sphere removes no bias for fix ave/chunk"), "{t}");
}
