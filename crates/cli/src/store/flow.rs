//! The flow stage's file (`dispmix flow`), read by the tracking stage and ParaView. Layout in full
//! in `docs/data-format.md`:
//!
//! ```text
//! /mesh              the mesh once, at the reference pose (every zone at angle 0)
//! /tracking          per zone the tracking nodes in the zone's own (body) frame, fixed
//! /steps/NNNNNN      per stored step: cell fields, posed vertices, tracking values
//! /steps/time ...    per-step summaries (time, zone angles, diagnostics)
//! /distributions     volume-weighted CDFs of lambda and mu*gdot, mean lambda
//! ```
//!
//! Tracking nodes: the seven quantities `u, v, du/dx, du/dy, dv/dx, dv/dy, mu` (absolute frame
//! components, at the node's position at that step) at every interior face centre, every
//! boundary edge centre and every sliding-interface face centre of a zone. Interface face values
//! are the length-weighted mean over the overlap segments that cover the face, so every zone's
//! node set is the same at every step and fixed in the zone's frame: zone `z` at step `s` stands
//! at angle `zone_angle[s][z]` about `zone_centre[z]`, and a node `xi` of the zone is at
//! `centre + R(angle) (xi - centre)`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use flow::mesh::{FaceKind, Mesh, PatchKind, Point};
use flow::solver::{NodeLocation, Solution, State};
use hdf5::types::VarLenUnicode;
use hdf5::{Group, H5Type};

use super::{open, read_str_attr, write_attr, write_str_attr};
use crate::error::InputError;

/// Node kind code of an interior face centre.
pub const NODE_INTERIOR: i64 = 0;
/// Node kind code of a boundary edge centre.
pub const NODE_BOUNDARY: i64 = 1;
/// Node kind code of a sliding-interface face centre.
pub const NODE_INTERFACE: i64 = 2;

/// The cell fields of every stored step: dataset name, units, description (in this order in
/// [`StepRecord::cells`]).
pub const CELL_FIELDS: [(&str, &str, &str); 11] = [
    ("u", "m/s", "x velocity"),
    ("v", "m/s", "y velocity"),
    ("p", "Pa", "pressure (zero volume mean in a closed chamber)"),
    ("dudx", "1/s", "velocity gradient du/dx"),
    ("dudy", "1/s", "velocity gradient du/dy"),
    ("dvdx", "1/s", "velocity gradient dv/dx"),
    ("dvdy", "1/s", "velocity gradient dv/dy"),
    ("mu", "Pa s", "viscosity k gdot^(n-1), bounded"),
    ("gdot", "1/s", "shear rate sqrt(2 e:e)"),
    ("stress", "Pa", "shear stress mu*gdot"),
    (
        "lambda",
        "1",
        "mixing index |E|/(|E|+|W|): 0 rotation, 0.5 shear, 1 elongation",
    ),
];

/// Index of a cell field in [`CELL_FIELDS`].
pub fn cell_field_index(name: &str) -> Option<usize> {
    CELL_FIELDS.iter().position(|f| f.0 == name)
}

/// The mesh as stored in `/mesh`: everything needed to draw it, pose it and tell whether a point
/// lies in the fluid.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredMesh {
    /// Vertex positions at the reference pose, m.
    pub vertices: Vec<Point>,
    /// Zone of each vertex (vertices on a sliding interface are not shared between zones).
    pub vertex_zone: Vec<usize>,
    /// `cell_vertices[cell_offsets[c]..cell_offsets[c + 1]]`: the vertices of cell `c`,
    /// counter-clockwise.
    pub cell_offsets: Vec<usize>,
    /// Concatenated cell vertex lists.
    pub cell_vertices: Vec<usize>,
    /// Zone of each cell.
    pub cell_zone: Vec<usize>,
    /// Cell areas (volume per unit depth), m^2; unchanged by rotation.
    pub cell_area: Vec<f64>,
    /// Boundary edges as vertex pairs, the fluid on the left going from the first to the second.
    pub boundary_faces: Vec<[usize; 2]>,
    /// Patch of each boundary edge.
    pub boundary_patch: Vec<usize>,
    /// Patch names (`rotor_left_wall`, `chamber_wall`, `inlet`, ...).
    pub patch_names: Vec<String>,
    /// Whether each patch is a no-slip wall (else an open pressure boundary).
    pub patch_is_wall: Vec<bool>,
    /// Zone names (`stator`, `rotor_left`, ...); zone 0 is the stator.
    pub zone_names: Vec<String>,
    /// Rotation centre of each zone, m.
    pub zone_centre: Vec<Point>,
    /// Angular velocity of each zone, rad/s, counter-clockwise positive.
    pub zone_omega: Vec<f64>,
    /// Centre of each sliding interface circle, m.
    pub interface_centre: Vec<Point>,
    /// Radius of each sliding interface circle, m.
    pub interface_radius: Vec<f64>,
    /// Rotating zone inside each interface.
    pub interface_rotor_zone: Vec<usize>,
    /// Stationary zone outside each interface.
    pub interface_stator_zone: Vec<usize>,
}

/// `x` turned by `angle` (rad) about `centre`.
fn rotate(x: Point, centre: Point, angle: f64) -> Point {
    if angle == 0.0 {
        return x;
    }
    let (s, c) = angle.sin_cos();
    let d = [x[0] - centre[0], x[1] - centre[1]];
    [
        centre[0] + c * d[0] - s * d[1],
        centre[1] + s * d[0] + c * d[1],
    ]
}

