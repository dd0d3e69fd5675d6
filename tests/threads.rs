//! The force loop's promise: the same bits for any thread count and any kernel (README, "Command line"). Each
//! scene is run with `--threads 1` (the serial sweeps) and `--threads 2` (the parallel ones: a share of rows per
//! thread, the terms that cross shares added afterwards in the serial order; the two-thread scalar run moves the
//! split between the threads at random every few passes, `SABLIER_REBALANCE=shuffle`), each with the kernel the machine picks (the four-lane AVX2 one where the processor has AVX2, as here
//! and in CI) and with `SABLIER_KERNEL=scalar` (one pair at a time, the kernel written after LAMMPS's source).
//! Every file the deck writes (%.17g dumps of x, v, omega every 100 steps, the thesis' rpack dumps, the
//! kinetic-energy print) must be byte-identical across the four, and so must the thermo rows on the screen
//! (every 50 steps: temperature, energy and the pressure, whose virial the parallel pass sums in the serial order). A periodic box and a walled cylinder cover image pairs, walls and the spatial sort (2,500 steps
//! cross two sorts, so shares are re-split); the full-size box covers the parallel per-atom loops, the smooth
//! cylinder the parallel wall fix. No lmp needed: the two sablier runs are each other's oracle.

mod common;

use std::path::{Path, PathBuf};

fn same_bits(deck: &str, data: &str, steps: &str, min_files: usize) {
    same_bits_of(&common::root().join("tests/decks").join(deck), data, steps, min_files);
}

/// `same_bits` for a deck anywhere (`deck`: its path).
fn same_bits_of(deck: &Path, data: &str, steps: &str, min_files: usize) {
    let lanes = lanes_kernel();
    same_bits_with(deck, data, steps, min_files, &[("1", lanes), ("2", lanes), ("1", "scalar"), ("2", "scalar")]);
}

/// The kernel the comparisons with `scalar` run: where lmp is required (CI), `lanes`, which makes sablier fail
/// unless the AVX2 lanes compute every pair (else "auto" against "scalar" would compare the scalar kernel with
/// itself on a processor without AVX2); elsewhere `auto`.
fn lanes_kernel() -> &'static str {
    if std::env::var_os("SABLIER_REQUIRE_LMP").is_some() {
        "lanes"
    } else {
        "auto"
    }
}

/// `same_bits_of` over the given (thread count, kernel) variants, the first being the reference.
fn same_bits_with(deck: &Path, data: &str, steps: &str, min_files: usize, variants: &[(&str, &str)]) {
    let root = common::root();
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    let mut thermo = Vec::new();
    for &(t, kernel) in variants {
        let out = dir.path().join(format!("t{t}-{kernel}"));
        let mut cmd = common::sablier();
        // The parallel passes whatever the machine's load (else the pool may run a loaded machine's steps serially).
        cmd.args(["--threads", t]).env("SABLIER_KERNEL", kernel).env("SABLIER_POOL", "parallel");
        if (t, kernel) == ("2", "scalar") || t == "3" {
            // The split between the threads moves by measured time in real runs; here it moves at random every
            // seven passes, so that the bits are checked for many splits, not one.
            cmd.env("SABLIER_REBALANCE", "shuffle");
        }
        let data = root.join(data);
        let o = common::run_in(
            cmd,
            dir.path(),
            deck.to_str().unwrap(),
            &["-var", "data", data.to_str().unwrap(), "-var", "out", out.to_str().unwrap(), "-var", "tapSteps", steps, "-var", "relaxSteps", steps, "-var", "dumpEvery", "100", "-var", "thermoEvery", "50"],
        );
        assert!(o.status.success(), "--threads {t}: {}", common::text(&o));
        outs.push(out);
        thermo.push(String::from_utf8_lossy(&o.stdout).lines().filter(|l| common::is_thermo_row(l)).map(str::to_string).collect::<Vec<_>>());
    }
    // Two runs of `steps` steps each, a row every 50 steps plus each run's first and last.
    let expected = 2 * (steps.parse::<usize>().unwrap() / 50 + 1);
    assert!(thermo[0].len() >= expected, "expected {expected} thermo rows, got {}", thermo[0].len());
    for (k, rows) in thermo.iter().enumerate().skip(1) {
        assert!(rows == &thermo[0], "thermo rows differ between {:?} and {:?}:\n{:?}\n{:?}", variants[0], variants[k], thermo[0].iter().zip(rows).find(|(a, b)| a != b), rows.len());
    }
    let rel = |v: &[PathBuf], base: &Path| v.iter().map(|p| p.strip_prefix(base).unwrap().to_path_buf()).collect::<Vec<_>>();
    let a = common::files_below(&outs[0]);
    assert!(a.len() >= min_files, "expected {min_files} files and more, got {}", a.len());
    for (k, out) in outs.iter().enumerate().skip(1) {
        let b = common::files_below(out);
        assert_eq!(rel(&a, &outs[0]), rel(&b, out), "{:?} and {:?} wrote different files", variants[0], variants[k]);
        for (x, y) in a.iter().zip(&b) {
            assert!(std::fs::read(x).unwrap() == std::fs::read(y).unwrap(), "{} differs between {:?} and {:?}", x.display(), variants[0], variants[k]);
        }
    }
}

