//! The key a parse error is at, for errors that carry only a span: named by the dotted path
//! of the parsed keys (a table header's comment or spacing is never part of a name).

use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// A key of the parsed file: its dotted path, where the key starts, the span of its value,
/// and whether the value is a table.
struct Key {
    path: Vec<String>,
    start: usize,
    value: std::ops::Range<usize>,
    table: bool,
}

/// The key whose line holds `offset`: the last key (at any depth) that starts at or before
/// it, whole when it is a table, on the offset's line, or holds the offset in its value;
/// else the table it is in. The file is parsed with recovery, so a syntax error still has
/// the keys before it.
pub(in crate::problem) fn key_at(source: &str, offset: usize) -> String {
    let (root, _) = DeTable::parse_recoverable(source);
    let mut keys = Vec::new();
    collect(root.get_ref(), &mut Vec::new(), &mut keys);
    let last = keys
        .into_iter()
        .filter(|k| k.start <= offset)
        .max_by_key(|k| (k.start, k.path.len()));
    let Some(mut key) = last else {
        return crate::problem::error::WHOLE_FILE.to_string();
    };
    let same_line = !source
        .get(key.start..offset.min(source.len()))
        .is_some_and(|between| between.contains('\n'));
    if !(key.table || same_line || key.value.contains(&offset)) {
        key.path.pop();
    }
    // a recovered parse can hold a key of no name (a line that starts with `=`)
    match key.path.join(".") {
        name if name.is_empty() => crate::problem::error::WHOLE_FILE.to_string(),
        name => name,
    }
}

/// Every key of `table` and of the tables within it (arrays of tables included), under
/// `path`.
fn collect(table: &DeTable<'_>, path: &mut Vec<String>, keys: &mut Vec<Key>) {
    for (name, value) in table.iter() {
        path.push(name.get_ref().to_string());
        keys.push(Key {
            path: path.clone(),
            start: name.span().start,
            value: value.span(),
            table: matches!(value.get_ref(), DeValue::Table(_)),
        });
        within(value, path, keys);
        path.pop();
    }
}

/// The keys inside a value: a table's, or those of the tables in an array.
fn within(value: &Spanned<DeValue<'_>>, path: &mut Vec<String>, keys: &mut Vec<Key>) {
    match value.get_ref() {
        DeValue::Table(t) => collect(t, path, keys),
        DeValue::Array(items) => {
            for item in items {
                within(item, path, keys);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(source: &str, needle: &str) -> String {
        key_at(source, source.find(needle).expect("needle"))
    }

    #[test]
    fn a_commented_header_names_its_keys_by_path() {
        let s = "[bounds]    # what optimize may choose [a, b]\nleg_lenght = 1\n";
        assert_eq!(at(s, "leg_lenght"), "bounds.leg_lenght");
        assert_eq!(at(s, "bounds"), "bounds");
        let dotted = "[ materials . piezo ] # the ceramic\nname = \"x\"\n";
        assert_eq!(at(dotted, "name"), "materials.piezo.name");
    }

    #[test]
    fn a_key_on_an_earlier_line_names_its_table() {
        let s = "[robot] # r\nlegs = 2\n\nmass = = 1\n";
        assert_eq!(at(s, "= 1"), "robot.mass");
        let s = "[robot] # r\nlegs = 2\n# nothing here\n";
        assert_eq!(at(s, "# nothing"), "robot");
        assert_eq!(at("x = 1\n", "x"), "x");
        assert_eq!(
            key_at("# only a comment\n", 3),
            crate::problem::error::WHOLE_FILE
        );
    }

    /// The fuzzer's find: a line that starts with `=` parses, with recovery, to a key of no
    /// name; the error names the whole file instead of an empty key.
    #[test]
    fn a_key_of_no_name_names_the_whole_file() {
        let s = "# a comment\n=\0\0 \"wan\n[bg\"oun";
        let name = key_at(s, s.find('=').expect("="));
        assert!(!name.is_empty());
        let e = crate::problem::Problem::from_toml(s, "fuzz").expect_err("not TOML");
        assert!(!e.key.is_empty(), "{e}");
    }
}
