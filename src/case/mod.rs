//! Case files: reading (with `--set` overrides), schema errors that name the key, and
//! validation of values that name the key and the value.

pub mod build;
pub mod footprint;
mod gmsh_body;
mod grid;
mod initial_stress;
pub mod overrides;
pub mod schema;
mod surface_load;

pub use build::{Built, RunControl, Scales, build, dimension, spelt, validate};
pub use schema::CaseFile;

use std::path::{Path, PathBuf};

/// A case as it will run: the parsed schema and the resolved TOML (overrides applied).
#[derive(Clone, Debug)]
pub struct Case {
    pub path: PathBuf,
    pub spec: CaseFile,
    pub resolved: String,
}

#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    #[error("{file}: cannot read the case: {reason}")]
    Io { file: String, reason: std::io::Error },
    #[error("{file}: {message}")]
    Parse { file: String, message: String },
    #[error("{file}: {key} = {value}: {message}")]
    Invalid { file: String, key: String, value: String, message: String },
    #[error("--set {message}")]
    Override { message: String },
}

impl Case {
    /// Read a case file and apply `key.path=value` overrides.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Self, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|reason| CaseError::Io { file: path.display().to_string(), reason })?;
        Self::from_str(&text, path, overrides)
    }

    /// Parse case text; `path` names it in messages.
    pub fn from_str(text: &str, path: &Path, overrides: &[String]) -> Result<Self, CaseError> {
        let file = path.display().to_string();
        let mut table: toml::Table =
            text.parse().map_err(|e: toml::de::Error| CaseError::Parse { file: file.clone(), message: e.to_string() })?;
        for o in overrides {
            overrides::apply(&mut table, o).map_err(|message| CaseError::Override { message })?;
        }
        let resolved = toml::to_string(&table).unwrap_or_default();
        let spec: CaseFile = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
            let at = e.path().to_string();
            // toml appends the table it was reading ("in `solver`"): the path already says it.
            let inner: String =
                e.into_inner().to_string().lines().filter(|l| !l.starts_with("in `") && !l.trim().is_empty()).collect::<Vec<_>>().join(" ");
            let message = if at.is_empty() || at == "." { inner } else { format!("{at}: {inner}") };
            CaseError::Parse { file: file.clone(), message }
        })?;
        Ok(Self { path: path.to_path_buf(), spec, resolved })
    }

    pub fn file(&self) -> String {
        self.path.display().to_string()
    }

    /// A short stable hash (FNV-1a) of the resolved case without `solver.end_time`, and of the
    /// bytes of the Gmsh files it names (the grid's and mesh bodies'), to check a resume: a run
    /// may be continued to a later end time, nothing else may change.
    pub fn fingerprint(&self) -> u64 {
        let mut t: toml::Table = self.resolved.parse().unwrap_or_default();
        if let Some(toml::Value::Table(s)) = t.get_mut("solver") {
            s.remove("end_time");
        }
        let text = toml::to_string(&t).unwrap_or_default();
        let fnv = |h: u64, bytes: &[u8]| bytes.iter().fold(h, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3));
        let mut h = fnv(0xcbf29ce484222325u64, text.as_bytes());
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let bodies = self.spec.bodies.iter().filter_map(|b| match b {
            schema::BodySpec::Mesh { file, .. } => Some(file),
            _ => None,
        });
        for file in self.spec.grid.mesh.iter().chain(bodies) {
            // A file that cannot be read fails the build; here it hashes as empty.
            h = fnv(h, &std::fs::read(dir.join(file)).unwrap_or_default());
        }
        h
    }
}
