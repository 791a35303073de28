// Regression inputs of issue 9 for the DeepCAD and Fusion 360 JSON importers (core/data/
// import_cad_json.h); see test_regress_issue9.cpp for the other readers and why this is apart.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/common/atomic_file.h"
#include "core/data/import_cad_json.h"

using namespace prismcad;

namespace {

const std::string kDir = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/regress_issue9/";

struct Case {
  CadJsonFormat format;
  const char* file;
  const char* needle;  ///< part of the expected error message
};

const Case kCases[] = {
    {CadJsonFormat::DeepCad, "import_empty_object.json", "missing key '(root).entities'"},
};

}  // namespace

TEST(RegressIssue9Import, EveryFindingNowGivesACleanError) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.file);
    Expected<std::string> text = read_file_bytes(kDir + c.file);
    ASSERT_TRUE(text) << text.error().message;
    Expected<CadSequence> r = parse_cad_json(*text, c.format, kDir + c.file);
    ASSERT_FALSE(r) << c.file << " was accepted";
    EXPECT_NE(r.error().message.find(c.file), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.needle), std::string::npos) << r.error().message;
  }
}
