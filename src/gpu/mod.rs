//! The GPU path: WGSL compute shaders (shaders/) scheduled by a thin wgpu host.

pub mod context;
pub mod pipe;
pub mod shaders;
pub mod solver;
