//! Reader of Kratos' `.mdpa` model-part files: nodes, elements, conditions and (nested) sub model
//! parts. Blocks other than these (`ModelPartData`, `Properties`, `Tables`, nodal data) are
//! skipped; an element or condition block keeps its type name (`Element2D3N`, …).
//!
//! ```text
//!   Begin Nodes                       id x y z
//!   Begin Elements Element2D3N        id property n₁ n₂ n₃
//!   Begin SubModelPart NAME           (SubModelPartNodes / Elements / Conditions: one id a line,
//!                                      nested SubModelParts named PARENT.CHILD)
//! ```

use std::collections::BTreeMap;
use std::path::Path;

/// An element or condition: its block's type name and its node ids.
#[derive(Clone, Debug, PartialEq)]
pub struct Entity {
    pub kind: String,
    pub nodes: Vec<usize>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct SubModelPart {
    pub nodes: Vec<usize>,
    pub elements: Vec<usize>,
    pub conditions: Vec<usize>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mdpa {
    pub nodes: BTreeMap<usize, [f64; 3]>,
    pub elements: BTreeMap<usize, Entity>,
    pub conditions: BTreeMap<usize, Entity>,
    /// By dotted path (`Parts_Column`, `Parent.Child`).
    pub sub_model_parts: BTreeMap<String, SubModelPart>,
}

pub fn read(path: &Path) -> Result<Mdpa, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse(&text).map_err(|m| format!("{}:{m}", path.display()))
}

/// Parse the text of an `.mdpa` file; errors start with the line number.
pub fn parse(text: &str) -> Result<Mdpa, String> {
    let mut m = Mdpa::default();
    // The open blocks, innermost last: (keyword, argument).
    let mut stack: Vec<(String, String)> = Vec::new();
    let mut parts: Vec<String> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split("//").next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let err = |msg: String| format!("{}: {msg}", i + 1);
        let words: Vec<&str> = line.split_whitespace().collect();
        match words[0] {
            "Begin" => {
                let kw = words.get(1).ok_or_else(|| err("`Begin` without a block name".into()))?.to_string();
                let arg = words.get(2).unwrap_or(&"").to_string();
                if kw == "SubModelPart" {
                    let path = match parts.last() {
                        Some(p) => format!("{p}.{arg}"),
                        None => arg.clone(),
                    };
                    m.sub_model_parts.entry(path.clone()).or_default();
                    parts.push(path);
                }
                stack.push((kw, arg));
            }
            "End" => {
                let kw = words.get(1).unwrap_or(&"");
                match stack.pop() {
                    Some((open, _)) if open == *kw => {
                        if open == "SubModelPart" {
                            parts.pop();
                        }
                    }
                    Some((open, _)) => return Err(err(format!("`End {kw}` closes `Begin {open}`"))),
                    None => return Err(err(format!("`End {kw}` without a `Begin`"))),
                }
            }
            _ => {
                let Some((block, arg)) = stack.last() else {
                    return Err(err(format!("`{line}` outside any block")));
                };
                let num = |w: &str| w.parse::<f64>().map_err(|_| err(format!("`{w}` is not a number in block {block}")));
                let id = |w: &str| w.parse::<usize>().map_err(|_| err(format!("`{w}` is not an id in block {block}")));
                match block.as_str() {
                    "Nodes" => {
                        if words.len() < 4 {
                            return Err(err(format!("a node needs `id x y z`, got `{line}`")));
                        }
                        m.nodes.insert(id(words[0])?, [num(words[1])?, num(words[2])?, num(words[3])?]);
                    }
                    "Elements" | "Conditions" => {
                        if words.len() < 3 {
                            return Err(err(format!("an entity needs `id property nodes…`, got `{line}`")));
                        }
                        let nodes = words[2..].iter().map(|w| id(w)).collect::<Result<Vec<_>, _>>()?;
                        let e = Entity { kind: arg.clone(), nodes };
                        let into = if block == "Elements" { &mut m.elements } else { &mut m.conditions };
                        into.insert(id(words[0])?, e);
                    }
                    "SubModelPartNodes" | "SubModelPartElements" | "SubModelPartConditions" => {
                        let part = parts.last().ok_or_else(|| err(format!("{block} outside a SubModelPart")))?;
                        let smp = m.sub_model_parts.get_mut(part).expect("opened above");
                        let list = match block.as_str() {
                            "SubModelPartNodes" => &mut smp.nodes,
                            "SubModelPartElements" => &mut smp.elements,
                            _ => &mut smp.conditions,
                        };
                        for w in &words {
                            list.push(id(w)?);
                        }
                    }
                    _ => {} // data blocks talus does not read
                }
            }
        }
    }
    if let Some((open, _)) = stack.last() {
        return Err(format!(" end of file: `Begin {open}` is never closed"));
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nodes_elements_and_nested_parts() {
        let text = "Begin ModelPartData\nEnd ModelPartData\nBegin Properties 0\nEnd Properties\n\
            Begin Nodes\n 1 0.0 0.0 0.0\n 2 1.0 0.0 0.0\n 3 1.0 1.0 0.0 // corner\nEnd Nodes\n\
            Begin Elements Element2D3N\n 7 0 1 2 3\nEnd Elements\n\
            Begin SubModelPart Outer\n Begin SubModelPartNodes\n 1\n 2\n End SubModelPartNodes\n\
              Begin SubModelPart Inner\n  Begin SubModelPartElements\n  7\n  End SubModelPartElements\n End SubModelPart\n\
            End SubModelPart\n";
        let m = parse(text).unwrap();
        assert_eq!(m.nodes.len(), 3);
        assert_eq!(m.nodes[&3], [1.0, 1.0, 0.0]);
        assert_eq!(m.elements[&7], Entity { kind: "Element2D3N".into(), nodes: vec![1, 2, 3] });
        assert_eq!(m.sub_model_parts["Outer"].nodes, vec![1, 2]);
        assert_eq!(m.sub_model_parts["Outer.Inner"].elements, vec![7]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("Begin Nodes\n 1 0.0 x 0.0\nEnd Nodes\n").unwrap_err();
        assert!(e.starts_with("2: `x` is not a number"), "{e}");
        let e = parse("Begin Nodes\n 1 0 0 0\n").unwrap_err();
        assert!(e.contains("never closed"), "{e}");
        let e = parse("Begin Nodes\nEnd Elements\n").unwrap_err();
        assert!(e.starts_with("2: `End Elements` closes `Begin Nodes`"), "{e}");
    }
}
