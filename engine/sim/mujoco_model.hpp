#pragma once
// MuJoCo's model and data for an MJCF text, owned together (sim/ internal).

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace gs {

class MujocoModel {
 public:
  /// Compiles `xml` (an MJCF text; file names in it are looked up on disk relative to the
  /// working folder). Throws std::runtime_error with MuJoCo's message when it refuses it.
  explicit MujocoModel(const std::string& xml) {
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    const char* name = "gaitstudio-robot.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("MuJoCo's virtual file system refused the model text");
    }
    const int file = mj_findFileVFS(vfs.get(), name);
    std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[file]));
    char error[1000] = "";
    model_ = mj_loadXML(name, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (!model_) throw std::runtime_error(std::string("MuJoCo refused the model: ") + error);
    data_ = mj_makeData(model_);
    if (!data_) {
      mj_deleteModel(model_);
      throw std::runtime_error("MuJoCo could not allocate its data for the model");
    }
  }
  ~MujocoModel() {
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  const mjModel* model() const { return model_; }
  mjModel* mutableModel() { return model_; }
  mjData* data() { return data_; }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

}  // namespace gs
