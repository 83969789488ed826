// PCD reading and writing. The header is checked here first (so that errors name a line);
// PCL's reader then decodes the data section (ascii, binary, LZF binary_compressed).
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/objects/cloud.h"

namespace rendezvous::objects {
namespace {

struct Header {
  std::vector<std::string> fields;
  long width = -1;
  long height = -1;
  long points = -1;
  int data_line = 0;
};

// WIDTH and HEIGHT are uint32 in PCL; larger values would overflow its point counts.
constexpr long kMaxPcdDimension = 4294967295L;
// binary_compressed is LZF: one 3-byte back reference repeats at most 264 bytes, so a data
// section expands at most ~88 times. A larger claimed cloud is corrupt (and a huge allocation).
constexpr uint64_t kMaxLzfExpansion = 100;

std::vector<std::string> Tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

long ParseCount(const std::string& path, int line, const std::string& key, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < 0 || errno == ERANGE || n > kMaxPcdDimension) {
    throw ParseError(path, line,
                     key + " expects an integer in [0, " + std::to_string(kMaxPcdDimension) +
                         "], got '" + v + "'");
  }
  return n;
}

// Checks the text header up to DATA, and that the data section can hold WIDTH * HEIGHT points;
// the data section itself is left to PCL, which must never see a header it would misread (it
// drops fields with a bad COUNT and then indexes past its field list).
Header CheckHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open PCD file");
  Header h;
  std::vector<long> sizes, counts;
  std::vector<std::string> types;
  std::set<std::string> seen;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find('\0') != std::string::npos) throw ParseError(path, n, "NUL byte in the header");
    const auto tok = Tokens(line);
    if (tok.empty() && !line.empty()) {
      throw ParseError(path, n,
                       "a header line of only spaces or a carriage return (PCL would end the "
                       "header there)");
    }
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string& key = tok[0];
    const auto args = std::vector<std::string>(tok.begin() + 1, tok.end());
    if (!seen.insert(key).second) throw ParseError(path, n, key + " given twice");
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      h.fields = args;
    } else if (key == "SIZE") {
      for (const auto& a : args) {
        sizes.push_back(ParseCount(path, n, key, a));
        if (sizes.back() != 1 && sizes.back() != 2 && sizes.back() != 4 && sizes.back() != 8) {
          throw ParseError(path, n, "SIZE values must be 1, 2, 4 or 8, got '" + a + "'");
        }
      }
    } else if (key == "TYPE") {
      for (const auto& a : args) {
        if (a != "F" && a != "I" && a != "U") {
          throw ParseError(path, n, "TYPE values must be F, I or U, got '" + a + "'");
        }
        types.push_back(a);
      }
    } else if (key == "COUNT") {
      for (const auto& a : args) {
        counts.push_back(ParseCount(path, n, key, a));
        if (counts.back() < 1) throw ParseError(path, n, "COUNT values must be >= 1");
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (args.size() != 1) throw ParseError(path, n, key + " expects one value");
      const long v = ParseCount(path, n, key, args[0]);
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
    } else if (key == "DATA") {
      if (args.size() != 1 ||
          (args[0] != "ascii" && args[0] != "binary" && args[0] != "binary_compressed")) {
        throw ParseError(path, n, "DATA must be ascii, binary or binary_compressed");
      }
      if (h.fields.empty()) throw ParseError(path, n, "no FIELDS line before DATA");
      if (sizes.size() != h.fields.size() || types.size() != h.fields.size() ||
          (!counts.empty() && counts.size() != h.fields.size())) {
        throw ParseError(path, n, "FIELDS, SIZE, TYPE and COUNT have different lengths");
      }
      uint64_t point_step = 0;
      for (size_t i = 0; i < h.fields.size(); ++i) {
        const bool ok = types[i] == "F" ? (sizes[i] == 4 || sizes[i] == 8) : sizes[i] != 8;
        if (!ok) {
          throw ParseError(path, n,
                           "field '" + h.fields[i] + "': TYPE " + types[i] + " with SIZE " +
                               std::to_string(sizes[i]) + " is not a PCD type");
        }
        point_step += static_cast<uint64_t>(sizes[i]) * (counts.empty() ? 1 : counts[i]);
      }
      if (h.width < 0 || h.height < 0) throw ParseError(path, n, "WIDTH or HEIGHT missing");
      // Both are at most 2^32 - 1: the product fits in 64 bits.
      const uint64_t num_points = static_cast<uint64_t>(h.width) * static_cast<uint64_t>(h.height);
      if (h.points >= 0 && static_cast<uint64_t>(h.points) != num_points) {
        throw ParseError(path, n, "POINTS differs from WIDTH * HEIGHT");
      }
      for (const char* axis : {"x", "y", "z"}) {
        if (std::find(h.fields.begin(), h.fields.end(), axis) == h.fields.end()) {
          throw ParseError(path, n, std::string("no '") + axis + "' field");
        }
      }
      // What the data section can hold: binary point_step bytes a point, ascii at least two
      // characters a value, compressed at most kMaxLzfExpansion times its size.
      const std::streamoff data_start = in.tellg();
      std::error_code ec;
      const uintmax_t file_size = std::filesystem::file_size(path, ec);
      const uint64_t data_bytes =
          ec || data_start < 0 || file_size < static_cast<uintmax_t>(data_start)
              ? 0
              : static_cast<uint64_t>(file_size - static_cast<uintmax_t>(data_start));
      const uint64_t values = h.fields.size();
      const bool fits =
          args[0] == "binary"  ? num_points <= data_bytes / std::max<uint64_t>(point_step, 1)
          : args[0] == "ascii" ? num_points <= data_bytes / (2 * values)
                               : num_points * point_step <= kMaxLzfExpansion * data_bytes;
      if (!fits) {
        throw ParseError(path, n,
                         "WIDTH * HEIGHT = " + std::to_string(num_points) +
                             " points do not fit in " + std::to_string(data_bytes) + " bytes of " +
                             args[0] + " data");
      }
      // PCL's header parser goes on after DATA while lines are empty or start like a header
      // line, and re-reads FIELDS, WIDTH, ... from the data (then reads past its buffers).
      std::string next;
      int next_line = n;
      bool have_next = false;
      while (std::getline(in, next)) {
        ++next_line;
        if (!next.empty() && next != "\r") {
          have_next = true;
          break;
        }
      }
      const auto next_tokens = Tokens(next);
      if (!next_tokens.empty()) {
        const std::string& first = next_tokens[0];
        for (const char* k : {"#", "VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH",
                              "HEIGHT", "VIEWPOINT", "POINTS", "DATA"}) {
          if (first.compare(0, std::strlen(k), k) == 0) {
            throw ParseError(path, n,
                             std::string("the data section starts like a header line (") + k +
                                 "), PCL would read it as one");
          }
        }
      }
      // PCL's ascii reader indexes a row's values without checking their number: every row
      // must have exactly the values FIELDS and COUNT give (blank lines are skipped).
      if (args[0] == "ascii") {
        size_t row_values = 0;
        for (size_t i = 0; i < h.fields.size(); ++i) row_values += counts.empty() ? 1 : counts[i];
        uint64_t rows = 0;
        for (bool have = have_next; have && rows < num_points;
             have = static_cast<bool>(std::getline(in, next)), ++next_line) {
          if (next.empty() || next == "\r") continue;
          const size_t got = Tokens(next).size();
          if (got != row_values) {
            throw ParseError(path, next_line,
                             "point " + std::to_string(rows) + " has " + std::to_string(got) +
                                 " values, FIELDS and COUNT give " + std::to_string(row_values));
          }
          ++rows;
        }
      }
      h.data_line = n;
      return h;
    } else {
      throw ParseError(path, n, "unknown header keyword '" + key + "'");
    }
  }
  if (n == 0) throw ParseError(path, 1, "empty file, not a PCD file");
  throw ParseError(path, n, "no DATA line (not a PCD file?)");
}

