// The grasp-type names at the boundary: comma-separated lists as the command line and the Python
// module take them.

#include "taxonomy/grasp_type.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace trigrasp::taxonomy {
namespace {

TEST(GraspTypeListTest, ParsesNamesInOrder) {
  EXPECT_TRUE(ParseGraspTypeList("").empty());
  EXPECT_EQ(ParseGraspTypeList("spherical"), std::vector<GraspType>{GraspType::kSpherical});
  EXPECT_EQ(ParseGraspTypeList("palm_supported_pinch,pinch"),
            (std::vector<GraspType>{GraspType::kPalmSupportedPinch, GraspType::kPinch}));
  // A trailing comma ends the list.
  EXPECT_EQ(ParseGraspTypeList("pinch,"), std::vector<GraspType>{GraspType::kPinch});
}

TEST(GraspTypeListTest, UnknownNameIsNamedWithTheKnownOnes) {
  for (const std::string list : {"grab", "pinch,,spherical", ",pinch", "Pinch"}) {
    SCOPED_TRACE(list);
    try {
      ParseGraspTypeList(list);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("unknown grasp type '", 0), 0u) << what;
      EXPECT_NE(what.find("(pinch, thumb_supported_pinch, spherical, palm_supported_pinch)"),
                std::string::npos)
          << what;
    }
  }
}

}  // namespace
}  // namespace trigrasp::taxonomy
