// As-built files (docs/asbuilt-format.md): any bytes give an AsBuilt or an
// InputError.
#include "fuzz_common.hpp"
#include "vantage/errors.hpp"
#include "vantage/layout/asbuilt.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    vantage::layout::ParseAsBuilt(vantage::fuzz::Text(data, size), "fuzz.yaml");
  } catch (const vantage::InputError&) {
  }
  return 0;
}