const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& c, const std::string& name) {
  for (const auto& f : c.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// One scalar of any PCD type, as double (labels fit exactly up to 2^53).
double ReadScalar(const uint8_t* p, uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8: {
      uint8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::INT16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default:
      return std::nan("");
  }
}

}  // namespace

size_t Cloud::NumValid() const {
  size_t n = 0;
  for (const auto& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

Cloud MakeCloud(std::vector<Eigen::Vector3f> points) {
  Cloud c;
  c.width = static_cast<uint32_t>(points.size());
  c.height = points.empty() ? 0 : 1;
  c.points = std::move(points);
  return c;
}

Cloud ReadPcd(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw IoError(path + ": is a folder, not a PCD file");
  const Header header = CheckHeader(path);
  pcl::PCLPointCloud2 raw;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  int rc = -1;
  try {
    rc = reader.read(path, raw, origin, orientation, version);
  } catch (const std::exception& e) {
    throw ParseError(path, header.data_line, std::string("data section unreadable: ") + e.what());
  }
  if (rc < 0)
    throw ParseError(path, header.data_line, "data section unreadable (truncated or corrupt)");
  const size_t n = static_cast<size_t>(raw.width) * raw.height;
  if (raw.data.size() < n * raw.point_step) {
    throw ParseError(path, header.data_line, "data section shorter than WIDTH * HEIGHT points");
  }
  Cloud cloud;
  cloud.width = raw.width;
  cloud.height = n == 0 ? 0 : raw.height;
  const pcl::PCLPointField* fx = FindField(raw, "x");
  const pcl::PCLPointField* fy = FindField(raw, "y");
  const pcl::PCLPointField* fz = FindField(raw, "z");
  const pcl::PCLPointField* fl = FindField(raw, "label");
  const pcl::PCLPointField* fc = FindField(raw, "rgba");
  if (!fc) fc = FindField(raw, "rgb");
  if (!fx || !fy || !fz) throw ParseError(path, header.data_line, "x, y or z field missing");
  if (fc && pcl::getFieldSize(fc->datatype) != 4) fc = nullptr;  // colours are 4 packed bytes
  cloud.points.resize(n);
  if (fl) cloud.labels.resize(n);
  if (fc) cloud.rgba.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = raw.data.data() + i * raw.point_step;
    cloud.points[i] = Eigen::Vector3f(static_cast<float>(ReadScalar(p + fx->offset, fx->datatype)),
                                      static_cast<float>(ReadScalar(p + fy->offset, fy->datatype)),
                                      static_cast<float>(ReadScalar(p + fz->offset, fz->datatype)));
    if (!cloud.points[i].allFinite()) {
      cloud.points[i].setConstant(std::numeric_limits<float>::quiet_NaN());
    }
    if (fl) {
      const double v = ReadScalar(p + fl->offset, fl->datatype);
      cloud.labels[i] = std::isfinite(v) && v >= 0 ? static_cast<uint32_t>(v) : 0u;
    }
    if (fc) std::memcpy(&cloud.rgba[i], p + fc->offset, 4);
  }
  return cloud;
}

void WriteLabelledPcd(const std::string& path, const Cloud& cloud,
                      const std::vector<uint32_t>& labels) {
  if (labels.size() != cloud.size()) {
    throw ProblemError(path + ": " + std::to_string(labels.size()) + " labels for " +
                       std::to_string(cloud.size()) + " points");
  }
  Cloud labelled = cloud;
  labelled.labels = labels;
  WritePcd(path, labelled);
}

void WritePcd(const std::string& path, const Cloud& cloud) {
  const bool labelled = cloud.labels.size() == cloud.size() && !cloud.empty();
  const bool colour = cloud.rgba.size() == cloud.size() && !cloud.empty();
  pcl::PCLPointCloud2 raw;
  raw.height = cloud.empty() ? 0 : cloud.height;
  raw.width = cloud.width;
  if (!cloud.empty() && static_cast<size_t>(raw.width) * raw.height != cloud.size()) {
    raw.width = static_cast<uint32_t>(cloud.size());  // inconsistent shape: write unorganised
    raw.height = 1;
  }
  auto add_field = [&raw](const char* name, uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = raw.point_step;
    f.datatype = type;
    f.count = 1;
    raw.fields.push_back(f);
    raw.point_step += 4;
  };
  add_field("x", pcl::PCLPointField::FLOAT32);
  add_field("y", pcl::PCLPointField::FLOAT32);
  add_field("z", pcl::PCLPointField::FLOAT32);
  if (colour) add_field("rgba", pcl::PCLPointField::UINT32);
  if (labelled) add_field("label", pcl::PCLPointField::UINT32);
  raw.row_step = raw.point_step * raw.width;
  raw.is_dense = cloud.NumValid() == cloud.size();
  raw.data.resize(cloud.size() * raw.point_step);
  for (size_t i = 0; i < cloud.size(); ++i) {
    uint8_t* p = raw.data.data() + i * raw.point_step;
    std::memcpy(p, cloud.points[i].data(), 12);
    size_t off = 12;
    if (colour) {
      std::memcpy(p + off, &cloud.rgba[i], 4);
      off += 4;
    }
    if (labelled) std::memcpy(p + off, &cloud.labels[i], 4);
  }
  pcl::PCDWriter writer;
  int rc = -1;
  try {
    // PCL refuses to compress an empty cloud; an empty cloud is written uncompressed.
    rc = cloud.empty() ? writer.writeASCII(path, raw) : writer.writeBinaryCompressed(path, raw);
  } catch (const std::exception& e) {
    throw IoError(path + ": cannot write PCD file: " + e.what());
  }
  if (rc < 0) throw IoError(path + ": cannot write PCD file");
}

}  // namespace rendezvous::objects
