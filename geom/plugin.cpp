#include "geom/plugin.h"

#include <dlfcn.h>

#include <filesystem>

namespace thrustspace::geom {

void* plugin_entry(const std::string& file, const char* entry, const void* anchor,
                   std::string& error) {
  std::vector<std::string> dirs;
#ifdef THRUSTSPACE_PLUGIN_DIRS
  for (const char* dir : {THRUSTSPACE_PLUGIN_DIRS}) dirs.push_back(dir);
#endif
  std::vector<std::filesystem::path> candidates;
  Dl_info self{};
  if (::dladdr(anchor, &self) != 0 && self.dli_fname != nullptr) {
    candidates.push_back(std::filesystem::path(self.dli_fname).parent_path() / file);
  }
  for (const std::string& dir : dirs) candidates.push_back(std::filesystem::path(dir) / file);
  for (const std::filesystem::path& path : candidates) {
    std::error_code ignored;
    if (!std::filesystem::exists(path, ignored)) continue;
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      error = "the plugin " + path.string() + " does not load: " + ::dlerror();
      return nullptr;
    }
    void* address = ::dlsym(handle, entry);
    if (address == nullptr) error = "the plugin " + path.string() + " has no " + entry;
    return address;
  }
  std::string looked;
  for (const std::filesystem::path& path : candidates) {
    looked += (looked.empty() ? "" : ", ") + path.string();
  }
  error = "the plugin " + file + " is missing (looked for " + looked + ")";
  return nullptr;
}

}  // namespace thrustspace::geom
