// The per-point integer files (convert --labels, SCAN.gt.txt): what is written reads back, and a
// bad line is a format error that names it.
#include "c2c/io/labels_file.h"

#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "test_util.h"

namespace c2c::io {
namespace {

TEST(LabelsFile, ReadsBackWhatItWrote) {
  test::TempDir dir;
  const std::vector<int> labels = {0, 3, -1, 2147483647, -2147483647 - 1};
  write_labels(dir / "l.txt", labels);
  EXPECT_EQ(read_labels(dir / "l.txt"), labels);
  test::write_file(dir / "gt.txt", "# face group\n0 4\r\n\n1\t5  \n-1 -1\n");
  EXPECT_EQ(read_labels(dir / "gt.txt", 0), (std::vector<int>{0, 1, -1}));
  EXPECT_EQ(read_labels(dir / "gt.txt", 1), (std::vector<int>{4, 5, -1}));
}

TEST(LabelsFile, BadLinesAreNamed) {
  test::TempDir dir;
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"1\n2\nx\n", "line 3: column 1 is not an integer"},
           {"1\n2.5\n", "line 2: column 1 is not an integer"},
           {"1\n99999999999\n", "line 2: column 1: the integer is out of range"},
           {"1 2\n3\n", "line 2: expected an integer in column 2"},
           {"1 nan\n", "line 1: column 2 is not an integer"}}) {
    test::write_file(dir / "bad.txt", text);
    try {
      read_labels(dir / "bad.txt", message.find("column 2") != std::string::npos ? 1 : 0);
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kFormat);
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_labels(dir / "absent.txt"), Error);
}

}  // namespace
}  // namespace c2c::io
