#!/bin/sh
# Re-make the small test configurations of reference/configs/ with lmp, one run at a time.
# Screen output (thermo, settle KE) goes to reference/configs/<name>.fill.txt, without the 3 lines that each of
# the 1120 create_atoms single of the rough wall prints.
set -e
cd "$(dirname "$0")/.."
run() {
    name=$1; shift
    start=$(date +%s.%N)
    lmp -in "$@" -log none -echo none -var out reference/configs/$name.data |
        grep -v -e '^Created 1 atoms$' -e '^  create_atoms CPU' -e '^  using box units in' > reference/configs/$name.fill.txt
    end=$(date +%s.%N)
    printf '%s: %.1f s wall\n' "$name" "$(echo "$end - $start" | bc)" | tee -a reference/configs/$name.fill.txt
}
run box_mono   reference/fill/box.in
run box_poly   reference/fill/box.in -var dmin 0.8 -var dmax 1.2
run smooth_cyl reference/fill/smooth_cyl.in
run rough_cyl  reference/fill/rough_cyl.in
