//! The one reader of delimited files (docs/cli.md "Reading files"): measurements, held-out
//! measurements, measured parts and the Calibration panel's preview all come through
//! [`read`], on the `csv` crate (the field's maintained RFC 4180 reader), and every number
//! through [`Numbers::parse`].
//!
//! - RFC 4180 quoting: a quoted field may hold the delimiter, `""` and newlines. A quote
//!   that is never closed, a quote inside an unquoted field and text after a closing quote
//!   are refused, naming the line and the column (a malformed quote never shifts the fields
//!   that follow it).
//! - A UTF-8 byte-order mark (also before a comment line), CRLF line ends, `#` comment lines
//!   anywhere, blank rows and rows of delimiters only (a spreadsheet's `;;;;`) skipped;
//!   trailing empty columns ignored.
//! - The delimiter (`,`, `;` or a tab) is told from the header line.
//! - Numbers: a decimal comma only where the delimiter is not a comma, one decimal mark in
//!   a file; a thousands separator (`1,234.5`, `1.234,5`, `1 234`) and a non-finite value
//!   are refused, naming the line and the column.

/// A delimited file as read: its header and its data rows (each with the line it starts
/// on), every field trimmed.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub header: Vec<String>,
    /// The line the header is on (1-based, comments and blank lines counted).
    pub header_line: usize,
    pub delimiter: u8,
    pub rows: Vec<Row>,
}

/// A data row: the line it starts on, its number among the data rows (from 1) and its
/// fields (as many as the header has columns).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub line: usize,
    pub row: usize,
    pub fields: Vec<String>,
}

impl Row {
    /// Where it is, for messages: "line 6 (row 3)".
    pub fn at(&self) -> String {
        format!("line {} (row {})", self.line, self.row)
    }
}

/// The delimiter a header line uses, looking outside quotes: a tab, else `;`, else `,`.
pub fn delimiter_of(header: &str) -> u8 {
    let mut quoted = false;
    let (mut tab, mut semi) = (false, false);
    for c in header.chars() {
        match c {
            '"' => quoted = !quoted,
            '\t' if !quoted => tab = true,
            ';' if !quoted => semi = true,
            _ => {}
        }
    }
    if tab {
        b'\t'
    } else if semi {
        b';'
    } else {
        b','
    }
}

/// Whether a line is blank or a comment.
fn skipped(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#')
}

/// How many data rows to read, and what more rows mean.
#[derive(Debug, Clone, Copy)]
enum Limit {
    /// At most this many: one more is refused.
    Refuse(usize),
    /// The first this many: the rest is not read (a preview).
    Stop(usize),
}

/// Reads a delimited file: the header (the first line that is neither blank nor a
/// comment) and at most `max_rows` data rows. Errors name the line (and the column).
pub fn read(text: &str, max_rows: usize) -> Result<Table, String> {
    read_with(text, Limit::Refuse(max_rows))
}

/// The header and the first `rows` data rows of a delimited file, as [`read`] reads them:
/// what comes after them is neither read nor checked (a file whose later rows are wrong
/// still previews).
pub fn read_head(text: &str, rows: usize) -> Result<Table, String> {
    // Enough lines for the header, the rows and comments among them, cut at a line end.
    let mut end = text.len();
    let mut lines = 0usize;
    for (i, c) in text.char_indices() {
        if c == '\n' {
            lines += 1;
            if lines > 4 * rows + 64 {
                end = i + 1;
                break;
            }
        }
    }
    read_with(&text[..end], Limit::Stop(rows))
}

