// libFuzzer harness: a URDF (urdfdom + our conversion, meshes through assimp) placed in the desk's
// folder of a copy of the models, so its mesh references resolve to the real meshes.
#include "scene/model.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& dir = pg::fuzz::Scratch() / "models";
  static const auto scene = [&] {
    const auto p = dir / "urdf_fuzz.scene";
    const std::string text =
        "physics_hz 240\ncontrol_hz 30\n"
        "camera eye 1 1 1 target 0 0 0 up 0 0 1 fovy_deg 45 near 0.1 far 10\n"
        "body fuzz desk/fuzz.urdf fixed 0 0 0 0 0 0\n";
    pg::fuzz::WriteBytes(p, reinterpret_cast<const uint8_t*>(text.data()), text.size());
    return p;
  }();
  pg::fuzz::WriteBytes(dir / "desk" / "fuzz.urdf", data, size);
  // The scene has no robot: a URDF that loads completely ends in "no 'robot arm' line".
  pg::fuzz::Expect([&] { (void)pg::scene::LoadModel(scene.string()); });
  return 0;
}