#[test]
fn periodic_box_is_bit_identical_on_one_and_two_threads() {
    same_bits("box.in", "reference/configs/box_poly.data", "1250", 26);
}

/// Three shares (more threads than this machine's two cores, so the pool's workers yield): terms crossing from
/// two lower shares, the lanes kernel, and cuts moved at random every seven passes.
#[test]
fn periodic_box_is_bit_identical_on_one_and_three_threads_with_moving_cuts() {
    same_bits_with(&common::root().join("tests/decks/box.in"), "reference/configs/box_poly.data", "300", 6, &[("1", lanes_kernel()), ("3", lanes_kernel())]);
}

#[test]
fn rough_cylinder_is_bit_identical_on_one_and_two_threads() {
    same_bits("rough_cyl.in", "reference/configs/rough_cyl.data", "1250", 26);
}

/// Full size: above the thresholds of the parallel per-atom loops (nve/sphere, the rebuild check), which the
/// small scenes run serially.
#[test]
fn full_size_box_is_bit_identical_on_one_and_two_threads() {
    same_bits("box.in", "inputs/configuration.box", "200", 5);
}

/// The smooth cylinder: `fix wall/gran/region` shares its culled atoms between threads, here with grains
/// pressing on the side wall (shear history carried across neighbor builds).
#[test]
fn smooth_cylinder_is_bit_identical_on_one_and_two_threads() {
    same_bits("smooth_cyl.in", "reference/configs/smooth_cyl.data", "1250", 26);
}

/// The smooth cylinder made rough (`common::rough_wall_deck`): grains slide along the side wall with friction 0.5,
/// so `fix wall/gran/region`'s shear history is carried from step to step on both threads' atoms (with the history
/// update skipped on the second thread's atoms, this test fails; the thesis' frictionless wall never reads it).
#[test]
fn cylinder_with_grains_sliding_on_a_rough_wall_is_bit_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let deck = common::rough_wall_deck(dir.path(), "0.5");
    same_bits_of(&deck, "reference/configs/smooth_cyl.data", "1250", 26);
}

/// `SABLIER_KERNEL=lanes` (what the comparisons above run under CI) refuses, at the run, a pair model the lanes do
/// not compute (a rolling model, which takes the serial general pass), and runs ones they do (the same law on
/// lanes for every damping model): the requirement is real, so a comparison with the scalar kernel that passes
/// under it compared two kernels.
#[test]
fn lanes_requirement_refuses_what_the_lanes_do_not_compute() {
    let dir = tempfile::tempdir().unwrap();
    for (damping, ok) in [("mass_velocity rolling sds 100 1 0.1", false), ("tsuji", true), ("mass_velocity", true)] {
        let deck = format!(
            "units lj\natom_style sphere\nboundary p p p\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n\
             create_atoms 1 single 1 1 1\ncreate_atoms 1 single 1.9 1 1\nset type 1 diameter 1.0\nset type 1 density 1.0\n\
             comm_modify vel yes\npair_style granular\n\
             pair_coeff * * hooke 1000 0.5 tangential linear_history 700 0.5 0.5 damping {damping}\n\
             fix 1 all nve/sphere\nrun 10\n"
        );
        std::fs::write(dir.path().join("d.in"), deck).unwrap();
        let o = common::sablier().current_dir(dir.path()).env("SABLIER_KERNEL", "lanes").env("SABLIER_POOL", "parallel").args(["-in", "d.in", "-log", "none"]).output().unwrap();
        let text = common::text(&o);
        if ok && has_avx2() {
            assert!(o.status.success(), "{damping}: {text}");
        } else {
            assert_eq!(o.status.code(), Some(1), "{damping}: {text}");
            assert!(text.contains("SABLIER_KERNEL=lanes, but the AVX2 contact kernel cannot run here") && text.contains("d.in:14:1"), "{damping}: {text}");
        }
    }
}

fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
