//! Documents to Python objects as their JSON reads: objects to dicts (in the document's key
//! order), arrays to lists, numbers to int or float, null (a missing or non-finite number)
//! to None.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;
use serde_json::Value;

/// The Python object of `document`, as its JSON reads.
pub fn document_to_python<'py, T: Serialize>(
    py: Python<'py>,
    document: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let json =
        serde_json::to_value(document).map_err(|e| crate::failure::internal(e.to_string()))?;
    to_python(py, &json)
}

/// The Python object of a JSON value.
fn to_python<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, to_python(py, item)?)?;
            }
            dict.into_any()
        }
    })
}
