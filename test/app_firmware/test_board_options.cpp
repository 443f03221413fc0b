// The emulated board's start-up options (QEMU's -append), including the fault-hook test options.
#include <gtest/gtest.h>

#include "firmware/board_options.hpp"

namespace dss::firmware {
namespace {

TEST(BoardOptions, EveryKeyIsParsedAndUnknownWordsIgnored) {
  BoardOptions o;
  parse_board_options("storage=/tmp/s.bin  chunk_delay_us=3000 junk hang_at_s=8 smash_stack_at_s=9", o);
  EXPECT_STREQ(o.storage, "/tmp/s.bin");
  EXPECT_EQ(o.chunk_delay_us, 3000u);
  EXPECT_EQ(o.hang_at_s, 8u);
  EXPECT_EQ(o.smash_stack_at_s, 9u);
}

TEST(BoardOptions, MalformedNumbersLeaveTheDefault) {
  BoardOptions o;
  parse_board_options("hang_at_s=8x chunk_delay_us=12345678 smash_stack_at_s=", o);
  EXPECT_EQ(o.hang_at_s, 0u);
  EXPECT_EQ(o.chunk_delay_us, 0u);
  EXPECT_EQ(o.smash_stack_at_s, 0u);
}

}  // namespace
}  // namespace dss::firmware
