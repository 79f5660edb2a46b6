//! Tables as CSV, read and written with the `csv` crate: the one reader of a sweep's
//! speed-against-error curve (`photon sweep --compare-csv`, the app's chart) and the one writer
//! of a sweep's results. Quoted fields, a UTF-8 byte-order mark and CRLF line ends are read as
//! any spreadsheet writes them; an error names `file:line:col`, what was wrong and what is
//! allowed.

/// The time columns a curve may use, in order of preference.
pub const TIME_COLUMNS: [&str; 4] = ["total_s", "time_s", "render_s", "seconds"];
/// The error columns a curve may use, in order of preference.
pub const ERROR_COLUMNS: [&str; 3] = ["rel_mse", "relmse", "error"];

/// Speed against error: one point per row of a sweep CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Seconds per render.
    pub seconds: Vec<f64>,
    /// relMSE against the reference.
    pub error: Vec<f64>,
    /// The columns used (time, error), as the header names them (lower case).
    pub columns: (String, String),
}

/// Reads a sweep CSV: a header row naming a time column ([`TIME_COLUMNS`]) and an error column
/// ([`ERROR_COLUMNS`]), then one row per run; other columns are ignored, blank lines skipped.
/// Errors name `file:line:col` and what was wrong.
pub fn read_sweep(text: &str, file: &str) -> Result<Sweep, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        // Rows may have fewer cells than the header: the missing one is named in the error.
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let header = match records.next() {
        None => return Err(format!("{file}:1:1: empty file; expected a header row")),
        Some(r) => r.map_err(|e| located(file, text, &e))?,
    };
    let names: Vec<String> = header
        .iter()
        .map(|s| s.trim().to_ascii_lowercase())
        .collect();
    let find = |wanted: &[&str]| {
        wanted
            .iter()
            .find_map(|w| names.iter().position(|n| n == w))
    };
    let t = find(&TIME_COLUMNS).ok_or_else(|| {
        format!(
            "{file}:1:1: no time column; the header needs one of {}",
            TIME_COLUMNS.join(", ")
        )
    })?;
    let e = find(&ERROR_COLUMNS).ok_or_else(|| {
        format!(
            "{file}:1:1: no error column; the header needs one of {}",
            ERROR_COLUMNS.join(", ")
        )
    })?;
    let mut sweep = Sweep {
        seconds: Vec::new(),
        error: Vec::new(),
        columns: (names[t].clone(), names[e].clone()),
    };
    for record in records {
        let record = record.map_err(|e| located(file, text, &e))?;
        // A blank line reads as one empty cell.
        if record.len() == 1 && record[0].trim().is_empty() {
            continue;
        }
        let line = record.position().map_or(0, |p| p.line());
        let start = record.position().map_or(0, |p| p.byte() as usize);
        let get = |c: usize| -> Result<f64, String> {
            let col = column_of(text, start, c);
            let raw = record
                .get(c)
                .ok_or_else(|| format!("{file}:{line}:{col}: missing column '{}'", names[c]))?;
            raw.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| {
                    format!(
                        "{file}:{line}:{col}: '{}' is not a non-negative number (column '{}')",
                        raw.trim(),
                        names[c]
                    )
                })
        };
        let (s, err) = (get(t)?, get(e)?);
        sweep.seconds.push(s);
        sweep.error.push(err);
    }
    if sweep.seconds.is_empty() {
        return Err(format!("{file}:2:1: no rows after the header"));
    }
    Ok(sweep)
}

/// A table as CSV text: the header, then each row; a cell holding a comma, a quote or a line
/// break is quoted, as the reader reads it back.
pub fn write_csv<R, C>(header: &[&str], rows: R) -> String
where
    R: IntoIterator<Item = Vec<C>>,
    C: AsRef<str>,
{
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    // Writing to memory cannot fail but for a row of another length, which is a caller's bug.
    w.write_record(header).expect("a CSV header");
    for row in rows {
        let row: Vec<&str> = row.iter().map(|c| c.as_ref()).collect();
        assert_eq!(row.len(), header.len(), "a CSV row as long as the header");
        w.write_record(&row).expect("a CSV row");
    }
    let bytes = w.into_inner().expect("CSV into memory");
    String::from_utf8(bytes).expect("CSV of UTF-8 cells")
}

