//! JUnit XML for CI systems that show test results: one test case per frame. The format is
//! small enough to write directly (a testsuite of testcases with optional failures).

use std::fmt::Write as _;
use std::path::Path;

use super::{escape_xml as escape, FrameResult};
use crate::atomic::write_atomic;
use crate::output::frame_file_name;
use crate::Result;

/// The JUnit XML of `results`.
pub fn to_xml(results: &[FrameResult], golden: &Path) -> String {
    let failures = results.iter().filter(|r| r.failed()).count();
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"footlight check\" \
         tests=\"{}\" failures=\"{failures}\">\n  <testsuite name=\"footlight check\" \
         tests=\"{}\" failures=\"{failures}\">\n",
        results.len(),
        results.len()
    );
    for r in results {
        let name = escape(&frame_file_name(r.frame));
        let class = escape(&r.scene);
        if r.failed() {
            let message = escape(&r.line(golden));
            let _ = writeln!(
                xml,
                "    <testcase classname=\"{class}\" name=\"{name}\">\n      <failure \
                 message=\"{message}\"/>\n    </testcase>"
            );
        } else {
            let _ = writeln!(xml, "    <testcase classname=\"{class}\" name=\"{name}\"/>");
        }
    }
    xml.push_str("  </testsuite>\n</testsuites>\n");
    xml
}

pub fn write(path: &Path, results: &[FrameResult], golden: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    }
    write_atomic(path, to_xml(results, golden).as_bytes())
}
