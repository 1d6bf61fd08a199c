//! Gmsh `.msh` 4.1 meshes (ASCII or binary), read with `mshio`: the nodes, the linear elements of
//! one dimension (2-node lines in 1D, 3-node triangles and 4-node quadrilaterals in 2D, 4-node
//! tetrahedra and 8-node hexahedra in 3D: Gmsh orders their nodes as VTK does) and the physical
//! group each belongs to,
//! with the groups' names from the `$PhysicalNames` section (which `mshio` skips; it is text in
//! either encoding).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// A linear element kind of a Gmsh mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CellKind {
    Line,
    Triangle,
    Quad,
    Tetrahedron,
    Hexahedron,
}

impl CellKind {
    pub fn dim(self) -> usize {
        match self {
            CellKind::Line => 1,
            CellKind::Triangle | CellKind::Quad => 2,
            _ => 3,
        }
    }
    pub fn nodes(self) -> usize {
        match self {
            CellKind::Line => 2,
            CellKind::Triangle => 3,
            CellKind::Quad | CellKind::Tetrahedron => 4,
            CellKind::Hexahedron => 8,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            CellKind::Line => "line",
            CellKind::Triangle => "triangle",
            CellKind::Quad => "quadrilateral",
            CellKind::Tetrahedron => "tetrahedron",
            CellKind::Hexahedron => "hexahedron",
        }
    }
}

/// An element: its kind, node coordinates, the nodes' Gmsh tags (what elements that share a
/// node share) and physical group tag (None: in no group).
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub kind: CellKind,
    pub nodes: Vec<[f64; 3]>,
    pub tags: Vec<u64>,
    pub group: Option<i32>,
}

/// The elements of one dimension of a Gmsh mesh, with the physical groups' names.
#[derive(Clone, Debug, Default)]
pub struct GmshMesh {
    pub cells: Vec<Cell>,
    /// (dimension, tag) → name of the physical groups the file names.
    pub names: BTreeMap<(i32, i32), String>,
    /// Elements of that dimension of other kinds (second order, prisms, pyramids), which are not
    /// read, by Gmsh type number.
    pub skipped: BTreeMap<i32, usize>,
}

impl GmshMesh {
    /// The groups of the cells (tag and name, when named), in tag order.
    pub fn groups(&self, dim: usize) -> Vec<(i32, Option<String>)> {
        let mut tags: Vec<i32> = self.cells.iter().filter_map(|c| c.group).collect();
        tags.sort();
        tags.dedup();
        tags.into_iter().map(|t| (t, self.names.get(&(dim as i32, t)).cloned())).collect()
    }
}

/// Read the elements of dimension `dim` from a `.msh` 4.1 file.
pub fn read(path: &Path, dim: usize) -> Result<GmshMesh, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read it: {e}"))?;
    parse(&bytes, dim)
}

/// Parse the bytes of a `.msh` 4.1 file (see [`read`]).
pub fn parse(bytes: &[u8], dim: usize) -> Result<GmshMesh, String> {
    let msh = mshio::parse_msh_bytes(bytes).map_err(|e| {
        let text = e.to_string();
        format!("is not a Gmsh 4.1 mesh mshio can read: {}", text.lines().next().unwrap_or("").trim())
    })?;
    if msh.header.version < 4.1 - 1e-9 {
        return Err(format!("is MSH version {} (write version 4.1: Gmsh's -format msh41)", msh.header.version));
    }
    let nodes = msh.data.nodes.as_ref().ok_or("has no $Nodes section")?;
    let sparse = nodes.max_node_tag - nodes.min_node_tag + 1 != nodes.num_nodes;
    let mut at: HashMap<u64, [f64; 3]> = HashMap::new();
    let mut next = nodes.min_node_tag;
    for block in &nodes.node_blocks {
        match &block.node_tags {
            Some(tags) if sparse => {
                for (tag, &i) in tags {
                    let n = &block.nodes[i];
                    at.insert(*tag, [n.x, n.y, n.z]);
                }
            }
            _ => {
                // Contiguous tags: mshio drops them; they run in file order from the smallest.
                for n in &block.nodes {
                    at.insert(next, [n.x, n.y, n.z]);
                    next += 1;
                }
            }
        }
    }
    // Each entity's physical group (the first, when it has several).
    let mut group_of: HashMap<(i32, i32), i32> = HashMap::new();
    if let Some(ent) = &msh.data.entities {
        let mut add = |d: i32, tag: i32, phys: &[i32]| {
            if let Some(&p) = phys.first() {
                group_of.insert((d, tag), p);
            }
        };
        for e in &ent.curves {
            add(1, e.tag, &e.physical_tags);
        }
        for e in &ent.surfaces {
            add(2, e.tag, &e.physical_tags);
        }
        for e in &ent.volumes {
            add(3, e.tag, &e.physical_tags);
        }
    }
    let mut mesh = GmshMesh { names: physical_names(bytes)?, ..Default::default() };
    let elements = msh.data.elements.as_ref().ok_or("has no $Elements section")?;
    for block in &elements.element_blocks {
        if block.entity_dim as usize != dim {
            continue;
        }
        let kind = match block.element_type {
            mshio::ElementType::Lin2 => CellKind::Line,
            mshio::ElementType::Tri3 => CellKind::Triangle,
            mshio::ElementType::Qua4 => CellKind::Quad,
            mshio::ElementType::Tet4 => CellKind::Tetrahedron,
            mshio::ElementType::Hex8 => CellKind::Hexahedron,
            other => {
                *mesh.skipped.entry(other as i32).or_default() += block.elements.len();
                continue;
            }
        };
        let group = group_of.get(&(block.entity_dim, block.entity_tag)).copied();
        for e in &block.elements {
            let tags: Vec<u64> = e.nodes.iter().take(kind.nodes()).copied().collect();
            let nodes = tags
                .iter()
                .map(|t| at.get(t).copied().ok_or_else(|| format!("element {} names node {t}, which $Nodes does not hold", e.element_tag)))
                .collect::<Result<Vec<_>, _>>()?;
            mesh.cells.push(Cell { kind, nodes, tags, group });
        }
    }
    Ok(mesh)
}

