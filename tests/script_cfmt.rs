//! `formats::cfmt` against an independent oracle: glibc's own `snprintf`, called from Python through
//! ctypes (tests/data/gen_cfmt.py made tests/data/cfmt_glibc.tsv), and Python's `repr` for the
//! {fmt} shortest form. Exact string equality: printf output is deterministic, no tolerance applies.

use sablier::formats::cfmt;

const DATA: &str = include_str!("data/cfmt_glibc.tsv");

#[test]
fn matches_glibc_and_fmt_on_every_oracle_row() {
    let mut checked = [0usize; 3];
    let mut failures = Vec::new();
    for line in DATA.lines().filter(|l| !l.starts_with('#') && !l.is_empty()) {
        let cols: Vec<&str> = line.splitn(4, '\t').collect();
        let [kind, spec, value, want] = cols[..] else { panic!("bad oracle row: {line}") };
        let got = match kind {
            "f" | "s" => {
                let v = f64::from_bits(u64::from_str_radix(value, 16).expect("hex bits"));
                if kind == "s" {
                    checked[2] += 1;
                    cfmt::shortest(v)
                } else {
                    checked[0] += 1;
                    cfmt::format_f64(spec, v).unwrap_or_else(|e| format!("ERROR {e}"))
                }
            }
            "i" => {
                checked[1] += 1;
                cfmt::format_i64(spec, value.parse().expect("int")).unwrap_or_else(|e| format!("ERROR {e}"))
            }
            _ => panic!("unknown kind in {line}"),
        };
        if got != want {
            failures.push(format!("{kind} {spec} {value}: got {got:?}, glibc {want:?}"));
        }
    }
    assert!(failures.is_empty(), "{} mismatches, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
    // The file really was read: thousands of float rows, all kinds present.
    assert!(checked[0] > 5000 && checked[1] > 100 && checked[2] > 300, "{checked:?}");
}

#[test]
fn g_is_percent_dot_p_g() {
    for &v in &[0.1, -8.45006e-18, 1e22, 123456789.0, f64::NAN] {
        for p in [1, 6, 15, 17] {
            assert_eq!(cfmt::g(v, p), cfmt::format_f64(&format!("%.{p}g"), v).unwrap());
        }
    }
}

#[test]
fn shortest_round_trips() {
    // The defining property of {fmt}'s `{}`: reading the text back gives the same bits.
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..20_000 {
        // xorshift64*: any bit pattern, subnormals and huge exponents included.
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        let v = f64::from_bits(x.wrapping_mul(0x2545_F491_4F6C_DD1D));
        if v.is_finite() {
            let s = cfmt::shortest(v);
            assert_eq!(s.parse::<f64>().map(f64::to_bits), Ok(v.to_bits()), "{s}");
        }
    }
}
