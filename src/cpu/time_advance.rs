//! Twin of shaders/time_advance.wgsl and of the step times of dt_final_advance and
//! dt_final_half (shaders/dt_final.wgsl, ADVANCE): the GPU keeps simulated time as a
//! compensated f32 pair in its status block (the CPU solver itself keeps f64).

use crate::layout::GpuState;

/// t_eval = t + dt/2 (where the corrector's rates are evaluated).
pub fn time_half(st: &mut GpuState) {
    st.t_eval = st.t_hi + (st.t_lo + 0.5 * st.dt);
}

/// t += dt (Neumaier sum), step += 1, t_eval = t; nothing but t_eval when dt = 0.
pub fn time_advance(st: &mut GpuState) {
    let dt = st.dt;
    if dt > 0.0 {
        let y = dt + st.t_lo;
        let s = st.t_hi + y;
        let lo = if st.t_hi.abs() >= y.abs() { (st.t_hi - s) + y } else { (y - s) + st.t_hi };
        st.t_hi = s;
        st.t_lo = lo;
        st.step += 1;
        st.dt_min = st.dt_min.min(dt);
        st.dt_max = st.dt_max.max(dt);
    }
    st.t_eval = st.t_hi + st.t_lo;
}