impl StoredMesh {
    /// The stored form of `mesh`.
    pub fn from_mesh(mesh: &Mesh) -> Self {
        let pose = mesh.pose(&vec![0.0; mesh.zones.len()]);
        let mut boundary_faces = Vec::new();
        let mut boundary_patch = Vec::new();
        for f in &mesh.faces {
            if let FaceKind::Boundary { patch } = f.kind {
                boundary_faces.push(f.nodes);
                boundary_patch.push(patch);
            }
        }
        StoredMesh {
            vertices: mesh.nodes.clone(),
            vertex_zone: mesh.node_zone.clone(),
            cell_offsets: mesh.cell_offsets.clone(),
            cell_vertices: mesh.cell_nodes.clone(),
            cell_zone: mesh.cell_zone.clone(),
            cell_area: pose.cell_volume,
            boundary_faces,
            boundary_patch,
            patch_names: mesh.patches.iter().map(|p| p.name.clone()).collect(),
            patch_is_wall: mesh
                .patches
                .iter()
                .map(|p| matches!(p.kind, PatchKind::Wall))
                .collect(),
            zone_names: mesh.zones.iter().map(|z| z.name.clone()).collect(),
            zone_centre: mesh.zones.iter().map(|z| z.centre).collect(),
            zone_omega: mesh.zones.iter().map(|z| z.omega).collect(),
            interface_centre: mesh.interfaces.iter().map(|i| i.centre).collect(),
            interface_radius: mesh.interfaces.iter().map(|i| i.radius).collect(),
            interface_rotor_zone: mesh.interfaces.iter().map(|i| i.rotor_zone).collect(),
            interface_stator_zone: mesh.interfaces.iter().map(|i| i.stator_zone).collect(),
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.cell_zone.len()
    }

    /// The vertices of cell `c`.
    pub fn cell(&self, c: usize) -> &[usize] {
        &self.cell_vertices[self.cell_offsets[c]..self.cell_offsets[c + 1]]
    }

    /// Vertex positions with zone `z` turned by `zone_angles[z]` (rad) about its centre, m.
    pub fn posed_vertices(&self, zone_angles: &[f64]) -> Vec<Point> {
        self.vertices
            .iter()
            .zip(&self.vertex_zone)
            .map(|(&x, &z)| rotate(x, self.zone_centre[z], zone_angles[z]))
            .collect()
    }

    /// Whether the point `x` (m) lies in the fluid with the zones at `zone_angles` (rad): an
    /// even-odd crossing test against every boundary edge at that pose. The walls of each zone
    /// form closed loops (sliding interfaces are not boundaries), so the parity is exact.
    pub fn contains(&self, x: Point, zone_angles: &[f64]) -> bool {
        let mut inside = false;
        for &[a, b] in &self.boundary_faces {
            let za = self.vertex_zone[a];
            let p = rotate(self.vertices[a], self.zone_centre[za], zone_angles[za]);
            let zb = self.vertex_zone[b];
            let q = rotate(self.vertices[b], self.zone_centre[zb], zone_angles[zb]);
            if (p[1] > x[1]) != (q[1] > x[1]) {
                let t = (x[1] - p[1]) / (q[1] - p[1]);
                if x[0] < p[0] + t * (q[0] - p[0]) {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

/// The tracking nodes of one zone, fixed in the zone's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingZone {
    /// Zone name.
    pub name: String,
    /// Rotation centre, m.
    pub centre: Point,
    /// Angular velocity, rad/s (counter-clockwise positive; its angle at time t is `omega t`).
    pub omega: f64,
    /// Node positions in the zone's frame (the reference pose), m.
    pub nodes: Vec<Point>,
    /// What each node is the centre of: [`NODE_INTERIOR`], [`NODE_BOUNDARY`], [`NODE_INTERFACE`].
    pub kind: Vec<i64>,
    /// Patch of each boundary node, interface of each interface node, -1 for interior nodes.
    pub tag: Vec<i64>,
}

/// The tracking values of one stored step.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingStep {
    /// Time, s.
    pub time: f64,
    /// Angle of each zone, rad.
    pub zone_angles: Vec<f64>,
    /// Per zone, per node: `[u, v, du/dx, du/dy, dv/dx, dv/dy, mu]` (m/s, 1/s, Pa s), absolute
    /// frame components at the node's position at this step.
    pub values: Vec<Vec<[f64; 7]>>,
}

/// Turns a solver's tracking nodes (interface nodes at the overlap segments, which move with
/// neither zone) into fixed per-zone node sets.
#[derive(Clone, Debug)]
pub struct TrackingMap {
    zones: Vec<TrackingZone>,
    /// Zone and index of each non-interface solver node, in the solver's order.
    fixed: Vec<(usize, usize)>,
    /// Zone and index of the node of each interface face (by mesh face index).
    face_slot: Vec<Option<(usize, usize)>>,
}

/// One tracking zone per zone of `mesh` (name, centre, angular velocity), with no nodes yet.
pub fn empty_zones(mesh: &Mesh) -> Vec<TrackingZone> {
    mesh.zones
        .iter()
        .map(|z| TrackingZone {
            name: z.name.clone(),
            centre: z.centre,
            omega: z.omega,
            nodes: Vec::new(),
            kind: Vec::new(),
            tag: Vec::new(),
        })
        .collect()
}

impl TrackingMap {
    /// The node layout of `mesh`, from the solver's nodes of a first solution.
    pub fn new(mesh: &Mesh, first: &Solution) -> Result<Self> {
        let mut zones = empty_zones(mesh);
        let mut patch_zone = vec![0; mesh.patches.len()];
        for f in &mesh.faces {
            if let FaceKind::Boundary { patch } = f.kind {
                patch_zone[patch] = mesh.cell_zone[f.owner];
            }
        }
        let mut fixed = Vec::new();
        for (x, loc) in first.nodes.position.iter().zip(&first.nodes.location) {
            let (z, kind, tag) = match *loc {
                NodeLocation::Zone(z) => (z, NODE_INTERIOR, -1),
                NodeLocation::Boundary(p) => (patch_zone[p], NODE_BOUNDARY, p as i64),
                NodeLocation::Interface(_) => continue,
            };
            let zone = &mut zones[z];
            fixed.push((z, zone.nodes.len()));
            zone.nodes
                .push(rotate(*x, zone.centre, -first.zone_angles[z]));
            zone.kind.push(kind);
            zone.tag.push(tag);
        }
        let mut face_slot = vec![None; mesh.faces.len()];
        for (i, itf) in mesh.interfaces.iter().enumerate() {
            for (faces, z) in [
                (&itf.rotor_faces, itf.rotor_zone),
                (&itf.stator_faces, itf.stator_zone),
            ] {
                for &f in faces {
                    let [a, b] = mesh.faces[f].nodes;
                    let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
                    let zone = &mut zones[z];
                    face_slot[f] = Some((z, zone.nodes.len()));
                    zone.nodes
                        .push([0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])]);
                    zone.kind.push(NODE_INTERFACE);
                    zone.tag.push(i as i64);
                }
            }
        }
        Ok(Self {
            zones,
            fixed,
            face_slot,
        })
    }

    /// The per-zone node layout.
    pub fn zones(&self) -> &[TrackingZone] {
        &self.zones
    }

    /// The per-zone node values of `sol` (a solution on the same mesh).
    pub fn values(&self, mesh: &Mesh, sol: &Solution) -> Result<Vec<Vec<[f64; 7]>>> {
        let mut out: Vec<Vec<[f64; 7]>> = self
            .zones
            .iter()
            .map(|z| vec![[0.0; 7]; z.nodes.len()])
            .collect();
        let mut weight: Vec<Vec<f64>> = self
            .zones
            .iter()
            .map(|z| vec![0.0; z.nodes.len()])
            .collect();
        let mut k = 0;
        let mut seg_nodes: Vec<Vec<usize>> = vec![Vec::new(); mesh.interfaces.len()];
        for (n, loc) in sol.nodes.location.iter().enumerate() {
            match *loc {
                NodeLocation::Interface(i) => seg_nodes[i].push(n),
                _ => {
                    let Some(&(z, j)) = self.fixed.get(k) else {
                        bail!("the solver returned more tracking nodes than its first step");
                    };
                    out[z][j] = sol.nodes.values[n];
                    weight[z][j] = 1.0;
                    k += 1;
                }
            }
        }
        if k != self.fixed.len() {
            bail!(
                "the solver returned {k} face and boundary nodes, its first step {}",
                self.fixed.len()
            );
        }
        if !mesh.interfaces.is_empty() {
            let pose = mesh.pose(&sol.zone_angles);
            for (i, segs) in pose.segments.iter().enumerate() {
                if segs.len() != seg_nodes[i].len() {
                    bail!(
                        "interface {i}: {} segments but {} tracking nodes",
                        segs.len(),
                        seg_nodes[i].len()
                    );
                }
                let r = mesh.interfaces[i].radius;
                for (s, &n) in segs.iter().zip(&seg_nodes[i]) {
                    let x = sol.nodes.position[n];
                    if (x[0] - s.centre[0]).hypot(x[1] - s.centre[1]) > 1e-9 * r {
                        bail!("interface {i}: tracking nodes out of the segments' order");
                    }
                    let w = s.area[0].hypot(s.area[1]);
                    for f in [s.rotor_face, s.stator_face] {
                        let (z, j) = self.face_slot[f].context("segment of an unknown face")?;
                        for (o, v) in out[z][j].iter_mut().zip(&sol.nodes.values[n]) {
                            *o += w * v;
                        }
                        weight[z][j] += w;
                    }
                }
            }
        }
        for (vals, ws) in out.iter_mut().zip(&weight) {
            for (v, &w) in vals.iter_mut().zip(ws) {
                if w <= 0.0 {
                    bail!("an interface face has no overlap segment");
                }
                if w != 1.0 {
                    v.iter_mut().for_each(|x| *x /= w);
                }
            }
        }
        Ok(out)
    }
}

/// Everything stored for one step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    /// Solver step (transient) or position (quasi-steady) index, from 0.
    pub step: usize,
    /// Time, s.
    pub time: f64,
    /// Angle of each zone, rad.
    pub zone_angles: Vec<f64>,
    /// The [`CELL_FIELDS`], in that order, one value per cell.
    pub cells: Vec<Vec<f64>>,
    /// Per zone, per tracking node, the seven quantities.
    pub tracking: Vec<Vec<[f64; 7]>>,
    /// Picard iterations of the solve.
    pub iterations: usize,
    /// Relative change of the last Picard iteration.
    pub change: f64,
    /// Discrete mass imbalance (largest cell net flux over the largest cell absolute flux).
    pub mass_imbalance: f64,
    /// Largest relative net flux through a sliding interface.
    pub interface_imbalance: f64,
    /// Torque of the fluid on each patch per unit depth, N m/m.
    pub patch_torque: Vec<f64>,
}

impl StepRecord {
    /// The record of solution `sol` at solver step `step` and time `time` (s).
    pub fn from_solution(
        step: usize,
        time: f64,
        mesh: &Mesh,
        map: &TrackingMap,
        sol: &Solution,
    ) -> Result<Self> {
        let g = &sol.velocity_gradient;
        let cells = vec![
            sol.velocity.iter().map(|u| u[0]).collect(),
            sol.velocity.iter().map(|u| u[1]).collect(),
            sol.pressure.clone(),
            g.iter().map(|g| g[0][0]).collect(),
            g.iter().map(|g| g[0][1]).collect(),
            g.iter().map(|g| g[1][0]).collect(),
            g.iter().map(|g| g[1][1]).collect(),
            sol.viscosity.clone(),
            sol.shear_rate.clone(),
            sol.stress.clone(),
            sol.mixing_index.clone(),
        ];
        Ok(Self {
            step,
            time,
            zone_angles: sol.zone_angles.clone(),
            cells,
            tracking: map.values(mesh, sol)?,
            iterations: sol.info.iterations,
            change: sol.info.change,
            mass_imbalance: sol.info.mass_imbalance,
            interface_imbalance: sol
                .info
                .interface_imbalance
                .iter()
                .fold(0.0, |m: f64, x| m.max(x.abs())),
            patch_torque: sol.patch_torque.clone(),
        })
    }

