// End of a step: t += dt (compensated sum), step += 1, dt range, t_eval = t; nothing when dt = 0 (the
// output time is reached and the rest of the batch idles). Twin: src/cpu/time.rs time_advance
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read_write> st: State;

@compute @workgroup_size(1)
fn main() {
    let dt = st.dt;
    if (dt > 0.0) {
        // Kahan-Babuska (Neumaier) sum of the pair and dt
        let y = dt + st.t_lo;
        let s = st.t_hi + y;
        var lo: f32;
        if (abs(st.t_hi) >= abs(y)) {
            lo = (st.t_hi - s) + y;
        } else {
            lo = (y - s) + st.t_hi;
        }
        st.t_hi = s;
        st.t_lo = lo;
        st.step = st.step + 1u;
        st.dt_min = min(st.dt_min, dt);
        st.dt_max = max(st.dt_max, dt);
    }
    st.t_eval = st.t_hi + st.t_lo;
}
