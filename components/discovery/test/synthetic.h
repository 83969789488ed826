// Synthetic test clouds: a table with boxes on it, as unorganised surface samples or as an
// organised top-down height image.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "rendezvous/discovery/cloud.h"

namespace rendezvous::discovery::test {

struct Box {
  Eigen::Vector3f min, max;
};

/// Surface points of an axis-aligned box (all six faces) at `pitch` spacing.
inline std::vector<Eigen::Vector3f> BoxSurface(const Box& b, float pitch) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Vector3f size = b.max - b.min;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (float s = 0; s <= size[u] + 1e-6f; s += pitch) {
      for (float t = 0; t <= size[v] + 1e-6f; t += pitch) {
        for (float side : {b.min[axis], b.max[axis]}) {
          Eigen::Vector3f p;
          p[axis] = side;
          p[u] = b.min[u] + s;
          p[v] = b.min[v] + t;
          out.push_back(p);
        }
      }
    }
  }
  return out;
}

/// Unorganised scene, sensor frame (camera at the origin looking down +z at a table z = 1):
/// the table is a 1 m square at 5 mm, boxes stand on it (their z runs from 1 - height to 1).
inline Cloud TableWithBoxes(const std::vector<Box>& boxes,
                            std::vector<size_t>* box_begin = nullptr) {
  std::vector<Eigen::Vector3f> pts;
  for (float x = -0.5f; x <= 0.5f; x += 0.005f) {
    for (float y = -0.5f; y <= 0.5f; y += 0.005f) pts.emplace_back(x, y, 1.f);
  }
  for (const Box& b : boxes) {
    if (box_begin) box_begin->push_back(pts.size());
    for (const auto& p : BoxSurface(b, 0.004f)) pts.push_back(p);
  }
  if (box_begin) box_begin->push_back(pts.size());
  return MakeCloud(std::move(pts));
}

/// Organised top-down height image (pitch 2.5 mm, 240 x 240): the table at z = 1 m, each box a
/// raised square (x0, y0, side, height) seen from above; `nan_every` > 0 blanks every k-th pixel.
struct Square {
  float x0, y0, side, height;
};
inline Cloud HeightImage(const std::vector<Square>& squares, int nan_every = 0) {
  Cloud c;
  c.width = 240;
  c.height = 240;
  const float pitch = 0.0025f;
  for (uint32_t r = 0; r < c.height; ++r) {
    for (uint32_t col = 0; col < c.width; ++col) {
      const float x = (col - 120.f) * pitch, y = (r - 120.f) * pitch;
      float z = 1.f;
      for (const Square& s : squares) {
        if (x >= s.x0 && x < s.x0 + s.side && y >= s.y0 && y < s.y0 + s.side) z = 1.f - s.height;
      }
      c.points.emplace_back(x, y, z);
      if (nan_every > 0 && c.points.size() % nan_every == 0) c.points.back().setConstant(NAN);
    }
  }
  return c;
}

}  // namespace rendezvous::discovery::test