fn read_with(text: &str, limit: Limit) -> Result<Table, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Some(header_text) = text.lines().find(|l| !skipped(l)) else {
        return Err("empty file: no header line".into());
    };
    let delimiter = delimiter_of(header_text);
    // Quotes checked and comment lines blanked (their line ends kept, so line numbers
    // stay), as the csv crate reads what is left.
    let text = &prepare(text, delimiter)?;
    let line_starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let bytes = text.as_bytes();
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .flexible(true)
        .from_reader(bytes);
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut rows = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        let more = reader.read_record(&mut record).map_err(|e| {
            let line = e
                .position()
                .map_or(0, |p| line_of(&line_starts, p.byte() as usize));
            format!("line {line}: {e}")
        })?;
        if !more {
            break;
        }
        // The line a record starts on, counted in the text (the csv crate's own count
        // differs): its position can be at the line end before it (CRLF) or at blank lines
        // skipped before it.
        let mut at = record.position().map_or(0, |p| p.byte() as usize);
        while at < bytes.len() && matches!(bytes[at], b'\r' | b'\n') {
            at += 1;
        }
        let mut line = line_of(&line_starts, at);
        while line >= 1 && line < line_starts.len() && skipped(line_text(text, &line_starts, line))
        {
            line += 1;
        }
        let fields: Vec<String> = record.iter().map(|f| f.trim().to_string()).collect();
        // Blank rows and rows of delimiters only (a spreadsheet's trailing `;;;;`).
        if fields.iter().all(String::is_empty) {
            continue;
        }
        match &header {
            None => {
                let mut names = fields;
                while names.last().is_some_and(String::is_empty) {
                    names.pop();
                }
                header = Some((line, names));
            }
            Some((_, names)) => {
                match limit {
                    Limit::Refuse(max) if rows.len() == max => {
                        return Err(format!("line {line}: more than {max} rows"));
                    }
                    Limit::Stop(n) if rows.len() == n => break,
                    _ => {}
                }
                let mut fields = fields;
                // Trailing empty columns are ignored; a value beyond the header is not.
                while fields.len() > names.len() && fields.last().is_some_and(String::is_empty) {
                    fields.pop();
                }
                let row = rows.len() + 1;
                if fields.len() != names.len() {
                    return Err(format!(
                        "line {line} (row {row}): {} fields, expected {} (the header's columns)",
                        fields.len(),
                        names.len()
                    ));
                }
                rows.push(Row { line, row, fields });
            }
        }
    }
    let (header_line, header) = header.ok_or("empty file: no header line")?;
    for (i, n) in header.iter().enumerate() {
        if !n.is_empty() && header[..i].contains(n) {
            return Err(format!(
                "line {header_line}: the column '{n}' appears twice in the header"
            ));
        }
    }
    Ok(Table {
        header,
        header_line,
        delimiter,
        rows,
    })
}

/// The text of line `line` (from 1).
fn line_text<'a>(text: &'a str, line_starts: &[usize], line: usize) -> &'a str {
    let start = line_starts[line - 1];
    let end = line_starts.get(line).copied().unwrap_or(text.len());
    &text[start..end]
}

/// The line (from 1) that byte `at` is on, given where each line starts.
fn line_of(line_starts: &[usize], at: usize) -> usize {
    line_starts.partition_point(|s| *s <= at)
}

