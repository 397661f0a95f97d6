// Compiled-model cache of the plant (issue 13: where a `dcmwalk walk` spends its time besides the loop).
//
// Why. mj_compile of a robot with its meshes decodes every mesh file and builds its bounding-volume hierarchy and
// convex hull. Measured for iCub v2.5 (39 meshes, `/usr/bin/time dcmwalk sim --stand 0.01`, CPU time): 0.6 s with
// the meshes against 0.1 s with sim.load_meshes=false, while a walk of 2 m at 0.2 m/s costs about 0.5 s of CPU in
// its loop. With the cache (a hit; 5 runs, idle machine): `sim --stand 0.01` 0.60 -> 0.15-0.17 s CPU; the demo walk
// (`dcmwalk walk --no-figures`, 17.4 s simulated, 3 runs each) 1.11-1.13 -> 0.65-0.66 s CPU, 1.13 -> 0.67-0.68 s
// wall: 15x -> 26x real time for the whole command (5 more runs later: 0.68-0.74 s wall, median of all 8 24.9x).
//
// What. compileCached(spec) returns mj_compile(spec) the first time and, after that, the model saved then
// (mj_saveModel), read back: an MJB file holds every array of mjModel, so the two are the same model and the physics
// is bit-identical (tested: test_model_cache.cpp). The file is named by a 128-bit hash of
//   - the caller's `inputs`: everything that made the spec (the plant: the description's text, every field of the
//     robot file and of SimParams, and the build of plant.cpp, whose code edits the spec; MuJoCo writes a spec as
//     MJCF only once compiled, so the spec itself cannot be the key),
//   - MuJoCo's version string,
//   - path, size and modification time of every file the spec reads (meshes, height fields, textures, skins);
// a changed description, robot file, sim parameter, asset, plant build or MuJoCo version is a new entry. Entries are
// written to a temporary name and renamed (concurrent runs see a whole file or none); a hit refreshes the file's time
// and the directory keeps the `kMaxEntries` most recently used. The cache never makes a run fail: an unreadable,
// unwritable or corrupt entry means compiling as without it.
//
// Where. sim.model_cache (config, on by default) and the environment variable DCMWALK_MODEL_CACHE: a directory,
// or "off". Default directory $XDG_CACHE_HOME/dcmwalk/mujoco, else $HOME/.cache/dcmwalk/mujoco (no HOME: off).
#pragma once

#include <functional>
#include <string>

struct mjSpec_;
struct mjModel_;

namespace dcmwalk::sim {

inline constexpr int kMaxEntries = 8;

/// The cache directory in force ("" when the cache is off): DCMWALK_MODEL_CACHE, else the XDG default above.
std::string modelCacheDir();

/// An edit of a spec made from the model it compiled to (for example, meshes replaced by their compiled convex
/// hulls), and what the edit must keep: `keeps(before, after)` false means the edited model is dropped and the
/// model before the edit is used.
struct SpecRefinement {
  std::function<void(mjSpec_*, const mjModel_*)> edit;
  std::function<bool(const mjModel_*, const mjModel_*)> keeps;
};

/// mj_compile(spec) through the cache in `dir` ("" = no cache); `inputs` as above. Returns nullptr when the spec
/// does not compile (the caller reads mjs_getError), as mj_compile does. The caller owns the model (mj_deleteModel).
/// With a `refine` (its `edit` set), the model is that of the spec compiled, edited from that model and compiled
/// again (on a hit, neither compile runs); `inputs` must then tell the refinement apart.
mjModel_* compileCached(mjSpec_* spec, const std::string& dir, const std::string& inputs,
                        const SpecRefinement& refine = {});

}  // namespace dcmwalk::sim
