// Person scripts (docs/runtime.md): any bytes give a spec or an InputError, and
// an accepted script can be built and sampled (finite duration).
#include <cmath>
#include <cstdlib>

#include "fuzz_common.hpp"
#include "vantage/errors.hpp"
#include "vantage/runtime/person_script.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const vantage::runtime::PersonScriptSpec spec =
        vantage::runtime::ParsePersonScript(vantage::fuzz::Text(data, size), "fuzz.yaml");
    const vantage::runtime::PersonScript script(spec);
    const double d = script.duration_s();
    if (!(d >= 0.0 && d <= vantage::runtime::MaxScriptDurationS())) std::abort();
    script.StateAt(0.5 * d);
  } catch (const vantage::InputError&) {
  }
  return 0;
}