/// The `$PhysicalNames` section: `count`, then `dim tag "name"` per line.
fn physical_names(bytes: &[u8]) -> Result<BTreeMap<(i32, i32), String>, String> {
    let mut out = BTreeMap::new();
    let Some(start) = find(bytes, b"$PhysicalNames") else { return Ok(out) };
    let rest = &bytes[start + b"$PhysicalNames".len()..];
    let end = find(rest, b"$EndPhysicalNames").ok_or("has a $PhysicalNames section without its end")?;
    let text = String::from_utf8_lossy(&rest[..end]);
    for line in text.lines().skip_while(|l| l.trim().is_empty()).skip(1) {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let mut parts = line.splitn(3, char::is_whitespace);
        let bad = || format!("has a $PhysicalNames line it cannot read: {line:?}");
        let d: i32 = parts.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
        let t: i32 = parts.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
        let name = parts.next().ok_or_else(bad)?.trim().trim_matches('"').to_string();
        out.insert((d, t), name);
    }
    Ok(out)
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// A physical group to write: its dimension, name and elements (kind, node ids).
pub struct Group<'a> {
    pub dim: usize,
    pub name: &'a str,
    pub elements: &'a [(CellKind, Vec<usize>)],
}

/// A Gmsh `.msh` 4.1 ASCII file of one physical group `name` (tag 1) of dimension `dim`: the
/// nodes by id and the elements by kind and node ids (the importers' way of handing a body mesh
/// to a case).
pub fn write_ascii(dim: usize, name: &str, nodes: &BTreeMap<usize, [f64; 3]>, elements: &[(CellKind, Vec<usize>)]) -> String {
    write_groups(nodes, &[Group { dim, name, elements }])
}

