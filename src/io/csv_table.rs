//! CSV tables, all written through the csv crate: a text cell is quoted only where it
//! must be (a comma, a quote, a line break), a number reads back as the same number,
//! an integer is written as one, and a value not measured is an empty cell.

/// A table being written row by row, header first.
pub struct CsvTable {
    writer: csv::Writer<Vec<u8>>,
}

/// One cell of a row.
pub enum Cell<'a> {
    /// Text as it is (quoted by the writer where it must be).
    Text(&'a str),
    /// A number (empty where it is NaN).
    Number(f64),
}

impl CsvTable {
    /// A table with these column names.
    pub fn new<'a>(header: impl IntoIterator<Item = &'a str>) -> CsvTable {
        let mut writer = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(vec![]);
        writer
            .write_record(header)
            .expect("a record into memory cannot fail");
        CsvTable { writer }
    }

    /// Append one row.
    pub fn row<'a>(&mut self, cells: impl IntoIterator<Item = Cell<'a>>) {
        let fields: Vec<String> = cells
            .into_iter()
            .map(|c| match c {
                Cell::Text(t) => t.to_string(),
                Cell::Number(v) => number(v),
            })
            .collect();
        self.writer
            .write_record(&fields)
            .expect("a record into memory cannot fail");
    }

    /// The table's text.
    pub fn finish(self) -> String {
        let bytes = self
            .writer
            .into_inner()
            .expect("flushing into memory cannot fail");
        String::from_utf8(bytes).expect("the cells are UTF-8")
    }
}

/// A number as a CSV cell: empty for NaN, an integer as an integer (up to 2^53, where
/// every integer is exact), anything else in the shortest form that reads back as the
/// same f64.
pub fn number(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v.fract() == 0.0 && v.abs() < 9.007_199_254_740_992e15 {
        format!("{v:.0}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Text with commas, quotes and line breaks is one cell that reads back as it was;
    /// integers are integers, the rest reads back exactly, NaN is empty.
    #[test]
    fn cells_read_back_as_written() {
        let mut t = CsvTable::new(["name", "count", "value", "missing"]);
        let name = "gold, \"Table 1\"\nsecond line";
        t.row([
            Cell::Text(name),
            Cell::Number(737_000_000.0),
            Cell::Number(0.1 + 0.2),
            Cell::Number(f64::NAN),
        ]);
        let text = t.finish();
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let row = r.records().next().unwrap().unwrap();
        assert_eq!(&row[0], name);
        assert_eq!(&row[1], "737000000");
        assert_eq!(row[2].parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(&row[3], "");
        assert_eq!(number(-3.0), "-3");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(2.5e-9), "2.5e-9");
    }
}
