#include "real_data.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::bench::real {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  for (std::string w; s >> w;) out.push_back(w);
  return out;
}

double Number(const std::string& text, const std::string& source, int line,
              const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw ParseError(source, line, what + " '" + text + "' is not a finite number");
  }
  return v;
}

int Integer(const std::string& text, const std::string& source, int line, const std::string& what) {
  const double v = Number(text, source, line, what);
  if (v != std::floor(v) || std::abs(v) > 1e9) {
    throw ParseError(source, line, what + " '" + text + "' is not an integer");
  }
  return static_cast<int>(v);
}

bool Skip(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

}  // namespace

std::vector<association::Detection> ReadYoloBoxes(std::istream& in, const std::string& source,
                                                  int num_classes) {
  std::vector<association::Detection> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (Skip(line)) continue;
    const auto f = Split(line);
    if (f.size() != 6) {
      throw ParseError(source, n,
                       "expected 6 columns (class x y w h score), got " + std::to_string(f.size()));
    }
    association::Detection d;
    d.class_id = Integer(f[0], source, n, "class");
    if (d.class_id < 0 || d.class_id >= num_classes) {
      throw ParseError(source, n,
                       "class " + f[0] + " outside 0.." + std::to_string(num_classes - 1));
    }
    const double x = Number(f[1], source, n, "x"), y = Number(f[2], source, n, "y");
    const double w = Number(f[3], source, n, "w"), h = Number(f[4], source, n, "h");
    d.score = Number(f[5], source, n, "score");
    if (!(w > 0 && h > 0)) throw ParseError(source, n, "box size must be > 0");
    if (!(d.score >= 0 && d.score <= 1)) throw ParseError(source, n, "score outside [0, 1]");
    d.z = Eigen::Vector2d(x + (w - 1) / 2, y + (h - 1) / 2);
    d.box_size_px = Eigen::Vector2d(w, h);
    out.push_back(d);
  }
  return out;
}

std::vector<KittiLabel> ReadKittiLabels(std::istream& in, const std::string& source) {
  std::vector<KittiLabel> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (Skip(line)) continue;
    const auto f = Split(line);
    if (f.size() != 17) {
      throw ParseError(
          source, n,
          "expected 17 columns (frame track type ... ry), got " + std::to_string(f.size()));
    }
    KittiLabel l;
    l.frame = Integer(f[0], source, n, "frame");
    l.track = Integer(f[1], source, n, "track_id");
    l.type = f[2];
    l.truncated = Number(f[3], source, n, "truncated");
    l.occluded = Integer(f[4], source, n, "occluded");
    for (int i = 0; i < 4; ++i) l.box[i] = Number(f[6 + i], source, n, "box");
    for (int i = 0; i < 3; ++i) l.hwl[i] = Number(f[10 + i], source, n, "dimensions");
    for (int i = 0; i < 3; ++i) l.location[i] = Number(f[13 + i], source, n, "location");
    l.ry = Number(f[16], source, n, "rotation_y");
    out.push_back(l);
  }
  return out;
}

std::vector<KittiLabel> ReadKittiLabels(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open");
  return ReadKittiLabels(in, path);
}

Eigen::Vector3d LabelCentreWorld(const KittiLabel& label, const Trajectory& T_world_camera) {
  const Eigen::Vector3d centre = label.location - Eigen::Vector3d(0, label.hwl[0] / 2, 0);
  return T_world_camera.at(static_cast<size_t>(label.frame)).pose * centre;
}

std::set<int> StillTracks(const std::vector<KittiLabel>& labels, const Trajectory& T_world_camera,
                          const std::string& type, double max_deviation_m, int min_frames) {
  std::map<int, std::vector<Eigen::Vector3d>> centres;
  for (const KittiLabel& l : labels) {
    if (l.type != type || l.track < 0 || l.frame < 0 ||
        static_cast<size_t>(l.frame) >= T_world_camera.size()) {
      continue;
    }
    centres[l.track].push_back(LabelCentreWorld(l, T_world_camera));
  }
  std::set<int> still;
  for (const auto& [track, c] : centres) {
    if (static_cast<int>(c.size()) < min_frames) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : c) mean += p;
    mean /= static_cast<double>(c.size());
    double worst = 0.0;
    for (const auto& p : c) worst = std::max(worst, (p - mean).norm());
    if (worst <= max_deviation_m) still.insert(track);
  }
  return still;
}

PairwiseScores ScorePairs(const std::vector<int>& landmark, const std::vector<int>& track) {
  if (landmark.size() != track.size()) throw ValueError("ScorePairs: sizes differ");
  // Pairs from the contingency table: sum of n (n - 1) / 2 over its cells, rows and columns.
  std::map<std::pair<int, int>, double> cell;
  std::map<int, double> per_landmark, per_track;
  for (size_t i = 0; i < landmark.size(); ++i) {
    per_track[track[i]] += 1;
    if (landmark[i] < 0) continue;
    per_landmark[landmark[i]] += 1;
    cell[{landmark[i], track[i]}] += 1;
  }
  const auto pairs = [](double n) { return n * (n - 1) / 2; };
  PairwiseScores s;
  for (const auto& [k, n] : cell) s.correct_pairs += pairs(n);
  for (const auto& [k, n] : per_landmark) s.predicted_pairs += pairs(n);
  for (const auto& [k, n] : per_track) s.true_pairs += pairs(n);
  s.precision = s.predicted_pairs > 0 ? s.correct_pairs / s.predicted_pairs : 1.0;
  s.recall = s.true_pairs > 0 ? s.correct_pairs / s.true_pairs : 1.0;
  return s;
}

