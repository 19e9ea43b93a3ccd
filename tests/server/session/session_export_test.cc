#include "server/session/session_export.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace odori::session {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(text.substr(start, end - start));
  return lines;
}

RawScore ScoreWith(std::string comment) {
  RawScore s;
  s.generation = 0;
  s.score_id = "1";
  s.evaluator = "e1";
  s.candidate = "g0c0";
  s.scores = {{"innovation", 7}};
  s.comment = std::move(comment);
  s.at = "2026-12-24T17:00:00Z";
  return s;
}

TEST(ScoresCsvTest, PlainCellsAreWrittenAsTheyCame) {
  const std::vector<protocol::Criterion> criteria = {{"innovation", 1, 10}};
  const std::string csv = ScoresCsv(criteria, {ScoreWith("clean, a bit stiff")},
                                    {{"e1", "s1", "Ms. Tanaka", "h", false, ""}});
  const auto lines = Lines(csv);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "generation,candidate,evaluator,evaluator_name,score_id,innovation,comment,stored_at,"
            "revises,latest");
  EXPECT_EQ(lines[1], "0,g0c0,e1,Ms. Tanaka,1,7,\"clean, a bit stiff\",2026-12-24T17:00:00Z,,1");
}

// CSV injection: a cell a spreadsheet would take for a formula is written as quoted text with an
// apostrophe before it; the same characters later in a cell change nothing.
TEST(ScoresCsvTest, CellsThatWouldBeFormulasAreWrittenAsText) {
  const std::vector<protocol::Criterion> criteria = {{"innovation", 1, 10}};
  const struct {
    std::string comment, cell;
  } cases[] = {
      {"=HYPERLINK(\"http://x\",\"y\")", "\"'=HYPERLINK(\"\"http://x\"\",\"\"y\"\")\""},
      {"+1+2", "\"'+1+2\""},
      {"-2+3", "\"'-2+3\""},
      {"@SUM(A1)", "\"'@SUM(A1)\""},
      {"\t=1", "\"'\t=1\""},
      {"\r=1", "\"'\r=1\""},
      {"'tis fine", "\"''tis fine\""},
      {"a=1+2", "a=1+2"},
      {"", ""},
  };
  for (const auto& c : cases) {
    const auto lines = Lines(ScoresCsv(criteria, {ScoreWith(c.comment)}, {}));
    ASSERT_EQ(lines.size(), 2u) << c.comment;
    EXPECT_EQ(lines[1], "0,g0c0,e1,,1,7," + c.cell + ",2026-12-24T17:00:00Z,,1") << c.comment;
  }
  // The evaluator's name, set by the operator, and a client's score_id are guarded too.
  RawScore named = ScoreWith("");
  named.score_id = "=1";
  const auto lines = Lines(ScoresCsv(criteria, {named}, {{"e1", "s1", "-Tanaka", "h", false, ""}}));
  EXPECT_EQ(lines[1], "0,g0c0,e1,\"'-Tanaka\",\"'=1\",7,,2026-12-24T17:00:00Z,,1");
}

// A revised score has a row per version, each with its time; the latest one counts. The
// version it revises is named (guarded like any client id), and only the same evaluator's
// revision supersedes a score.
TEST(ScoresCsvTest, EveryVersionOfARevisedScoreIsARowAndTheLatestCounts) {
  const std::vector<protocol::Criterion> criteria = {{"innovation", 1, 10}};
  RawScore first = ScoreWith(""), revised = ScoreWith("on second thought"), other = ScoreWith("");
  first.score_id = "-1";
  revised.score_id = "2";
  revised.revises = "-1";
  revised.scores = {{"innovation", 9}};
  revised.at = "2026-12-24T17:05:00Z";
  other.evaluator = "e2";
  other.score_id = "-1";
  const auto lines = Lines(ScoresCsv(criteria, {first, other, revised}, {}));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1], "0,g0c0,e1,,\"'-1\",7,,2026-12-24T17:00:00Z,,0");
  EXPECT_EQ(lines[2], "0,g0c0,e2,,\"'-1\",7,,2026-12-24T17:00:00Z,,1");
  EXPECT_EQ(lines[3], "0,g0c0,e1,,2,9,on second thought,2026-12-24T17:05:00Z,\"'-1\",1");
}

}  // namespace
}  // namespace odori::session
