// libFuzzer: arbitrary text into the motion-capture pose line parser. A line either parses to
// finite values inside the documented ranges — which printed back (%.17g) parse to the same
// values — or is rejected with a message; nothing else (no crash, no exception).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "pushgrasp/link/pose_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace link = pushgrasp::link;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  const auto fix = link::parsePoseLine(text, error);
  if (!fix) return 0;
  const bool in_range = std::isfinite(fix->x) && std::isfinite(fix->y) && std::isfinite(fix->theta) &&
                        std::abs(fix->x) <= link::kPoseMaxAbsPosition_m && std::abs(fix->y) <= link::kPoseMaxAbsPosition_m &&
                        std::abs(fix->theta) <= link::kPoseMaxAbsTheta_rad && fix->age_s >= 0.0 &&
                        fix->age_s * 1000.0 <= link::kPoseMaxAge_ms * (1.0 + 1e-12);
  if (!in_range || !error.empty()) std::abort();
  char line[256];
  std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g", fix->x, fix->y, fix->theta, fix->age_s * 1000.0);
  std::string again_error;
  const auto again = link::parsePoseLine(line, again_error);
  if (!again || again->x != fix->x || again->y != fix->y || again->theta != fix->theta ||
      std::abs(again->age_s - fix->age_s) > 1e-12 * (1.0 + fix->age_s))
    std::abort();
  return 0;
}
