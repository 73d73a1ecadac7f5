// Layout files (docs/layout-format.md): any bytes give a Layout or an InputError.
#include "fuzz_common.hpp"
#include "vantage/errors.hpp"
#include "vantage/layout/layout_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const vantage::layout::Layout layout =
        vantage::layout::FromJson(vantage::fuzz::Text(data, size), "fuzz.json");
    // What was read writes and reads back.
    vantage::layout::FromJson(vantage::layout::ToJson(layout), "again.json");
  } catch (const vantage::InputError&) {
  }
  return 0;
}
