//! The measured struts of a selective assembly (docs/model.md §16, docs/cli.md "Selective
//! assembly"): a file read by the one delimited reader ([`crate::delimited`]).

use crate::design::Design;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most struts a file may hold: the `rss` pairing keeps one bit per (strut, pair), so
/// its memory is bounded by `n·n/4` bits (20,000 struts: 12 MiB at most).
pub const MAX_STRUTS: usize = 20_000;

/// The largest deviation accepted, µm: a strut more than a millimetre off its nominal is a
/// wrong unit or a wrong column, not a strut.
pub const MAX_DEVIATION_UM: f64 = 1000.0;

/// The two strut types, matched separately: the parallelograms of chains 1 and 2 (length
/// `l2`) and chain 3's (length `l23`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum StrutType {
    Chain12,
    Chain3,
}

impl StrutType {
    /// Both, in the order of the files and tables.
    pub const ALL: [StrutType; 2] = [StrutType::Chain12, StrutType::Chain3];

    /// The `chain` column's value: `12` or `3`.
    pub fn name(self) -> &'static str {
        match self {
            StrutType::Chain12 => "12",
            StrutType::Chain3 => "3",
        }
    }

    /// The type a `chain` value names.
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim() {
            "12" => Some(StrutType::Chain12),
            "3" => Some(StrutType::Chain3),
            _ => None,
        }
    }

    /// The nominal length of a strut of this type, mm.
    pub fn nominal_mm(self, design: &Design) -> f64 {
        match self {
            StrutType::Chain12 => design.chain12.strut_length,
            StrutType::Chain3 => design.chain3.strut_length,
        }
    }

    /// The pairs one machine takes: two parallelograms of chains 1, 2 and one of chain 3.
    pub fn pairs_per_machine(self) -> usize {
        match self {
            StrutType::Chain12 => 2,
            StrutType::Chain3 => 1,
        }
    }

    /// Its index in [`Self::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What the file says of a strut: its measured length or its deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measured {
    /// `length_mm`: the measured length.
    LengthMm(f64),
    /// `deviation_um`: measured minus nominal.
    DeviationUm(f64),
}

/// One measured strut, as its file gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Strut {
    pub id: String,
    pub kind: StrutType,
    pub measured: Measured,
    /// The line of the file it was read from (for messages).
    pub line: usize,
}

impl Strut {
    /// Its deviation from `design`'s nominal length, µm (`d` of docs/model.md §16).
    pub fn deviation_um(&self, design: &Design) -> f64 {
        match self.measured {
            Measured::DeviationUm(d) => d,
            Measured::LengthMm(l) => (l - self.kind.nominal_mm(design)) * 1000.0,
        }
    }
}

/// A struts file as a document holds it: where it was read from and what it said.
#[derive(Debug, Clone, PartialEq)]
pub struct StrutsFile {
    /// Absolute, as a read review holds its paths.
    pub path: PathBuf,
    pub struts: Arc<Vec<Strut>>,
}

impl StrutsFile {
    /// Reads a struts file through the bounded reader ([`parse_struts`]); errors name the
    /// file.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = crate::files::read_text(path, crate::files::INPUT_LIMIT)
            .map_err(|e| format!("'{}': {e}", path.display()))?;
        let struts = parse_struts(&text).map_err(|e| format!("'{}': {e}", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            struts: Arc::new(struts),
        })
    }

    /// The deviations of the file's struts from `design`'s nominals, each checked within
    /// ±[`MAX_DEVIATION_UM`] (a length file read against a design whose nominal is far off
    /// is refused here, naming the strut).
    pub fn deviations(&self, design: &Design) -> Result<Vec<f64>, String> {
        deviations(&self.struts, design)
    }
}

