//! Minimum-cost assignment between predicted and GT parts or joints (Kuhn–Munkres with
//! potentials, O(r²c) for r ≤ c), as SINGAPO uses for part matching. Real2Code instead tries
//! all permutations, which gives the same optimum and is only feasible for a handful of joints.

/// The optimal matching of a rows × cols cost matrix: min(rows, cols) pairs; every row or
/// column without a partner is listed as unmatched.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Assignment {
    /// (row, col), sorted by row.
    pub pairs: Vec<(usize, usize)>,
    pub unmatched_rows: Vec<usize>,
    pub unmatched_cols: Vec<usize>,
    /// Sum of the costs of `pairs`.
    pub total_cost: f64,
}

/// Optimal assignment for `cost[row][col]`. `None` if the rows have different lengths or a cost
/// is not finite (an infinite "forbidden" cost would make the potentials meaningless).
pub fn assign(cost: &[Vec<f64>]) -> Option<Assignment> {
    let rows = cost.len();
    let cols = cost.first().map_or(0, Vec::len);
    if cost
        .iter()
        .any(|r| r.len() != cols || r.iter().any(|c| !c.is_finite()))
    {
        return None;
    }
    // The algorithm needs rows ≤ cols; solve the transpose otherwise.
    let pairs = if rows <= cols {
        solve(rows, cols, |i, j| cost[i][j])
    } else {
        let mut t: Vec<(usize, usize)> = solve(cols, rows, |i, j| cost[j][i])
            .into_iter()
            .map(|(c, r)| (r, c))
            .collect();
        t.sort_unstable();
        t
    };
    let mut row_used = vec![false; rows];
    let mut col_used = vec![false; cols];
    for &(r, c) in &pairs {
        row_used[r] = true;
        col_used[c] = true;
    }
    Some(Assignment {
        total_cost: pairs.iter().map(|&(r, c)| cost[r][c]).sum(),
        pairs,
        unmatched_rows: (0..rows).filter(|&r| !row_used[r]).collect(),
        unmatched_cols: (0..cols).filter(|&c| !col_used[c]).collect(),
    })
}

/// Shortest-augmenting-path Hungarian algorithm with row/column potentials (1-based inside,
/// index 0 is the virtual start column). Requires n ≤ m. Returns (row, col) sorted by row.
fn solve(n: usize, m: usize, a: impl Fn(usize, usize) -> f64) -> Vec<(usize, usize)> {
    let mut u = vec![0.0f64; n + 1];
    let mut v = vec![0.0f64; m + 1];
    // row_of[j]: the row matched to column j (0 = none).
    let mut row_of = vec![0usize; m + 1];
    let mut way = vec![0usize; m + 1];
    for i in 1..=n {
        row_of[0] = i;
        let mut j0 = 0;
        let mut min_slack = vec![f64::INFINITY; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = row_of[j0];
            let (mut delta, mut j1) = (f64::INFINITY, 0);
            for j in 1..=m {
                if used[j] {
                    continue;
                }
                let slack = a(i0 - 1, j - 1) - u[i0] - v[j];
                if slack < min_slack[j] {
                    min_slack[j] = slack;
                    way[j] = j0;
                }
                if min_slack[j] < delta {
                    delta = min_slack[j];
                    j1 = j;
                }
            }
            for j in 0..=m {
                if used[j] {
                    u[row_of[j]] += delta;
                    v[j] -= delta;
                } else {
                    min_slack[j] -= delta;
                }
            }
            j0 = j1;
            if row_of[j0] == 0 {
                break;
            }
        }
        // Flip the augmenting path back to the start.
        while j0 != 0 {
            let j1 = way[j0];
            row_of[j0] = row_of[j1];
            j0 = j1;
        }
    }
    let mut pairs: Vec<(usize, usize)> = (1..=m)
        .filter(|&j| row_of[j] != 0)
        .map(|j| (row_of[j] - 1, j - 1))
        .collect();
    pairs.sort_unstable();
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::sampling::splitmix64_at;

    /// Minimum over all injections of the smaller side into the larger.
    fn brute_force(cost: &[Vec<f64>]) -> f64 {
        let (rows, cols) = (cost.len(), cost[0].len());
        fn go(cost: &[Vec<f64>], i: usize, used: &mut Vec<bool>, transposed: bool) -> f64 {
            let (n, m) = if transposed {
                (cost[0].len(), cost.len())
            } else {
                (cost.len(), cost[0].len())
            };
            if i == n {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for j in 0..m {
                if !used[j] {
                    used[j] = true;
                    let c = if transposed { cost[j][i] } else { cost[i][j] };
                    best = best.min(c + go(cost, i + 1, used, transposed));
                    used[j] = false;
                }
            }
            best
        }
        let transposed = rows > cols;
        go(cost, 0, &mut vec![false; rows.max(cols)], transposed)
    }

    #[test]
    fn matches_brute_force_on_random_matrices() {
        let mut k = 0u64;
        for rows in 1..=6 {
            for cols in 1..=6 {
                for trial in 0..8 {
                    let cost: Vec<Vec<f64>> = (0..rows)
                        .map(|_| {
                            (0..cols)
                                .map(|_| {
                                    k += 1;
                                    // Integer costs in a small range create many ties.
                                    let x = splitmix64_at(99, k);
                                    if trial % 2 == 0 {
                                        (x % 7) as f64
                                    } else {
                                        (x >> 11) as f64 / (1u64 << 53) as f64 * 10.0 - 3.0
                                    }
                                })
                                .collect()
                        })
                        .collect();
                    let a = assign(&cost).unwrap();
                    let expected = brute_force(&cost);
                    assert!(
                        (a.total_cost - expected).abs() < 1e-9,
                        "{rows}x{cols}: {} vs {expected}",
                        a.total_cost
                    );
                    assert_eq!(a.pairs.len(), rows.min(cols));
                    assert_eq!(a.unmatched_rows.len(), rows - a.pairs.len());
                    assert_eq!(a.unmatched_cols.len(), cols - a.pairs.len());
                    let mut seen_r: Vec<usize> = a
                        .pairs
                        .iter()
                        .map(|p| p.0)
                        .chain(a.unmatched_rows.iter().copied())
                        .collect();
                    let mut seen_c: Vec<usize> = a
                        .pairs
                        .iter()
                        .map(|p| p.1)
                        .chain(a.unmatched_cols.iter().copied())
                        .collect();
                    seen_r.sort_unstable();
                    seen_c.sort_unstable();
                    assert_eq!(seen_r, (0..rows).collect::<Vec<_>>());
                    assert_eq!(seen_c, (0..cols).collect::<Vec<_>>());
                }
            }
        }
    }

    #[test]
    fn small_known_cases() {
        let a = assign(&[
            vec![4.0, 1.0, 3.0],
            vec![2.0, 0.0, 5.0],
            vec![3.0, 2.0, 2.0],
        ])
        .unwrap();
        assert_eq!(a.pairs, vec![(0, 1), (1, 0), (2, 2)]);
        assert_eq!(a.total_cost, 5.0);
        let tall = assign(&[vec![1.0], vec![0.5], vec![2.0]]).unwrap();
        assert_eq!(
            (tall.pairs, tall.unmatched_rows),
            (vec![(1, 0)], vec![0, 2])
        );
        let empty = assign(&[]).unwrap();
        assert!(empty.pairs.is_empty() && empty.total_cost == 0.0);
        assert!(assign(&[vec![1.0, f64::NAN]]).is_none());
        assert!(assign(&[vec![1.0, 2.0], vec![1.0]]).is_none());
    }
}
