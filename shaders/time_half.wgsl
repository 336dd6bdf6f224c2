// Evaluation time of the corrector's rates: t_eval = t + dt/2. Twin: src/cpu/time.rs time_half
#include "common/state.wgsl"

@group(0) @binding(1) var<storage, read_write> st: State;

@compute @workgroup_size(1)
fn main() {
    st.t_eval = st.t_hi + (st.t_lo + 0.5 * st.dt);
}