/// Checks the quoting (RFC 4180) and blanks the comment lines: a line whose first
/// character outside a quoted field, spaces aside, is `#`. Refused, naming where: a quote
/// never closed, a quote inside an unquoted field, text after a closing quote.
fn prepare(text: &str, delimiter: u8) -> Result<String, String> {
    #[derive(PartialEq)]
    enum State {
        FieldStart,
        Unquoted,
        Quoted,
        AfterQuote,
        Comment,
    }
    let d = delimiter as char;
    let (mut line, mut column) = (1usize, 1usize);
    let mut opened = (1usize, 1usize);
    let mut state = State::FieldStart;
    // Only spaces so far on a line that starts a record.
    let mut record_start = true;
    // Spaces before the first field of a record (a quote after them is the csv crate's
    // literal, so it is refused here rather than read differently).
    let mut spaced = false;
    let mut out = String::with_capacity(text.len());
    // Where the current line began in `out` (a comment is cut back to it).
    let mut line_begin = 0usize;
    for c in text.chars() {
        // A line end outside a quoted field ends the record (a comment line is cut back to
        // its start, so it reads as a blank line).
        if c == '\n' && state != State::Quoted {
            if state == State::Comment {
                out.truncate(line_begin);
            }
            out.push('\n');
            line_begin = out.len();
            line += 1;
            column = 1;
            state = State::FieldStart;
            record_start = true;
            spaced = false;
            continue;
        }
        match state {
            State::Comment => continue,
            State::FieldStart | State::Unquoted => {
                if c == '"' && state == State::FieldStart && !spaced {
                    opened = (line, column);
                    state = State::Quoted;
                    record_start = false;
                } else if c == '"' {
                    return Err(format!(
                        "line {line}, column {column}: a quote inside an unquoted field \
                         (quote the whole field, doubling the quotes inside it)"
                    ));
                } else if c == '#' && record_start {
                    state = State::Comment;
                    continue;
                } else if c == d {
                    column += 1;
                    state = State::FieldStart;
                    record_start = false;
                    spaced = false;
                } else if c == ' ' && record_start {
                    // Spaces before a comment's `#` (and before a first field: trimmed).
                    spaced = true;
                } else if c != '\r' {
                    state = State::Unquoted;
                    record_start = false;
                }
            }
            State::Quoted => {
                if c == '"' {
                    state = State::AfterQuote;
                } else if c == '\n' {
                    line += 1;
                }
            }
            State::AfterQuote => {
                if c == '"' {
                    state = State::Quoted;
                } else if c == d {
                    column += 1;
                    state = State::FieldStart;
                } else if c == ' ' || c == '\r' {
                } else {
                    return Err(format!(
                        "line {line}, column {column}: text after the closing quote of a \
                         quoted field"
                    ));
                }
            }
        }
        out.push(c);
    }
    match state {
        State::Quoted => Err(format!(
            "line {}, column {}: the quote opened here is never closed",
            opened.0, opened.1
        )),
        State::Comment => {
            out.truncate(line_begin);
            Ok(out)
        }
        _ => Ok(out),
    }
}

/// Reads the numbers of one file under one rule: the decimal mark the file uses (a comma
/// only where the delimiter is not a comma), the same in every field.
#[derive(Debug, Clone)]
pub struct Numbers {
    delimiter: u8,
    /// The decimal mark seen first, and its line.
    mark: Option<(char, usize)>,
}

impl Numbers {
    /// The rule for a file of this delimiter.
    pub fn new(delimiter: u8) -> Self {
        Self {
            delimiter,
            mark: None,
        }
    }

    /// The number in `raw` of column `column` at `row`, or why it is none.
    pub fn parse(&mut self, raw: &str, row: &Row, column: &str) -> Result<f64, String> {
        let line = row.line;
        let at = format!("{}: {column}", row.at());
        let t = raw.trim();
        if t.is_empty() {
            return Err(format!("{at} is empty"));
        }
        let thousands = || {
            format!(
                "{at} '{raw}': a thousands separator (write the number without one, \
                 e.g. 1234.5)"
            )
        };
        if t.contains([' ', '\u{a0}', '\u{202f}', '\'']) {
            return Err(thousands());
        }
        let (commas, points) = (t.matches(',').count(), t.matches('.').count());
        if commas > 0 && self.delimiter == b',' {
            return Err(format!(
                "{at} '{raw}': a comma in a number of a comma-separated file (a decimal comma \
                 or a thousands separator: write a decimal point, or separate the columns \
                 with ';')"
            ));
        }
        if (commas > 0 && points > 0) || commas > 1 || points > 1 {
            return Err(thousands());
        }
        let mark = match (commas, points) {
            (1, _) => Some(','),
            (_, 1) => Some('.'),
            _ => None,
        };
        if let Some(m) = mark {
            match self.mark {
                None => self.mark = Some((m, line)),
                Some((first, first_line)) if first != m => {
                    return Err(format!(
                        "{at} '{raw}': a decimal {} where line {first_line} has a decimal {} \
                         (a file uses one decimal mark)",
                        mark_name(m),
                        mark_name(first)
                    ));
                }
                Some(_) => {}
            }
        }
        let x: f64 = t
            .replace(',', ".")
            .parse()
            .map_err(|_| format!("{at} '{raw}' is not a number"))?;
        if !x.is_finite() {
            return Err(format!("{at} '{raw}' is not a finite number"));
        }
        Ok(x)
    }
}

fn mark_name(c: char) -> &'static str {
    if c == ',' { "comma" } else { "point" }
}
