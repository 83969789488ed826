#include "rendezvous/interfaces/trajectory_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/so3.h"
#include "text_records.h"

namespace rendezvous {
namespace {

constexpr double kUnitTolerance = 1e-3;  // quaternion norm and KITTI orthonormality

using text::Where;

// Calls `fn(text, where)` for every line that is not blank or a '#' comment.
template <typename Fn>
void ForEachDataLine(std::istream& in, const std::string& source, Fn fn) {
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();  // files written on Windows
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    fn(text, Where{source, line});
  }
}

std::vector<std::string> SplitWhitespace(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> tokens;
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> tokens;
  std::istringstream in(text);
  for (std::string token; std::getline(in, token, ',');) {
    const auto b = token.find_first_not_of(" \t");
    const auto e = token.find_last_not_of(" \t");
    tokens.push_back(b == std::string::npos ? "" : token.substr(b, e - b + 1));
  }
  return tokens;
}

void CheckColumns(const std::vector<std::string>& tokens, std::size_t expected,
                  const std::string& layout, const Where& where) {
  if (tokens.size() != expected) {
    where.Fail("expected " + std::to_string(expected) + " columns (" + layout + "), got " +
               std::to_string(tokens.size()));
  }
}

// Column numbers in messages are 1-based, as in the file.
double ParseNumber(const std::string& token, std::size_t column, const Where& where) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (token.empty() || end != begin + token.size()) {
    where.Fail("column " + std::to_string(column) + " is not a number: '" + token + "'");
  }
  if (!std::isfinite(value)) {  // nan, inf, or overflow to inf
    where.Fail("column " + std::to_string(column) + " is not finite: '" + token + "'");
  }
  return value;
}

// Parses tokens[first, first + n) as numbers.
std::vector<double> ParseNumbers(const std::vector<std::string>& tokens, std::size_t first,
                                 std::size_t n, const Where& where) {
  std::vector<double> values(n);
  for (std::size_t k = 0; k < n; ++k) {
    values[k] = ParseNumber(tokens[first + k], first + k + 1, where);
  }
  return values;
}

Eigen::Matrix3d CheckedQuaternion(double qw, double qx, double qy, double qz, const Where& where) {
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  const double norm = q.norm();
  if (std::abs(1.0 - norm) > kUnitTolerance) {
    std::ostringstream reason;
    reason << "quaternion norm " << norm << " is not 1 (tolerance " << kUnitTolerance << ")";
    where.Fail(reason.str());
  }
  return q.normalized().toRotationMatrix();
}

std::ifstream OpenForReading(const std::string& path) {
  // A folder opens as a stream but reads as empty; say so instead of returning no poses.
  if (std::filesystem::is_directory(path)) throw IoError("is a folder, not a file: " + path);
  std::ifstream in(path);
  if (!in) throw IoError("cannot open trajectory file for reading: " + path);
  return in;
}

std::ofstream OpenForWriting(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot open trajectory file for writing: " + path);
  return out;
}

void CheckWritten(const std::ostream& out, const std::string& path) {
  if (!out) throw IoError("failed writing trajectory file: " + path);
}

// Enough digits for doubles to survive a write/read round trip, restoring the caller's
// precision afterwards.
class RoundTripPrecision {
 public:
  explicit RoundTripPrecision(std::ostream& out)
      : out_(out), saved_(out.precision(std::numeric_limits<double>::max_digits10)) {}
  ~RoundTripPrecision() { out_.precision(saved_); }

 private:
  std::ostream& out_;
  std::streamsize saved_;
};

}  // namespace

// ---- TUM ----

Trajectory ReadTum(std::istream& in, const std::string& source) {
  Trajectory trajectory;
  ForEachDataLine(in, source, [&](const std::string& text, const Where& where) {
    const auto tokens = SplitWhitespace(text);
    CheckColumns(tokens, 8, "t tx ty tz qx qy qz qw", where);
    const auto v = ParseNumbers(tokens, 0, 8, where);
    const Eigen::Matrix3d R = CheckedQuaternion(v[7], v[4], v[5], v[6], where);
    trajectory.push_back({v[0], Pose3(R, Eigen::Vector3d(v[1], v[2], v[3]))});
  });
  return trajectory;
}

