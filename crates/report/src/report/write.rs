//! Writing the report to disk so that an interrupted run never leaves a complete-looking one.
//!
//! Order: every chart is drawn in memory first (a drawing error touches nothing); then a stale
//! `index.html` is removed; then each figure file and finally `index.html` are written to a
//! temporary name in the same directory and renamed into place. Rename is atomic within a
//! directory on POSIX file systems, so each file is either absent, old or complete, and
//! `index.html` exists only once all its figures do. `index.html` is also flushed to disk
//! (`fsync`) before its rename; the figure files, copies of what the page holds inline, are not,
//! which keeps a 60-figure report from spending most of its time waiting on the disk.

use std::fs;
use std::path::{Path, PathBuf};

use steerfeel_io::Durability;

use super::Report;
use crate::error::ReportError;

/// What [`Report::write`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WrittenReport {
    /// The page.
    pub index_html: PathBuf,
    /// Every figure file (`ID.svg` and `ID.png`), in page order.
    pub figure_files: Vec<PathBuf>,
}

/// Creates `dir` if needed and proves it writable by creating and removing a probe file. Call
/// it before long work so a bad output directory fails in the first second, not the last.
pub fn ensure_writable(dir: &Path) -> Result<(), ReportError> {
    if dir.exists() && !dir.is_dir() {
        return Err(ReportError::NotADirectory {
            path: dir.to_path_buf(),
        });
    }
    fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        action: "create directory",
        path: dir.to_path_buf(),
        source,
    })?;
    let probe = dir.join(format!(".steerfeel-write-probe-{}", std::process::id()));
    fs::write(&probe, b"probe").map_err(|source| ReportError::Io {
        action: "write to directory",
        path: dir.to_path_buf(),
        source,
    })?;
    fs::remove_file(&probe).map_err(|source| ReportError::Io {
        action: "remove probe file",
        path: probe,
        source,
    })
}

/// Writes `bytes` to `path` atomically (see [`steerfeel_io::write_atomic_with`]).
fn write_atomic(path: &Path, bytes: &[u8], durability: Durability) -> Result<(), ReportError> {
    steerfeel_io::write_atomic_with(path, bytes, durability).map_err(|e| ReportError::Io {
        action: e.action,
        path: e.path,
        source: e.source,
    })
}

impl Report {
    /// Writes `DIR/index.html` and `DIR/ID.svg`, `DIR/ID.png` for every figure (under
    /// `DIR/<figure_dir>/` when set), creating `dir` if needed. See the module doc for why an
    /// interrupted write never looks complete.
    pub fn write(&self, dir: &Path) -> Result<WrittenReport, ReportError> {
        self.validate()?;
        let (svgs, pngs): (Vec<String>, Vec<Vec<u8>>) = self.render_all()?.into_iter().unzip();
        let page = super::page::render(self, &svgs);

        ensure_writable(dir)?;
        let index_html = dir.join("index.html");
        match fs::remove_file(&index_html) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => {
                return Err(ReportError::Io {
                    action: "remove the previous",
                    path: index_html,
                    source,
                })
            }
        }
        let fig_dir = dir.join(&self.figure_dir);
        fs::create_dir_all(&fig_dir).map_err(|source| ReportError::Io {
            action: "create directory",
            path: fig_dir.clone(),
            source,
        })?;
        let mut figure_files = Vec::new();
        for ((f, svg), png) in self.figures().zip(&svgs).zip(&pngs) {
            let svg_path = fig_dir.join(format!("{}.svg", f.id));
            write_atomic(&svg_path, svg.as_bytes(), Durability::Rename)?;
            let png_path = fig_dir.join(format!("{}.png", f.id));
            write_atomic(&png_path, png, Durability::Rename)?;
            figure_files.push(svg_path);
            figure_files.push(png_path);
        }
        // Only the page is flushed: it is self-contained (the SVGs are inline), so after a power
        // cut an intact index.html is a whole report; the figure files are copies for reuse.
        write_atomic(&index_html, page.as_bytes(), Durability::Sync)?;
        Ok(WrittenReport {
            index_html,
            figure_files,
        })
    }
}
