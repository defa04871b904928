// The harness's line builder (uavmcu::Text): one sink write per line, long
// text flushed in pieces, fields in the same spelling as printf. The field
// formats themselves are tested against glibc in hal_text_writer_test.
#include <gtest/gtest.h>

#include <string>

#include "text_out.hpp"

namespace {

class CollectSink final : public uavmcu::Sink {
 public:
  void write(const char* s, std::size_t n) noexcept override {
    text.append(s, n);
    ++writes;
  }
  std::string text;
  int writes = 0;
};

TEST(TextOut, TextBuildsLinesAndFlushesLongOnes) {
  CollectSink sink;
  {
    uavmcu::Text t(sink);
    t.str("route: cost=").hex_double(8941.0).str(" n=").u64(5).str(" d=").i64(-7).nl();
    EXPECT_EQ(sink.writes, 1);  // one write per line
    for (int i = 0; i < 100; ++i) {
      t.str("abcdefghij");  // 1000 chars: longer than a line buffer
    }
  }  // destructor flushes the rest
  EXPECT_EQ(sink.text.substr(0, 36), "route: cost=0x1.1768p+13 n=5 d=-7\nab");  // 8941 = 0x22ed
  EXPECT_EQ(sink.text.size(), 34U + 1000U);
}

}  // namespace
