// The PDS SHADR reader (data/gravity/README.md): layout, and refusal of malformed files.
#include <gtest/gtest.h>

#include <sstream>

#include "gravity/sha_model.hpp"

namespace dss::gravity {
namespace {

const char* kDegree2 =
    " 0.1000E+04, 0.5000E+04, 0.1E-03,    2,    2,    1, 0.0, 0.0\n"
    "    1,    0, 0.0, 0.0, 0.0, 0.0\n"
    "    1,    1, 0.0, 0.0, 0.0, 0.0\n"
    "    2,    0,-0.1E-02, 0.0, 0.1E-08, 0.0\n"
    "    2,    1, 0.2E-05, 0.3E-05, 0.1E-08, 0.2E-08\n"
    "    2,    2, 0.4E-04,-0.5E-04, 0.3E-08, 0.4E-08\n";

TEST(ShaModel, ReadsHeaderAndCoefficientsIntoGeographicLibLayout) {
  std::istringstream in(kDegree2);
  ShaModel m;
  std::string error;
  ASSERT_TRUE(parse_sha(in, m, error)) << error;
  EXPECT_DOUBLE_EQ(m.radius_m, 1e6);
  EXPECT_DOUBLE_EQ(m.gm_m3_s2, 5e12);
  EXPECT_EQ(m.degree, 2);
  ASSERT_EQ(m.c.size(), 6u);  // (N + 1)(N + 2) / 2
  ASSERT_EQ(m.s.size(), 3u);  // N (N + 1) / 2
  EXPECT_EQ(m.c[0], 1.0);     // C00
  EXPECT_DOUBLE_EQ(m.c[m.index_c(2, 0)], -1e-3);
  EXPECT_DOUBLE_EQ(m.c[m.index_c(2, 2)], 4e-5);
  EXPECT_DOUBLE_EQ(m.s[m.index_s(2, 1)], 3e-6);
  EXPECT_DOUBLE_EQ(m.s[m.index_s(2, 2)], -5e-5);
  EXPECT_DOUBLE_EQ(m.sigma_s[m.index_s(2, 2)], 4e-9);
  EXPECT_DOUBLE_EQ(m.degree_variance(2), 1e-6 + 4e-12 + 9e-12 + 16e-10 + 25e-10);
}

TEST(ShaModel, RefusesMissingDuplicateAndUnnormalizedInput) {
  std::string missing(kDegree2);
  missing.erase(missing.find("    2,    1"), std::string(kDegree2).find("    2,    2") - std::string(kDegree2).find("    2,    1"));
  std::string duplicate = std::string(kDegree2) + "    2,    2, 0.0, 0.0, 0.0, 0.0\n";
  std::string schmidt(kDegree2);
  schmidt.replace(schmidt.find("    1, 0.0, 0.0\n"), 16, "    0, 0.0, 0.0\n");
  std::string beyond = std::string(kDegree2) + "    3,    0, 0.0, 0.0, 0.0, 0.0\n";
  std::string garbage = std::string(kDegree2) + "    2,    x, 0.0, 0.0, 0.0, 0.0\n";
  for (const std::string& text : {missing, duplicate, schmidt, beyond, garbage}) {
    std::istringstream in(text);
    ShaModel m;
    std::string error;
    EXPECT_FALSE(parse_sha(in, m, error)) << text;
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace
}  // namespace dss::gravity
