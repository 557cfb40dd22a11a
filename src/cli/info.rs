//! `uvlab info FILE [--json]`: topology and validation findings of a mesh file.

use std::path::PathBuf;

use serde_json::json;

use crate::mesh::{Topology, ValidationReport};

#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    /// The mesh file (.obj, .gltf, .glb).
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// How many offending indices the JSON lists per kind of finding.
const EXAMPLES: usize = 10;

pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let surface = crate::io::load(&args.file)?;
    let mesh = &surface.mesh;
    let topology = Topology::build(mesh);
    let report = ValidationReport::check(mesh, &topology);
    if args.json {
        let first = |list: &Vec<u32>| list.iter().take(EXAMPLES).copied().collect::<Vec<_>>();
        let value = json!({
            "file": args.file.display().to_string(),
            "vertices": mesh.vertex_count(),
            "faces": mesh.face_count(),
            "edges": topology.edges.len(),
            "components": topology.components.len(),
            "boundary_loops": topology.boundary_loops.len(),
            "euler_characteristic": topology.euler_characteristic(),
            "genus": topology.genus(),
            "has_uvs": surface.corner_uvs.is_some(),
            "non_manifold_edges": report.non_manifold_edges.len(),
            "non_manifold_vertices": report.non_manifold_vertices.len(),
            "degenerate_faces": report.degenerate_faces.len(),
            "faces_repeating_a_vertex": report.faces_repeating_a_vertex.len(),
            "unreferenced_vertices": report.unreferenced_vertices.len(),
            "non_finite_vertices": report.non_finite_vertices.len(),
            "inconsistently_oriented_edges": report.inconsistently_oriented_edges.len(),
            "duplicate_faces": report.duplicate_faces.len(),
            "examples": {
                "non_manifold_edges": report.non_manifold_edges.iter().take(EXAMPLES)
                    .map(|&e| topology.edges[e as usize]).collect::<Vec<_>>(),
                "non_manifold_vertices": first(&report.non_manifold_vertices),
                "degenerate_faces": first(&report.degenerate_faces),
                "faces_repeating_a_vertex": first(&report.faces_repeating_a_vertex),
                "unreferenced_vertices": first(&report.unreferenced_vertices),
                "inconsistently_oriented_edges": report.inconsistently_oriented_edges.iter()
                    .take(EXAMPLES).map(|&e| topology.edges[e as usize]).collect::<Vec<_>>(),
                "duplicate_faces": first(&report.duplicate_faces),
            },
            "component_list": topology.components,
            "warnings": surface.warnings,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    println!("{}", args.file.display());
    println!(
        "  {} vertices, {} faces, {} edges{}",
        mesh.vertex_count(),
        mesh.face_count(),
        topology.edges.len(),
        if surface.corner_uvs.is_some() {
            ", with UVs"
        } else {
            ""
        }
    );
    println!(
        "  {} components, {} boundary loops, Euler characteristic {}, genus {}",
        topology.components.len(),
        topology.boundary_loops.len(),
        topology.euler_characteristic(),
        topology.genus()
    );
    for (i, c) in topology.components.iter().enumerate().take(EXAMPLES) {
        let shape = match c.why_not_disk() {
            None => "a disk".to_string(),
            Some(why) => why,
        };
        println!(
            "  component {i}: {} faces, {} vertices, χ = {}: {shape}",
            c.faces, c.vertices, c.euler_characteristic
        );
    }
    if topology.components.len() > EXAMPLES {
        println!(
            "  … and {} more components",
            topology.components.len() - EXAMPLES
        );
    }
    for warning in &surface.warnings {
        println!("  warning: {warning}");
    }
    let findings = report.findings();
    if findings.is_empty() {
        println!("  no problems found");
    }
    for finding in findings {
        println!("  problem: {finding}");
    }
    Ok(())
}
