//! The counting sort by cell (bin_count, bin_scan, bin_scatter) against a plain sort, on random
//! particles (some outside the grid, some flagged out), and the neighbour gather against brute
//! force, across a periodic seam.

mod common;
use common::Rng;
use remous::case::{Case, Overrides};
use remous::cpu::bin::{bin, bin_scan, cell_of};
use remous::cpu::{min_image, Grid};
use remous::geometry::{FLUID, OUT};
use remous::layout::SimParams;

fn params(periodic: bool) -> SimParams {
    params_reach(periodic, 2)
}

fn params_reach(periodic: bool, reach: u32) -> SimParams {
    params_reach_xy(periodic, reach, reach)
}

fn params_reach_xy(periodic: bool, reach: u32, reach_y: u32) -> SimParams {
    let src = format!(
        r#"
[case]
version = 1
name = "t"
t_end_s = 1.0
[domain]
min_m = [0.0, 0.0]
max_m = [1.0, 0.5]
periodic_x = {periodic}
[fluid]
c0_m_s = 10.0
[numerics]
dr_m = 0.01
cell_reach = {reach}
cell_reach_y = {reach_y}
[[fluid_block]]
min_m = [0.1, 0.1]
max_m = [0.2, 0.2]
"#
    );
    let case = Case::parse(&src, "t.toml", &Overrides::default()).unwrap();
    SimParams::new(&case, 0, 0.2)
}

#[test]
fn scan_of_a_length_that_is_no_multiple_of_a_workgroup() {
    let counts: Vec<u32> = (0..1000u32).map(|i| (i * 7919) % 13).collect();
    let mut start = vec![];
    bin_scan(&counts, &mut start);
    assert_eq!(start.len(), counts.len() + 1);
    let mut acc = 0;
    for (i, c) in counts.iter().enumerate() {
        assert_eq!(start[i], acc);
        acc += c;
    }
    assert_eq!(*start.last().unwrap(), acc);
}

/// The subgroup form's scan (lavapipe): block totals (bin_count's), then each block from the
/// totals before it; equal to the scan by levels, over one block and over several.
#[test]
fn the_subgroup_scan_twins_equal_the_scan_by_levels() {
    use remous::cpu::bin::{bin_block_totals, bin_scan_levels, bin_scan_subgroup, SCAN_BLOCK};
    // the last two with blocks of zeros (empty cells), whose cursors are not written but the
    // total's
    for (n, zeros) in [(1, 0..0), (1000, 0..0), (SCAN_BLOCK, 0..0), (3 * SCAN_BLOCK + 17, 0..0)].into_iter().chain([
        (3 * SCAN_BLOCK + 17, SCAN_BLOCK..2 * SCAN_BLOCK),
        (2 * SCAN_BLOCK + 5, 2 * SCAN_BLOCK..2 * SCAN_BLOCK + 5),
    ]) {
        let mut data: Vec<u32> = (0..n as u32).map(|i| (i * 7919) % 13 + 1).collect();
        data[zeros.clone()].iter_mut().for_each(|v| *v = 0);
        let mut want = data.clone();
        bin_scan_levels(&mut want);
        let mut sums = vec![0; n.div_ceil(SCAN_BLOCK)];
        bin_block_totals(&data, &mut sums);
        assert_eq!(sums.iter().sum::<u32>(), data.iter().sum::<u32>());
        assert_eq!(sums.iter().filter(|&&s| s == 0).count(), usize::from(!zeros.is_empty()));
        let (mut got, mut cursor) = (data.clone(), vec![u32::MAX; n + 1]);
        bin_scan_subgroup(&mut got, &sums, &mut cursor);
        assert_eq!(got, want, "n = {n}");
        for i in 0..n {
            let written = !zeros.contains(&i) || i == n - 1;
            assert_eq!(cursor[i], if written { want[i] } else { u32::MAX }, "cursor {i}, n = {n}");
        }
    }
}

