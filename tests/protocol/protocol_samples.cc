// Prints one of every protocol message as the C++ codec writes it, one JSON per line, for the
// schema test (tests/protocol/schema_test.py) to check against protocol/schema/.
#include <cstdio>

#include "protocol/codec.h"
#include "tests/protocol/samples.h"

int main() {
  using namespace odori::protocol;
  for (const ClientMessage& m : testing::ClientSamples()) std::puts(Serialize(m).c_str());
  std::puts(Serialize(Welcome{"r1", "operator", "odori 0.1.0", "", "", {}}).c_str());
  std::puts(Serialize(Welcome{"r1", "evaluator", "odori 0.1.0", "s1", "e1", {}}).c_str());
  std::puts(Serialize(Result{"r2", R"({"session":"s1","state":"created"})"}).c_str());
  std::puts(Serialize(ErrorReply{"r3", ErrorCode::kForbidden, "operators only", ""}).c_str());
  std::puts(Serialize(ErrorReply{"", ErrorCode::kBadRequest, "the frame is not JSON", ""}).c_str());
  std::puts(
      Serialize(ErrorReply{"r4", ErrorCode::kBadRequest, "population: too small", "population"})
          .c_str());
  std::puts(Serialize(Event{"s1", 7, "score.accepted", R"({"candidate":"c-17"})"}).c_str());
  return 0;
}
