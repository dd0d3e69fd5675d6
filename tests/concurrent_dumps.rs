//! Two runs writing the same dump paths at once (issue 24): a deck started twice in one folder, as a user
//! relaunching a job before the first one ended. Each per-step file is written under a temporary name of its own
//! writer and renamed (`formats::temporary_beside`); with one shared `NAME.partial`, one writer renamed the other's
//! half-written file away and the loser died with "Error writing dump file". Both must exit 0, leave no
//! temporary behind, and the folder must hold what one run alone writes, byte for byte (the runs are
//! deterministic, so whichever writer renamed last, each file is whole).

mod common;

use std::path::Path;
use std::process::Stdio;

/// 243 grains (a 9 x 9 x 3 lattice) falling in a closed box for 400 steps, dumped at every step: to one file per step and to one
/// file of every snapshot, so the two writers collide on hundreds of renames (each run takes about a second).
const DECK: &str = "units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block 0 0.02 0 0.02 0 0.04
create_box 1 box
lattice sc 0.002
region fill block 0.001 0.019 0.001 0.019 0.001 0.007 units box
create_atoms 1 region fill
set type 1 diameter 0.001
set type 1 density 2500
pair_style granular
pair_coeff * * hooke 2e5 5.0 tangential linear_history 6e4 200 0.3 damping mass_velocity
neighbor 0.0005 bin
fix grav all gravity 9.81 vector 0 0 -1
fix walls all wall/gran hooke/history 2e5 NULL 5.0 NULL 0.3 0 zplane 0 NULL
fix 1 all nve/sphere
timestep 1e-5
dump per all custom 1 race.*.txt id type x y z vx vy vz
dump one all custom 1 race.txt id type x y z
run 400
";

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    common::files_below(dir)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("race")))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect()
}

#[test]
fn two_runs_writing_the_same_dumps_at_once_both_finish_and_leave_whole_files() {
    let shared = tempfile::tempdir().unwrap();
    let alone = tempfile::tempdir().unwrap();
    for d in [shared.path(), alone.path()] {
        std::fs::write(d.join("d.in"), DECK).unwrap();
    }
    let start = || {
        let mut c = common::sablier();
        c.current_dir(shared.path()).args(["-in", "d.in", "-log", "none", "-echo", "none", "--no-progress"]);
        c.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
    };
    let (a, b) = (start(), start());
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    for o in [&a, &b] {
        assert!(o.status.success(), "a run failed beside the other:\n{}", common::text(o));
        assert!(!common::text(o).contains("Error writing dump file"), "{}", common::text(o));
    }
    let o = common::run_in(common::sablier(), alone.path(), "d.in", &["--no-progress"]);
    assert!(o.status.success(), "{}", common::text(&o));
    let (got, want) = (files(shared.path()), files(alone.path()));
    // race.txt, race.0.txt ... race.400.txt; a temporary left behind would be one more name.
    assert_eq!(want.len(), 402, "{:?}", want.iter().map(|f| &f.0).collect::<Vec<_>>());
    assert_eq!(got.iter().map(|f| &f.0).collect::<Vec<_>>(), want.iter().map(|f| &f.0).collect::<Vec<_>>());
    for ((name, g), (_, w)) in got.iter().zip(&want) {
        assert!(g == w, "{name}: not what one run alone writes ({} bytes against {})", g.len(), w.len());
    }
}
