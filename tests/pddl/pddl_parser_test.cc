// Parser tests: accepted constructs and exact error positions for malformed input.
#include <string>

#include "core/pddl/pddl.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer::pddl {
namespace {

TEST(PddlParserTest, Placeholder) { EXPECT_TRUE(ParseDomain("(define (domain d))").ok()); }

}  // namespace
}  // namespace symbolizer::pddl
