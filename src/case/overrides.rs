//! `--set key.path=value`: override any key of a case before it is read.
//!
//! The value is parsed as a TOML value (`1e-4`, `"mixed"`, `[0.0, -9.81]`, `true`); a bare word
//! that is not valid TOML is taken as a string, so `--set solver.formulation=mixed` works.
//! Path segments that are integers index arrays of tables (`bodies.0.velocity`). The last
//! segment may name a key the file does not set yet; the schema then decides whether it exists.

use toml::{Table, Value};

/// Apply one `key.path=value` override to a parsed case.
pub fn apply(table: &mut Table, assignment: &str) -> Result<(), String> {
    let (path, raw) = assignment.split_once('=').ok_or_else(|| format!("`{assignment}`: expected key.path=value"))?;
    let path = path.trim();
    let segments: Vec<&str> = path.split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err(format!("`{path}`: empty key in path"));
    }
    let mut root = Value::Table(std::mem::take(table));
    let result = assign(&mut root, path, &segments, parse_value(raw.trim()));
    if let Value::Table(t) = root {
        *table = t;
    }
    result
}

fn assign(root: &mut Value, path: &str, segments: &[&str], value: Value) -> Result<(), String> {
    let (last, parents) = segments.split_last().unwrap();
    let mut here = root;
    let mut walked = String::new();
    for seg in parents {
        walked = if walked.is_empty() { seg.to_string() } else { format!("{walked}.{seg}") };
        here = step(here, seg).ok_or_else(|| format!("`{path}`: the case has no `{walked}`"))?;
    }
    match here {
        Value::Table(t) => {
            t.insert(last.to_string(), value);
            Ok(())
        }
        Value::Array(a) => {
            let i: usize = last.parse().map_err(|_| format!("`{path}`: `{walked}` is an array; index it with a number"))?;
            let n = a.len();
            let slot = a.get_mut(i).ok_or_else(|| format!("`{path}`: `{walked}` has {n} entries"))?;
            *slot = value;
            Ok(())
        }
        _ => Err(format!("`{path}`: `{walked}` is a value, not a table")),
    }
}

fn step<'a>(v: &'a mut Value, seg: &str) -> Option<&'a mut Value> {
    match v {
        Value::Table(t) => Some(t.entry(seg.to_string()).or_insert_with(|| Value::Table(Table::new()))),
        Value::Array(a) => seg.parse::<usize>().ok().and_then(move |i| a.get_mut(i)),
        _ => None,
    }
}

fn parse_value(raw: &str) -> Value {
    match format!("v = {raw}").parse::<Table>() {
        Ok(mut t) => t.remove("v").unwrap(),
        Err(_) => Value::String(raw.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_set_nested_and_indexed_keys() {
        let mut t: Table = "[solver]\ndt = 1e-5\n[[bodies]]\nvelocity = [0.0, 0.0]\n".parse().unwrap();
        apply(&mut t, "solver.dt=2e-4").unwrap();
        apply(&mut t, "solver.formulation=mixed").unwrap();
        apply(&mut t, "bodies.0.velocity=[1.0, 2.0]").unwrap();
        assert_eq!(t["solver"]["dt"].as_float(), Some(2e-4));
        assert_eq!(t["solver"]["formulation"].as_str(), Some("mixed"));
        assert_eq!(t["bodies"][0]["velocity"][1].as_float(), Some(2.0));
        apply(&mut t, "output.every=0.5").unwrap();
        assert_eq!(t["output"]["every"].as_float(), Some(0.5));
        assert!(apply(&mut t, "bodies.3.velocity=1").unwrap_err().contains("no `bodies.3`"));
        assert!(apply(&mut t, "solver.dt.x=1").unwrap_err().contains("not a table"));
        assert!(apply(&mut t, "solver").is_err());
    }
}
