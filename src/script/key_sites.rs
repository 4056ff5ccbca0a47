//! Where a script added each key: the place and the property as written, kept while the
//! script runs for the warnings about keys that only the whole script shows (traps.rs).

use crate::scene::NodeId;
use crate::SourceLoc;

/// Each key the script added: its node, the property as the script wrote it, its time and
/// its place, in the order they were added.
#[derive(Default)]
pub struct KeySites {
    sites: Vec<(NodeId, String, f64, SourceLoc)>,
}

impl KeySites {
    pub fn add(&mut self, node: NodeId, prop: &str, time: f64, site: SourceLoc) {
        self.sites.push((node, prop.to_string(), time, site));
    }

    /// The keys, in the order they were added.
    pub fn iter(&self) -> impl Iterator<Item = (NodeId, &str, f64, &SourceLoc)> {
        self.sites.iter().map(|(node, prop, time, site)| (*node, prop.as_str(), *time, site))
    }
}