#[test]
fn counting_sort_equals_a_stable_sort_by_cell() {
    let prm = params(false);
    let mut rng = Rng(0x9e3779b97f4a7c15);
    let n = 5000;
    let pos: Vec<[f32; 2]> = (0..n).map(|_| [rng.f() * 1.2 - 0.1, rng.f() * 0.6 - 0.05]).collect();
    let kind: Vec<u32> = (0..n).map(|i| if i % 97 == 0 { OUT } else { FLUID }).collect();
    let mut grid = Grid::default();
    bin(&prm, &pos, &kind, &mut grid);
    let mut want: Vec<(u32, u32)> = (0..n as u32)
        .filter_map(|i| {
            let c = if kind[i as usize] == OUT { u32::MAX } else { cell_of(&prm, pos[i as usize]) };
            (c != u32::MAX).then_some((c, i))
        })
        .collect();
    want.sort(); // by cell, then index: the deterministic in-cell order
    let binned = *grid.start.last().unwrap() as usize;
    let got: Vec<(u32, u32)> = grid.sorted[..binned].iter().map(|&i| (grid.cell[i as usize], i)).collect();
    assert_eq!(got, want);
    // then every particle outside the cells, once
    let tail: Vec<u32> = grid.sorted[binned..].to_vec();
    let outside: Vec<u32> = (0..n as u32).filter(|&i| grid.cell[i as usize] == u32::MAX).collect();
    assert_eq!(tail, outside);
    assert_eq!(grid.sorted.len(), n);
    assert!(want.len() < n && want.len() > n / 2, "some particles lie outside the grid");
    for c in 0..(prm.ncell[0] * prm.ncell[1]) as usize {
        for &i in &grid.sorted[grid.start[c] as usize..grid.start[c + 1] as usize] {
            assert_eq!(grid.cell[i as usize] as usize, c);
        }
    }
    // twice gives the same lists
    let mut again = Grid::default();
    bin(&prm, &pos, &kind, &mut again);
    assert_eq!(again.sorted, grid.sorted);
}

#[test]
fn neighbour_gather_finds_exactly_the_pairs_within_the_support() {
    // square cells at reach 1 to 4, and cells narrower than tall (reach along x over y)
    let reaches = [(1, 1), (2, 2), (3, 3), (4, 4), (4, 1), (3, 1), (1, 3)];
    for (periodic, (reach, reach_y)) in [false, true].into_iter().flat_map(|p| reaches.map(|r| (p, r))) {
        let prm = params_reach_xy(periodic, reach, reach_y);
        assert_eq!((prm.reach, prm.reach_y), (reach, reach_y));
        let cs = [prm.radius / reach as f32, prm.radius / reach_y as f32];
        assert!(
            prm.cell_size[0] >= cs[0] * 0.999999 && (prm.cell_size[1] - cs[1]).abs() <= cs[1] * 1e-6,
            "{:?}",
            prm.cell_size
        );
        let mut rng = Rng(12345);
        let n = 3000;
        let pos: Vec<[f32; 2]> = (0..n).map(|_| [rng.f() * 0.999, rng.f() * 0.499]).collect();
        let kind = vec![FLUID; n];
        let mut grid = Grid::default();
        bin(&prm, &pos, &kind, &mut grid);
        let r2max = prm.radius * prm.radius;
        for a in (0..n).step_by(7) {
            let mut got = vec![];
            grid.for_neighbours(&prm, &pos, a, |b, _, _, _| got.push(b));
            got.sort();
            let want: Vec<usize> = (0..n)
                .filter(|&b| {
                    let mut dx = pos[a][0] - pos[b][0];
                    if periodic {
                        dx = min_image(dx, prm.period());
                    }
                    let dy = pos[a][1] - pos[b][1];
                    dx * dx + dy * dy < r2max
                })
                .collect();
            assert_eq!(got, want, "particle {a}, periodic {periodic}, reach {reach} x {reach_y}");
        }
    }
}