Stats Summarise(std::vector<double> v) {
  Stats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(n);
  const size_t rank = static_cast<size_t>(std::ceil(0.9 * static_cast<double>(n)));
  s.p90 = v[std::max<size_t>(rank, 1) - 1];
  s.max = v.back();
  return s;
}

std::string TopViewSvg(const std::string& title, const std::vector<Eigen::Vector3d>& trajectory,
                       const std::vector<TopViewPoint>& points,
                       const std::map<int, std::string>& class_names, int axis_u, int axis_v,
                       bool flip_v, double margin_m, int width_px) {
  static const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf",
                                   "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173"};
  std::map<int, std::string> colour;
  for (const auto& [id, name] : class_names) {
    // By class id, so a class has one colour in every plot.
    colour[id] =
        kPalette[static_cast<size_t>(std::abs(id)) % (sizeof(kPalette) / sizeof(kPalette[0]))];
  }
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  const auto grow = [&](const Eigen::Vector3d& p) {
    u0 = std::min(u0, p[axis_u]), u1 = std::max(u1, p[axis_u]);
    v0 = std::min(v0, p[axis_v]), v1 = std::max(v1, p[axis_v]);
  };
  for (const auto& p : trajectory) grow(p);
  if (trajectory.empty()) {
    for (const auto& p : points) grow(p.p);
  }
  if (u0 > u1) u0 = v0 = u1 = v1 = 0;
  u0 -= margin_m, v0 -= margin_m, u1 += margin_m, v1 += margin_m;
  const auto inside = [&](const Eigen::Vector3d& p) {
    return p[axis_u] >= u0 && p[axis_u] <= u1 && p[axis_v] >= v0 && p[axis_v] <= v1;
  };
  const auto outside = std::count_if(points.begin(), points.end(),
                                     [&](const TopViewPoint& p) { return !inside(p.p); });
  const double span = std::max({u1 - u0, v1 - v0, 1e-3});
  const double margin = 20, plot = width_px - 2 * margin, scale = plot / span;
  const double legend_h = 16.0 * static_cast<double>(class_names.size()) + 10;
  const double height = 40 + plot * (v1 - v0) / span + 2 * margin + legend_h;
  const auto X = [&](const Eigen::Vector3d& p) { return margin + (p[axis_u] - u0) * scale; };
  const auto Y = [&](const Eigen::Vector3d& p) {
    const double t = flip_v ? (p[axis_v] - v0) : (v1 - p[axis_v]);
    return 40 + margin + t * scale;
  };
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width_px << "' height='" << height
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n<text x='"
    << margin << "' y='20' font-size='14'>" << title << "</text>\n<text x='" << margin
    << "' y='34' fill='#555' font-size='11'>top view, axes "
    << "xyz"[axis_u] << " / "
    << "xyz"[axis_v] << ", grid 1 m, grey: camera path; " << outside << " point(s) beyond "
    << margin_m << " m not drawn</text>\n";
  for (double g = std::ceil(u0); g <= u1; g += 1.0) {
    const double x = margin + (g - u0) * scale;
    s << "<line x1='" << x << "' y1='" << 40 + margin << "' x2='" << x << "' y2='"
      << 40 + margin + (v1 - v0) * scale << "' stroke='#eee'/>\n";
  }
  for (double g = std::ceil(v0); g <= v1; g += 1.0) {
    const double y = 40 + margin + (flip_v ? g - v0 : v1 - g) * scale;
    s << "<line x1='" << margin << "' y1='" << y << "' x2='" << margin + (u1 - u0) * scale
      << "' y2='" << y << "' stroke='#eee'/>\n";
  }
  if (!trajectory.empty()) {
    s << "<polyline fill='none' stroke='#888' stroke-width='1.5' points='";
    for (const auto& p : trajectory) s << X(p) << "," << Y(p) << " ";
    s << "'/>\n";
  }
  for (const auto& p : points) {
    if (!inside(p.p)) continue;
    const auto c = colour.find(p.class_id);
    s << "<circle cx='" << X(p.p) << "' cy='" << Y(p.p) << "' r='4' fill='"
      << (c == colour.end() ? "#000" : c->second) << "' stroke='black' stroke-width='0.5'/>\n";
  }
  double ly = 40 + 2 * margin + (v1 - v0) * scale;
  for (const auto& [id, name] : class_names) {
    s << "<circle cx='" << margin + 5 << "' cy='" << ly << "' r='4' fill='" << colour[id]
      << "'/><text x='" << margin + 14 << "' y='" << ly + 4 << "'>" << name << "</text>\n";
    ly += 16;
  }
  s << "</svg>\n";
  return s.str();
}

void ExtractTarGz(const std::string& archive, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const auto quote = [](const std::string& p) {
    std::string q = "'";
    for (char c : p) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string command = "tar -xzf " + quote(archive) + " -C " + quote(dir);
  if (std::system(command.c_str()) != 0) throw IoError(archive + ": tar failed: " + command);
}

}  // namespace rendezvous::bench::real
