// PCD reading and writing: formats, order and NaNs kept, errors that name the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "rendezvous/discovery/cloud.h"
#include "rendezvous/interfaces/errors.h"
#include "rendezvous/test_support/temp_dir.h"
#include "synthetic.h"

namespace rendezvous::discovery {
namespace {

using PcdIo = ::rendezvous::TempDirTest;

const char* kAsciiHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb label\nSIZE 4 4 4 4 4\nTYPE F F F F U\n"
    "COUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n";

TEST_F(PcdIo, ReadsAsciiWithColourAndLabels) {
  const std::string path =
      Write("a.pcd", std::string(kAsciiHeader) + "1 2 3 0 7\nnan nan nan 0 0\n-1 0.5 2 0 42\n");
  const Cloud c = ReadPcd(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.width, 3u);
  EXPECT_EQ(c.height, 1u);
  EXPECT_FALSE(c.IsOrganized());
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_TRUE(std::isnan(c.points[1].x()));
  EXPECT_EQ(c.labels, (std::vector<uint32_t>{7, 0, 42}));
  EXPECT_EQ(c.rgba.size(), 3u);
  EXPECT_EQ(c.NumValid(), 2u);
}

TEST_F(PcdIo, RoundTripKeepsOrderShapeNansAndWritesLabels) {
  Cloud c = test::HeightImage({{-0.1f, -0.1f, 0.1f, 0.05f}}, 5);
  c.rgba.assign(c.size(), 0xff112233u);
  std::vector<uint32_t> labels(c.size());
  for (size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<uint32_t>(i % 11);
  WriteLabelledPcd(Path("out.pcd"), c, labels);
  const Cloud back = ReadPcd(Path("out.pcd"));
  EXPECT_EQ(back.width, c.width);
  EXPECT_EQ(back.height, c.height);
  ASSERT_EQ(back.size(), c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    if (c.points[i].allFinite()) {
      ASSERT_EQ(back.points[i], c.points[i]) << i;
    } else {
      ASSERT_FALSE(back.points[i].allFinite()) << i;
    }
  }
  EXPECT_EQ(back.labels, labels);
  EXPECT_EQ(back.rgba, c.rgba);
}

TEST_F(PcdIo, WritesAndReadsAnEmptyCloud) {
  WriteLabelledPcd(Path("empty.pcd"), MakeCloud({}), {});
  EXPECT_TRUE(ReadPcd(Path("empty.pcd")).empty());
}

TEST_F(PcdIo, MissingFileThrowsIoErrorNamingIt) {
  try {
    ReadPcd(Path("missing.pcd"));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pcd"), std::string::npos);
  }
}

TEST_F(PcdIo, FolderThrowsIoError) { EXPECT_THROW(ReadPcd(dir_.string()), IoError); }

TEST_F(PcdIo, MalformedHeaderThrowsParseErrorWithLine) {
  const std::string path = Write("bad.pcd",
                                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\n"
                                 "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  try {
    ReadPcd(path);
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 8);
    EXPECT_NE(e.reason().find("SIZE"), std::string::npos);
  }
}

TEST_F(PcdIo, UnknownKeywordAndMissingXyzAreParseErrors) {
  EXPECT_THROW(ReadPcd(Write("k.pcd", "VERSION 0.7\nBOGUS 1\n")), ParseError);
  EXPECT_THROW(ReadPcd(Write("x.pcd",
                             "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\n"
                             "DATA ascii\n1 2 3\n")),
               ParseError);
  EXPECT_THROW(ReadPcd(Write("e.pcd", "")), ParseError);
  EXPECT_THROW(ReadPcd(Write("t.txt", "hello world\n")), ParseError);
}

TEST_F(PcdIo, TruncatedBinaryDataIsAParseError) {
  Cloud c = test::HeightImage({});
  WriteLabelledPcd(Path("full.pcd"), c, std::vector<uint32_t>(c.size(), 0));
  std::ifstream in(Path("full.pcd"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = Write("cut.pcd", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadPcd(path), ParseError);
}

class PcdHeader : public PcdIo {
 protected:
  // "LINE: REASON" of the ParseError that reading `text` as a PCD file throws ("" if it reads).
  std::string ErrorOf(const std::string& text) const {
    try {
      ReadPcd(Write("fuzz.pcd", text));
    } catch (const ParseError& e) {
      return std::to_string(e.line()) + ": " + e.reason();
    }
    return "";
  }
};

// Found by fuzzing (test/fuzz/regressions/pcd/bad_count_repeated_size.regression): a non-numeric
// COUNT and a second SIZE line passed the header check and PCL's reader then read out of bounds.
TEST_F(PcdHeader, HeaderValuesAreCheckedBeforePclReadsTheData) {
  const std::string xyz = "FIELDS x y z\n";
  const std::string tail = "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n";
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 4\nTYPE F F F\nCOUNT DS x y\n" + tail),
            "4: COUNT expects an integer in [0, 4294967295], got 'DS'");
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 4\nSIZE 1 1 1\nTYPE F F F\n" + tail), "3: SIZE given twice");
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 3\nTYPE F F F\n" + tail),
            "2: SIZE values must be 1, 2, 4 or 8, got '3'");
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 4\nTYPE F F X\n" + tail),
            "3: TYPE values must be F, I or U, got 'X'");
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 2\nTYPE F F F\n" + tail),
            "6: field 'z': TYPE F with SIZE 2 is not a PCD type");
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1\n" + tail),
            "4: COUNT values must be >= 1");
  EXPECT_EQ(ErrorOf(std::string("VERSION .7\0\n", 12) + xyz + tail), "1: NUL byte in the header");
  EXPECT_EQ(ErrorOf(xyz + "SIZE 4 4 4\nTYPE F F F\nPOINTS 1\n" + tail), "");
}

