// docs/scene-format.md's contact tables are what the models declare
// (scene/ContactDoc.hpp): adding a model and not the docs fails here.
#include "scene/ContactDoc.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace hf {
namespace {

TEST(ContactDoc, SceneFormatHoldsTheTablesTheDeclarationsGive) {
  const std::string path = std::string(HEAPFLOW_SOURCE_DIR) + "/docs/scene-format.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  // The first line that differs, rather than the whole file.
  std::istringstream have(text.str()), want(with_contact_tables(text.str()));
  std::string a, b;
  for (int line = 1; std::getline(want, b); ++line) {
    const bool more = static_cast<bool>(std::getline(have, a));
    ASSERT_TRUE(more && a == b) << "docs/scene-format.md:" << line << " is\n  " << a
                                << "\nthe declarations give\n  " << b
                                << "\nrun: heapflow models --update docs/scene-format.md";
  }
  EXPECT_FALSE(std::getline(have, a)) << "docs/scene-format.md is longer than expected";
}

TEST(ContactDoc, AFileWithoutTheMarkersIsRefused) {
  EXPECT_THROW(with_contact_tables("# no tables here\n"), std::runtime_error);
}

} // namespace
} // namespace hf