/// The deviations of `struts` from `design`'s nominals, µm, each within ±1 mm.
pub fn deviations(struts: &[Strut], design: &Design) -> Result<Vec<f64>, String> {
    struts
        .iter()
        .map(|s| {
            let d = s.deviation_um(design);
            if !d.is_finite() || d.abs() > MAX_DEVIATION_UM {
                let what = match s.measured {
                    Measured::DeviationUm(_) => {
                        "deviation_um is in µm: a wrong unit (mm given as µm)?".to_string()
                    }
                    Measured::LengthMm(l) => format!(
                        "length_mm {l} against the nominal {} mm of a chain-{} strut: a wrong unit or the wrong design?",
                        s.kind.nominal_mm(design),
                        s.kind.name()
                    ),
                };
                return Err(format!(
                    "line {}: strut '{}': a deviation of {d:.1} µm is beyond ±1 mm ({what})",
                    s.line, s.id
                ));
            }
            Ok(d)
        })
        .collect()
}

/// Parses a struts file: columns `id`, `chain` (`12` or `3`) and `length_mm` or
/// `deviation_um` (one of the two), other columns ignored; ids unique. Errors name the
/// line and the column.
pub fn parse_struts(text: &str) -> Result<Vec<Strut>, String> {
    let table = crate::delimited::read(text, MAX_STRUTS).map_err(|e| {
        if e.starts_with("empty file") {
            "empty file: expected the header 'id,chain,deviation_um' (or length_mm)".to_string()
        } else {
            e
        }
    })?;
    let column = |name: &str| table.header.iter().position(|h| h == name);
    let header = || table.header.join(&(table.delimiter as char).to_string());
    let missing = |name: &str| {
        format!(
            "line {}: '{}': no column '{name}' (a struts file has id, chain and length_mm or deviation_um)",
            table.header_line,
            header()
        )
    };
    let id = column("id").ok_or_else(|| missing("id"))?;
    let chain = column("chain").ok_or_else(|| missing("chain"))?;
    let value = match (column("length_mm"), column("deviation_um")) {
        (Some(c), None) => (c, "length_mm"),
        (None, Some(c)) => (c, "deviation_um"),
        (Some(_), Some(_)) => {
            return Err(format!(
                "line {}: '{}': both length_mm and deviation_um: give one of them",
                table.header_line,
                header()
            ));
        }
        (None, None) => return Err(missing("length_mm' or 'deviation_um")),
    };
    let mut numbers = crate::delimited::Numbers::new(table.delimiter);
    let mut seen = std::collections::HashMap::new();
    let mut out = Vec::with_capacity(table.rows.len());
    for r in &table.rows {
        let name = r.fields[id].clone();
        if name.is_empty() {
            return Err(format!("{}: id is empty", r.at()));
        }
        if let Some(first) = seen.insert(name.clone(), r.line) {
            return Err(format!(
                "{}: id '{name}' twice (first on line {first})",
                r.at()
            ));
        }
        let kind = StrutType::parse(&r.fields[chain]).ok_or_else(|| {
            format!(
                "{}: strut '{name}': chain '{}' is unknown (a strut is of chain 12 — chains 1 and 2 — or 3)",
                r.at(),
                r.fields[chain]
            )
        })?;
        let x = numbers.parse(&r.fields[value.0], r, value.1)?;
        let measured = if value.1 == "length_mm" {
            if x <= 0.0 {
                return Err(format!(
                    "{}: strut '{name}': length_mm {x} is not a length (must be > 0)",
                    r.at()
                ));
            }
            Measured::LengthMm(x)
        } else {
            if x.abs() > MAX_DEVIATION_UM {
                return Err(format!(
                    "{}: strut '{name}': deviation_um {x} is beyond ±1 mm (deviation_um is in µm: a wrong unit?)",
                    r.at()
                ));
            }
            Measured::DeviationUm(x)
        };
        out.push(Strut {
            id: name,
            kind,
            measured,
            line: r.line,
        });
    }
    Ok(out)
}

/// `n machine` or `n machines`.
pub fn machines_text(n: usize) -> String {
    format!("{n} machine{}", if n == 1 { "" } else { "s" })
}

/// The most machines the struts allow: each takes four chain-12 and two chain-3 struts.
pub fn most_machines(struts: &[Strut]) -> usize {
    let count = |k: StrutType| struts.iter().filter(|s| s.kind == k).count();
    (count(StrutType::Chain12) / 4).min(count(StrutType::Chain3) / 2)
}