/// The 1-based column (in characters) where cell `index` of the record starting at byte
/// `start` of `text` begins, quotes respected; a missing cell is placed just past the line.
fn column_of(text: &str, start: usize, index: usize) -> usize {
    let line = &text[start.min(text.len())..];
    let line = line.split(['\n', '\r']).next().unwrap_or_default();
    let (mut cell, mut quoted) = (0, false);
    for (col, ch) in line.chars().enumerate() {
        if cell == index {
            return col + 1;
        }
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => cell += 1,
            _ => {}
        }
    }
    line.chars().count() + 1
}

/// A CSV syntax error (an unclosed quote, invalid UTF-8) at its place in `file`.
fn located(file: &str, text: &str, e: &csv::Error) -> String {
    match e.position() {
        Some(p) => {
            let start = p.byte() as usize;
            let line_start = text[..start.min(text.len())]
                .rfind('\n')
                .map_or(0, |i| i + 1);
            let col = text[line_start..start.min(text.len())].chars().count() + 1;
            format!("{file}:{}:{col}: {}", p.line(), kind_text(e))
        }
        None => format!("{file}: {}", kind_text(e)),
    }
}

/// What a CSV error says, without the position the caller already gives.
fn kind_text(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Utf8 { .. } => "not UTF-8 text (save the CSV as UTF-8)".to_string(),
        _ => format!("unreadable CSV: {e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_csv_is_read_or_its_error_located() {
        let s = read_sweep(
            "photons,total_s,rel_mse\n1000,0.5,0.1\n10000,1.5,0.02\n",
            "s.csv",
        )
        .unwrap();
        assert_eq!(s.seconds, vec![0.5, 1.5]);
        assert_eq!(s.error, vec![0.1, 0.02]);
        let e = read_sweep("photons,total_s,rel_mse\n1000,0.5,x\n", "s.csv").unwrap_err();
        assert!(e.starts_with("s.csv:2:10: 'x' is not"), "{e}");
        let e = read_sweep("photons,total_s,rel_mse\n1000,0.5\n", "s.csv").unwrap_err();
        assert!(e.starts_with("s.csv:2:9: missing column 'rel_mse'"), "{e}");
        let e = read_sweep("photons,rel_mse\n1,2\n", "s.csv").unwrap_err();
        assert!(e.contains("s.csv:1:1: no time column"), "{e}");
        assert!(read_sweep("", "s.csv").unwrap_err().contains("empty file"));
        assert!(
            read_sweep("total_s,rel_mse\n", "s.csv")
                .unwrap_err()
                .contains("no rows")
        );
    }

    /// As a spreadsheet saves it: a byte-order mark, quoted cells with commas and quotes in
    /// them, CRLF line ends, a blank line.
    #[test]
    fn quoted_fields_a_bom_and_crlf_are_read() {
        let text = "\u{feff}\"label\",\"total_s\",\"rel_mse\"\r\n\"path, 16 spp\",\"2.5\",0.04\r\n\r\n\"say \"\"hi\"\"\",3,0.01\r\n";
        let s = read_sweep(text, "s.csv").unwrap();
        assert_eq!(s.columns, ("total_s".into(), "rel_mse".into()));
        assert_eq!(s.seconds, vec![2.5, 3.0]);
        assert_eq!(s.error, vec![0.04, 0.01]);
        // A bad cell after a quoted comma is still placed at its own column.
        let e = read_sweep("label,total_s,rel_mse\n\"a,b\",1,bad\n", "s.csv").unwrap_err();
        assert!(e.starts_with("s.csv:2:9: 'bad' is not"), "{e}");
    }

    #[test]
    fn what_is_written_reads_back() {
        let text = write_csv(
            &["label", "total_s", "rel_mse"],
            [
                vec!["plain", "1.5", "0.1"],
                vec!["with, comma \"and quote\"", "2", "0.05"],
            ],
        );
        assert!(
            text.starts_with("label,total_s,rel_mse\nplain,1.5,0.1\n"),
            "{text}"
        );
        let s = read_sweep(&text, "w.csv").unwrap();
        assert_eq!(s.seconds, vec![1.5, 2.0]);
        assert_eq!(s.error, vec![0.1, 0.05]);
    }
}
