//! `sablier compare`: deviation statistics between two dump series against values computed by hand on
//! synthetic dumps (including a periodic wrap and an atom missing from one side), and `compare --run` on the
//! box differential deck against LAMMPS's own envelope.

mod common;

use serde_json::Value;

fn dump(step: i64, rows: &[(i64, i64, [f64; 3])]) -> String {
    let mut s = format!("ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp mm\n0 10\n0 10\n0 20\nITEM: ATOMS id type x y z vx vy vz\n", rows.len());
    for (id, t, x) in rows {
        s += &format!("{id} {t} {:?} {:?} {:?} 0 0 0\n", x[0], x[1], x[2]);
    }
    s
}

#[test]
fn deviation_statistics_by_hand() {
    let dir = tempfile::tempdir().unwrap();
    let a = [(1, 1, [0.05, 5.0, 1.0]), (2, 1, [5.0, 5.0, 2.0]), (3, 2, [5.0, 5.0, 0.5]), (4, 1, [1.0, 1.0, 1.0])];
    // Atom 1 crosses the periodic x side (0.05 -> 9.95: a displacement of -0.1), atom 2 moves up 0.3,
    // atom 3 (type 2) does not move, atom 4 is missing from B; B lists its rows in another order.
    let b = [(3, 2, [5.0, 5.0, 0.5]), (2, 1, [5.0, 5.0, 2.3]), (1, 1, [9.95, 5.0, 1.0])];
    std::fs::write(dir.path().join("a.dmp"), dump(0, &a) + &dump(10, &a)).unwrap();
    std::fs::write(dir.path().join("b.0.txt"), dump(0, &b)).unwrap();
    std::fs::write(dir.path().join("b.10.txt"), dump(10, &b)).unwrap();
    let out = common::sablier().current_dir(dir.path()).args(["compare", "a.dmp", "b.*.txt", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", common::text(&out));
    let rows: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 2, "both steps matched");
    let r = &rows[0];
    let close = |v: &Value, x: f64| (v.as_f64().unwrap() - x).abs() < 1e-12;
    assert_eq!(r["atoms"], 3);
    assert_eq!(r["unmatched"], 1);
    assert!(close(&r["max"], 0.3) && r["max_id"] == 2, "{}", r);
    assert!(close(&r["median"], 0.1), "median of 0, 0.1, 0.3: {}", r);
    // Mean displacement: x (-0.1)/3 through the periodic image, z 0.3/3.
    assert!(close(&r["barycentre"][0], -0.1 / 3.0) && close(&r["barycentre"][2], 0.1), "{}", r);
    assert!(close(&r["by_type"][0]["max"], 0.3) && close(&r["by_type"][0]["dz_barycentre"], 0.15));
    assert!(close(&r["by_type"][1]["max"], 0.0));
    // Without the periodic image the crossing atom counts as a 9.9 jump.
    let out = common::sablier().current_dir(dir.path()).args(["compare", "a.dmp", "b.*.txt", "--json", "--periodic", "none"]).output().unwrap();
    let rows: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(close(&rows[0]["max"], 9.9), "{}", rows[0]);
    // The text form names the step and the worst atom.
    let out = common::sablier().current_dir(dir.path()).args(["compare", "a.dmp", "b.*.txt"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.lines().nth(1).unwrap().starts_with("0 0 3 0.3 (2)"), "{}", text);
    // Matching by time: B's steps at dt 2 meet A's at dt 1 only at t = 0 (A has no step 20).
    let out = common::sablier().current_dir(dir.path()).args(["compare", "a.dmp", "b.*.txt", "--json", "--dt", "1,2"]).output().unwrap();
    let rows: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 1);
    // Usage errors are errors, not panics.
    let out = common::sablier().current_dir(dir.path()).args(["compare", "a.dmp"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
}

/// The box deck for 300 tap steps, dumped every 100: sablier's deviation from lmp against lmp's skin 0.3 vs 0.2.
/// sablier's dumps are lmp's bytes, so the tool must report zero deviation and a zero worst ratio; lmp against
/// itself differs by one rounding (1.1e-16) at step 300, and the tool's envelope must equal the difference this
/// test computes from the dumps with its own reader.
#[test]
fn compare_run_on_the_box_deck() {
    if !common::lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = common::sablier()
        .current_dir(common::root())
        .args(["compare", "--run", "tests/decks/box.in", "--var", "tapSteps=300", "--var", "relaxSteps=0", "--var", "dumpEvery=100", "--json", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", common::text(&out));
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&r["steps"]).unwrap());
    assert_eq!(r["dump"], "out/dump.*.txt");
    assert!((r["alt_skin"].as_f64().unwrap() - 0.3).abs() < 1e-12);
    assert_eq!(r["runs"].as_array().unwrap().len(), 3);
    assert!(r["runs"].as_array().unwrap().iter().all(|x| x["ok"] == true));
    let steps = r["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 4, "steps 0, 100, 200, 300");
    // Checked independently of the tool: sablier's dumps are lmp's bytes, so the tool must report zero for
    // them, and its envelope (lmp against lmp with the other skin) must be the largest position difference this
    // test computes itself from the two dump series (minimum image on the periodic x and y).
    for (k, st) in steps.iter().enumerate() {
        let step = 100 * k;
        let name = format!("out/dump.{step}.txt");
        let read = |who: &str| std::fs::read_to_string(dir.path().join(who).join(&name)).unwrap();
        assert!(read("sablier") == read("lmp"), "{name}: sablier's dump differs from lmp's");
        assert_eq!((st["ours"]["max"].as_f64(), st["ours"]["max_velocity"].as_f64()), (Some(0.0), Some(0.0)), "step {step}: {st:#}");
        let (a, b) = (positions(&read("lmp")), positions(&read("lmp-skin")));
        assert_eq!(a.0.len(), 394);
        let mut worst = 0.0f64;
        for (id, pa) in &a.0 {
            let pb = b.0[id];
            let mut d2 = 0.0;
            for q in 0..3 {
                let mut d = pb[q] - pa[q];
                if q < 2 {
                    d -= a.1[q] * (d / a.1[q]).round();
                }
                d2 += d * d;
            }
            worst = worst.max(d2.sqrt());
        }
        let tool = st["envelope"]["max"].as_f64().unwrap();
        eprintln!("step {step}: lmp vs lmp skin 0.3, max |dr| {worst:e} (tool {tool:e})");
        assert!((tool - worst).abs() <= 1e-9 * worst, "step {step}: the tool's envelope {tool:e} against {worst:e}");
    }
    assert_eq!(r["worst_ratio"].as_f64(), Some(0.0), "{}", r["worst_ratio"]);
}

/// A text dump's atoms by id (x, y, z) and the box lengths, read here rather than by the code under test.
fn positions(text: &str) -> (std::collections::HashMap<i64, [f64; 3]>, [f64; 3]) {
    let lines: Vec<&str> = text.lines().collect();
    let b = lines.iter().position(|l| l.starts_with("ITEM: BOX BOUNDS")).unwrap();
    let len = |k: usize| {
        let w: Vec<f64> = lines[b + 1 + k].split_whitespace().map(|x| x.parse().unwrap()).collect();
        w[1] - w[0]
    };
    let h = lines.iter().position(|l| l.starts_with("ITEM: ATOMS")).unwrap();
    let cols: Vec<&str> = lines[h].split_whitespace().skip(2).collect();
    let at = |n: &str| cols.iter().position(|c| *c == n).unwrap();
    let (ci, cx, cy, cz) = (at("id"), at("x"), at("y"), at("z"));
    let atoms = lines[h + 1..]
        .iter()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[ci].parse().unwrap(), [w[cx].parse().unwrap(), w[cy].parse().unwrap(), w[cz].parse().unwrap()])
        })
        .collect();
    (atoms, [len(0), len(1), len(2)])
}
