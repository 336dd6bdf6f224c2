// The small status block every step reads and a few passes write. Keep in sync with
// src/gpu/layout.rs (GpuState). `escaped` and `nan` are atomics in the passes that add to them
// (flag_out, nan_check); the others bind the same bytes through this plain view.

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
