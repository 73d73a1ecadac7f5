// Scene files (docs/scene-format.md): any bytes give a Scene or an InputError.
#include "fuzz_common.hpp"
#include "vantage/errors.hpp"
#include "vantage/geometry/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    // No base dir with files in it: mesh and OctoMap references fail cleanly.
    vantage::geometry::ParseScene(vantage::fuzz::Text(data, size), "fuzz.yaml",
                                  "/nonexistent");
  } catch (const vantage::InputError&) {
  }
  return 0;
}