    /// Field `name` of [`CELL_FIELDS`].
    pub fn field(&self, name: &str) -> Option<&[f64]> {
        cell_field_index(name).map(|i| self.cells[i].as_slice())
    }
}

/// Volume-weighted distributions over the chamber and all stored steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Distributions {
    /// Mixing-index values at which the CDF is given.
    pub lambda: Vec<f64>,
    /// Volume fraction with mixing index <= `lambda[i]`.
    pub lambda_cdf: Vec<f64>,
    /// Stress values at which the CDF is given (log-spaced), Pa.
    pub stress: Vec<f64>,
    /// Volume fraction with `mu gdot <= stress[i]`.
    pub stress_cdf: Vec<f64>,
    /// Volume-mean mixing index of each stored step.
    pub mean_lambda_per_step: Vec<f64>,
    /// Volume- and step-mean mixing index.
    pub mean_lambda: f64,
    /// Volume- and step-mean stress, Pa.
    pub mean_stress: f64,
    /// Largest cell stress over all stored steps, Pa.
    pub max_stress: f64,
}

/// Dataset metadata.
struct Meta<'a> {
    units: &'a str,
    description: &'a str,
}

fn write_nd<T: H5Type>(
    group: &Group,
    name: &str,
    data: &[T],
    shape: &[usize],
    meta: Meta,
) -> Result<()> {
    let view = ndarray::ArrayViewD::from_shape(ndarray::IxDyn(shape), data)?;
    let ds = group
        .new_dataset_builder()
        .with_data(view)
        .create(name)
        .with_context(|| format!("cannot write dataset {name}"))?;
    write_str_attr(&ds, "units", meta.units)?;
    write_str_attr(&ds, "description", meta.description)?;
    Ok(())
}

