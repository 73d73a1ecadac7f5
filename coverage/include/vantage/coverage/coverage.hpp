#pragma once
// Umbrella header of the coverage module.

#include "vantage/coverage/bitset.hpp"
#include "vantage/coverage/engine.hpp"
#include "vantage/coverage/face.hpp"
#include "vantage/coverage/fov.hpp"
#include "vantage/coverage/ray_caster.hpp"
#include "vantage/coverage/report.hpp"
#include "vantage/coverage/roi.hpp"
#include "vantage/coverage/volume.hpp"