Trajectory ReadTum(const std::string& path) {
  auto in = OpenForReading(path);
  return ReadTum(in, path);
}

void WriteTum(std::ostream& out, const Trajectory& trajectory) {
  const RoundTripPrecision precision(out);
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const auto& p : trajectory) {
    const Eigen::Quaterniond q = p.pose.Quaternion();
    out << p.stamp << ' ' << p.pose.t.x() << ' ' << p.pose.t.y() << ' ' << p.pose.t.z() << ' '
        << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
}

void WriteTum(const std::string& path, const Trajectory& trajectory) {
  auto out = OpenForWriting(path);
  WriteTum(out, trajectory);
  CheckWritten(out, path);
}

// ---- KITTI ----

Trajectory ReadKitti(std::istream& in, const std::string& source) {
  Trajectory trajectory;
  ForEachDataLine(in, source, [&](const std::string& text, const Where& where) {
    const auto tokens = SplitWhitespace(text);
    CheckColumns(tokens, 12, "3x4 matrix [R t], row-major", where);
    const auto v = ParseNumbers(tokens, 0, 12, where);
    Eigen::Matrix3d R;
    R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    const double error = so3::OrthonormalityError(R);
    if (error > kUnitTolerance) {
      std::ostringstream reason;
      reason << "rotation is not orthonormal (error " << error << ", tolerance " << kUnitTolerance
             << ")";
      where.Fail(reason.str());
    }
    // The files print 9 digits or fewer: project so that Pose3 holds a true rotation.
    trajectory.push_back({static_cast<double>(trajectory.size()),
                          Pose3(so3::Project(R), Eigen::Vector3d(v[3], v[7], v[11]))});
  });
  return trajectory;
}

std::vector<double> ReadStamps(std::istream& in, const std::string& source) {
  std::vector<double> stamps;
  ForEachDataLine(in, source, [&](const std::string& text, const Where& where) {
    const auto tokens = SplitWhitespace(text);
    CheckColumns(tokens, 1, "time in seconds", where);
    stamps.push_back(ParseNumber(tokens[0], 1, where));
  });
  return stamps;
}

Trajectory ReadKitti(const std::string& path, const std::string& times_path) {
  auto in = OpenForReading(path);
  Trajectory trajectory = ReadKitti(in, path);
  if (times_path.empty()) return trajectory;

  auto times_in = OpenForReading(times_path);
  const std::vector<double> stamps = ReadStamps(times_in, times_path);
  if (stamps.size() != trajectory.size()) {
    // Blank and comment lines are skipped, so report the count rather than guess a line.
    throw ParseError(times_path, static_cast<int>(stamps.size()),
                     "has " + std::to_string(stamps.size()) + " stamps but " + path + " has " +
                         std::to_string(trajectory.size()) + " poses");
  }
  for (std::size_t k = 0; k < stamps.size(); ++k) trajectory[k].stamp = stamps[k];
  return trajectory;
}

void WriteKitti(std::ostream& out, const Trajectory& trajectory) {
  const RoundTripPrecision precision(out);
  for (const auto& p : trajectory) {
    const Eigen::Matrix3d& R = p.pose.R;
    const Eigen::Vector3d& t = p.pose.t;
    for (int r = 0; r < 3; ++r) {
      out << R(r, 0) << ' ' << R(r, 1) << ' ' << R(r, 2) << ' ' << t(r) << (r < 2 ? ' ' : '\n');
    }
  }
}

void WriteKitti(const std::string& path, const Trajectory& trajectory) {
  auto out = OpenForWriting(path);
  WriteKitti(out, trajectory);
  CheckWritten(out, path);
}

// ---- g2o vertices ----