fn write_f64(group: &Group, name: &str, data: &[f64], shape: &[usize], meta: Meta) -> Result<()> {
    write_nd(group, name, data, shape, meta)
}

fn write_points(group: &Group, name: &str, data: &[Point], meta: Meta) -> Result<()> {
    let flat: Vec<f64> = data.iter().flatten().copied().collect();
    write_nd(group, name, &flat, &[data.len(), 2], meta)
}

fn write_index(group: &Group, name: &str, data: &[usize], shape: &[usize], d: &str) -> Result<()> {
    let v: Vec<i64> = data.iter().map(|&x| x as i64).collect();
    write_nd(
        group,
        name,
        &v,
        shape,
        Meta {
            units: "1",
            description: d,
        },
    )
}

fn write_strings(group: &Group, name: &str, data: &[String], d: &str) -> Result<()> {
    let v: Vec<VarLenUnicode> = data
        .iter()
        .map(|s| s.parse().map_err(|e| anyhow::anyhow!("{name}: {e:?}")))
        .collect::<Result<_>>()?;
    write_nd(
        group,
        name,
        &v,
        &[v.len()],
        Meta {
            units: "1",
            description: d,
        },
    )
}

fn read_vec<T: H5Type>(group: &Group, name: &str) -> Result<Vec<T>> {
    let ds = group
        .dataset(name)
        .map_err(|_| InputError::new(format!("missing dataset {}/{name}", group.name())))?;
    Ok(ds.read_raw::<T>()?)
}

fn read_f64(group: &Group, name: &str) -> Result<Vec<f64>> {
    read_vec::<f64>(group, name)
}

