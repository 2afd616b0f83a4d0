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
  EXPECT_EQ(text.str(), with_contact_tables(text.str()))
      << "run: heapflow models --update docs/scene-format.md";
}

TEST(ContactDoc, AFileWithoutTheMarkersIsRefused) {
  EXPECT_THROW(with_contact_tables("# no tables here\n"), std::runtime_error);
}

} // namespace
} // namespace hf
