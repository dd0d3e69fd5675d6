//! A group's atoms as runs of consecutive indices, so per-atom loops over a group are loops over slices of
//! components without a membership test per atom (which the compiler can turn into vector operations). After
//! LAMMPS's spatial sort the grains and the base spheres of the thesis decks each come in long runs.

/// The atoms whose `mask` has `bit`, as sorted, disjoint ranges [start, end).
pub fn group_runs(mask: &[u32], bit: u32) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut i = 0;
    while i < mask.len() {
        let start = i;
        while i < mask.len() && mask[i] & bit != 0 {
            i += 1;
        }
        if i > start {
            runs.push((start, i));
        }
        i += 1;
    }
    runs
}

/// The parts of the sorted, disjoint `runs` that fall within atoms lo..hi (a thread's or a chunk's share).
pub fn runs_within(runs: &[(usize, usize)], lo: usize, hi: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
    let first = runs.partition_point(|&(_, e)| e <= lo);
    runs[first..].iter().take_while(move |&&(s, _)| s < hi).map(move |&(s, e)| (s.max(lo), e.min(hi)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_of_a_group() {
        assert_eq!(group_runs(&[1, 3, 3, 1, 3, 1, 1, 3], 2), vec![(1, 3), (4, 5), (7, 8)]);
        assert_eq!(group_runs(&[3, 3], 2), vec![(0, 2)]);
        assert!(group_runs(&[1, 1], 2).is_empty());
    }

    #[test]
    fn runs_are_clipped_to_a_share() {
        let runs = [(0, 3), (5, 9), (12, 20)];
        assert_eq!(runs_within(&runs, 4, 13).collect::<Vec<_>>(), vec![(5, 9), (12, 13)]);
        assert_eq!(runs_within(&runs, 9, 12).count(), 0);
        assert_eq!(runs_within(&runs, 0, 100).collect::<Vec<_>>(), runs.to_vec());
    }
}