fn read_points(group: &Group, name: &str) -> Result<Vec<Point>> {
    let flat = read_f64(group, name)?;
    Ok(flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

fn read_index(group: &Group, name: &str) -> Result<Vec<usize>> {
    Ok(read_vec::<i64>(group, name)?
        .into_iter()
        .map(|x| x as usize)
        .collect())
}

fn read_strings(group: &Group, name: &str) -> Result<Vec<String>> {
    Ok(read_vec::<VarLenUnicode>(group, name)?
        .iter()
        .map(|s| s.as_str().to_string())
        .collect())
}

fn read_scalar_attr<T: H5Type>(loc: &hdf5::Location, name: &str) -> Result<T> {
    Ok(loc
        .attr(name)
        .with_context(|| format!("missing attribute {name}"))?
        .read_scalar()?)
}

/// Writes `/mesh` and `/tracking` (the nodes) into `file`.
pub fn write_mesh(file: &Group, mesh: &StoredMesh, zones: &[TrackingZone]) -> Result<()> {
    let g = file.create_group("mesh")?;
    let nc = mesh.n_cells();
    write_attr(&g, "cells", nc as u64)?;
    write_attr(&g, "vertices", mesh.vertices.len() as u64)?;
    write_points(
        &g,
        "vertices",
        &mesh.vertices,
        Meta {
            units: "m",
            description: "vertex positions at the reference pose (every zone at angle 0)",
        },
    )?;
    write_index(
        &g,
        "vertex_zone",
        &mesh.vertex_zone,
        &[mesh.vertex_zone.len()],
        "zone of each vertex",
    )?;
    write_index(
        &g,
        "cell_offsets",
        &mesh.cell_offsets,
        &[mesh.cell_offsets.len()],
        "cell c has the vertices cell_vertices[cell_offsets[c]:cell_offsets[c+1]]",
    )?;
    write_index(
        &g,
        "cell_vertices",
        &mesh.cell_vertices,
        &[mesh.cell_vertices.len()],
        "concatenated counter-clockwise vertex lists of the cells (polygons)",
    )?;
    write_index(&g, "cell_zone", &mesh.cell_zone, &[nc], "zone of each cell")?;
    write_f64(
        &g,
        "cell_area",
        &mesh.cell_area,
        &[nc],
        Meta {
            units: "m^2",
            description: "cell area (volume per unit depth), unchanged by rotation",
        },
    )?;
    let bf: Vec<usize> = mesh.boundary_faces.iter().flatten().copied().collect();
    write_index(
        &g,
        "boundary_faces",
        &bf,
        &[mesh.boundary_faces.len(), 2],
        "boundary edges as vertex pairs, fluid on the left from the first to the second",
    )?;
    write_index(
        &g,
        "boundary_patch",
        &mesh.boundary_patch,
        &[mesh.boundary_patch.len()],
        "patch of each boundary edge",
    )?;
    write_strings(&g, "patch_names", &mesh.patch_names, "patch names")?;
    let walls: Vec<usize> = mesh.patch_is_wall.iter().map(|&w| w as usize).collect();
    write_index(
        &g,
        "patch_is_wall",
        &walls,
        &[walls.len()],
        "1 for a no-slip wall moving with its zone, 0 for an open pressure boundary",
    )?;
    write_strings(
        &g,
        "zone_names",
        &mesh.zone_names,
        "zone names, 0 the stator",
    )?;
    write_points(
        &g,
        "zone_centre",
        &mesh.zone_centre,
        Meta {
            units: "m",
            description: "rotation centre of each zone",
        },
    )?;
    let nz = mesh.zone_omega.len();
    write_f64(
        &g,
        "zone_omega",
        &mesh.zone_omega,
        &[nz],
        Meta {
            units: "rad/s",
            description: "angular velocity of each zone, counter-clockwise positive",
        },
    )?;
    let ni = mesh.interface_radius.len();
    write_points(
        &g,
        "interface_centre",
        &mesh.interface_centre,
        Meta {
            units: "m",
            description: "centre of each sliding interface circle",
        },
    )?;
    write_f64(
        &g,
        "interface_radius",
        &mesh.interface_radius,
        &[ni],
        Meta {
            units: "m",
            description: "radius of each sliding interface circle",
        },
    )?;
    write_index(
        &g,
        "interface_rotor_zone",
        &mesh.interface_rotor_zone,
        &[ni],
        "rotating zone inside each interface",
    )?;
    write_index(
        &g,
        "interface_stator_zone",
        &mesh.interface_stator_zone,
        &[ni],
        "stationary zone outside each interface",
    )?;
    // XDMF "Mixed" topology: per cell the polygon type code 3, its vertex count, its vertices.
    let mut topo = Vec::with_capacity(mesh.cell_vertices.len() + 2 * nc);
    for c in 0..nc {
        let cell = mesh.cell(c);
        topo.push(3usize);
        topo.push(cell.len());
        topo.extend_from_slice(cell);
    }
    write_index(
        &g,
        "xdmf_topology",
        &topo,
        &[topo.len()],
        "XDMF Mixed topology: per cell 3 (polygon), vertex count, vertices",
    )?;
    let t = file.create_group("tracking")?;
    write_attr(&t, "zones", zones.len() as u64)?;
    for (z, zone) in zones.iter().enumerate() {
        let g = t.create_group(&format!("zone_{z}"))?;
        write_str_attr(&g, "name", &zone.name)?;
        write_attr(&g, "nodes", zone.nodes.len() as u64)?;
        write_attr(&g, "omega", zone.omega)?;
        write_str_attr(&g, "omega_units", "rad/s")?;
        write_f64(
            &g,
            "centre",
            &zone.centre,
            &[2],
            Meta {
                units: "m",
                description: "rotation centre of the zone",
            },
        )?;
        write_points(
            &g,
            "nodes",
            &zone.nodes,
            Meta {
                units: "m",
                description: "node positions in the zone's frame (reference pose), fixed",
            },
        )?;
        write_nd(
            &g,
            "kind",
            &zone.kind,
            &[zone.kind.len()],
            Meta {
                units: "1",
                description:
                    "0 interior face centre, 1 boundary edge centre, 2 interface face centre",
            },
        )?;
        write_nd(
            &g,
            "tag",
            &zone.tag,
            &[zone.tag.len()],
            Meta {
                units: "1",
                description: "patch of a boundary node, interface of an interface node, -1 else",
            },
        )?;
    }
    Ok(())
}

/// Reads `/mesh` and `/tracking`.
pub fn read_mesh(file: &Group) -> Result<(StoredMesh, Vec<TrackingZone>)> {
    let g = file
        .group("mesh")
        .map_err(|_| InputError::new("missing group /mesh (not a flow file?)"))?;
    let bf = read_index(&g, "boundary_faces")?;
    let mesh = StoredMesh {
        vertices: read_points(&g, "vertices")?,
        vertex_zone: read_index(&g, "vertex_zone")?,
        cell_offsets: read_index(&g, "cell_offsets")?,
        cell_vertices: read_index(&g, "cell_vertices")?,
        cell_zone: read_index(&g, "cell_zone")?,
        cell_area: read_f64(&g, "cell_area")?,
        boundary_faces: bf.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        boundary_patch: read_index(&g, "boundary_patch")?,
        patch_names: read_strings(&g, "patch_names")?,
        patch_is_wall: read_index(&g, "patch_is_wall")?
            .into_iter()
            .map(|w| w != 0)
            .collect(),
        zone_names: read_strings(&g, "zone_names")?,
        zone_centre: read_points(&g, "zone_centre")?,
        zone_omega: read_f64(&g, "zone_omega")?,
        interface_centre: read_points(&g, "interface_centre")?,
        interface_radius: read_f64(&g, "interface_radius")?,
        interface_rotor_zone: read_index(&g, "interface_rotor_zone")?,
        interface_stator_zone: read_index(&g, "interface_stator_zone")?,
    };
    let t = file
        .group("tracking")
        .map_err(|_| InputError::new("missing group /tracking (not a flow file?)"))?;
    let nz: u64 = read_scalar_attr(&t, "zones")?;
    let mut zones = Vec::new();
    for z in 0..nz {
        let g = t.group(&format!("zone_{z}"))?;
        let c = read_f64(&g, "centre")?;
        zones.push(TrackingZone {
            name: read_str_attr(&g, "name")?,
            centre: [c[0], c[1]],
            omega: read_scalar_attr(&g, "omega")?,
            nodes: read_points(&g, "nodes")?,
            kind: read_vec(&g, "kind")?,
            tag: read_vec(&g, "tag")?,
        });
    }
    Ok((mesh, zones))
}

/// The group name of stored step `index`.
pub fn step_name(index: usize) -> String {
    format!("{index:06}")
}

/// Writes one step as group `name` of `parent`: cell fields (as `f32` when `single`), the posed
/// vertices, the tracking values and the diagnostics.
pub fn write_step(
    parent: &Group,
    name: &str,
    rec: &StepRecord,
    mesh: &StoredMesh,
    single: bool,
) -> Result<()> {
    let g = parent.create_group(name)?;
    write_attr(&g, "step", rec.step as u64)?;
    write_attr(&g, "time", rec.time)?;
    write_attr(&g, "iterations", rec.iterations as u64)?;
    write_attr(&g, "change", rec.change)?;
    write_attr(&g, "mass_imbalance", rec.mass_imbalance)?;
    write_attr(&g, "interface_imbalance", rec.interface_imbalance)?;
    write_f64(
        &g,
        "zone_angle",
        &rec.zone_angles,
        &[rec.zone_angles.len()],
        Meta {
            units: "rad",
            description: "angle of each zone",
        },
    )?;
    write_f64(
        &g,
        "patch_torque",
        &rec.patch_torque,
        &[rec.patch_torque.len()],
        Meta {
            units: "N m/m",
            description: "torque of the fluid on each patch about its zone's centre, per depth",
        },
    )?;
    let nc = mesh.n_cells();
    for ((field, units, description), data) in CELL_FIELDS.iter().zip(&rec.cells) {
        let meta = Meta { units, description };
        if single {
            let v: Vec<f32> = data.iter().map(|&x| x as f32).collect();
            write_nd(&g, field, &v, &[nc], meta)?;
        } else {
            write_f64(&g, field, data, &[nc], meta)?;
        }
    }
    let posed = mesh.posed_vertices(&rec.zone_angles);
    if single {
        let v: Vec<f32> = posed.iter().flatten().map(|&x| x as f32).collect();
        write_nd(
            &g,
            "vertices",
            &v,
            &[posed.len(), 2],
            Meta {
                units: "m",
                description: "vertex positions at this step",
            },
        )?;
    } else {
        write_points(
            &g,
            "vertices",
            &posed,
            Meta {
                units: "m",
                description: "vertex positions at this step",
            },
        )?;
    }
    let t = g.create_group("tracking")?;
    for (z, vals) in rec.tracking.iter().enumerate() {
        let flat: Vec<f64> = vals.iter().flatten().copied().collect();
        write_f64(
            &t,
            &format!("zone_{z}"),
            &flat,
            &[vals.len(), 7],
            Meta {
                units: "m/s, m/s, 1/s, 1/s, 1/s, 1/s, Pa s",
                description: "u, v, du/dx, du/dy, dv/dx, dv/dy, mu at the zone's tracking nodes",
            },
        )?;
    }
    Ok(())
}

/// Reads the tracking values of step group `g`.
fn read_tracking(g: &Group, zones: usize) -> Result<Vec<Vec<[f64; 7]>>> {
    let t = g.group("tracking")?;
    (0..zones)
        .map(|z| {
            let flat = read_f64(&t, &format!("zone_{z}"))?;
            Ok(flat
                .chunks_exact(7)
                .map(|c| std::array::from_fn(|i| c[i]))
                .collect())
        })
        .collect()
}

/// The solver state (velocity and pressure per cell) of a step group written by
/// [`write_step`], without the rest of the step.
pub fn read_cell_state(g: &Group) -> Result<State> {
    let (u, v) = (read_f64(g, "u")?, read_f64(g, "v")?);
    Ok(State {
        u: u.into_iter().zip(v).map(|(u, v)| [u, v]).collect(),
        p: read_f64(g, "p")?,
    })
}

/// The `f64` cell state of a part file (velocity and pressure per cell), which the image of
/// a quasi-steady position starts from: the part's `restart` level where it has one (a
/// single-precision part keeps its sources' state so, beside its `f32` fields), else the
/// cell fields of its `step` group.
pub fn read_part_state(part: &Group) -> Result<State> {
    if part.link_exists("restart") {
        Ok(read_restart(part)?.0)
    } else {
        read_cell_state(&part.group("step")?)
    }
}

/// Reads a step group written by [`write_step`].
pub fn read_step(g: &Group, zones: usize) -> Result<StepRecord> {
    Ok(StepRecord {
        step: read_scalar_attr::<u64>(g, "step")? as usize,
        time: read_scalar_attr(g, "time")?,
        zone_angles: read_f64(g, "zone_angle")?,
        cells: CELL_FIELDS
            .iter()
            .map(|(name, ..)| read_f64(g, name))
            .collect::<Result<_>>()?,
        tracking: read_tracking(g, zones)?,
        iterations: read_scalar_attr::<u64>(g, "iterations")? as usize,
        change: read_scalar_attr(g, "change")?,
        mass_imbalance: read_scalar_attr(g, "mass_imbalance")?,
        interface_imbalance: read_scalar_attr(g, "interface_imbalance")?,
        patch_torque: read_f64(g, "patch_torque")?,
    })
}

/// Writes the per-step summaries `/steps/time`, `/steps/zone_angle`, ... over `records`
/// (in stored order).
pub fn write_step_summaries(steps: &Group, summary: &StepSummary) -> Result<()> {
    let s = summary.time.len();
    write_attr(steps, "count", s as u64)?;
    write_f64(
        steps,
        "time",
        &summary.time,
        &[s],
        Meta {
            units: "s",
            description: "time of each stored step",
        },
    )?;
    let nz = summary.zone_angle.len().checked_div(s).unwrap_or(0);
    write_f64(
        steps,
        "zone_angle",
        &summary.zone_angle,
        &[s, nz],
        Meta {
            units: "rad",
            description: "angle of each zone (columns) at each stored step (rows)",
        },
    )?;
    write_index(
        steps,
        "step",
        &summary.step,
        &[s],
        "solver step / position index of each stored step",
    )?;
    write_index(
        steps,
        "iterations",
        &summary.iterations,
        &[s],
        "Picard iterations of each stored step",
    )?;
    write_f64(
        steps,
        "mass_imbalance",
        &summary.mass_imbalance,
        &[s],
        Meta {
            units: "1",
            description: "largest cell net flux over the largest cell absolute flux",
        },
    )?;
    write_f64(
        steps,
        "mean_lambda",
        &summary.mean_lambda,
        &[s],
        Meta {
            units: "1",
            description: "volume-mean mixing index of each stored step",
        },
    )?;
    Ok(())
}

/// The per-step summary columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepSummary {
    /// Time, s.
    pub time: Vec<f64>,
    /// Zone angles, row-major (steps, zones), rad.
    pub zone_angle: Vec<f64>,
    /// Solver step index.
    pub step: Vec<usize>,
    /// Picard iterations.
    pub iterations: Vec<usize>,
    /// Mass imbalance.
    pub mass_imbalance: Vec<f64>,
    /// Volume-mean mixing index.
    pub mean_lambda: Vec<f64>,
}

impl StepSummary {
    /// Appends a record's summary; `area` are the cell areas.
    pub fn push(&mut self, rec: &StepRecord, area: &[f64]) {
        self.time.push(rec.time);
        self.zone_angle.extend_from_slice(&rec.zone_angles);
        self.step.push(rec.step);
        self.iterations.push(rec.iterations);
        self.mass_imbalance.push(rec.mass_imbalance);
        let lambda = rec.field("lambda").unwrap_or(&[]);
        let total: f64 = area.iter().sum();
        self.mean_lambda
            .push(lambda.iter().zip(area).map(|(l, a)| l * a).sum::<f64>() / total);
    }
}

/// Writes `/distributions`.
pub fn write_distributions(file: &Group, d: &Distributions) -> Result<()> {
    let g = file.create_group("distributions")?;
    write_attr(&g, "mean_lambda", d.mean_lambda)?;
    write_attr(&g, "mean_stress", d.mean_stress)?;
    write_attr(&g, "max_stress", d.max_stress)?;
    write_str_attr(&g, "stress_units", "Pa")?;
    let cols: [(&str, &[f64], &str, &str); 5] = [
        ("lambda", &d.lambda, "1", "mixing index values of the CDF"),
        (
            "lambda_cdf",
            &d.lambda_cdf,
            "1",
            "volume fraction (over the chamber and the stored steps) with mixing index <= lambda",
        ),
        (
            "stress",
            &d.stress,
            "Pa",
            "stress values of the CDF (log-spaced)",
        ),
        (
            "stress_cdf",
            &d.stress_cdf,
            "1",
            "volume fraction (over the chamber and the stored steps) with mu*gdot <= stress",
        ),
        (
            "mean_lambda_per_step",
            &d.mean_lambda_per_step,
            "1",
            "volume-mean mixing index of each stored step",
        ),
    ];
    for (name, data, units, description) in cols {
        write_f64(&g, name, data, &[data.len()], Meta { units, description })?;
    }
    Ok(())
}

fn read_distributions(file: &Group) -> Result<Distributions> {
    let g = file
        .group("distributions")
        .map_err(|_| InputError::new("missing group /distributions"))?;
    Ok(Distributions {
        lambda: read_f64(&g, "lambda")?,
        lambda_cdf: read_f64(&g, "lambda_cdf")?,
        stress: read_f64(&g, "stress")?,
        stress_cdf: read_f64(&g, "stress_cdf")?,
        mean_lambda_per_step: read_f64(&g, "mean_lambda_per_step")?,
        mean_lambda: read_scalar_attr(&g, "mean_lambda")?,
        mean_stress: read_scalar_attr(&g, "mean_stress")?,
        max_stress: read_scalar_attr(&g, "max_stress")?,
    })
}

/// Writes the restart state (the last two levels of a transient run) as group `restart`.
pub fn write_restart(parent: &Group, current: &State, previous: Option<&State>) -> Result<()> {
    let g = parent.create_group("restart")?;
    for (name, s) in [("current", Some(current)), ("previous", previous)] {
        let Some(s) = s else { continue };
        let h = g.create_group(name)?;
        write_points(
            &h,
            "velocity",
            &s.u,
            Meta {
                units: "m/s",
                description: "cell velocity",
            },
        )?;
        write_f64(
            &h,
            "pressure",
            &s.p,
            &[s.p.len()],
            Meta {
                units: "Pa",
                description: "cell pressure (solver's gauge)",
            },
        )?;
    }
    Ok(())
}

/// Reads the restart state written by [`write_restart`]: current and previous level.
pub fn read_restart(parent: &Group) -> Result<(State, Option<State>)> {
    let g = parent.group("restart")?;
    let read = |name: &str| -> Result<Option<State>> {
        match g.group(name) {
            Ok(h) => Ok(Some(State {
                u: read_points(&h, "velocity")?,
                p: read_f64(&h, "pressure")?,
            })),
            Err(_) => Ok(None),
        }
    };
    let current = read("current")?.context("restart without a current level")?;
    Ok((current, read("previous")?))
}

/// A finished flow file, open for reading: what the tracking stage, figures and Python use.
///
/// ```no_run
/// # fn main() -> anyhow::Result<()> {
/// use dispmix_cli::store::flow::FlowFile;
/// let f = FlowFile::open(std::path::Path::new("flow.h5"))?;
/// let step = f.tracking_step(0)?;
/// for (zone, values) in f.tracking_zones().iter().zip(&step.values) {
///     assert_eq!(zone.nodes.len(), values.len());
/// }
/// assert!(f.mesh().contains([0.0, 0.0], &step.zone_angles) || true);
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct FlowFile {
    file: hdf5::File,
    path: PathBuf,
    mesh: StoredMesh,
    zones: Vec<TrackingZone>,
    times: Vec<f64>,
    zone_angles: Vec<Vec<f64>>,
}

impl FlowFile {
    /// Opens a flow file, reading its mesh, nodes and step times.
    pub fn open(path: &Path) -> Result<Self> {
        let file = open(path)?;
        let stage = read_str_attr(&file, "stage").unwrap_or_default();
        if stage != "flow" {
            return Err(InputError::new(format!(
                "{}: not a flow file (stage {stage:?})",
                path.display()
            ))
            .into());
        }
        let (mesh, zones) =
            read_mesh(&file).with_context(|| format!("reading {}", path.display()))?;
        let steps = file.group("steps")?;
        let times = read_f64(&steps, "time")?;
        let angles = read_f64(&steps, "zone_angle")?;
        let nz = mesh.zone_names.len().max(1);
        Ok(Self {
            file,
            path: path.to_path_buf(),
            mesh,
            zones,
            times,
            zone_angles: angles.chunks(nz).map(|c| c.to_vec()).collect(),
        })
    }

    /// The path it was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The mesh.
    pub fn mesh(&self) -> &StoredMesh {
        &self.mesh
    }

    /// The tracking nodes of each zone (fixed in the zone's frame) and the zones' motion.
    pub fn tracking_zones(&self) -> &[TrackingZone] {
        &self.zones
    }

    /// Number of stored steps.
    pub fn n_steps(&self) -> usize {
        self.times.len()
    }

    /// Time of each stored step, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Zone angles of stored step `i`, rad.
    pub fn zone_angles(&self, i: usize) -> &[f64] {
        &self.zone_angles[i]
    }

    /// A root attribute as text (`geometry`, `mode`, `case`, ...).
    pub fn attr(&self, name: &str) -> Result<String> {
        read_str_attr(&self.file, name)
    }

    /// A numeric root attribute (`power_law_index`, `consistency`, `dt`, ...).
    pub fn number(&self, name: &str) -> Result<f64> {
        read_scalar_attr(&self.file, name)
    }

    fn step_group(&self, i: usize) -> Result<Group> {
        if i >= self.n_steps() {
            return Err(InputError::new(format!(
                "{}: step {i} out of range (0..{})",
                self.path.display(),
                self.n_steps()
            ))
            .into());
        }
        Ok(self.file.group(&format!("steps/{}", step_name(i)))?)
    }

    /// The tracking values of stored step `i`.
    pub fn tracking_step(&self, i: usize) -> Result<TrackingStep> {
        let g = self.step_group(i)?;
        Ok(TrackingStep {
            time: self.times[i],
            zone_angles: self.zone_angles[i].clone(),
            values: read_tracking(&g, self.zones.len())?,
        })
    }

    /// Cell field `name` ([`CELL_FIELDS`]) of stored step `i`.
    pub fn cell_field(&self, i: usize, name: &str) -> Result<Vec<f64>> {
        if cell_field_index(name).is_none() {
            bail!("no cell field {name}");
        }
        read_f64(&self.step_group(i)?, name)
    }

    /// Everything stored for step `i`.
    pub fn step(&self, i: usize) -> Result<StepRecord> {
        read_step(&self.step_group(i)?, self.zones.len())
    }

    /// The distributions.
    pub fn distributions(&self) -> Result<Distributions> {
        read_distributions(&self.file)
    }
}

/// The XDMF (version 3) description of a flow file `h5_name` (the name as seen from the XDMF
/// file's folder): a temporal collection of the stored steps, each a polygon mesh at its pose
/// with the [`CELL_FIELDS`] and the cell zone as cell attributes. ParaView opens it with its
/// XDMF reader.
pub fn xdmf(h5_name: &str, mesh: &StoredMesh, times: &[f64], single: bool) -> String {
    use std::fmt::Write;
    let nc = mesh.n_cells();
    let nv = mesh.vertices.len();
    let topo_len = mesh.cell_vertices.len() + 2 * nc;
    let precision = if single { 4 } else { 8 };
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n");
    s.push_str("    <Grid Name=\"flow\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (i, t) in times.iter().enumerate() {
        let step = step_name(i);
        let _ = writeln!(s, "      <Grid Name=\"step_{step}\" GridType=\"Uniform\">");
        let _ = writeln!(s, "        <Time Value=\"{t:e}\"/>");
        let _ = writeln!(
            s,
            "        <Topology TopologyType=\"Mixed\" NumberOfElements=\"{nc}\">\n          <DataItem Dimensions=\"{topo_len}\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{h5_name}:/mesh/xdmf_topology</DataItem>\n        </Topology>"
        );
        let _ = writeln!(
            s,
            "        <Geometry GeometryType=\"XY\">\n          <DataItem Dimensions=\"{nv} 2\" NumberType=\"Float\" Precision=\"{precision}\" Format=\"HDF\">{h5_name}:/steps/{step}/vertices</DataItem>\n        </Geometry>"
        );
        let _ = writeln!(
            s,
            "        <Attribute Name=\"zone\" AttributeType=\"Scalar\" Center=\"Cell\">\n          <DataItem Dimensions=\"{nc}\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{h5_name}:/mesh/cell_zone</DataItem>\n        </Attribute>"
        );
        for (name, ..) in CELL_FIELDS {
            let _ = writeln!(
                s,
                "        <Attribute Name=\"{name}\" AttributeType=\"Scalar\" Center=\"Cell\">\n          <DataItem Dimensions=\"{nc}\" NumberType=\"Float\" Precision=\"{precision}\" Format=\"HDF\">{h5_name}:/steps/{step}/{name}</DataItem>\n        </Attribute>"
            );
        }
        s.push_str("      </Grid>\n");
    }
    s.push_str("    </Grid>\n  </Domain>\n</Xdmf>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use flow::geometry::CouetteGeometry;
    use flow::solver::{FlowParams, QuasiSteadySolver};
    use flow::NoProgress;

    fn couette() -> (Mesh, Solution) {
        let geo = CouetteGeometry {
            n_radial_rotor: 3,
            n_radial_stator: 3,
            n_theta_rotor: 24,
            n_theta_stator: 30,
            ..Default::default()
        };
        let mesh = geo.mesh().unwrap();
        let params = FlowParams {
            power_law_index: 1.0,
            ..Default::default()
        };
        let mut solver = QuasiSteadySolver::new(mesh.clone(), params).unwrap();
        let sol = solver.solve_at_time(0.05, &NoProgress).unwrap();
        (mesh, sol)
    }

    /// Every zone's nodes come back at the solver's positions once turned by the zone's angle,
    /// interface nodes sit on the circle, and a step round-trips through the file.
    #[test]
    fn tracking_nodes_and_steps_round_trip() {
        let (mesh, sol) = couette();
        let map = TrackingMap::new(&mesh, &sol).unwrap();
        let rec = StepRecord::from_solution(0, 0.05, &mesh, &map, &sol).unwrap();
        let stored = StoredMesh::from_mesh(&mesh);
        // Rigid rotation in the rotor ring near the inner wall: u = omega x r there.
        let omega = mesh.zones[1].omega;
        for (zone, vals) in map.zones().iter().zip(&rec.tracking) {
            assert_eq!(zone.nodes.len(), vals.len());
            let angle = sol.zone_angles[stored
                .zone_names
                .iter()
                .position(|n| *n == zone.name)
                .unwrap()];
            for ((x, &kind), v) in zone.nodes.iter().zip(&zone.kind).zip(vals) {
                let r = x[0].hypot(x[1]);
                if kind == NODE_INTERFACE {
                    // Chord midpoints lie just inside the circle.
                    assert!(r < 0.15 && r > 0.15 * 0.99, "{r}");
                }
                if kind == NODE_BOUNDARY && r < 0.11 {
                    let p = rotate(*x, zone.centre, angle);
                    let expect = [-omega * p[1], omega * p[0]];
                    assert!((v[0] - expect[0]).abs() < 1e-9 && (v[1] - expect[1]).abs() < 1e-9);
                }
            }
        }
        // Interface nodes get the speed of the flow there: between the wall speeds.
        let u_wall = omega * 0.1;
        for vals in &rec.tracking {
            for v in vals {
                let speed = v[0].hypot(v[1]);
                assert!(speed <= u_wall * (1.0 + 1e-6), "{speed}");
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flow.h5");
        let mut summary = StepSummary::default();
        summary.push(&rec, &stored.cell_area);
        super::super::write_atomically(&path, "flow", "", |f| {
            write_mesh(f, &stored, map.zones())?;
            let steps = f.create_group("steps")?;
            write_step(&steps, &step_name(0), &rec, &stored, false)?;
            write_step_summaries(&steps, &summary)
        })
        .unwrap();
        let file = FlowFile::open(&path).unwrap();
        assert_eq!(file.mesh(), &stored);
        assert_eq!(file.tracking_zones(), map.zones());
        assert_eq!(file.step(0).unwrap(), rec);
        let t = file.tracking_step(0).unwrap();
        assert_eq!(t.values, rec.tracking);
        assert_eq!(t.zone_angles, sol.zone_angles);
        assert_eq!(file.cell_field(0, "stress").unwrap(), sol.stress);
        assert!(file.cell_field(1, "stress").is_err());
    }

    /// The fluid is the annulus between the cylinders, whatever the rotor angle.
    #[test]
    fn contains_is_the_annulus() {
        let (mesh, _) = couette();
        let stored = StoredMesh::from_mesh(&mesh);
        for angle in [0.0, 0.3, 2.0] {
            let a = [0.0, angle];
            assert!(!stored.contains([0.0, 0.0], &a));
            assert!(!stored.contains([0.05, 0.02], &a));
            assert!(stored.contains([0.12, 0.05], &a));
            assert!(stored.contains([-0.15, 0.01], &a));
            assert!(!stored.contains([0.25, 0.0], &a));
        }
    }

    #[test]
    fn xdmf_names_every_step_and_field() {
        let (mesh, _) = couette();
        let stored = StoredMesh::from_mesh(&mesh);
        let text = xdmf("flow.h5", &stored, &[0.0, 0.1], true);
        assert_eq!(text.matches("<Grid Name=\"step_").count(), 2);
        assert!(text.contains("flow.h5:/steps/000001/lambda"));
        assert!(text.contains("Precision=\"4\""));
    }
}
