// Compiled-model cache (see model_cache.hpp).
#include "dcmwalk/sim/model_cache.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace dcmwalk::sim {

namespace fs = std::filesystem;

namespace {

// Two 64-bit FNV-1a hashes with different offset bases: a 128-bit name, enough against accidental collisions of
// cache entries (the key is not adversarial).
struct Hash128 {
  std::uint64_t a = 0xcbf29ce484222325ULL, b = 0x84222325cbf29ce4ULL;
  void add(const std::string& s) {
    for (unsigned char c : s) {
      a = (a ^ c) * 0x100000001b3ULL;
      b = (b ^ c) * 0x100000001b3ULL;
    }
    a = (a ^ 0xff) * 0x100000001b3ULL;  // separator: ("ab","c") != ("a","bc")
    b = (b ^ 0xfe) * 0x100000001b3ULL;
  }
  std::string hex() const {
    static const char* d = "0123456789abcdef";
    std::string out;
    for (std::uint64_t v : {a, b})
      for (int k = 60; k >= 0; k -= 4) out += d[(v >> k) & 0xf];
    return out;
  }
};

// path, size, mtime of one asset file; false when it cannot be read (no cache then).
bool addFile(Hash128& h, const std::string& file, const std::string& dir) {
  if (file.empty()) return true;
  std::error_code ec;
  fs::path p(file);
  if (p.is_relative()) p = fs::path(dir) / p;
  const auto size = fs::file_size(p, ec);
  if (ec) return false;
  const auto mtime = fs::last_write_time(p, ec);
  if (ec) return false;
  h.add(p.string() + " " + std::to_string(size) + " " + std::to_string(mtime.time_since_epoch().count()));
  return true;
}

std::string str(const mjString* s) { return s ? std::string(mjs_getString(s)) : std::string(); }

// The key of the spec, or "" when an asset cannot be read.
std::string keyOf(mjSpec* s, const std::string& inputs) {
  Hash128 h;
  h.add("dcmwalk model cache v1");
  h.add(mj_versionString());
  h.add(inputs);
  const std::string base = str(s->modelfiledir);
  const std::string meshdir = (fs::path(base) / str(s->compiler.meshdir)).string();
  const std::string texdir = (fs::path(base) / str(s->compiler.texturedir)).string();
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_MESH); e; e = mjs_nextElement(s, e))
    if (!addFile(h, str(mjs_asMesh(e)->file), meshdir)) return "";
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_HFIELD); e; e = mjs_nextElement(s, e))
    if (!addFile(h, str(mjs_asHField(e)->file), meshdir)) return "";
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_SKIN); e; e = mjs_nextElement(s, e))
    if (!addFile(h, str(mjs_asSkin(e)->file), meshdir)) return "";
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_TEXTURE); e; e = mjs_nextElement(s, e))
    if (!addFile(h, str(mjs_asTexture(e)->file), texdir)) return "";
  return h.hex();
}

mjModel* readEntry(const fs::path& p) {
  std::error_code ec;
  const auto n = fs::file_size(p, ec);
  if (ec || n == 0) return nullptr;
  std::ifstream in(p, std::ios::binary);
  std::vector<char> buf(n);
  if (!in.read(buf.data(), static_cast<std::streamsize>(n))) return nullptr;  // one read (iCub: 12 MB, hulls)
  return mj_loadModelBuffer(buf.data(), static_cast<mjtSize>(n));
}

void prune(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".mjb") entries.emplace_back(e.last_write_time(ec), e.path());
  if (static_cast<int>(entries.size()) <= kMaxEntries) return;
  std::sort(entries.begin(), entries.end());
  for (std::size_t k = 0; k + kMaxEntries < entries.size(); ++k) fs::remove(entries[k].second, ec);
}

void writeEntry(const mjModel* m, const fs::path& dir, const fs::path& p) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const auto n = static_cast<std::size_t>(mj_sizeModel(m));
  std::vector<char> buf(n);
  mj_saveModel(m, nullptr, buf.data(), static_cast<mjtSize>(n));
  const fs::path tmp = p.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(buf.data(), static_cast<std::streamsize>(n));
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) fs::remove(tmp, ec);
  prune(dir);
}

}  // namespace

std::string modelCacheDir() {
  if (const char* v = std::getenv("DCMWALK_MODEL_CACHE")) {
    const std::string s(v);
    return s == "off" ? std::string() : s;
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "dcmwalk" / "mujoco").string();
  if (const char* home = std::getenv("HOME"); home && *home)
    return (fs::path(home) / ".cache" / "dcmwalk" / "mujoco").string();
  return "";
}

namespace {

mjModel* compileRefined(mjSpec* s, const SpecRefinement& refine) {
  mjModel* m = mj_compile(s, nullptr);
  if (!m || !refine.edit) return m;
  refine.edit(s, m);
  mjModel* edited = mj_compile(s, nullptr);
  if (edited && (!refine.keeps || refine.keeps(m, edited))) {
    mj_deleteModel(m);
    return edited;
  }
  if (edited) mj_deleteModel(edited);
  return m;
}

}  // namespace

mjModel* compileCached(mjSpec* s, const std::string& dir, const std::string& inputs, const SpecRefinement& refine) {
  if (dir.empty()) return compileRefined(s, refine);
  const std::string key = keyOf(s, inputs);
  if (key.empty()) return compileRefined(s, refine);
  const fs::path p = fs::path(dir) / (key + ".mjb");
  if (mjModel* m = readEntry(p)) {
    std::error_code ec;
    fs::last_write_time(p, fs::file_time_type::clock::now(), ec);  // most recently used
    return m;
  }
  mjModel* m = compileRefined(s, refine);
  if (m) writeEntry(m, dir, p);
  return m;
}

}  // namespace dcmwalk::sim