// Found by fuzzing (test/fuzz/regressions/pcd/binary_data_starts_with_fields.regression): PCL's
// header parser re-read binary data starting with "FIELDS" as a header line and then crashed.
TEST_F(PcdHeader, DataSectionThatLooksLikeAHeaderLineIsRefused) {
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\n";
  EXPECT_EQ(ErrorOf(head + "DATA binary\nFIELDS\xff\xff" + std::string(4, 'a')),
            "6: the data section starts like a header line (FIELDS), PCL would read it as one");
  EXPECT_EQ(ErrorOf(head + "DATA ascii\n\n# 1 2 3\n"),
            "6: the data section starts like a header line (#), PCL would read it as one");
  EXPECT_EQ(ErrorOf(head + "POINTS 1\nDATA ascii\n\n1 2 3\n"), "");
}

// Found by fuzzing (test/fuzz/regressions/pcd/ascii_short_row.regression): PCL's ascii reader
// crashed on a row with fewer values than the fields.
TEST_F(PcdHeader, AsciiRowsMustHaveEveryValue) {
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  EXPECT_EQ(ErrorOf(head + "WIDTH 2\nHEIGHT 1\nDATA ascii\n\n1 2 3\n1 0 \n"),
            "10: point 1 has 2 values, FIELDS and COUNT give 3");
  EXPECT_EQ(ErrorOf(head + "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3 4\n"),
            "8: point 0 has 4 values, FIELDS and COUNT give 3");
  EXPECT_EQ(ErrorOf(head + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n\n4 5 6\n"), "");
}

// Found by fuzzing (test/fuzz/regressions/pcd/carriage_return_lines_before_header.regression): PCL
// ends the header at a line of only "\r" or spaces and then crashed on the field-less cloud.
TEST_F(PcdHeader, WhitespaceOnlyHeaderLineIsRefused) {
  const std::string rest =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_EQ(ErrorOf("\n\r\n" + rest),
            "2: a header line of only spaces or a carriage return (PCL would end the header "
            "there)");
  EXPECT_EQ(ErrorOf("VERSION .7\n  \n" + rest),
            "2: a header line of only spaces or a carriage return (PCL would end the header "
            "there)");
  EXPECT_EQ(ErrorOf("\nVERSION .7\r\n" + rest), "");
}

// Huge WIDTH * HEIGHT in a small file: an error before any allocation, never an overflow.
TEST_F(PcdHeader, DimensionsMustFitTheDataSection) {
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  EXPECT_EQ(ErrorOf(head + "WIDTH 9223372036854775807\nHEIGHT 2\nDATA ascii\n"),
            "4: WIDTH expects an integer in [0, 4294967295], got '9223372036854775807'");
  EXPECT_EQ(
      ErrorOf(head + "WIDTH 4294967295\nHEIGHT 4294967295\nDATA binary\n" + std::string(24, '\0')),
      "6: WIDTH * HEIGHT = 18446744065119617025 points do not fit in 24 bytes of binary data");
  EXPECT_EQ(ErrorOf(head + "WIDTH 3\nHEIGHT 1\nDATA binary\n" + std::string(24, '\0')),
            "6: WIDTH * HEIGHT = 3 points do not fit in 24 bytes of binary data");
  EXPECT_EQ(ErrorOf(head + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" + std::string(24, '\0')),
            "");
  EXPECT_EQ(ErrorOf(head + "WIDTH 4000\nHEIGHT 1\nDATA ascii\n1 2 3\n"),
            "6: WIDTH * HEIGHT = 4000 points do not fit in 6 bytes of ascii data");
}

}  // namespace
}  // namespace rendezvous::discovery
