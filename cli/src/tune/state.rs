//! The resumable state of a tune: `DIR/state.jsonl`, a stamp line (what tune this is) and one
//! line per evaluated candidate, appended as each finishes. The optimizer's state is a replay of
//! these values (optimizer.rs), so this file is all a resumed, an ask/tell or a Dask tune needs.
//! A line cut by a kill is dropped on the next start and that candidate evaluated again.
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One evaluated candidate (a line of state.jsonl, of `--evaluate`'s output and `--tell`'s input).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// Evaluation index.
    pub index: u64,
    /// Generation (across restarts).
    pub generation: u64,
    /// Restart run.
    pub run: u32,
    /// Internal coordinates as asked (unclamped).
    pub z: Vec<f64>,
    /// What the optimizer minimises: the objective plus the box penalty.
    pub value: f64,
    /// The objective (mean over the cases).
    pub objective: f64,
    /// Cases that met the criteria.
    pub passed: usize,
    /// Cases that stopped early.
    pub stopped: usize,
    /// Cases.
    pub cases: usize,
    /// Mean RMS |zeta_e| over t >= criteria.after of the finished cases.
    pub rms_pos: Option<f64>,
    /// Mean RMS |gamma_e| over t >= criteria.after of the finished cases.
    pub rms_att: Option<f64>,
    /// `"ok"`, `"refused: <core's message>"` or `"stopped: <first reason>"`.
    pub status: String,
}

/// An ask as a line (`--ask`'s output, `--evaluate`'s input).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AskLine {
    /// Evaluation index.
    pub index: u64,
    /// Generation.
    pub generation: u64,
    /// Restart run.
    pub run: u32,
    /// Internal coordinates.
    pub z: Vec<f64>,
}

/// The open state file.
pub struct State {
    path: PathBuf,
    /// Evaluations by index.
    pub records: BTreeMap<u64, Record>,
    file: Mutex<std::fs::File>,
}

impl State {
    /// Opens (or creates) DIR/state.jsonl for the tune stamped `stamp`: a file of another tune is
    /// refused; complete lines are kept (the file is rewritten with them).
    pub fn open(dir: &Path, stamp: &str) -> Result<Self, String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let path = dir.join("state.jsonl");
        let err = |e: std::io::Error| format!("{}: {e}", path.display());
        let mut records = BTreeMap::new();
        if let Ok(text) = std::fs::read_to_string(&path) {
            let mut lines = text.lines();
            if let Some(first) = lines.next() {
                if first != stamp {
                    return Err(format!(
                        "{} holds another tune (campaign, objective, law, parameters or seed differ); use another \
                         --out or remove it",
                        path.display()
                    ));
                }
                for l in lines {
                    // A torn last line does not parse: that candidate is simply evaluated again.
                    if let Ok(r) = serde_json::from_str::<Record>(l) {
                        records.insert(r.index, r);
                    }
                }
            }
        }
        let mut text = format!("{stamp}\n");
        for r in records.values() {
            text += &serde_json::to_string(r).expect("a record serialises");
            text.push('\n');
        }
        std::fs::write(&path, text).map_err(err)?;
        let file = std::fs::OpenOptions::new().append(true).open(&path).map_err(err)?;
        Ok(Self { path, records, file: Mutex::new(file) })
    }

    /// Appends one record (flushed, so a kill after it loses nothing).
    pub fn append(&self, r: &Record) -> Result<(), String> {
        let mut f = self.file.lock().map_err(|_| "state lock poisoned".to_string())?;
        writeln!(f, "{}", serde_json::to_string(r).expect("a record serialises"))
            .and_then(|_| f.flush())
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }
}
