#include "server/net/byte_range.h"

#include <gtest/gtest.h>

namespace odori::net {
namespace {

using Kind = ByteRange::Kind;

TEST(ByteRangeTest, OnePartFromTheStartTheEndOrOpenEnded) {
  ByteRange r = ParseByteRange("bytes=0-99", 1000);
  EXPECT_EQ(r.kind, Kind::kPart);
  EXPECT_EQ(r.first, 0u);
  EXPECT_EQ(r.last, 99u);
  EXPECT_EQ(r.ContentRange(1000), "bytes 0-99/1000");
  r = ParseByteRange("bytes=900-", 1000);  // what a <video> asks when it seeks
  EXPECT_EQ(r.kind, Kind::kPart);
  EXPECT_EQ(r.first, 900u);
  EXPECT_EQ(r.last, 999u);
  r = ParseByteRange("bytes=-10", 1000);
  EXPECT_EQ(r.first, 990u);
  EXPECT_EQ(r.last, 999u);
  r = ParseByteRange("bytes=-5000", 1000);  // more than there is: all of it, as a part
  EXPECT_EQ(r.first, 0u);
  r = ParseByteRange("bytes=500-5000", 1000);  // cut at the end
  EXPECT_EQ(r.last, 999u);
}

TEST(ByteRangeTest, PastTheEndIsUnsatisfiable) {
  const ByteRange r = ParseByteRange("bytes=1000-", 1000);
  EXPECT_EQ(r.kind, Kind::kUnsatisfiable);
  EXPECT_EQ(r.ContentRange(1000), "bytes */1000");
  EXPECT_EQ(ParseByteRange("bytes=-0", 1000).kind, Kind::kUnsatisfiable);
}

TEST(ByteRangeTest, WhatItDoesNotReadIsAnsweredWithTheWholeBody) {
  for (const char* header : {"", "items=0-1", "bytes=0-1,5-6", "bytes=abc", "bytes=5-2", "bytes=-",
                             "bytes=1-x", "bytes=99999999999999999999999-"})
    EXPECT_EQ(ParseByteRange(header, 1000).kind, Kind::kWhole) << header;
}

}  // namespace
}  // namespace odori::net