/// A Gmsh `.msh` 4.1 ASCII file of the nodes by id and the physical groups, each its own
/// entity (tags 1, 2, … in the order given): a grid's elements and named groups of its faces.
/// The nodes are listed under the first group's entity.
pub fn write_groups(nodes: &BTreeMap<usize, [f64; 3]>, groups: &[Group]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "$MeshFormat\n4.1 0 8\n$EndMeshFormat");
    let _ = writeln!(s, "$PhysicalNames\n{}", groups.len());
    for (t, g) in groups.iter().enumerate() {
        let _ = writeln!(s, "{} {} \"{}\"", g.dim, t + 1, g.name);
    }
    let _ = writeln!(s, "$EndPhysicalNames");
    // Entities: one per group, its bounding box, its physical tag, no bounding entities.
    let mut counts = [0usize; 4];
    for g in groups {
        counts[g.dim] += 1;
    }
    let _ = writeln!(s, "$Entities\n{} {} {} {}", counts[0], counts[1], counts[2], counts[3]);
    for d in 0..4 {
        for (t, g) in groups.iter().enumerate().filter(|(_, g)| g.dim == d) {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for (_, e) in g.elements {
                for id in e {
                    if let Some(x) = nodes.get(id) {
                        for k in 0..3 {
                            lo[k] = lo[k].min(x[k]);
                            hi[k] = hi[k].max(x[k]);
                        }
                    }
                }
            }
            let tail = if d == 0 { "" } else { " 0" };
            let _ = writeln!(s, "{} {} {} {} {} {} {} 1 {}{tail}", t + 1, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2], t + 1);
        }
    }
    let _ = writeln!(s, "$EndEntities");
    let (first, last) = (nodes.keys().next().copied().unwrap_or(0), nodes.keys().last().copied().unwrap_or(0));
    let home = groups.first().map_or(0, |g| g.dim);
    let _ = writeln!(s, "$Nodes\n1 {} {first} {last}\n{home} 1 0 {}", nodes.len(), nodes.len());
    for id in nodes.keys() {
        let _ = writeln!(s, "{id}");
    }
    for x in nodes.values() {
        let _ = writeln!(s, "{:?} {:?} {:?}", x[0], x[1], x[2]);
    }
    let _ = writeln!(s, "$EndNodes");
    let gmsh_type = |kind: CellKind| match kind {
        CellKind::Line => 1,
        CellKind::Triangle => 2,
        CellKind::Quad => 3,
        CellKind::Tetrahedron => 4,
        CellKind::Hexahedron => 5,
    };
    let kinds = [CellKind::Line, CellKind::Triangle, CellKind::Quad, CellKind::Tetrahedron, CellKind::Hexahedron];
    let mut blocks = Vec::new();
    for (t, g) in groups.iter().enumerate() {
        for kind in kinds {
            let of_kind: Vec<&Vec<usize>> = g.elements.iter().filter(|(k, _)| *k == kind).map(|(_, n)| n).collect();
            if !of_kind.is_empty() {
                blocks.push((g.dim, t + 1, kind, of_kind));
            }
        }
    }
    let total: usize = blocks.iter().map(|b| b.3.len()).sum();
    let _ = writeln!(s, "$Elements\n{} {total} 1 {total}", blocks.len());
    let mut id = 0;
    for (dim, tag, kind, elements) in blocks {
        let _ = writeln!(s, "{dim} {tag} {} {}", gmsh_type(kind), elements.len());
        for n in elements {
            id += 1;
            let list: Vec<String> = n.iter().map(|v| v.to_string()).collect();
            let _ = writeln!(s, "{id} {}", list.join(" "));
        }
    }
    let _ = writeln!(s, "$EndElements");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles in group 1 ("soil") and one quad in group 2 (unnamed), with a sparse node
    /// numbering, written by hand in the 4.1 ASCII layout.
    const SMALL: &str = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"soil\"\n$EndPhysicalNames\n\
$Entities\n0 0 2 0\n1 0 0 0 1 1 0 1 1 0\n2 1 0 0 2 1 0 1 2 0\n$EndEntities\n\
$Nodes\n2 6 1 20\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0 2\n10\n20\n2 0 0\n2 1 0\n$EndNodes\n\
$Elements\n2 3 1 3\n2 1 2 2\n1 1 2 3\n2 1 3 4\n2 2 3 1\n3 2 10 20 3\n$EndElements\n";

    #[test]
    fn reads_cells_groups_and_names() {
        let m = parse(SMALL.as_bytes(), 2).unwrap();
        assert_eq!(m.cells.len(), 3);
        assert_eq!(m.cells[0].kind, CellKind::Triangle);
        assert_eq!(m.cells[0].nodes, vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]);
        assert_eq!(m.cells[0].tags, vec![1, 2, 3]);
        assert_eq!(m.cells[2].kind, CellKind::Quad);
        assert_eq!(m.cells[2].tags, vec![2, 10, 20, 3]);
        assert_eq!(m.cells[2].nodes, vec![[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [1.0, 1.0, 0.0]]);
        assert_eq!(m.groups(2), vec![(1, Some("soil".to_string())), (2, None)]);
        assert!(parse(b"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", 2).is_err());
    }

    #[test]
    fn written_groups_read_back() {
        let nodes: BTreeMap<usize, [f64; 3]> =
            [(1, [0.0, 0.0, 0.0]), (2, [1.0, 0.0, 0.0]), (3, [1.0, 1.0, 0.0]), (5, [0.0, 1.0, 0.0])].into();
        let cells = [(CellKind::Triangle, vec![1, 2, 3]), (CellKind::Triangle, vec![1, 3, 5])];
        let base = [(CellKind::Line, vec![1, 2])];
        let text =
            write_groups(&nodes, &[Group { dim: 2, name: "grid", elements: &cells }, Group { dim: 1, name: "base", elements: &base }]);
        let m = parse(text.as_bytes(), 2).unwrap();
        assert_eq!(m.cells.len(), 2);
        assert_eq!(m.cells[1].tags, vec![1, 3, 5]);
        assert_eq!(m.cells[1].nodes[2], [0.0, 1.0, 0.0]);
        let f = parse(text.as_bytes(), 1).unwrap();
        assert_eq!(f.cells.len(), 1);
        assert_eq!(f.names.get(&(1, f.cells[0].group.unwrap())).map(String::as_str), Some("base"));
    }
}
