// examples/mujoco/mujoco_models.hpp - compiling MJCF models (from memory or from a file) into a
// shared, read-only mjModel. mj_loadXML takes a global lock, so every model is loaded once.
#pragma once

#include "mujoco_errors.hpp"

#include <kspin/core/error.hpp>

#include <mujoco/mujoco.h>

#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

namespace kspin_mujoco {

using Model = std::shared_ptr<const mjModel>;

namespace detail {
inline Model own_model(mjModel* model) {
  return Model(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}
inline std::string trimmed(const char* text) {
  std::string s(text);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
inline std::mutex& load_mutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace detail

// Compiles MJCF text from memory through MuJoCo's virtual file system (2.2: an empty VFS file
// filled in place). `name` is the file name messages show. Malformed XML or a model MuJoCo
// refuses raises std::invalid_argument with MuJoCo's message.
inline Model load_model_xml(std::string_view xml, const std::string& name) {
  install_handlers();
  kspin::detail::require(!xml.empty(), name, "the model text is empty");
  auto vfs = std::make_unique<mjVFS>();  // 2 MB: on the heap
  mj_defaultVFS(vfs.get());
  char error[1000] = "";
  mjModel* model = nullptr;
  {
    std::lock_guard guard(detail::load_mutex());
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0)
      kspin::detail::fail(name, "MuJoCo's virtual file system refused the model text");
    const int index = mj_findFileVFS(vfs.get(), name.c_str());
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    model = mj_loadXML(name.c_str(), vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
  }
  if (model == nullptr) kspin::detail::fail(name, "MuJoCo cannot load the model: ", detail::trimmed(error));
  return detail::own_model(model);
}

// Loads an MJCF file (its includes and meshes relative to it). A missing file raises
// std::runtime_error (kspin-mujoco exits with 1, as for any file it cannot open); a model MuJoCo
// refuses, std::invalid_argument (bad input: exit 2).
inline Model load_model_file(const std::string& path) {
  install_handlers();
  std::error_code ignored;
  if (!std::filesystem::is_regular_file(path, ignored)) kspin::detail::fail_io(path, "no such model file");
  char error[1000] = "";
  mjModel* model = nullptr;
  {
    std::lock_guard guard(detail::load_mutex());
    model = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  }
  if (model == nullptr) kspin::detail::fail(path, "MuJoCo cannot load the model: ", detail::trimmed(error));
  return detail::own_model(model);
}

}  // namespace kspin_mujoco
