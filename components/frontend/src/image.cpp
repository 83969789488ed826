#include <cmath>

#include "rendezvous/frontend/image.h"

namespace rendezvous::frontend {

bool CameraIntrinsics::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(fx > 0 && std::isfinite(fx))) return fail("fx must be > 0");
  if (!(fy > 0 && std::isfinite(fy))) return fail("fy must be > 0");
  if (!std::isfinite(cx)) return fail("cx must be finite");
  if (!std::isfinite(cy)) return fail("cy must be finite");
  return true;
}

}  // namespace rendezvous::frontend
