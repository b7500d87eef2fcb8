// footing::core is mostly headers; this file gives the library an object so that every
// header is compiled at least once with the project's warnings.
#include "footing/core/clock.hpp"
#include "footing/core/counters.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/core/error.hpp"
#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/core/point_cloud.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/core/terrain_palette.hpp"
