// Recording index files (index.jsonl, docs/runtime.md): any bytes give a
// Recording or an InputError. The index is written to a folder of its own.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "fuzz_common.hpp"
#include "vantage/errors.hpp"
#include "vantage/runtime/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("vantage_fuzz_recording_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "index.jsonl", std::ios::binary | std::ios::trunc)
      << vantage::fuzz::Text(data, size);
  try {
    vantage::runtime::LoadRecording(dir.string());
  } catch (const vantage::InputError&) {
  }
  return 0;
}
