#include "rendezvous/frontend/image.h"

namespace rendezvous::frontend {

CameraInfo TumFreiburg3Camera() {
  return CameraInfo::Pinhole(640, 480, 535.4, 539.2, 320.1, 247.6);
}

}  // namespace rendezvous::frontend
