//! The machine a run is made on, for run.json, the validation records and the reports: its
//! processor and threads, its name.

/// What this machine computes with, for run.json and the reports: the processor's model (from
/// /proc/cpuinfo where there is one), the threads the CPU path runs on and the logical CPUs there
/// are, and the operating system and architecture; a GPU run names its adapter beside it.
pub fn machine() -> String {
    let model =
        crate::cpu::work::cpuinfo("model name").filter(|m| !m.is_empty()).unwrap_or_else(|| "unknown processor".into());
    let cpus = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    format!(
        "{model}, {} of {cpus} logical CPUs, {} {}",
        rayon::current_num_threads(),
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

/// This machine's name (for run.json and the status of killed runs).
pub fn hostname() -> String {
    let mut buf = [0u8; 256];
    let ok = unsafe { libc::gethostname(buf.as_mut_ptr() as *mut libc::c_char, buf.len()) } == 0;
    if !ok {
        return String::new();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}
