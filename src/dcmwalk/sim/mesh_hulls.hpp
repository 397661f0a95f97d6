// Meshes replaced by their convex hulls (sim.mesh_shapes = hulls; issue 13: the start-up of a walk).
//
// Why. The plant's meshes are visual, and the description's collision meshes only detect falls, by MuJoCo's narrow
// phase (mj_geomDistance), which collides a mesh as its convex hull. The compiled model of iCub v2.5 with its 39
// meshes as decoded is 51 MB (135k vertices, 273k faces and a bounding-volume hierarchy of 547k nodes over them),
// and reading it back from the model cache was about 60 ms of the 0.7 s demo walk command (perf).
//
// What. Each mesh of the spec that MuJoCo compiled with a convex hull becomes a mesh of the hull's vertices only,
// given in the mesh asset's own frame (scaled; MuJoCo re-centres a mesh on its volume's centroid and principal axes,
// mesh_pos and mesh_quat, so a compiled vertex v is the asset point mesh_pos + R(mesh_quat) v), with no faces: MuJoCo
// then makes the mesh the convex hull of its vertices. So every geom keeps its place, size and name, the convex shape
// the narrow phase sees is the same (up to the single-precision rounding of the vertices, about 1e-8 m), and only
// the look of the visual geoms changes (a video or a viewer needs sim.mesh_shapes = full). Masses are untouched when
// the description gives every body its inertia (a URDF does); the plant checks that no body's mass moves.
#pragma once

struct mjSpec_;
struct mjModel_;

namespace dcmwalk::sim {

/// Replaces, in `spec`, every mesh that `compiled` (the model `spec` compiled to) holds a convex hull of by that
/// hull's vertices, as above. Meshes without a hull (too few points) and meshes with a reference frame (refpos,
/// refquat) are kept as they are. Returns the number of meshes replaced.
int replaceMeshesByHulls(mjSpec_* spec, const mjModel_* compiled);

/// When mesh_hulls.cpp was built: part of the model cache's key, since its code edits the spec.
const char* meshHullsBuild();

}  // namespace dcmwalk::sim
