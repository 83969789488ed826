#include "rendezvous/eval/loop_closure_truth.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous::eval {
namespace {

std::string WriteTruthFile(const std::string& name, const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rendezvous_" + name + ".xml")).string();
  std::ofstream(path) << text;
  return path;
}

TEST(LoopClosureTruth, ReadsInliersAndOutliers) {
  const std::string path =
      WriteTruthFile("truth_ok",
                     "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<struct>\n"
                     "    <inlier_lc_indices>4</inlier_lc_indices>\n"
                     "    <outlier_lc_indices>5</outlier_lc_indices>\n"
                     "    <inlier_lc_indices>6</inlier_lc_indices>\n</struct>\n");
  const LoopClosureTruth t = ReadLoopClosureTruth(path);
  EXPECT_EQ(t.inliers, (std::set<size_t>{4, 6}));
  EXPECT_EQ(t.outliers, (std::set<size_t>{5}));
}

void ExpectTruthError(const std::string& name, const std::string& text, const std::string& what) {
  const std::string path = WriteTruthFile(name, text);
  try {
    ReadLoopClosureTruth(path);
    FAIL() << "no error for " << name;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(LoopClosureTruth, MalformedInputNamesFileAndLine) {
  ExpectTruthError("truth_bad_number", "<struct>\n<inlier_lc_indices>x4</inlier_lc_indices>\n",
                   "truth_bad_number.xml:2: expected");
  ExpectTruthError("truth_twice",
                   "<struct>\n<inlier_lc_indices>4</inlier_lc_indices>\n"
                   "<outlier_lc_indices>4</outlier_lc_indices>\n",
                   "truth_twice.xml:3: edge 4 listed twice");
  ExpectTruthError("truth_zero", "<struct>\n<inlier_lc_indices>0</inlier_lc_indices>\n",
                   "truth_zero.xml:2: edge numbers are 1-based");
  ExpectTruthError("truth_tags", "<struct>\n<inlier_lc_indices>3</outlier_lc_indices>\n",
                   "truth_tags.xml:2: mismatched closing tag");
  ExpectTruthError("truth_empty", "<struct>\n</struct>\n", "no loop closures listed");
  ExpectTruthError("truth_no_struct", "<inlier_lc_indices>3</inlier_lc_indices>\n",
                   "truth_no_struct.xml:1: element before <struct>");
}

TEST(LoopClosureTruth, MissingFileIsAnIoError) {
  EXPECT_THROW(ReadLoopClosureTruth("/nonexistent/gt_info.xml"), IoError);
}

TEST(LoopClosureTruth, ScoresPrecisionAndRecall) {
  LoopClosureTruth t;
  t.inliers = {2, 3, 4, 5};
  t.outliers = {6, 7};
  // Edge 1 is odometry; reject inlier 5 and outlier 6, keep outlier 7.
  const std::vector<bool> rejected{false, false, false, false, true, true, false};
  const RejectionScore s = ScoreRejection(t, rejected);
  EXPECT_EQ(s.kept_inliers, 3u);
  EXPECT_EQ(s.kept_outliers, 1u);
  EXPECT_DOUBLE_EQ(s.precision, 0.75);
  EXPECT_DOUBLE_EQ(s.recall, 0.75);
  EXPECT_THROW(ScoreRejection(t, std::vector<bool>(3, false)), ValueError);
}

}  // namespace
}  // namespace rendezvous::eval
