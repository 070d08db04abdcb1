//! Field paths into TOML documents, as study and comparison files write them:
//! `vehicles[0].speed_kmh`, `road.bumps[1].height_m`, `bridge.girder_bridge.deck.width_m` (keys
//! separated by `.`, array indices in brackets after a key).

/// One step of a field path: a key, then any indices.
fn path_steps(path: &str) -> Option<Vec<(String, Vec<usize>)>> {
    path.split('.')
        .map(|part| {
            let (key, mut rest) = part.split_once('[').map_or((part, ""), |(key, rest)| (key, rest));
            if part.contains('[') && rest.is_empty() {
                return None;
            }
            let mut indices = Vec::new();
            while !rest.is_empty() {
                let (index, after) = rest.split_once(']')?;
                indices.push(index.parse().ok()?);
                rest = after.strip_prefix('[').unwrap_or(after);
                if !after.is_empty() && !after.starts_with('[') {
                    return None;
                }
            }
            (!key.is_empty()).then(|| (key.to_string(), indices))
        })
        .collect()
}

/// The value at `path` in a TOML table, mutably (`None` if the path is malformed or absent).
pub(crate) fn field_at<'a>(table: &'a mut toml::Table, path: &str) -> Option<&'a mut toml::Value> {
    let mut steps = path_steps(path)?.into_iter();
    let (key, indices) = steps.next()?;
    let mut value = table.get_mut(&key)?;
    value = index_into(value, &indices)?;
    for (key, indices) in steps {
        value = match value {
            toml::Value::Table(inner) => inner.get_mut(&key)?,
            _ => return None,
        };
        value = index_into(value, &indices)?;
    }
    Some(value)
}

fn index_into<'a>(mut value: &'a mut toml::Value, indices: &[usize]) -> Option<&'a mut toml::Value> {
    for index in indices {
        value = match value {
            toml::Value::Array(items) => items.get_mut(*index)?,
            _ => return None,
        };
    }
    Some(value)
}

/// The table that holds the last step of `path`, created (as empty tables) where missing, and
/// that last step.
fn parent_of<'a>(table: &'a mut toml::Table, path: &str) -> Result<(&'a mut toml::Table, String, Vec<usize>), String> {
    let mut steps = path_steps(path).ok_or_else(|| format!("`{path}` is not a field path like `a.b[0].c`"))?;
    let (last, last_indices) = steps.pop().ok_or_else(|| format!("`{path}` is empty"))?;
    let mut current = table;
    for (key, indices) in steps {
        let entry = current.entry(key.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let value = index_into(entry, &indices).ok_or_else(|| format!("`{path}`: `{key}` has no such element"))?;
        current = match value {
            toml::Value::Table(inner) => inner,
            other => return Err(format!("`{path}`: `{key}` holds a {}, not a table", other.type_str())),
        };
    }
    Ok((current, last, last_indices))
}

/// Sets the field at `path` to `value`: replaces it, or creates it (with any missing tables on
/// the way); an index one past the end of an array appends. An integer written over a float
/// becomes a float (so `speed_kmh = 60` works).
pub(crate) fn set_field(table: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let (parent, key, indices) = parent_of(table, path)?;
    let coerce = |old: Option<&toml::Value>, value: toml::Value| match (old, value) {
        (Some(toml::Value::Float(_)), toml::Value::Integer(number)) => toml::Value::Float(number as f64),
        (_, value) => value,
    };
    let Some((last_index, outer)) = indices.split_last() else {
        let value = coerce(parent.get(&key), value);
        parent.insert(key, value);
        return Ok(());
    };
    let entry = parent.entry(key.clone()).or_insert_with(|| toml::Value::Array(Vec::new()));
    let array = match index_into(entry, outer) {
        Some(toml::Value::Array(items)) => items,
        Some(other) => return Err(format!("`{path}`: `{key}` holds a {}, not an array", other.type_str())),
        None => return Err(format!("`{path}`: `{key}` has no such element")),
    };
    match (*last_index).cmp(&array.len()) {
        std::cmp::Ordering::Less => {
            let value = coerce(array.get(*last_index), value);
            array[*last_index] = value;
        }
        std::cmp::Ordering::Equal => array.push(value),
        std::cmp::Ordering::Greater => {
            return Err(format!("`{path}`: index {last_index} is past the end of `{key}` ({} elements)", array.len()));
        }
    }
    Ok(())
}

/// Removes the field at `path` (a key, or an element of an array); an absent field is an error.
pub(crate) fn remove_field(table: &mut toml::Table, path: &str) -> Result<(), String> {
    let (parent, key, indices) = parent_of(table, path)?;
    let absent = || format!("the scenario has no field `{path}` to remove");
    let Some((last_index, outer)) = indices.split_last() else {
        return parent.remove(&key).map(|_| ()).ok_or_else(absent);
    };
    match parent.get_mut(&key).and_then(|entry| index_into(entry, outer)) {
        Some(toml::Value::Array(items)) if *last_index < items.len() => {
            items.remove(*last_index);
            Ok(())
        }
        _ => Err(absent()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap_or_default()
    }

    #[test]
    fn fields_are_found_set_created_appended_and_removed() {
        let mut document = table("a = 1.5\n[[v]]\nx = 2.0\n[t]\nn = 3\n");
        assert_eq!(field_at(&mut document, "v[0].x").and_then(|v| v.as_float()), Some(2.0));
        assert!(field_at(&mut document, "v[1].x").is_none());
        assert!(set_field(&mut document, "a", toml::Value::Integer(60)).is_ok());
        assert_eq!(document.get("a").and_then(|v| v.as_float()), Some(60.0));
        assert!(set_field(&mut document, "t.new.deep", toml::Value::Boolean(true)).is_ok());
        assert_eq!(field_at(&mut document, "t.new.deep").and_then(|v| v.as_bool()), Some(true));
        assert!(set_field(&mut document, "v[1]", toml::Value::Table(table("x = 4.0"))).is_ok());
        assert_eq!(field_at(&mut document, "v[1].x").and_then(|v| v.as_float()), Some(4.0));
        let error = set_field(&mut document, "v[5]", toml::Value::Integer(1)).err().unwrap_or_default();
        assert!(error.contains("past the end"), "{error}");
        assert!(
            set_field(&mut document, "a.b", toml::Value::Integer(1)).err().unwrap_or_default().contains("not a table")
        );
        assert!(remove_field(&mut document, "v[0]").is_ok());
        assert_eq!(field_at(&mut document, "v[0].x").and_then(|v| v.as_float()), Some(4.0));
        assert!(remove_field(&mut document, "t.n").is_ok());
        assert!(remove_field(&mut document, "t.n").err().unwrap_or_default().contains("no field"));
        assert!(
            set_field(&mut document, "a[", toml::Value::Integer(1))
                .err()
                .unwrap_or_default()
                .contains("not a field path")
        );
    }
}
