//! The row codec of a study's `samples.csv` and result tables, through the `csv` crate: a record
//! is written with LF line ends and a field quoted only where it must be (a comma or a quote in
//! a variant's or variable's name), so identifier-like names and the numbers are written as
//! they are; fields are read back by the same crate (a quoted field is unquoted).
//!
//! A record is one line: no field holds a line break (study names cannot, and numbers do not),
//! which is what lets a resume find a torn last line by its missing line break.

/// One record with its line break.
pub(crate) fn record<T: AsRef<str>>(fields: &[T]) -> String {
    let mut writer = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    let written = writer.write_record(fields.iter().map(|field| field.as_ref().as_bytes()));
    let bytes = written
        .ok()
        .and_then(|()| writer.into_inner().ok())
        .expect("a CSV record written into memory: no I/O that could fail");
    String::from_utf8(bytes).expect("UTF-8 fields give a UTF-8 record")
}

/// The fields of one line (without its line break); an empty line is one empty field, as it
/// would be written.
pub(crate) fn fields(line: &str) -> Vec<String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .buffer_capacity(line.len().max(1))
        .from_reader(line.as_bytes());
    let mut record = csv::StringRecord::new();
    match reader.read_record(&mut record) {
        Ok(true) => record.iter().map(str::to_string).collect(),
        // Nothing to read (an empty line), or a field that is not UTF-8 (a &str always is).
        _ => vec![String::new()],
    }
}

#[cfg(test)]
mod tests {
    use super::{fields, record};

    #[test]
    fn identifier_like_fields_are_written_as_a_plain_join_and_read_back() {
        let row = ["0", "base run", "61.5", "", "1.0324", "-0.00123"];
        assert_eq!(record(&row), "0,base run,61.5,,1.0324,-0.00123\n");
        assert_eq!(fields(record(&row).trim_end_matches('\n')), row);
    }

    #[test]
    fn a_field_with_a_comma_or_quote_is_quoted_and_reads_back_whole() {
        let row = ["1", "40 km/h, no bump", "say \"hi\""];
        let text = record(&row);
        assert_eq!(text, "1,\"40 km/h, no bump\",\"say \"\"hi\"\"\"\n");
        assert_eq!(fields(text.trim_end_matches('\n')), row);
    }

    #[test]
    fn an_empty_line_is_one_empty_field() {
        assert_eq!(fields(""), [""]);
        assert_eq!(fields(",").len(), 2);
    }
}
