#include "rendezvous/eval/loop_closure_truth.h"

#include <fstream>
#include <regex>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {

LoopClosureTruth ReadLoopClosureTruth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open");
  static const std::regex element(
      R"(\s*<(inlier|outlier)_lc_indices>\s*([0-9]+)\s*</(inlier|outlier)_lc_indices>\s*)");
  static const std::regex frame(R"(\s*(<\?xml.*\?>|<struct>|</struct>)?\s*)");
  LoopClosureTruth truth;
  std::string text;
  int line = 0;
  bool opened = false;
  while (std::getline(in, text)) {
    ++line;
    std::smatch m;
    if (std::regex_match(text, m, element)) {
      if (!opened) throw ParseError(path, line, "element before <struct>");
      if (m[1] != m[3]) throw ParseError(path, line, "mismatched closing tag");
      size_t edge = 0;
      try {
        edge = std::stoul(m[2]);
      } catch (const std::exception&) {
        throw ParseError(path, line, "edge number out of range");
      }
      if (edge == 0) throw ParseError(path, line, "edge numbers are 1-based");
      if (truth.inliers.count(edge) || truth.outliers.count(edge)) {
        throw ParseError(path, line, "edge " + std::to_string(edge) + " listed twice");
      }
      (m[1] == "inlier" ? truth.inliers : truth.outliers).insert(edge);
    } else if (std::regex_match(text, m, frame)) {
      if (text.find("<struct>") != std::string::npos) opened = true;
    } else {
      throw ParseError(path, line,
                       "expected <inlier_lc_indices>N</inlier_lc_indices> or "
                       "<outlier_lc_indices>N</outlier_lc_indices>");
    }
  }
  if (truth.inliers.empty() && truth.outliers.empty()) {
    throw ParseError(path, line, "no loop closures listed");
  }
  return truth;
}

RejectionScore ScoreRejection(const LoopClosureTruth& truth, const std::vector<bool>& rejected) {
  RejectionScore s;
  s.inliers = truth.inliers.size();
  s.outliers = truth.outliers.size();
  auto kept = [&](size_t edge) {
    if (edge > rejected.size()) {
      throw ValueError("ground truth names edge " + std::to_string(edge) + " but the graph has " +
                       std::to_string(rejected.size()) + " edges");
    }
    return !rejected[edge - 1];
  };
  for (size_t e : truth.inliers) s.kept_inliers += kept(e);
  for (size_t e : truth.outliers) s.kept_outliers += kept(e);
  const size_t k = s.kept_inliers + s.kept_outliers;
  s.precision = k ? double(s.kept_inliers) / k : 1.0;
  s.recall = s.inliers ? double(s.kept_inliers) / s.inliers : 1.0;
  return s;
}

}  // namespace rendezvous::eval
