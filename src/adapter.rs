//! The record of what rendered a job's frames: the adapter's name, graphics API, device type
//! and driver, as the render module reports them and as manifests, `check`'s reports and
//! the benchmarks record them. Plain data, so the layers that record it need not know the
//! renderer.

/// The adapter a render ran on, as the manifest records it.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdapterRecord {
    pub name: String,
    pub backend: String,
    pub device_type: String,
    pub driver: String,
    pub driver_info: String,
}
