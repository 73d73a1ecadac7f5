#pragma once
// The resource policy (docs/resources.md): every input whose size the program
// derives from its numbers (ROI points, candidate poses, face elements, rail
// length, simulated time, recording length, nesting depth, file size) is
// estimated before anything is allocated and refused, as a vantage::InputError
// naming the field and the limit, when the estimate exceeds its share of one
// memory budget. The budget is process-wide: the CLI sets it from
// `--memory-limit` (the planner's budget, the same number); the default is
// DefaultMemoryBudgetBytes().
//
// Limits that are not memory (threads, nesting, coordinates) are fixed below.

#include <cstddef>
#include <string>

namespace vantage {

// Half the physical RAM, and at most half the address-space or data-segment
// limit (ulimit -v / -d) when one is set; 4 GiB when neither is known.
size_t DefaultMemoryBudgetBytes();

// The process's budget: the last SetMemoryBudgetBytes, else the default.
// 0 = no limit.
size_t MemoryBudgetBytes();
void SetMemoryBudgetBytes(size_t bytes);

// How many elements of `bytes_each` the budget holds (SIZE_MAX without a limit).
size_t BudgetCount(size_t bytes_each);

// "1.5 GiB", "512 MiB", "800 kiB", "12 B".
std::string FormatBytes(double bytes);

// Worker threads any option may ask for (0 = all cores); more only costs
// stacks and makes TBB fail.
inline constexpr int kMaxThreads = 256;

// Nesting depth of YAML and JSON input files (the formats need fewer than 10).
inline constexpr int kMaxNestingDepth = 64;

// |coordinate| of any position in a scene, m (a building is well below 10 km).
inline constexpr double kMaxCoordinateM = 1e4;

// Memory of one ROI grid point while it is sampled, sorted and packed, and in
// the per-point state of a plan (coordinates, indices, counters), bytes.
inline constexpr size_t kRoiPointBytes = 128;

// Per-element state of a face plan besides the candidates' sets (required and
// covered bits, counters, the selection's row state), bytes.
inline constexpr size_t kFaceElementBytes = 32;

// Characters of an id (camera, rail): it is printed on drawings and sheets.
inline constexpr size_t kMaxIdLength = 128;

// Input files (scene, layout, as-built, person script, recording index) are read
// whole: at most this share of the budget, and never more than 1 GiB.
size_t MaxInputFileBytes();

}  // namespace vantage
