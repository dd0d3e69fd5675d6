#!/usr/bin/env python3
"""Oracle for src/formats/cfmt.rs: calls glibc's own snprintf through ctypes (not Python's
`%`, which re-implements float formatting and prints NaN without its sign).
Regenerate with:  python3 tests/data/gen_cfmt.py > tests/data/cfmt_glibc.tsv
Made against Debian GLIBC 2.36 (the libc lmp runs on here).
Columns: kind (f = double, i = int64, s = {fmt} shortest), spec, value (hex bits for doubles), expected."""
import ctypes, ctypes.util, random, struct, math

libc = ctypes.CDLL(ctypes.util.find_library("c"))
buf = ctypes.create_string_buffer(4096)

def cf(spec, v):
    libc.snprintf(buf, 4096, spec.encode(), ctypes.c_double(v))
    return buf.value.decode()

def ci(spec, v):
    # %d/%i take an int: print int64 values through the `ll` length modifier for the oracle.
    s = spec[:-1].rstrip("l") + "ll" + spec[-1]
    libc.snprintf(buf, 4096, s.encode(), ctypes.c_longlong(v))
    return buf.value.decode()

def bits(v):
    return struct.unpack("<Q", struct.pack("<d", v))[0]

def shortest(v):
    # {fmt}'s `{}`: shortest round-trip digits; fixed for decimal exponents in [-4, 16), like repr().
    if math.isnan(v):
        return "-nan" if math.copysign(1, v) < 0 else "nan"
    if math.isinf(v):
        return "-inf" if v < 0 else "inf"
    r = repr(v)
    return r[:-2] if r.endswith(".0") else r

rng = random.Random(20211029)
vals = [0.0, -0.0, 1.0, -1.0, 0.5, 1.5, 2.5, -2.5, 0.125, 0.375, 1/3, 2/3, 0.1, 0.2, 0.3, 1e-5, 1e-4,
        9.9999e-5, 0.00099999, 123456.0, 999999.5, 9999995.0, 0.000123456789, 3.14159265358979,
        math.pi, math.e, 5e-324, -5e-324, 2.2250738585072014e-308, 2.225073858507201e-308, 1.7976931348623157e308,
        -8.45006e-18, 0.0020000000000000013, 0.06, -0.06, 0.001152, 1.0000000000000002, 0.9999999999999999,
        float("inf"), float("-inf"), float("nan"), -float("nan")]
vals += [9.6, 96.0, 99.6, 999.6, 9996.0, 9.9999995, 99999.95, 999999.5, 9999995.0, 0.0009996, 9.96e-05, 9.5, 0.95]
vals += [10.0 ** k for k in range(15, 23)] + [-(10.0 ** k) for k in range(15, 23)]
vals += [10.0 ** k * 0.5 for k in range(-6, 8)]            # decimal ties at many precisions
vals += [k + 0.5 for k in range(0, 12)] + [k / 8 for k in range(-20, 21)]
vals += [rng.uniform(-1, 1) * 10.0 ** rng.randint(-30, 30) for _ in range(150)]
vals += [struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0] for _ in range(60)]
specs = ["%g", "%.15g", "%.17g", "%.20g", "%12.8g", "%-1.16e", "%e", "%E", "%.0e", "%#.0e", "%f", "%.0f",
         "%#.0f", "%.3f", "%10.4f", "%-10.4f|", "%+g", "% g", "%010.3e", "%#g", "%#.3g", "%#.2g", "%#.1g", "%#.0g", "%#12.4G", "%.0g", "%G", "%.1g",
         "%20.15g", "%.10e", "%F", "%+.2f", "%-+12.5g", "%08g", "%.30f", "%.40e", "%5.1f"]
print("# " + __doc__.splitlines()[2].strip())
for v in vals:
    for sp in specs:
        if sp.endswith("|"):
            continue
        out = cf(sp, v)
        if "nan" in out.lower() or "inf" in out.lower() or abs(v) < 1e30 or "f" not in sp.lower():
            print(f"f\t{sp}\t{bits(v):016x}\t{out}")
    print(f"s\t{{}}\t{bits(v):016x}\t{shortest(v)}")
ivals = [0, 1, -1, 7, -42, 123456789, -2**63, 2**63 - 1, 2**31, -2**31 - 1]
for v in ivals:
    for sp in ["%d", "%i", "%8d", "%-8d", "%08d", "%+d", "% d", "%.3d", "%08.3d", "%.0d", "%ld", "%lld", "%-+6d"]:
        print(f"i\t{sp}\t{v}\t{ci(sp, v)}")
