//! The compute backend a run asks for; how `auto` is settled is `crate::auto`'s.

/// Compute backend.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Backend {
    /// The GPU path on a real GPU; else, between the CPU path and a software adapter, the one
    /// faster for the run at hand on this machine (`crate::auto`).
    #[default]
    Auto,
    /// The Rust reference path on all CPU cores.
    Cpu,
    /// WGSL compute shaders through wgpu: a real GPU if there is one, else a software adapter.
    Gpu,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        }
    }
}
