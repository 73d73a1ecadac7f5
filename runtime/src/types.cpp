#include "vantage/runtime/types.hpp"

namespace vantage::runtime {

std::string_view ToString(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kPerson:
      return "person";
    case ObjectKind::kQuadrotor:
      return "quadrotor";
  }
  return "unknown";
}

std::string_view ToString(TrackState state) {
  switch (state) {
    case TrackState::kTentative:
      return "tentative";
    case TrackState::kConfirmed:
      return "confirmed";
    case TrackState::kDeleted:
      return "deleted";
  }
  return "unknown";
}

}  // namespace vantage::runtime
