//! The separation sweep (`granular::separations`) four listed pairs at a time on AVX lanes: which pairs touch.
//!
//! Why: the scalar sweep spends ~35 instructions per listed pair, most of them loading the two positions and
//! radii component by component, and was the largest single cost of a step (perf, full box: 38 %). Here the
//! positions and radius of each atom are one aligned 32-byte row (`Packed`, filled once per force evaluation),
//! so a pair costs two loads; four pairs' rows are transposed into x, y, z and radius lanes, and the touching
//! pairs are written out compacted through a 16-entry table, without a branch.
//!
//! Each lane performs the scalar test's IEEE operations in its order (`apart_or_touching`: j's position plus
//! the image shift, the three differences, `(dx*dx + dy*dy) + dz*dz`, `radi + radj`, "not `rsq >= radsum²`"),
//! so the same pairs are found touching. The shift rows' fourth entry is -0, so j's radius passes the shift
//! addition unchanged (r + -0 is r for every r, -0 included).

use std::arch::x86_64::*;

use super::granular::{Packed, Rows};
use crate::engine::neighbor::History;
use super::lanes::{rows4, shift_rows};

/// For each 4-bit touching mask: the lanes that touch, in order, then padding (lane indices 0-3).
const COMPACT: [[u32; 4]; 16] = {
    let mut t = [[0u32; 4]; 16];
    let mut m = 0;
    while m < 16 {
        let mut k = 0;
        let mut l = 0;
        while l < 4 {
            if m & (1 << l) != 0 {
                t[m][k] = l as u32;
                k += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
};

/// For each 4-bit touching mask: the four touch-flag bytes (1 where the lane touches).
const FLAGS: [u32; 16] = {
    let mut t = [0u32; 16];
    let mut m = 0;
    while m < 16 {
        let mut l = 0;
        while l < 4 {
            if m & (1 << l) != 0 {
                t[m] |= 1 << (8 * l);
            }
            l += 1;
        }
        m += 1;
    }
    t
};

/// The sweep over the pairs `pairs` (a whole number of rows: `rows.start` of the first and last row), on lanes
/// for as many groups of four as there are, the rest by `scalar_tail(first_pair, k, touch, hist, tp)` which must
/// finish the range and return the final count. Writes the touching pairs to the front of `tp`, sets the touch flag of
/// every pair (`touch`, slots from the range's first pair) to whether it touches, clears the history (`hist`,
/// same slots) of those that touched and no longer do, and returns how many touch.
///
/// # Safety
/// The processor must have AVX2. Every partner `rows.j[p]` and owner `owner[p]` of the range must index
/// `packed`; `touch`, `hist` and `tp` must hold the range's pairs.
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn separations4(packed: &[Packed], owner: &[u32], rows: &Rows, pairs: std::ops::Range<usize>, touch: &mut [bool], hist: &mut [History], tp: &mut [u32], scalar_tail: impl FnOnce(usize, usize, &mut [bool], &mut [History], &mut [u32]) -> usize) -> usize {
    let base = pairs.start;
    let len = pairs.end - pairs.start;
    assert!(touch.len() >= len && hist.len() >= len && tp.len() >= len && owner.len() >= pairs.end && rows.j.len() >= pairs.end && rows.shift.len() >= pairs.end);
    let shifts = shift_rows(rows.shifts);
    let (jp, op, sp) = (rows.j.as_ptr(), owner.as_ptr(), rows.shift.as_ptr());
    let mut k = 0usize;
    let mut p = base;
    while p + 4 <= pairs.end {
        let four = |a: *const u32| [*a.add(p) as usize, *a.add(p + 1) as usize, *a.add(p + 2) as usize, *a.add(p + 3) as usize];
        let sh = |l: usize| &shifts[(*sp.add(p + l) & 31) as usize];
        // j's row plus its image shift (x + sx, y + sy, z + sz, r + -0), as LAMMPS's ghost atom holds it.
        let t = rows4(packed, &four(jp), Some([sh(0), sh(1), sh(2), sh(3)]));
        let a = rows4(packed, &four(op), None);
        let delx = _mm256_sub_pd(a[0], t[0]);
        let dely = _mm256_sub_pd(a[1], t[1]);
        let delz = _mm256_sub_pd(a[2], t[2]);
        let rsq = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(delx, delx), _mm256_mul_pd(dely, dely)), _mm256_mul_pd(delz, delz));
        let radsum = _mm256_add_pd(a[3], t[3]);
        // "not rsq >= radsum²": true when unordered, so a NaN separation counts as touching.
        let touching = _mm256_cmp_pd::<_CMP_NGE_UQ>(rsq, _mm256_mul_pd(radsum, radsum));
        let m = _mm256_movemask_pd(touching) as usize;
        let lanes = _mm_loadu_si128(COMPACT[m].as_ptr() as *const __m128i);
        // Touching lanes first, in order: pair indices p + lane. Four slots are written; the next group
        // overwrites the ones past the count (k + 4 <= p - base + 4 <= len).
        _mm_storeu_si128(tp.as_mut_ptr().add(k) as *mut __m128i, _mm_add_epi32(_mm_set1_epi32(p as i32), lanes));
        let flags = touch.as_mut_ptr().add(p - base) as *mut u32;
        // Each pair's flag says whether it touches now; a pair that touched and no longer does loses its
        // history (a branch taken for a few pairs per step, see `granular::separations_scalar`).
        let gone = flags.read_unaligned() & !FLAGS[m];
        flags.write_unaligned(FLAGS[m]);
        if gone != 0 {
            for l in 0..4 {
                if gone & (0xff << (8 * l)) != 0 {
                    hist[p - base + l] = [0.0; 3];
                }
            }
        }
        k += m.count_ones() as usize;
        p += 4;
    }
    scalar_tail(p, k, touch, hist, tp)
}
