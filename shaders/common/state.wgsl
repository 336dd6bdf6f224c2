// The small status block every step reads and a few passes write. Keep in sync with
// src/layout.rs (GpuState; tests/layout.rs compares the two). `escaped` and `nan` are atomics
// in the passes that add to them (bin_count, nan_check); the others bind the same bytes through
// this plain view.

struct State {
    // simulated time as a compensated pair t = t_hi + t_lo
    t_hi: f32,
    t_lo: f32,
    dt: f32,
    // the next output time: dt is capped to land on it, and is 0 once it is reached
    t_out: f32,
    // time at which walls are placed and wall accelerations taken in the current evaluation
    t_eval: f32,
    step: u32,
    escaped: u32,
    nan: u32,
    umax: f32,
    amax: f32,
    // smallest and largest dt taken so far (time_advance)
    dt_min: f32,
    dt_max: f32,
}

// The same bytes for the passes that add to escaped (bin_count) and nan (nan_check)
struct StateAtomic {
    t_hi: f32, t_lo: f32, dt: f32, t_out: f32, t_eval: f32, step: u32,
    escaped: atomic<u32>,
    nan: atomic<u32>,
    umax: f32, amax: f32, dt_min: f32, dt_max: f32,
}

// (t_hi, t_lo) after a step of dt: the Neumaier sum of time_advance; unchanged unless dt > 0
fn time_after(t_hi: f32, t_lo: f32, dt: f32) -> vec2<f32> {
    if (!(dt > 0.0)) {
        return vec2<f32>(t_hi, t_lo);
    }
    let y = dt + t_lo;
    let s = t_hi + y;
    var lo: f32;
    if (abs(t_hi) >= abs(y)) {
        lo = (t_hi - s) + y;
    } else {
        lo = (y - s) + t_hi;
    }
    return vec2<f32>(s, lo);
}

// The status after a step of dt (time_advance): t += dt, step += 1, the dt range, t_eval = t;
// only t_eval = t unless dt > 0
fn state_after(s0: State, dt: f32) -> State {
    var s = s0;
    let t = time_after(s.t_hi, s.t_lo, dt);
    if (dt > 0.0) {
        s.t_hi = t.x;
        s.t_lo = t.y;
        s.step = s.step + 1u;
        s.dt_min = min(s.dt_min, dt);
        s.dt_max = max(s.dt_max, dt);
    }
    s.t_eval = t.x + t.y;
    return s;
}