Trajectory ReadG2oVertices(std::istream& in, const std::string& source) {
  std::map<unsigned long long, Pose3> by_id;  // ordered by id
  ForEachDataLine(in, source, [&](const std::string& text, const Where& where) {
    const auto tokens = SplitWhitespace(text);
    if (tokens.empty()) return;  // only exotic whitespace such as \f
    const std::string& tag = tokens[0];
    const bool se3 = tag == "VERTEX_SE3:QUAT";
    if (!se3 && tag != "VERTEX_SE2") return;
    CheckColumns(tokens, se3 ? 9 : 5,
                 se3 ? "VERTEX_SE3:QUAT id x y z qx qy qz qw" : "VERTEX_SE2 id x y theta", where);
    // Ids are unsigned 64-bit: GTSAM symbols use the top byte.
    char* end = nullptr;
    errno = 0;
    const unsigned long long id = std::strtoull(tokens[1].c_str(), &end, 10);
    if (tokens[1][0] == '-' || *end != '\0' || errno == ERANGE) {
      where.Fail("vertex id is not a non-negative integer: '" + tokens[1] + "'");
    }
    const auto v = ParseNumbers(tokens, 2, tokens.size() - 2, where);
    const Pose3 pose = se3 ? Pose3(CheckedQuaternion(v[6], v[3], v[4], v[5], where),
                                   Eigen::Vector3d(v[0], v[1], v[2]))
                           : Pose3::FromPlanar(v[0], v[1], v[2]);
    if (!by_id.emplace(id, pose).second) where.Fail("duplicate vertex id " + tokens[1]);
  });
  Trajectory trajectory;
  trajectory.reserve(by_id.size());
  for (const auto& [id, pose] : by_id) {
    trajectory.push_back({static_cast<double>(trajectory.size()), pose});
  }
  return trajectory;
}

Trajectory ReadG2oVertices(const std::string& path) {
  auto in = OpenForReading(path);
  return ReadG2oVertices(in, path);
}

void WriteG2oVertices(std::ostream& out, const Trajectory& trajectory) {
  const RoundTripPrecision precision(out);
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Pose3& T = trajectory[k].pose;
    const Eigen::Quaterniond q = T.Quaternion();
    out << "VERTEX_SE3:QUAT " << k << ' ' << T.t.x() << ' ' << T.t.y() << ' ' << T.t.z() << ' '
        << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
}

void WriteG2oVertices(const std::string& path, const Trajectory& trajectory) {
  auto out = OpenForWriting(path);
  WriteG2oVertices(out, trajectory);
  CheckWritten(out, path);
}

// ---- EuRoC ASL csv ----

Trajectory ReadEurocCsv(std::istream& in, const std::string& source) {
  Trajectory trajectory;
  ForEachDataLine(in, source, [&](const std::string& text, const Where& where) {
    const auto tokens = SplitCommas(text);
    if (tokens.size() < 8) {
      where.Fail("expected at least 8 columns (timestamp[ns], px, py, pz, qw, qx, qy, qz), got " +
                 std::to_string(tokens.size()));
    }
    char* end = nullptr;
    errno = 0;
    const long long ns = std::strtoll(tokens[0].c_str(), &end, 10);
    if (tokens[0].empty() || *end != '\0' || errno == ERANGE || ns < 0) {
      where.Fail("column 1 is not a timestamp in nanoseconds: '" + tokens[0] + "'");
    }
    const auto v = ParseNumbers(tokens, 1, 7, where);
    const Eigen::Matrix3d R = CheckedQuaternion(v[3], v[4], v[5], v[6], where);
    // ns since 1970 exceed 2^53: convert whole seconds and the remainder separately.
    const double stamp = static_cast<double>(ns / 1000000000) + (ns % 1000000000) * 1e-9;
    trajectory.push_back({stamp, Pose3(R, Eigen::Vector3d(v[0], v[1], v[2]))});
  });
  return trajectory;
}

Trajectory ReadEurocCsv(const std::string& path) {
  auto in = OpenForReading(path);
  return ReadEurocCsv(in, path);
}

}  // namespace rendezvous
