// End of a step: t += dt (compensated sum), step += 1, dt range, t_eval = t; nothing when dt = 0 (the
// output time is reached and the rest of the batch idles). The symplectic Euler step does this in
// dt_final (its variant dt_final_advance). Twin: src/cpu/time.rs time_advance
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read_write> st: State;

@compute @workgroup_size(1)
fn main() {
    st = state_after(st, st.dt);
}
