//! Adapter policy and device creation: a real GPU when there is one, else the software adapter
//! (Vulkan lavapipe, then GL llvmpipe). `WGPU_BACKEND=vulkan|gl` narrows the search.

use std::fmt::Write as _;

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no GPU adapter found (on Debian: apt-get install mesa-vulkan-drivers libvulkan1 gives the lavapipe software adapter); use --backend cpu")]
    NoAdapter,
    #[error("adapter {adapter} offers {have} storage buffers per shader stage; remous needs 8")]
    TooFewStorageBuffers { adapter: String, have: u32 },
    #[error("could not open a device on {adapter}: {message}")]
    Device { adapter: String, message: String },
    #[error("the run does not fit the adapter {adapter}: {what}; at most about {fits} particles would fit")]
    TooLarge { adapter: String, what: String, fits: u64 },
    #[error("the cell grid of {ncx} x {ncy} cells is wider than the shaders index (columns and rows below 2^23); make [domain] smaller or dr coarser")]
    GridTooWide { ncx: u32, ncy: u32 },
    #[error("GPU error: {0}")]
    Wgpu(String),
}

/// What a run needs to know about the adapter it runs on.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
    pub timestamps: bool,
    /// see `shared_neighbour_loads`; decided once, when the device is made
    shared_loads: bool,
    /// the device has the SUBGROUP feature
    subgroups: bool,
}

/// An instance for some backends; `WGPU_BACKEND` (vulkan, gl, ...) narrows them further.
fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends &= backends;
    wgpu::Instance::new(desc)
}

/// Preference order: discrete, integrated, virtual GPU, then software (Vulkan before GL).
fn rank(info: &wgpu::AdapterInfo) -> u32 {
    let t = match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    };
    let b = match info.backend {
        wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
        wgpu::Backend::Gl => 1,
        _ => 2,
    };
    t * 10 + b
}

/// Every adapter of the given backends, best first.
fn adapters_of(backends: wgpu::Backends) -> Vec<wgpu::Adapter> {
    let mut v = pollster::block_on(instance(backends).enumerate_adapters(backends));
    v.sort_by_key(|a| rank(&a.get_info()));
    v
}

/// Every adapter, best first (GL included: probing it may print EGL warnings).
pub fn adapters() -> Vec<wgpu::Adapter> {
    adapters_of(wgpu::Backends::all())
}

/// The adapter a run uses: the best of Vulkan, Metal and DX12, and GL only when none of
/// those has one (GL's probing is slow and noisy).
pub fn best_adapter() -> Option<wgpu::Adapter> {
    adapters_of(wgpu::Backends::PRIMARY)
        .into_iter()
        .next()
        .or_else(|| adapters_of(wgpu::Backends::GL).into_iter().next())
}

pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

pub fn describe(info: &wgpu::AdapterInfo) -> String {
    // the driver's own version (lavapipe: the Mesa release), where the backend reports one
    let driver = info.driver_info.trim();
    if driver.is_empty() {
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    } else {
        format!("{} ({:?}, {:?}; {driver})", info.name, info.backend, info.device_type)
    }
}

/// The `remous info` report: every adapter with the limits that matter, and which one a run uses.
pub fn report() -> String {
    let list = adapters();
    let used = best_adapter().map(|a| a.get_info());
    let mut o = String::new();
    if list.is_empty() {
        let _ = writeln!(o, "  gpu  no adapter found");
        return o;
    }
    for (k, a) in list.iter().enumerate() {
        let i = a.get_info();
        let l = a.limits();
        let f = a.features();
        let mark = if used.as_ref() == Some(&i) { "  <- used by --backend gpu" } else { "" };
        let _ = writeln!(o, "  gpu  [{k}] {}{mark}", describe(&i));
        let _ = writeln!(
            o,
            "         storage buffers/stage {}, max buffer {} MiB, max storage binding {} MiB, workgroups/dim {}, invocations/workgroup {}, timestamps {}",
            l.max_storage_buffers_per_shader_stage,
            l.max_buffer_size >> 20,
            l.max_storage_buffer_binding_size >> 20,
            l.max_compute_workgroups_per_dimension,
            l.max_compute_invocations_per_workgroup,
            if f.contains(wgpu::Features::TIMESTAMP_QUERY) { "yes" } else { "no" },
        );
    }
    o
}

impl GpuContext {
    /// Open the best adapter with its real limits.
    pub fn new() -> Result<GpuContext, GpuError> {
        let adapter = best_adapter().ok_or(GpuError::NoAdapter)?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        if limits.max_storage_buffers_per_shader_stage < 8 {
            return Err(GpuError::TooFewStorageBuffers {
                adapter: describe(&info),
                have: limits.max_storage_buffers_per_shader_stage,
            });
        }
        let want =
            wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES | wgpu::Features::SUBGROUP;
        let features = adapter.features() & want;
        let desc = wgpu::DeviceDescriptor {
            label: Some("remous"),
            required_features: features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&desc))
            .map_err(|e| GpuError::Device { adapter: describe(&info), message: e.to_string() })?;
        let timestamps = features.contains(wgpu::Features::TIMESTAMP_QUERY);
        let shared_loads = features.contains(wgpu::Features::SUBGROUP)
            && info.device_type == wgpu::DeviceType::Cpu
            && std::env::var_os("REMOUS_NO_SUBGROUP").is_none();
        let subgroups = features.contains(wgpu::Features::SUBGROUP);
        Ok(GpuContext { device, queue, timestamps, info, limits, shared_loads, subgroups })
    }

    /// Whether the neighbour passes that have a form with loads shared across a subgroup
    /// (gpu::shaders::SUBGROUP_SHADERS) use it: on a CPU adapter with subgroups, where it was
    /// measured faster (lavapipe), unless REMOUS_NO_SUBGROUP is set (for comparisons). On a GPU
    /// the plain passes serve.
    pub fn shared_neighbour_loads(&self) -> bool {
        self.shared_loads
    }

    /// Whether the shaders take their index in the workgroup from the subgroup's
    /// (gpu::shaders::SUBGROUP_INDEX): wherever the adapter has subgroups, unless
    /// REMOUS_NO_SUBGROUP_IDS is set (for comparisons).
    pub fn subgroup_ids(&self) -> bool {
        self.subgroups && std::env::var_os("REMOUS_NO_SUBGROUP_IDS").is_none()
    }

    /// Whether the scan of the cell counts takes bin_scan_subgroup after bin_count's block totals
    /// (workgroups of one 8-lane subgroup, loads of consecutive values): where the shared
    /// neighbour loads serve and subgroups are exactly 8 wide (lavapipe on AVX2). Elsewhere
    /// bin_scan_local + bin_scan_add and a copy to the cursors.
    pub fn subgroup_scan(&self) -> bool {
        self.shared_loads && self.info.subgroup_min_size == 8 && self.info.subgroup_max_size == 8
    }

    pub fn adapter_name(&self) -> String {
        describe(&self.info)
    }
}
