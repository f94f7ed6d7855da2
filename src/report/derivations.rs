//! derivations/: one Markdown record per group of equations.
use crate::check::verify::Report;
use std::path::Path;

pub fn render_group(_report: &Report, _group: crate::catalogue::Group) -> String {
    String::new()
}

pub fn write(report: &Report, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for g in crate::catalogue::Group::ALL {
        std::fs::write(dir.join(g.file()), render_group(report, g))?;
    }
    Ok(())
}
