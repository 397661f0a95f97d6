// Meshes replaced by their convex hulls (see mesh_hulls.hpp).
#include "dcmwalk/sim/mesh_hulls.hpp"

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace dcmwalk::sim {

namespace {

bool hasReferenceFrame(const mjsMesh* mesh) {
  return mesh->refpos[0] != 0 || mesh->refpos[1] != 0 || mesh->refpos[2] != 0 || mesh->refquat[0] != 1 ||
         mesh->refquat[1] != 0 || mesh->refquat[2] != 0 || mesh->refquat[3] != 0;
}

// The hull's vertices of compiled mesh `id`, in the asset's scaled frame (x, y, z per vertex); empty: no hull.
std::vector<float> hullVertices(const mjModel* m, int id) {
  const int adr = m->mesh_graphadr[id];
  if (adr < 0) return {};
  const int* graph = m->mesh_graph + adr;  // numvert, numface, vert_edgeadr[numvert], vert_globalid[numvert], ...
  const int nv = graph[0];
  const int* globalid = graph + 2 + nv;
  const mjtNum* pos = m->mesh_pos + 3 * id;
  const mjtNum* quat = m->mesh_quat + 4 * id;
  std::vector<float> out;
  out.reserve(3 * static_cast<std::size_t>(nv));
  for (int k = 0; k < nv; ++k) {
    const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[id] + globalid[k]);
    mjtNum local[3] = {v[0], v[1], v[2]}, asset[3];
    mju_rotVecQuat(asset, local, quat);
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>(asset[c] + pos[c]));
  }
  return out;
}

}  // namespace

int replaceMeshesByHulls(mjSpec* s, const mjModel* m) {
  // A mesh decoded from a file keeps its decoded faces and normals in the compiler, so each hull is a new mesh of
  // the same name (geoms refer to meshes by name) and the old mesh is deleted.
  struct Hull {
    mjsElement* old;
    std::string name, material;
    mjtMeshInertia inertia;
    std::vector<float> vertices;
  };
  std::vector<Hull> hulls;
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_MESH); e; e = mjs_nextElement(s, e)) {
    const mjsMesh* mesh = mjs_asMesh(e);
    const std::string name = mjs_getString(mjs_getName(e));
    const int id = mj_name2id(m, mjOBJ_MESH, name.c_str());
    if (name.empty() || id < 0 || hasReferenceFrame(mesh)) continue;
    std::vector<float> v = hullVertices(m, id);
    if (v.size() < 12) continue;  // a hull has at least 4 vertices
    hulls.push_back({e, name, mjs_getString(mesh->material), mesh->inertia, std::move(v)});
  }
  for (Hull& h : hulls) {
    mjs_delete(s, h.old);
    mjsMesh* mesh = mjs_addMesh(s, nullptr);
    mjs_setName(mesh->element, h.name.c_str());
    mjs_setString(mesh->material, h.material.c_str());
    mesh->inertia = h.inertia;
    mjs_setFloat(mesh->uservert, h.vertices.data(), static_cast<int>(h.vertices.size()));
  }
  return static_cast<int>(hulls.size());
}

const char* meshHullsBuild() { return "mesh_hulls.cpp built " __DATE__ " " __TIME__; }

}  // namespace dcmwalk::sim
