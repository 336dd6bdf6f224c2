// The walk of the neighbour passes over the cells within reach of a particle: every candidate
// b of the cell list, row of cells by row (row_runs' two runs of a row, a periodic seam
// splitting it), in the order the CPU twins sum them. The pass includes this file and gives
// its own particle, sum and pair:
//   alias WalkOwn = <what particle a brings>;
//   alias WalkAcc = <the loop's sum>;
//   fn walk_pair(o: WalkOwn, b: u32, acc: ptr<function, WalkAcc>)
// and, for its subgroup form (neighbour_walk_subgroup.wgsl), what one lane loads of a
// candidate for the batch and the pair that takes it:
//   fn walk_load(o: WalkOwn, b: u32) -> Candidate
//   fn walk_take(o: WalkOwn, c: Candidate, acc: ptr<function, WalkAcc>)
// Needs params.wgsl; declares the cell list's bindings, which every walk reads.

@group(0) @binding(11) var<storage, read> start: array<u32>;
@group(0) @binding(13) var<storage, read> sorted: array<u32>;

// a candidate as one lane loads it for a batch: its index, its cell column (BATCH_NO_COLUMN:
// taken by no lane), its pv and rpm, and up to three more vectors of the pass's own
struct Candidate {
    b: u32,
    col: i32,
    pb: vec4<f32>,
    rb: vec4<f32>,
    x0: vec4<f32>,
    x1: vec4<f32>,
    x2: vec4<f32>,
}

// the column of a lane holding no candidate: in no lane's reach
const BATCH_NO_COLUMN: i32 = -1048576;

fn no_candidate() -> Candidate {
    return Candidate(0u, BATCH_NO_COLUMN, vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0),
                     vec4<f32>(0.0));
}

// the walk around the particle at p (none when p is outside the grid)
fn neighbour_walk(o: WalkOwn, p: vec2<f32>, acc: ptr<function, WalkAcc>) {
    let c = cell_of(prm, p);
    if (c == NONE) {
        return;
    }
    let cxy = cell_xy(prm, c);
    for (var oy = -i32(prm.reach_y); oy <= i32(prm.reach_y); oy = oy + 1) {
        walk_row(o, cxy, oy, acc);
    }
}

// the row oy of neighbour cells around the cell of column and row cxy
fn walk_row(o: WalkOwn, cxy: vec2<i32>, oy: i32, acc: ptr<function, WalkAcc>) {
    let runs = row_runs(prm, cxy, oy);
    for (var g = 0; g < 2; g = g + 1) {
        let kend = start[runs[g].y];
        for (var k = start[runs[g].x]; k < kend; k = k + 1u) {
            walk_pair(o, sorted[k], acc);
        }
    }
}

// a candidate's rpm: the one its lane loaded for the batch (`loaded`), else loaded here
fn rpm_of(b: u32, given: vec4<f32>, loaded: bool) -> vec4<f32> {
    var r = given;
    if (!loaded) {
        r = rpm[b];
    }
    return r;
}
