//! A run's manifest (TOML): the documents checked by default, the notation they are read
//! through, the errata list the gate holds them to, and the records `--write-derivations`
//! writes (a file and a title each, and the premises or sections whose equations go there).
//! Paths are relative to the manifest's folder. The binary knows only that a run has one;
//! the repository's is `derivations/derivcheck.toml`, a paper's (`derivcheck init`)
//! `derivcheck.toml`.

use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The notation file (none: the base notation, built in).
    #[serde(default)]
    pub notation: Option<String>,
    /// The premise of the documents' equations that no premise line states (`derivcheck init`
    /// writes one; none: such equations are decided on every scene).
    #[serde(default)]
    pub premise: Option<String>,
    /// The documents a default run checks, read as one report, in order.
    pub documents: Vec<String>,
    /// The errata list (`errata = ["307", …]`) the gate compares the verdicts with.
    #[serde(default)]
    pub errata: Option<String>,
    /// The records of a default run.
    #[serde(default)]
    pub records: Vec<Record>,
    /// The folder the manifest lives in (its paths are relative to it).
    #[serde(skip)]
    pub dir: PathBuf,
    /// The manifest's own path, as given.
    #[serde(skip)]
    pub file: String,
}

/// One record file: which equations go there, by premise or by section heading.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    pub file: String,
    pub title: String,
    #[serde(default)]
    pub premises: Vec<String>,
    #[serde(default)]
    pub sections: Vec<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    #[error("{file}: cannot read manifest: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: malformed manifest: {message}")]
    Malformed { file: String, message: String },
}

/// Where a run looks for its manifest when none is named, in the current folder: a paper's
/// own `derivcheck.toml` (as `derivcheck init` writes it), else a checkout's
/// `derivations/derivcheck.toml`.
pub const DEFAULT_PATHS: [&str; 2] = ["derivcheck.toml", "derivations/derivcheck.toml"];

impl Manifest {
    pub fn load(path: &Path) -> Result<Manifest, ManifestError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ManifestError::Unreadable {
            file: file.clone(),
            message: if e.kind() == std::io::ErrorKind::NotFound {
                format!("{e} (a run without FILE reads the documents a manifest names: run from a checkout, or give --manifest FILE)")
            } else {
                e.to_string()
            },
        })?;
        let mut m: Manifest = toml::from_str(&text)
            .map_err(|e| ManifestError::Malformed { file: file.clone(), message: e.to_string() })?;
        if m.documents.is_empty() {
            return Err(ManifestError::Malformed { file, message: "`documents` names no document".into() });
        }
        for r in &m.records {
            if r.premises.is_empty() && r.sections.is_empty() {
                return Err(ManifestError::Malformed {
                    file,
                    message: format!("record `{}` names no premise and no section", r.file),
                });
            }
        }
        m.dir = path.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        m.file = file;
        Ok(m)
    }

    /// A path the manifest names, relative to its folder.
    pub fn path(&self, relative: &str) -> PathBuf {
        self.dir.join(relative)
    }

    /// Whether `file` is one of the manifest's documents (the same file, however named).
    pub fn lists(&self, file: &Path) -> bool {
        let Ok(f) = file.canonicalize() else { return false };
        self.documents.iter().any(|d| self.path(d).canonicalize().is_ok_and(|p| p == f))
    }

    /// The record an equation under `premise` and `section` goes to: the first that names its
    /// section, else the first that names its premise.
    pub fn record_of(&self, premise: Option<&str>, section: Option<&str>) -> Option<&Record> {
        self.records
            .iter()
            .find(|r| section.is_some_and(|s| r.sections.iter().any(|x| x == s)))
            .or_else(|| self.records.iter().find(|r| premise.is_some_and(|p| r.premises.iter().any(|x| x == p))))
    }
}
