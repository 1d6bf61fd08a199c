//! A `shape = "mesh"` body: its Gmsh file read (all its elements, or those of the physical groups
//! `groups` names), its elements put in groups (one for all, or one per physical group), each
//! group's material named.

use super::CaseError;
use super::build::Checker;
use crate::particles::generate::BodyShape;
use crate::particles::mesh_body::MeshBody;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// The shape and the material name of each of its groups.
pub(super) fn mesh_shape<const D: usize>(
    c: &Checker,
    key: &dyn Fn(&str) -> String,
    case_dir: &Path,
    file: &str,
    (material, materials): (&Option<String>, &BTreeMap<String, String>),
    only: &[String],
) -> Result<(BodyShape<D>, Vec<String>), CaseError> {
    let path = case_dir.join(file);
    let mut mesh = crate::gmsh::read(&path, D).map_err(|m| c.err(key("file"), file, format!("{}: {m}", path.display())))?;
    if !only.is_empty() {
        let groups = mesh.groups(D);
        let label = |(t, n): &(i32, Option<String>)| n.clone().unwrap_or_else(|| t.to_string());
        let known: Vec<String> = groups.iter().map(label).collect();
        let mut keep = Vec::new();
        for (i, name) in only.iter().enumerate() {
            let tag = groups.iter().find(|g| label(g) == *name || g.0.to_string() == *name).map(|g| g.0);
            let what = format!("no such physical group of {D}D elements in {file} (it has: {})", known.join(", "));
            keep.push(tag.ok_or_else(|| c.err(format!("{}[{i}]", key("groups")), name, what))?);
        }
        mesh.cells.retain(|e| e.group.is_some_and(|t| keep.contains(&t)));
    }
    if let Some((t, n)) = mesh.skipped.iter().next() {
        return Err(c.err(
            key("file"),
            file,
            format!("holds {n} {D}D elements of Gmsh type {t}; only linear triangles, quadrilaterals, tetrahedra and hexahedra are read (mesh with order 1)"),
        ));
    }
    let faces = face_groups::<D>(&path).map_err(|m| c.err(key("file"), file, format!("{}: {m}", path.display())))?;
    let built = |group_of: &dyn Fn(Option<i32>) -> Option<u16>, names: Vec<String>| {
        let mut body = MeshBody::<D>::from_gmsh(&mesh, group_of, names).map_err(|m| c.err(key("file"), file, m))?;
        body.face_groups = faces.clone();
        Ok::<_, CaseError>(body)
    };
    match (material, materials.is_empty()) {
        (Some(m), true) => {
            let body = built(&|_| Some(0), vec!["all".into()])?;
            Ok((BodyShape::Mesh(Arc::new(body)), vec![m.clone()]))
        }
        (None, false) => {
            let groups = mesh.groups(D);
            let label = |(t, n): &(i32, Option<String>)| n.clone().unwrap_or_else(|| t.to_string());
            let known: Vec<String> = groups.iter().map(label).collect();
            for k in materials.keys() {
                let hit = groups.iter().any(|(t, n)| n.as_deref() == Some(k.as_str()) || t.to_string() == *k);
                c.require(
                    hit,
                    &format!("{}.{k}", key("materials")),
                    k,
                    &format!("no such physical group of {D}D elements in {file} (it has: {})", known.join(", ")),
                )?;
            }
            let mut mats = Vec::new();
            for (t, n) in &groups {
                let m = n.as_ref().and_then(|n| materials.get(n)).or_else(|| materials.get(&t.to_string())).ok_or_else(|| {
                    c.err(
                        key("materials"),
                        materials,
                        format!("gives no material for the physical group {} of {file}", label(&(*t, n.clone()))),
                    )
                })?;
                mats.push(m.clone());
            }
            let orphans = mesh.cells.iter().filter(|e| e.kind.dim() == D && e.group.is_none()).count();
            c.require(
                orphans == 0,
                &key("materials"),
                materials,
                &format!("{orphans} elements of {file} are in no physical group (give `material` for all, or group them in Gmsh)"),
            )?;
            let index = |tag: Option<i32>| tag.and_then(|t| groups.iter().position(|(g, _)| *g == t)).map(|i| i as u16);
            let body = built(&index, known)?;
            Ok((BodyShape::Mesh(Arc::new(body)), mats))
        }
        (Some(m), false) => {
            Err(c.err(key("material"), m, "give either material (for every element) or materials (per physical group), not both"))
        }
        (None, true) => {
            Err(c.err(key("material"), "missing", "a mesh body needs material (for every element) or materials (per physical group)"))
        }
    }
}

/// The file's physical groups one dimension down (lines in 2D, triangles and quadrilaterals in
/// 3D), by name (or tag, when unnamed), each face its corners: what a surface load's `group`
/// names.
fn face_groups<const D: usize>(path: &Path) -> Result<Vec<(String, Vec<Vec<[f64; D]>>)>, String> {
    let faces = crate::gmsh::read(path, D - 1)?;
    let mut groups: BTreeMap<i32, Vec<Vec<[f64; D]>>> = BTreeMap::new();
    for cell in &faces.cells {
        if let Some(t) = cell.group {
            groups.entry(t).or_default().push(cell.nodes.iter().map(|n| std::array::from_fn(|k| n[k])).collect());
        }
    }
    Ok(groups.into_iter().map(|(t, f)| (faces.names.get(&((D - 1) as i32, t)).cloned().unwrap_or_else(|| t.to_string()), f)).collect())
}
