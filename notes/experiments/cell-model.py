# The 8 lanes' shared candidate stream of the subgroup neighbour passes, modelled on a jittered
# lattice (h = 1.3 dr, support R = 2h): candidates per subgroup of 8 consecutive particles of one
# row of cells, for cells R/RX wide and R/RY tall. With --trim, also with each lane's runs cut to
# the columns its disk reaches in each row. Thirteenth session, notes/2026-12-16-session-13.md.
#   python3 cell-model.py RX RY [--trim]     (needs numpy)
import math
import sys

import numpy as np

rx, ry = int(sys.argv[1]), int(sys.argv[2])
trim = "--trim" in sys.argv
rng = np.random.default_rng(1)
dr = 1.0
h = 1.3 * dr
R = 2 * h
csx, csy = R / rx, R / ry
nx, ny = 120, 60
xs, ys = np.meshgrid(np.arange(nx) * dr + 0.5, np.arange(ny) * dr + 0.5)
x = xs.ravel() + rng.uniform(-0.15, 0.15, xs.size)
y = ys.ravel() + rng.uniform(-0.15, 0.15, xs.size)
ncx, ncy = int(math.ceil(nx * dr / csx)) + 1, int(math.ceil(ny * dr / csy)) + 1
cx, cy = np.floor(x / csx).astype(int), np.floor(y / csy).astype(int)
cell = cy * ncx + cx
order = np.lexsort((np.arange(x.size), cell))
start = np.concatenate([[0], np.cumsum(np.bincount(cell, minlength=ncx * ncy))])


def run(row, c0, c1):
    c0, c1 = max(c0, 0), min(c1, ncx - 1)
    return start[row * ncx + c0], start[row * ncx + c1 + 1]


def lane_run(a, row):
    """Lane a's run in `row`: its 2 rx + 1 cells, or with --trim those its disk reaches."""
    c0, c1 = cx[a] - rx, cx[a] + rx
    if trim:
        dy = max(0.0, row * csy - y[a], y[a] - (row + 1) * csy)
        if dy >= R:
            return None
        dxm = math.sqrt(R * R - dy * dy) * 1.001
        c0 = max(int(math.floor((x[a] - dxm) / csx)), c0)
        c1 = min(int(math.floor((x[a] + dxm) / csx)), c1)
    return run(row, c0, c1)


total = n_sub = n_all = 0
for s in range(0, len(order) - 8, 8):
    lanes = order[s:s + 8]
    n_all += 1
    if len(set(cy[lanes])) != 1:
        continue  # lanes over two rows of cells walk their own runs
    if cx[lanes].min() < rx + 1 or cx[lanes].max() > ncx - rx - 3 or cy[lanes[0]] < ry + 1 or cy[lanes[0]] > ncy - ry - 3:
        continue  # away from the lattice's edges
    n_sub += 1
    for oy in range(-ry, ry + 1):
        runs = [r for r in (lane_run(a, cy[lanes[0]] + oy) for a in lanes) if r is not None]
        if runs:
            total += max(r[1] for r in runs) - min(r[0] for r in runs)
print("cells %.2f x %.2f dr, reach %d x %d%s: candidates per subgroup %.1f (%d subgroups of %d in one row of cells)"
      % (csx, csy, rx, ry, ", runs trimmed" if trim else "", total / n_sub, n_sub, n_all))
