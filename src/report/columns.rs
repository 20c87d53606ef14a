//! CSV tables built from one list of columns: each column's name, its unit and the cell it
//! reads from a row, so that a header and its rows cannot drift apart.

use std::borrow::Cow;

/// One CSV column of rows of type `T`.
pub struct Column<'a, T> {
    name: Cow<'static, str>,
    /// The SI unit in the header (`[1]` for a pure number); none for text.
    unit: Option<&'static str>,
    cell: Box<dyn Fn(&T) -> String + 'a>,
}

impl<'a, T: 'a> Column<'a, T> {
    /// A number in SI units, written in its shortest round-trip form.
    pub fn number(
        name: impl Into<Cow<'static, str>>,
        unit: &'static str,
        value: impl Fn(&T) -> f64 + 'a,
    ) -> Self {
        Column {
            name: name.into(),
            unit: Some(unit),
            cell: Box::new(move |row| value(row).to_string()),
        }
    }

    /// A number in SI units where there is one, else an empty cell.
    pub fn optional(
        name: impl Into<Cow<'static, str>>,
        unit: &'static str,
        value: impl Fn(&T) -> Option<f64> + 'a,
    ) -> Self {
        Column {
            name: name.into(),
            unit: Some(unit),
            cell: Box::new(move |row| value(row).map_or(String::new(), |x| x.to_string())),
        }
    }

    /// A cell of text (a name, a flag, a list), with no unit.
    pub fn text(name: impl Into<Cow<'static, str>>, text: impl Fn(&T) -> String + 'a) -> Self {
        Column {
            name: name.into(),
            unit: None,
            cell: Box::new(text),
        }
    }

    /// This column with a unit in its header (for a number written as text).
    pub fn with_unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// The same column read from the part `part` of a larger row.
    pub fn of<R: 'a>(self, part: impl Fn(&R) -> &T + 'a) -> Column<'a, R> {
        let cell = self.cell;
        Column {
            name: self.name,
            unit: self.unit,
            cell: Box::new(move |row| cell(part(row))),
        }
    }

    /// The header: `name [unit]`, or the bare name of a text column.
    pub fn header(&self) -> String {
        match self.unit {
            Some(u) => format!("{} [{u}]", self.name),
            None => self.name.to_string(),
        }
    }

    /// This column's cell of `row`.
    pub fn cell(&self, row: &T) -> String {
        (self.cell)(row)
    }
}

/// Every column of `columns`, each read from the part `part` of a larger row.
pub fn all_of<'a, T: 'a, R: 'a>(
    columns: Vec<Column<'a, T>>,
    part: impl Fn(&R) -> &T + Clone + 'a,
) -> Vec<Column<'a, R>> {
    columns.into_iter().map(|c| c.of(part.clone())).collect()
}

/// The CSV text of `rows` under `columns`: the header line, then one line a row.
pub fn csv_bytes<'r, T: 'r>(
    columns: &[Column<'_, T>],
    rows: impl IntoIterator<Item = &'r T>,
) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns.iter().map(Column::header))?;
    for row in rows {
        w.write_record(columns.iter().map(|c| c.cell(row)))?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_and_cells_come_from_one_list() {
        struct Row {
            x: f64,
            name: &'static str,
        }
        let columns = vec![
            Column::number("x", "m", |r: &Row| r.x),
            Column::text("name", |r: &Row| r.name.to_string()),
        ];
        let rows = [
            Row { x: 0.1, name: "a" },
            Row {
                x: 2.5e-7,
                name: "b, c",
            },
        ];
        let text = String::from_utf8(csv_bytes(&columns, &rows).unwrap()).unwrap();
        // shortest round-trip numbers; the csv crate quotes a comma
        assert_eq!(text, "x [m],name\n0.1,a\n0.00000025,\"b, c\"\n");
    }

    #[test]
    fn a_column_reads_the_part_of_a_larger_row() {
        let inner = vec![Column::number("v", "V", |v: &f64| *v)];
        let outer: Vec<Column<(u8, f64)>> = all_of(inner, |r: &(u8, f64)| &r.1);
        assert_eq!(outer[0].header(), "v [V]");
        assert_eq!(outer[0].cell(&(1, 3.0)), "3");
    }
}
